#include "sand/physics/engine_options.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "sand/core/error.hpp"

namespace sand::physics {
namespace {

using D = units::Dimension;
using K = EngineOption::Kind;
using I = EngineOption::Id;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool always(const EngineOptions&) { return true; }
bool with_break_cost(const EngineOptions& e) { return contact_model_info(e.model).family; }
void no_set(EngineOptions&, double) {}

// One row per member of EngineOptions (break_cost holds two: its beta and first_contact).
const std::array kOptions{
    EngineOption{"dt", "dt", K::number, D::time, 0.0, kInf, false, "s",
                 "time step; 0 = automatic, dt_fraction t_c (the engine refuses one above its stability limit)",
                 I::always, true, always, [](const EngineOptions& e) { return nlohmann::json(e.dt); },
                 [](EngineOptions& e, double v) { e.dt = v; }},
    EngineOption{"dt_fraction", "dt-fraction", K::number, D::dimensionless, 1e-6, 1.0, false, "",
                 "the automatic time step as a fraction of t_c", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.dt_fraction); },
                 [](EngineOptions& e, double v) { e.dt_fraction = v; }},
    EngineOption{"threads", "threads", K::integer, D::dimensionless, 1.0, 1024.0, false, "",
                 "threads of the engine (the results do not depend on it)", I::never, false, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.threads); },
                 [](EngineOptions& e, double v) { e.threads = static_cast<int>(v); }},
    EngineOption{"model", "model", K::model, D::dimensionless, 0.0, 0.0, false, "",
                 "contact-model preset (contact_model.hpp, docs/contact-models.md)", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(std::string(name(e.model))); }, no_set},
    EngineOption{"break_cost", "break-cost", K::number, D::dimensionless, 0.0, 1.0, false, "",
                 "with model break-cost: the share beta of E_br - E_break_jkr a break costs", I::always, true,
                 with_break_cost, [](const EngineOptions& e) { return nlohmann::json(e.break_cost.beta); },
                 [](EngineOptions& e, double v) { e.break_cost.beta = v; }},
    EngineOption{"first_contact", "first-contact", K::choice, D::dimensionless, 0.0, 0.0, false, "",
                 "with model break-cost: the first-contact loss at every contact formation (every) or once per "
                 "pair (once)",
                 I::always, true, with_break_cost,
                 [](const EngineOptions& e) { return nlohmann::json(e.break_cost.every ? "every" : "once"); }, no_set},
    EngineOption{"inelastic", "", K::flag, D::dimensionless, 0.0, 0.0, false, "",
                 "false: the rolling, sliding and twisting springs never slip (energy tests)", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.inelastic); },
                 [](EngineOptions& e, double v) { e.inelastic = v != 0.0; }},
    EngineOption{"breaking", "", K::flag, D::dimensionless, 0.0, 0.0, false, "", "false: contacts never break",
                 I::always, true, always, [](const EngineOptions& e) { return nlohmann::json(e.breaking); },
                 [](EngineOptions& e, double v) { e.breaking = v != 0.0; }},
    EngineOption{"viscoelastic_tvis", "tvis", K::number, D::time, 0.0, 1e6, false, "s",
                 "viscoelastic normal damping time; 0 = off (as the seed)", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.viscoelastic_tvis); },
                 [](EngineOptions& e, double v) { e.viscoelastic_tvis = v; }},
    EngineOption{"rolling_modifier", "", K::number, D::dimensionless, 0.0, kInf, true, "",
                 "factor on the rolling stiffness k_r (comparisons with other codes)", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.rolling_modifier); },
                 [](EngineOptions& e, double v) { e.rolling_modifier = v; }},
    EngineOption{"sliding_modifier", "", K::number, D::dimensionless, 0.0, kInf, true, "",
                 "factor on the sliding stiffness k_s", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.sliding_modifier); },
                 [](EngineOptions& e, double v) { e.sliding_modifier = v; }},
    EngineOption{"twisting_modifier", "", K::number, D::dimensionless, 0.0, kInf, true, "",
                 "factor on the twisting stiffness k_t", I::always, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.twisting_modifier); },
                 [](EngineOptions& e, double v) { e.twisting_modifier = v; }},
    EngineOption{"event_energy_correction", "", K::flag, D::dimensionless, 0.0, 0.0, false, "",
                 "false: keep the energy a step makes up when a contact forms or breaks inside it (for showing "
                 "the first-order error it removes)",
                 I::when_not_default, true, always,
                 [](const EngineOptions& e) { return nlohmann::json(e.event_energy_correction); },
                 [](EngineOptions& e, double v) { e.event_energy_correction = v != 0.0; }},
};

}  // namespace

std::span<const EngineOption> engine_options() { return kOptions; }

const EngineOption& engine_option(std::string_view key) {
  for (const auto& o : kOptions)
    if (o.key == key) return o;
  std::string keys;
  for (const auto& o : kOptions) keys += fmt::format("{}{}", keys.empty() ? "" : ", ", o.key);
  throw Error(fmt::format("engine option: unknown key '{}' (known: {})", key, keys));
}

std::string range_text(const EngineOption& o) {
  if (std::isinf(o.max)) return fmt::format("{} {:g}", o.min_open ? ">" : ">=", o.min);
  return fmt::format("in {}{:g}, {:g}]", o.min_open ? "(" : "[", o.min, o.max);
}

void set_number(EngineOptions& e, const EngineOption& o, double value, std::string_view where) {
  const bool in = std::isfinite(value) && (o.min_open ? value > o.min : value >= o.min) && value <= o.max &&
                  (o.kind != EngineOption::Kind::integer || value == std::floor(value));
  if (!in)
    throw Error(fmt::format("{}: must be {}{}, got {:g}", where, o.kind == EngineOption::Kind::integer ? "an integer " : "",
                            range_text(o), value));
  o.set(e, value);
}

void set_flag(EngineOptions& e, const EngineOption& o, bool value) {
  if (o.kind != EngineOption::Kind::flag) throw Error(fmt::format("engine option {}: not a flag", o.key));
  o.set(e, value ? 1.0 : 0.0);
}

nlohmann::json engine_json(const EngineOptions& e) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& o : kOptions)
    if (o.applies(e)) j[std::string(o.key)] = o.get(e);
  return j;
}

nlohmann::json engine_id_json(const EngineOptions& e) {
  const EngineOptions defaults;
  nlohmann::json j = nlohmann::json::object();
  for (const auto& o : kOptions) {
    if (o.id == EngineOption::Id::never || !o.applies(e)) continue;
    nlohmann::json v = o.get(e);
    if (o.id == EngineOption::Id::when_not_default && v == o.get(defaults)) continue;
    j[std::string(o.key)] = std::move(v);
  }
  return j;
}

}  // namespace sand::physics
