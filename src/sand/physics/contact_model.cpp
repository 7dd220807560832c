#include "sand/physics/contact_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sand/core/error.hpp"

namespace sand::physics {
namespace {

using D = DerivedConstants;
using P = BreakCost;

// The parameter points each row is validated at (`sand validate models`, the scripts).
constexpr std::array kOnePoint{BreakCost{}};
// The family between first-contact(-every) and break-scaled, at its ends and inside.
constexpr std::array kFamilyPoints{BreakCost{0.0, true}, BreakCost{0.3, true}, BreakCost{1.0, true},
                                   BreakCost{0.3, false}};

// The share of E_br beyond the JKR break that break-scaled charges when a contact breaks.
double break_share(const D& d) { return std::max(0.0, d.E_br - d.E_break_jkr); }

// One row per preset, in the order of ContactModel. `energies` is the only place a preset's
// losses are derived; `expected` states what the preset claims, from its definition (the tests
// check that the two agree, validate that the engine does it). E_fc is the material's resolved
// first-contact energy, E_br - 0.9355 F_c delta_c unless a material file sets it, so for the
// presets below "a pair sticks below E_cycle_jkr + E_fc" is "below E_br".
constexpr std::array kModels{
    ContactModelInfo{
        ContactModel::jkr, "jkr", "JKR hysteresis and friction only (DT97, Wada et al. 2007)",
        [](const D&, const P&) { return ModelEnergies{}; },
        // Sticks below the touch-to-break JKR cycle, 0.9355 F_c delta_c; breaking from rest costs the
        // JKR break, 1.5426 F_c delta_c.
        [](const D& d, const P&) { return ModelExpectations{d.E_cycle_jkr, d.E_break_jkr}; }, 0.01, false,
        kOnePoint},
    ContactModelInfo{
        ContactModel::first_contact, "first-contact",
        "E_br - 0.9355 F_c delta_c removed once per pair, at its first touch",
        [](const D& d, const P&) { return ModelEnergies{d.first_contact_energy, false, 0.0}; },
        [](const D& d, const P&) { return ModelExpectations{d.E_cycle_jkr + d.first_contact_energy, d.E_break_jkr}; },
        0.02, false, kOnePoint},
    ContactModelInfo{
        ContactModel::first_contact_every, "first-contact-every",
        "E_br - 0.9355 F_c delta_c removed at every contact formation",
        [](const D& d, const P&) { return ModelEnergies{d.first_contact_energy, true, 0.0}; },
        [](const D& d, const P&) { return ModelExpectations{d.E_cycle_jkr + d.first_contact_energy, d.E_break_jkr}; },
        0.02, false, kOnePoint},
    ContactModelInfo{
        ContactModel::break_scaled, "break-scaled",
        "a contact costs E_br(scaled) to break; the first touch charges 0.6071 F_c delta_c",
        // A contact at rest costs E_br to break: the JKR part is E_break_jkr, the rest is charged
        // at the break. A head-on pair then sticks below 1/2 mu v^2 = E_br when the first touch
        // takes E_br - (touch-to-break JKR cycle) - break_extra = E_break_jkr - cycle.
        [](const D& d, const P&) {
          ModelEnergies e;
          e.break_extra = break_share(d);
          e.first_contact = std::max(0.0, d.first_contact_energy - e.break_extra);
          return e;
        },
        // Breaking from rest costs E_br; a pair sticks below E_cycle_jkr + E_fc (E_br), or below
        // what the break alone costs if a material's E_fc is smaller.
        [](const D& d, const P&) {
          return ModelExpectations{d.E_cycle_jkr + std::max(d.first_contact_energy, d.E_br - d.E_break_jkr),
                                   std::max(d.E_br, d.E_break_jkr)};
        },
        0.02, false, kOnePoint},
    ContactModelInfo{
        ContactModel::break_cost, "break-cost",
        "a contact costs E_break_jkr + beta (E_br - E_break_jkr) to break (--break-cost beta); "
        "the first touch charges the rest of E_br, once or at every formation",
        // The same arithmetic as break-scaled with beta of its break extra: beta = 1 gives its
        // energies to the bit, beta = 0 those of first-contact(-every).
        [](const D& d, const P& p) {
          ModelEnergies e;
          e.break_extra = p.beta * break_share(d);
          e.first_contact = std::max(0.0, d.first_contact_energy - e.break_extra);
          e.every_contact = p.every;
          return e;
        },
        [](const D& d, const P& p) {
          const double cost = d.E_break_jkr + p.beta * (d.E_br - d.E_break_jkr);
          return ModelExpectations{d.E_cycle_jkr + std::max(d.first_contact_energy, cost - d.E_break_jkr), cost};
        },
        0.02, true, kFamilyPoints},
};

constexpr bool rows_in_enum_order() {
  for (std::size_t k = 0; k < kModels.size(); ++k)
    if (static_cast<std::size_t>(kModels[k].model) != k || kModels[k].validated.empty()) return false;
  return true;
}
static_assert(rows_in_enum_order(), "kModels: one row per ContactModel, in its order, each with a validated point");

constexpr ContactModel kDefault = default_contact_model();

}  // namespace

std::span<const ContactModelInfo> contact_models() { return kModels; }

const ContactModelInfo& contact_model_info(ContactModel model) {
  const auto k = static_cast<std::size_t>(model);
  if (k >= kModels.size()) throw Error(fmt::format("contact model: no preset number {}", k));
  return kModels[k];
}

std::string_view name(ContactModel model) {
  const auto k = static_cast<std::size_t>(model);
  return k < kModels.size() ? kModels[k].name : "unknown";
}

std::string contact_model_names() {
  std::string out = "pd09";
  for (const auto& m : kModels) out += fmt::format("|{}", m.name);
  return out;
}

ContactModel parse_contact_model(std::string_view text, std::string_view where) {
  if (text == "pd09") return kDefault;
  for (const auto& m : kModels)
    if (m.name == text) return m.model;
  throw Error(fmt::format("{}: unknown contact model '{}' (known: {})", where, text, contact_model_names()));
}

ContactModel resolve_contact_model(std::string_view requested, const Material& material, std::string_view where) {
  if (!requested.empty()) return parse_contact_model(requested, where);
  if (!material.contact_model.empty())
    return parse_contact_model(material.contact_model, fmt::format("material '{}': model", material.name));
  return kDefault;
}

void check_break_cost(const BreakCost& p, std::string_view where) {
  if (!std::isfinite(p.beta) || p.beta < 0.0 || p.beta > 1.0)
    throw Error(fmt::format("{}: the break cost beta must be in [0, 1], got {}", where, p.beta));
}

BreakCost break_cost_from_options(ContactModel model, double beta, std::string_view first_contact,
                                  std::string_view where) {
  const ContactModelInfo& info = contact_model_info(model);
  if (!info.family && (beta >= 0 || !first_contact.empty()))
    throw Error(fmt::format("{}--break-cost and --first-contact go with --model break-cost", where));
  if (!info.family) return {};
  if (beta < 0) throw Error(fmt::format("{}--model {} needs --break-cost BETA (in [0, 1])", where, info.name));
  const BreakCost p{beta, first_contact != "once"};
  check_break_cost(p, std::string(where) + "--break-cost");
  return p;
}

std::string describe(ContactModel model, const BreakCost& p) {
  const ContactModelInfo& info = contact_model_info(model);
  if (!info.family) return std::string(info.name);
  return fmt::format("{} beta={:g} {}", info.name, p.beta, p.every ? "every" : "once");
}

std::string command_line(ContactModel model, const BreakCost& p) {
  const ContactModelInfo& info = contact_model_info(model);
  if (!info.family) return fmt::format("--model {}", info.name);
  return fmt::format("--model {} --break-cost {:g} --first-contact {}", info.name, p.beta, p.every ? "every" : "once");
}

ModelEnergies model_energies(ContactModel model, const DerivedConstants& d, const BreakCost& p) {
  return contact_model_info(model).energies(d, p);
}

ModelExpectations model_expectations(ContactModel model, const DerivedConstants& d, const BreakCost& p) {
  return contact_model_info(model).expected(d, p);
}

nlohmann::json model_json(ContactModel model, const BreakCost& p, const DerivedConstants& d) {
  const ContactModelInfo& info = contact_model_info(model);
  const ModelEnergies me = info.energies(d, p);
  nlohmann::json j = {{"name", info.name},
                      {"description", describe(model, p)},
                      {"first_contact_energy", me.first_contact},
                      {"every_contact", me.every_contact},
                      {"break_extra_energy", me.break_extra},
                      {"units", "erg"}};
  if (info.family) {
    j["break_cost"] = p.beta;
    j["first_contact"] = p.every ? "every" : "once";
  }
  return j;
}

}  // namespace sand::physics
