// sand generate: build an aggregate with one of the generators of sand::aggregate and write it
// as extended XYZ (docs/file-format.md).
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sand/aggregate/generate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/units.hpp"

namespace sand::cli {

void register_generate(CLI::App& app) {
  struct Opts {
    aggregate::GeneratorSpec spec;
    std::string radius = "0.6um";
    std::string output;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  std::string methods;
  for (const auto& m : aggregate::generator_methods()) methods += (methods.empty() ? "" : "|") + m;
  auto* cmd = app.add_subcommand("generate", "Generate an aggregate of equal monomers and write it as extended XYZ");
  cmd->add_option("--method,-m", o->spec.method, "Generator: " + methods)->capture_default_str();
  cmd->add_option("-n", o->spec.n, "Number of monomers")->required()->transform(integer_in(1, 10000000));
  cmd->add_option("--df", o->spec.df, "Fractal dimension D_f (tpca; compact bisects its own)")
      ->capture_default_str()
      ->check(real_in(1.0, 3.0));
  cmd->add_option("--kf", o->spec.kf, "Fractal prefactor k_f (tpca, compact)")
      ->capture_default_str()
      ->check(real_in(0.0, 1000.0, true));
  cmd->add_option("--radius", o->radius, "Monomer radius (a length, e.g. 0.6um; bare number = cm)")->capture_default_str();
  cmd->add_option("--seed", o->spec.seed, "Random seed")->required()->transform(seed_value());
  cmd->add_option("--rg-convention", o->spec.rg_convention, "tpca R_g convention: point-mass | filippov")->capture_default_str();
  cmd->add_option("--target-phi", o->spec.target_phi, "compact: target phi_sigma (exact area)")
      ->capture_default_str()
      ->check(real_in(0.0, 1.0, true, true));
  cmd->add_option("--max-restarts", o->spec.max_restarts, "tpca: restarts before giving up")
      ->capture_default_str()
      ->transform(integer_in(0, 10000));
  cmd->add_option("-o,--output", o->output, "Output file (.xyz)")->required();
  cmd->add_flag("--json", o->json, "Print a JSON record (inputs and structure measures) on stdout");
  cmd->callback([o] {
    o->spec.monomer_radius = units::parse(o->radius, units::Dimension::length, "--radius");
    require_positive(o->spec.monomer_radius, "--radius", o->radius);
    const aggregate::Aggregate agg = aggregate::generate(o->spec);
    aggregate::write_xyz(o->output, agg);
    if (o->json) {
      const aggregate::Structure s = aggregate::measure(agg);
      nlohmann::json j = program_info();
      j["command"] = "generate";
      j["inputs"] = {{"method", o->spec.method},   {"n", o->spec.n},
                     {"df", o->spec.df},           {"kf", o->spec.kf},
                     {"monomer_radius", o->spec.monomer_radius},
                     {"seed", o->spec.seed},       {"rg_convention", o->spec.rg_convention},
                     {"target_phi", o->spec.target_phi}, {"units", "cgs"}};
      j["output"] = o->output;
      j["info"] = agg.info;
      j["n"] = s.n;
      j["r_g"] = s.r_g;
      j["r_out"] = s.r_out;
      j["r_sigma"] = s.r_sigma;
      j["phi_sigma"] = s.phi_sigma;
      j["coordination"] = s.coordination;
      j["area_method"] = s.area_method;
      j["orientations"] = s.orientations;
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::fprintf(stderr, "sand: wrote %zu monomers (%s) to %s\n", agg.size(), o->spec.method.c_str(), o->output.c_str());
    }
  });
}

}  // namespace sand::cli
