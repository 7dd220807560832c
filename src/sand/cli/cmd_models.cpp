// sand models [--material NAME_OR_FILE] [--json] [--options]
// Lists the contact-model presets from the registry (physics/contact_model.hpp): each one's
// summary, the energies it charges for the material and what it claims a monomer pair does (the
// values `sand validate models` measures), at each parameter point validate runs for the family.
// --options prints one line of command-line options per such point, for scripts.
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sand/cli/commands.hpp"
#include "sand/cli/material_option.hpp"
#include "sand/core/material.hpp"
#include "sand/core/provenance.hpp"
#include "sand/physics/contact_model.hpp"

namespace sand::cli {
namespace {

struct ModelsArgs {
  std::string material = "quartz";
  bool json = false, options = false;
};

void run(const ModelsArgs& a) {
  namespace ph = sand::physics;
  const Material m = Material::resolve(a.material);
  const DerivedConstants d = derive(m);
  if (a.options) {
    for (const auto& info : ph::contact_models())
      for (const auto& p : info.validated) std::printf("%s\n", ph::command_line(info.model, p).c_str());
    return;
  }
  const auto v_stick = [&](double e) { return std::sqrt(4.0 * e / d.mass); };  // 1/2 (m0/2) v^2 = e
  if (a.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& info : ph::contact_models()) {
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : info.validated) {
        nlohmann::json j = ph::model_json(info.model, p, d);
        const ph::ModelExpectations x = ph::model_expectations(info.model, d, p);
        j["sticking_energy"] = x.sticking_energy;
        j["sticking_velocity"] = v_stick(x.sticking_energy);
        j["separation_energy"] = x.separation_energy;
        j["command_line"] = ph::command_line(info.model, p);
        points.push_back(std::move(j));
      }
      list.push_back({{"name", info.name},
                      {"summary", info.summary},
                      {"default", info.model == ph::default_contact_model()},
                      {"family", info.family},
                      {"points", std::move(points)}});
    }
    const nlohmann::json out = {{"program", program_info()},
                                {"material", material_json(m)},
                                {"models", std::move(list)},
                                {"default", ph::name(ph::default_contact_model())},
                                {"aliases", {{"pd09", ph::name(ph::default_contact_model())}}},
                                {"units", "cgs: erg, cm/s"}};
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::string s = fmt::format(
      "contact-model presets (docs/contact-models.md); pd09 = {}, the default. Material {}:\n"
      "E_br = {:.4g} erg, F_c delta_c = {:.4g} erg; a pair sticks below 1/2 mu v^2 = E_stick (mu = m0/2),\n"
      "a contact at rest costs E_sep to break.\n\n",
      ph::name(ph::default_contact_model()), m.name, d.E_br, d.F_c * d.delta_c);
  s += fmt::format("  {:<28} {:>11} {:>6} {:>11} {:>11} {:>9} {:>11}\n", "", "first touch", "every", "break extra",
                   "E_stick", "v_stick", "E_sep");
  s += fmt::format("  {:<28} {:>11} {:>6} {:>11} {:>11} {:>9} {:>11}\n", "", "[erg]", "", "[erg]", "[erg]", "[cm/s]",
                   "[erg]");
  for (const auto& info : ph::contact_models()) {
    s += fmt::format("{}: {}\n", info.name, info.summary);
    for (const auto& p : info.validated) {
      const ph::ModelEnergies e = ph::model_energies(info.model, d, p);
      const ph::ModelExpectations x = ph::model_expectations(info.model, d, p);
      s += fmt::format("  {:<28} {:>11.4g} {:>6} {:>11.4g} {:>11.4g} {:>9.5g} {:>11.4g}\n", ph::describe(info.model, p),
                       e.first_contact, e.every_contact ? "yes" : "no", e.break_extra, x.sticking_energy,
                       v_stick(x.sticking_energy), x.separation_energy);
    }
  }
  std::fputs(s.c_str(), stdout);
}

}  // namespace

void register_models(CLI::App& app) {
  auto args = std::make_shared<ModelsArgs>();
  auto* cmd = app.add_subcommand("models", "List the contact-model presets, their energies and expected values");
  add_material_option(cmd, args->material, "", "the energies and values are resolved for it");
  cmd->add_flag("--json", args->json, "JSON output");
  cmd->add_flag("--options", args->options,
                "one line of command-line options per preset (and per checked point of a family), for scripts");
  cmd->callback([args] { run(*args); });
}

}  // namespace sand::cli
