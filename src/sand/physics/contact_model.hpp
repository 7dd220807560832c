#pragma once
/// \file contact_model.hpp
/// The registry of contact-model presets: which extra losses, beyond the JKR hysteresis and the
/// rolling / sliding / twisting friction, a run charges. The seed (Paszun & Dominik 2009) says
/// only that energy is dissipated "upon the first contact of two particles" so that a monomer
/// pair sticks up to ~1 m/s, and that its energies are normalised by an empirical break-up
/// energy E_br(scaled); the presets are the readings of that sentence we can test against its
/// tables (docs/contact-models.md has the equations, docs/calibration.md the evidence).
///
/// One row per preset (`kModels` in contact_model.cpp): its name and summary, how its energies
/// (ModelEnergies) derive from the material's DerivedConstants and the break-cost parameters,
/// what it claims a monomer pair does (ModelExpectations: the sticking threshold and the cost of
/// breaking a contact at rest, written from the claim, not from the energies; `sand validate`
/// measures both and the tests compare them with the energies), and whether it takes the
/// break-cost parameters (its options, study keys and record keys). The CLI (`sand models`,
/// `--model` help), Python (`sand.contact_models()`), `sand validate models`, the scripts and
/// the record's "model" read the table. The rows today (quartz figures in docs/contact-models.md):
///
///   jkr                  no extra loss (Dominik & Tielens 1997, Wada et al. 2007); a pair
///                        sticks below 1/2 mu v^2 = 0.9355 F_c delta_c (0.1326 m/s, quartz)
///   first-contact        E_fc = E_br - 0.9355 F_c delta_c, once per pair (first touch only)
///   first-contact-every  the same E_fc at every contact formation (re-contacts, new contacts
///                        made while restructuring)
///   break-scaled         a contact costs E_br(scaled) to break: E_br - 1.5426 F_c delta_c on
///                        top of the JKR break (a separating pair that holds less snaps back
///                        into contact); the first touch charges what is left for a pair to
///                        stick below 1/2 mu v^2 = E_br, 0.6071 F_c delta_c
///   break-cost           the family between them (issue 23): a break costs E_break_jkr +
///                        beta (E_br - E_break_jkr) (refused as in break-scaled when the pair
///                        cannot pay), the first touch charges E_fc - beta (E_br - E_break_jkr),
///                        once per pair or at every formation. beta = 0, every: first-contact-
///                        every; beta = 0, once: first-contact; beta = 1, once: break-scaled, to
///                        the bit. A pair sticks below 1/2 mu v^2 = E_br for every beta.
///   pd09                 an alias, not a row: the preset the calibration at N = 1000 picked
///
/// The event hooks at the end of this header (on_contact_formed, on_contact_broken) are the whole
/// event policy of every preset: the engine calls them in its event pass (system_step.cpp) with
/// the energies resolved once at construction. They are inline, with no virtual call and no
/// allocation, since they run in the step.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "sand/core/material.hpp"
#include "sand/core/vec3.hpp"

