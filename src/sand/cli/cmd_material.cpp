// sand material [--material quartz|ice | --file F] [--json]   (--name: the old spelling)
// Prints the material's inputs and the derived contact constants (cgs).
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "sand/cli/commands.hpp"
#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/provenance.hpp"

namespace sand::cli {
namespace {

struct MaterialArgs {
  std::string name = "quartz";
  std::string file;
  bool json = false;
};

nlohmann::json derived_json(const DerivedConstants& d) {
  return {{"reduced_radius", d.reduced_radius}, {"mass", d.mass},
          {"moment_of_inertia", d.moment_of_inertia}, {"E_star", d.e_star},
          {"shear_modulus", d.shear_modulus}, {"a0", d.a0},
          {"delta_c", d.delta_c}, {"delta_0", d.delta_0},
          {"F_c", d.F_c}, {"t_c", d.t_c},
          {"E_roll", d.E_roll}, {"E_br", d.E_br},
          {"E_br_dt97", d.E_br_dt97}, {"E_break_jkr", d.E_break_jkr},
          {"k_r", d.k_r}, {"k_s", d.k_s},
          {"k_t", d.k_t}, {"zeta_crit", d.zeta_crit},
          {"phi_crit", d.phi_crit}, {"first_contact_energy", d.first_contact_energy}};
}

void run(const MaterialArgs& a, bool name_given) {
  if (name_given && !a.file.empty()) throw Error("material: give either --material or --file, not both");
  const Material m = a.file.empty() ? Material::by_name(a.name) : Material::from_toml_file(a.file);
  const DerivedConstants d = derive(m);
  if (a.json) {
    nlohmann::json j = derived_json(d);
    j["program"] = program_info();
    j["material"] = material_json(m);
    j["units"] = "cgs";
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::string s = fmt::format("material {} (cgs)\n", m.name);
  auto row = [&](const char* key, double v, const char* unit, const char* what) {
    s += fmt::format("  {:<22} {:>12.5g} {:<10} {}\n", key, v, unit, what);
  };
  s += "inputs\n";
  row("radius", m.radius, "cm", "monomer radius r0");
  row("density", m.density, "g/cm^3", "");
  row("surface_energy", m.surface_energy, "erg/cm^2", "gamma, per surface");
  row("youngs_modulus", m.youngs_modulus, "dyn/cm^2", "E");
  row("poisson_ratio", m.poisson_ratio, "", "nu");
  row("xi_crit", m.xi_crit, "cm", "critical rolling displacement");
  s += "derived (R = r0/2)\n";
  row("mass", d.mass, "g", "m0");
  row("E_star", d.e_star, "dyn/cm^2", "E/(2(1-nu^2))");
  row("a0", d.a0, "cm", "equilibrium contact radius");
  row("delta_0", d.delta_0, "cm", "equilibrium overlap");
  row("delta_c", d.delta_c, "cm", "critical pull-apart distance");
  row("F_c", d.F_c, "dyn", "pull-off force 3 pi gamma R");
  row("t_c", d.t_c, "s", "sqrt(m0 delta_c / F_c)");
  row("E_roll", d.E_roll, "erg", "6 pi^2 gamma R xi_crit");
  row("E_br", d.E_br, "erg", "seed's scaled breaking energy (A = 2.8e3)");
  row("E_br_dt97", d.E_br_dt97, "erg", "DT97 breaking energy (A = 43)");
  row("E_break_jkr", d.E_break_jkr, "erg", "JKR energy equilibrium -> break (1.5426 F_c delta_c)");
  row("k_r", d.k_r, "dyn/cm", "rolling spring 4 F_c/R");
  row("k_s", d.k_s, "dyn/cm", "sliding spring 8 a0 G*");
  row("k_t", d.k_t, "erg", "twisting spring 16/3 (G/2) a0^3");
  row("zeta_crit", d.zeta_crit, "cm", "critical sliding displacement");
  row("phi_crit", d.phi_crit, "rad", "critical twisting angle");
  row("first_contact_energy", d.first_contact_energy, "erg", "extra loss at first contact");
  std::fputs(s.c_str(), stdout);
}

}  // namespace

void register_material(CLI::App& app) {
  auto args = std::make_shared<MaterialArgs>();
  auto* cmd = app.add_subcommand("material", "Print a material's inputs and derived contact constants (cgs)");
  // --material as every other command spells it; --name, the first spelling, still works.
  auto* name = cmd->add_option("--material,--name", args->name, "Preset: quartz (default) or ice");
  cmd->add_option("--file", args->file, "TOML file (keys radius, density, surface_energy, youngs_modulus, "
                                         "poisson_ratio, xi_crit[, first_contact_energy]; values may carry units)");
  cmd->add_flag("--json", args->json, "JSON output");
  cmd->callback([args, name] { run(*args, name->count() > 0); });
}

}  // namespace sand::cli
