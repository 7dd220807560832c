// sand measure: structure measures of an aggregate file (extended XYZ) or a generator spec.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"
#include "sand/collision/setup.hpp"
#include "sand/collision/source_spec.hpp"
#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/units.hpp"

namespace sand::cli {

void register_measure(CLI::App& app) {
  struct Opts {
    std::string file;
    aggregate::MeasureOptions mo;
    std::string density;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("measure", "Structure measures of an aggregate: phi_sigma, R_sigma, R_out, R_g, coordination");
  cmd->add_option("file", o->file,
                  "Aggregate: an extended XYZ file or a generator spec like tpca:n=200,df=2,kf=1.6 (as collide takes)")
      ->required();
  cmd->add_option("--orientations", o->mo.orientations, "Directions of the orientation average of sigma")
      ->capture_default_str()
      ->transform(integer_in(1, 100000));
  cmd->add_option("--area", o->mo.area_method, "Projected-area method: exact (union of discs) | pixel (seed-like)")
      ->capture_default_str();
  cmd->add_option("--pixel-size", o->mo.pixel_size, "Pixel side in monomer radii (pixel method; 0 = default 0.5, the seed-like resolution)")
      ->capture_default_str()
      ->check(real_in(0.0, 100.0));
  cmd->add_option("--density", o->density, "Monomer material density for the mass (default: quartz, 2.65 g/cm^3)");
  cmd->add_option("--seed", o->mo.seed, "Seed of the random turn of the direction lattice")
      ->capture_default_str()
      ->transform(seed_value());
  cmd->add_flag("--json", o->json, "Print JSON (lengths in cm, mass in g)");
  cmd->callback([o] {
    const double rho = o->density.empty() ? Material::quartz().density
                                          : units::parse(o->density, units::Dimension::density, "--density");
    if (!(rho > 0)) throw Error(fmt::format("--density must be positive, got {}", o->density));
    // A spec is built as collide builds its projectile (quartz radius; no seed= means collide's
    // default --seed 1), so `measure SPEC` measures what `collide SPEC ...` collides.
    const collision::AggregateSource src = collision::parse_source(o->file);
    const aggregate::Aggregate agg = src.file.empty() ? collision::load_source(src, Material::quartz(), 1, 1)
                                                      : aggregate::read_xyz(o->file);
    const aggregate::Structure s = aggregate::measure(agg, o->mo);
    const double a = agg.monomer_radius;
    const double mass = static_cast<double>(s.n) * 4.0 / 3.0 * M_PI * a * a * a * rho;
    const double ratio = s.r_out / s.r_sigma;
    const double fit = 1.21 * std::pow(ratio, -0.3) * std::pow(static_cast<double>(s.n), -0.33);
    const auto ncomp = s.components;
    if (o->json) {
      nlohmann::json j = program_info();
      j["command"] = "measure";
      j["inputs"] = {{"file", o->file},
                     {"orientations", o->mo.orientations},
                     {"area", o->mo.area_method},
                     {"pixel_size_a", o->mo.pixel_size},
                     {"density", rho},
                     {"seed", o->mo.seed}};
      j["units"] = "cgs (lengths cm, area cm^2, mass g)";
      j["n"] = s.n;
      j["monomer_radius"] = a;
      j["sigma"] = s.sigma;
      j["sigma_spread"] = s.sigma_spread;
      j["r_sigma"] = s.r_sigma;
      j["phi_sigma"] = s.phi_sigma;
      j["r_out"] = s.r_out;
      j["r_g"] = s.r_g;
      j["r_out_over_r_sigma"] = ratio;
      j["phi_sigma_pd09_fit"] = fit;  // 1.21 (R_out/R_sigma)^-0.3 N^-0.33, valid for R_out/R_sigma > 1.2
      j["coordination"] = s.coordination;
      j["contacts"] = s.contacts;
      j["components"] = ncomp;
      j["mass"] = mass;
      j["area_method"] = s.area_method;
      j["orientations"] = s.orientations;
      j["pixel_size"] = s.pixel_size;
      j["aggregate_info"] = agg.info;
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("file          %s\n", o->file.c_str());
      std::printf("n             %zu\n", s.n);
      std::printf("a             %.6g cm\n", a);
      std::printf("sigma         %.6g cm^2 (%s, %zu directions%s)\n", s.sigma, s.area_method.c_str(), s.orientations,
                  s.area_method == "pixel" ? fmt::format(", pixel {:.3g} a", s.pixel_size / a).c_str() : "");
      std::printf("R_sigma       %.6g cm = %.4f a\n", s.r_sigma, s.r_sigma / a);
      std::printf("phi_sigma     %.4f\n", s.phi_sigma);
      std::printf("R_out         %.6g cm = %.4f a (R_out/R_sigma = %.3f; PD09 fit phi = %.4f)\n", s.r_out, s.r_out / a, ratio, fit);
      std::printf("R_g           %.6g cm = %.4f a\n", s.r_g, s.r_g / a);
      std::printf("coordination  %.4f (%zu contacts, %zu component%s)\n", s.coordination, s.contacts, ncomp, ncomp == 1 ? "" : "s");
      std::printf("mass          %.6g g (density %.4g g/cm^3)\n", mass, rho);
    }
  });
}

}  // namespace sand::cli
