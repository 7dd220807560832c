#include "sand/physics/contact_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "sand/core/error.hpp"

namespace sand::physics {
namespace {

constexpr std::array kModels{
    ContactModelInfo{ContactModel::jkr, "jkr", "JKR hysteresis and friction only (DT97, Wada et al. 2007)"},
    ContactModelInfo{ContactModel::first_contact, "first-contact",
                     "E_br - 0.9355 F_c delta_c removed once per pair, at its first touch"},
    ContactModelInfo{ContactModel::first_contact_every, "first-contact-every",
                     "E_br - 0.9355 F_c delta_c removed at every contact formation"},
    ContactModelInfo{ContactModel::break_scaled, "break-scaled",
                     "a contact costs E_br(scaled) to break; the first touch charges 0.6071 F_c delta_c"},
    ContactModelInfo{ContactModel::break_cost, "break-cost",
                     "a contact costs E_break_jkr + beta (E_br - E_break_jkr) to break (--break-cost beta); "
                     "the first touch charges the rest of E_br, once or at every formation"},
};

constexpr ContactModel kDefault = default_contact_model();

}  // namespace

std::span<const ContactModelInfo> contact_models() { return kModels; }

std::string_view name(ContactModel model) {
  for (const auto& m : kModels)
    if (m.model == model) return m.name;
  return "unknown";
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
  const bool family = model == ContactModel::break_cost;
  if (!family && (beta >= 0 || !first_contact.empty()))
    throw Error(fmt::format("{}--break-cost and --first-contact go with --model break-cost", where));
  if (!family) return {};
  if (beta < 0) throw Error(fmt::format("{}--model break-cost needs --break-cost BETA (in [0, 1])", where));
  const BreakCost p{beta, first_contact != "once"};
  check_break_cost(p, std::string(where) + "--break-cost");
  return p;
}

std::string describe(ContactModel model, const BreakCost& p) {
  if (model != ContactModel::break_cost) return std::string(name(model));
  return fmt::format("break-cost beta={:g} {}", p.beta, p.every ? "every" : "once");
}

ModelEnergies model_energies(ContactModel model, const DerivedConstants& d, const BreakCost& p) {
  ModelEnergies e;
  switch (model) {
    case ContactModel::jkr:
      break;
    case ContactModel::first_contact:
      e.first_contact = d.first_contact_energy;
      break;
    case ContactModel::first_contact_every:
      e.first_contact = d.first_contact_energy;
      e.every_contact = true;
      break;
    case ContactModel::break_scaled:
      // A contact at rest costs E_br to break: the JKR part is E_break_jkr, the rest is
      // charged at the break. A head-on pair then sticks below 1/2 mu v^2 = E_br when the first
      // touch takes E_br - (touch-to-break JKR cycle) - break_extra = E_break_jkr - cycle.
      e.break_extra = std::max(0.0, d.E_br - d.E_break_jkr);
      e.first_contact = std::max(0.0, d.first_contact_energy - e.break_extra);
      break;
    case ContactModel::break_cost:
      // The same arithmetic as break-scaled with beta of its break extra: beta = 1 gives its
      // energies to the bit, beta = 0 those of first-contact(-every).
      e.break_extra = p.beta * std::max(0.0, d.E_br - d.E_break_jkr);
      e.first_contact = std::max(0.0, d.first_contact_energy - e.break_extra);
      e.every_contact = p.every;
      break;
  }
  return e;
}

}  // namespace sand::physics