namespace sand::physics {

/// The presets, in the order of the registry (contact_model.cpp's kModels has one row each).
enum class ContactModel : std::uint8_t { jkr, first_contact, first_contact_every, break_scaled, break_cost };

/// The parameters of the break-cost family (read only by a row with `family` set).
struct BreakCost {
  double beta = 0.0;  // share of E_br - E_break_jkr charged when a contact breaks, in [0, 1]
  bool every = true;  // the first-contact loss at every contact formation (else once per pair)
};

/// The energies a preset charges, resolved for one material [erg]: what the event hooks read.
struct ModelEnergies {
  double first_contact = 0;   // removed from the relative normal motion when a contact forms
  bool every_contact = false; // at every formation (true) or only the first of each pair
  double break_extra = 0;     // removed from a separating pair when its contact breaks (a pair
                              // that holds less is sent back into contact: the break is refused)
};

/// What a preset claims a head-on monomer pair does, for one material [erg]; `sand validate`
/// measures both with the full engine (validation.hpp).
struct ModelExpectations {
  double sticking_energy = 0;    // a head-on pair sticks below 1/2 mu v^2 = this (mu = m0/2)
  double separation_energy = 0;  // the least kinetic energy that separates a pair bonded at rest
};

/// One preset: a row of the registry.
struct ContactModelInfo {
  ContactModel model;
  std::string_view name;     // as --model, study files, records and Python spell it
  std::string_view summary;  // one line, for `sand models`, Python and the docs
  /// Its energies from the material's constants (and, for the family, its parameters).
  ModelEnergies (*energies)(const DerivedConstants& d, const BreakCost& p);
  /// Its claims, written from the statement of the preset (E_br, 0.9355 F_c delta_c, ...).
  ModelExpectations (*expected)(const DerivedConstants& d, const BreakCost& p);
  double sticking_tolerance;  // relative tolerance of the measured sticking velocity (validate)
  /// Takes BreakCost: --break-cost / --first-contact, [engine] break_cost / first_contact, the
  /// record's model.break_cost / model.first_contact, the name "break-cost beta=B every|once".
  bool family;
  /// The parameter points `sand validate models` and the scripts run (one, {}, for a preset
  /// without parameters).
  std::span<const BreakCost> validated;
};

/// Every preset, in a fixed order (the aliases, such as pd09, are not in it).
[[nodiscard]] std::span<const ContactModelInfo> contact_models();
/// The row of a preset.
[[nodiscard]] const ContactModelInfo& contact_model_info(ContactModel model);
/// The preset the calibration at N = 1000 picked (docs/calibration.md); `pd09` names it.
[[nodiscard]] constexpr ContactModel default_contact_model() { return ContactModel::first_contact_every; }
[[nodiscard]] std::string_view name(ContactModel model);
/// A preset by name, or the alias "pd09"; throws sand::Error naming `where` and listing the
/// names for anything else.
[[nodiscard]] ContactModel parse_contact_model(std::string_view name, std::string_view where = "model");
/// The model a run uses: `requested` if not empty, else the material's own `model`, else the
/// default (pd09). Throws sand::Error naming `where` for an unknown name.
[[nodiscard]] ContactModel resolve_contact_model(std::string_view requested, const Material& material,
                                                 std::string_view where = "model");
/// The names accepted by parse_contact_model, "pd09|jkr|...".
[[nodiscard]] std::string contact_model_names();

/// Throws sand::Error naming `where` unless beta is finite and in [0, 1].
void check_break_cost(const BreakCost& p, std::string_view where);
/// The family's parameters as a command line gives them: `beta` < 0 means not given, `first_contact`
/// is "" (every), "every" or "once". Throws sand::Error (prefixed with `where`) when they are given
/// with another model, or when the family lacks its beta.
[[nodiscard]] BreakCost break_cost_from_options(ContactModel model, double beta, std::string_view first_contact,
                                                std::string_view where);
/// "break-cost beta=0.2 every" for the family, the preset's name otherwise.
[[nodiscard]] std::string describe(ContactModel model, const BreakCost& p);
/// The options that select it on a command line: "--model jkr",
/// "--model break-cost --break-cost 0.3 --first-contact once".
[[nodiscard]] std::string command_line(ContactModel model, const BreakCost& p);

/// The row's energies for a material (resolved once, when an engine is built).
[[nodiscard]] ModelEnergies model_energies(ContactModel model, const DerivedConstants& d, const BreakCost& p = {});
/// The row's claims for a material.
[[nodiscard]] ModelExpectations model_expectations(ContactModel model, const DerivedConstants& d,
                                                   const BreakCost& p = {});
/// What a run's record says of its model: name, description, the energies it charges (erg) and,
/// for the family, its parameters.
[[nodiscard]] nlohmann::json model_json(ContactModel model, const BreakCost& p, const DerivedConstants& d);

// --- the impulses ----------------------------------------------------------------------------
/// Every extra loss is taken from the relative normal motion of two equal monomers by equal and
/// opposite velocity changes along the line of centres n_c (from 2 to 1), so linear and angular
/// momentum are unchanged ((x1 - x2) x dp = 0). With u = (v1 - v2).n_c (< 0 approaching) and
/// mu = m/2: \f$ \tfrac12\mu u'^2 = \max(0, \tfrac12\mu u^2 - E) \f$,
/// \f$ \Delta v_1 = \tfrac12 (u' - u) n_c = -\Delta v_2 \f$ (docs/first-contact.md).
namespace impulse {

struct Impulse {
  Vec3 dv1;          // velocity change of monomer 1 [cm/s]
  Vec3 dv2;          // velocity change of monomer 2 [cm/s]
  double dissipated; // [erg]
};

/// The first-contact loss e_fc [erg] from an approaching pair (equal masses m; nothing happens
/// if it is not approaching). If its normal motion holds less than e_fc it is stopped.
[[nodiscard]] inline Impulse first_contact(const Vec3& v1, const Vec3& v2, const Vec3& nc, double m, double e_fc) {
  const double u = dot(v1 - v2, nc);
  if (u >= 0.0 || e_fc <= 0.0) return {{}, {}, 0.0};
  const double mu = 0.5 * m;
  const double k = 0.5 * mu * u * u;
  const double k_after = k > e_fc ? k - e_fc : 0.0;
  const double u_after = -std::sqrt(2.0 * k_after / mu);
  const double half = 0.5 * (u_after - u);
  return {half * nc, -half * nc, k - k_after};
}

/// Changes the kinetic energy of the relative normal motion of an equal-mass pair by -e [erg]
/// (e of either sign), keeping the direction of that motion; if the motion holds less than e it
/// is stopped. The break cost, and the event energies of contact_law.hpp.
[[nodiscard]] inline Impulse remove_normal_energy(const Vec3& v1, const Vec3& v2, const Vec3& nc, double m, double e) {
  const double u = dot(v1 - v2, nc);
  const double mu = 0.5 * m;
  const double k = 0.5 * mu * u * u;
  const double k_after = k > e ? k - e : 0.0;
  const double u_after = std::copysign(std::sqrt(2.0 * k_after / mu), u);
  const double half = 0.5 * (u_after - u);
  return {half * nc, -half * nc, k - k_after};
}

}  // namespace impulse

// --- the event hooks -------------------------------------------------------------------------
/// What a preset does at one contact event: the velocity changes of the two monomers (added by
/// the engine only when `kind` is not `none`), the energy taken (booked in the event's channel:
/// dissipated_first_contact when formed, dissipated_breaking_extra when broken) and whether a
/// break was refused.
struct EventOutcome {
  enum class Kind : std::uint8_t { none, charged, refused };
  Vec3 dv1{};
  Vec3 dv2{};
  double dissipated = 0;  // [erg]
  Kind kind = Kind::none;
};

/// A contact formed between monomers 1 and 2 (velocities v1, v2, equal masses m, n_c from 2 to 1);
/// `first` when the pair never touched before. The first-contact loss, once per pair or at every
/// formation.
[[nodiscard]] inline EventOutcome on_contact_formed(const ModelEnergies& e, const Vec3& v1, const Vec3& v2,
                                                    const Vec3& nc, double m, bool first) {
  if (!(e.first_contact > 0.0 && (first || e.every_contact))) return {};
  const impulse::Impulse imp = impulse::first_contact(v1, v2, nc, m, e.first_contact);
  return {imp.dv1, imp.dv2, imp.dissipated, EventOutcome::Kind::charged};
}

/// A contact broke (at -delta_c). The break costs e.break_extra on top of the JKR hysteresis: a
/// pair whose separating normal motion holds it pays; one that holds less cannot, and its normal
/// motion is reversed (u -> -u, no energy change), so it falls back into contact and loses the
/// JKR cycle again -- the contact has not broken (break-scaled, docs/contact-models.md).
[[nodiscard]] inline EventOutcome on_contact_broken(const ModelEnergies& e, const Vec3& v1, const Vec3& v2,
                                                    const Vec3& nc, double m) {
  if (!(e.break_extra > 0.0)) return {};
  const double u = dot(v1 - v2, nc);
  if (0.25 * m * u * u >= e.break_extra && u > 0.0) {
    const impulse::Impulse imp = impulse::remove_normal_energy(v1, v2, nc, m, e.break_extra);
    return {imp.dv1, imp.dv2, imp.dissipated, EventOutcome::Kind::charged};
  }
  const Vec3 dv = (u > 0.0 ? -u : 0.0) * nc;  // reverse the separating motion
  return {dv, -dv, 0.0, EventOutcome::Kind::refused};
}

}  // namespace sand::physics
