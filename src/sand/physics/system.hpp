#pragma once
/// \file system.hpp
/// The engine's public face: a set of equal monomers of one material, their JKR contacts with
/// rolling / sliding / twisting state, and a velocity-Verlet integrator. Collisions and
/// validations drive it through this class only.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "sand/core/material.hpp"
#include "sand/core/vec3.hpp"
#include "sand/physics/contact_model.hpp"

namespace sand::physics {

struct EngineOptions {
  double dt = 0.0;            // time step [s]; 0 = automatic, dt_fraction * t_c
  double dt_fraction = 0.1;   // automatic step as a fraction of t_c
  int threads = 1;            // OpenMP threads (results do not depend on it)
  /// Which extra losses a run charges (contact_model.hpp, docs/contact-models.md).
  ContactModel model = default_contact_model();
  BreakCost break_cost;       // the family's parameters (model break-cost only)
  bool inelastic = true;      // false: rolling/sliding/twisting springs never slip (energy tests)
  bool breaking = true;       // false: contacts never break
  double viscoelastic_tvis = 0.0;  // normal damping time [s]; 0 = off (default, as the seed)
  double rolling_modifier = 1.0;   // stiffening factors for comparisons with other codes
  double sliding_modifier = 1.0;
  double twisting_modifier = 1.0;
  /// Remove the kinetic energy a step makes up when a contact forms or breaks inside it (the
  /// JKR force jumps there); an impulse along the normal, see contact_law.hpp. Off only for
  /// demonstrating the first-order error it removes.
  bool event_energy_correction = true;
};

/// Energy accounting [erg]. Every joule that leaves the mechanical energy lands in one channel.
struct EnergyBudget {
  double kinetic_translation = 0, kinetic_rotation = 0;
  double elastic_normal = 0, elastic_rolling = 0, elastic_sliding = 0, elastic_twisting = 0;
  double dissipated_rolling = 0, dissipated_sliding = 0, dissipated_twisting = 0;
  double dissipated_breaking = 0;       // JKR hysteresis: energy lost when contacts break
  double dissipated_first_contact = 0;  // the contact model's first-contact loss (on_contact_formed)
  double dissipated_breaking_extra = 0; // the contact model's break cost beyond JKR (on_contact_broken)
  double dissipated_damping = 0;        // optional viscoelastic normal damping
  double dissipated_relaxation = 0;     // artificial velocity damping used only to relax aggregates
  /// Diagnostic, not a channel: event energy (contact_law.hpp) the engine could not yet take
  /// back from a pair's normal motion; the budget closes to within it [erg].
  double event_energy_pending = 0;
  [[nodiscard]] double kinetic() const { return kinetic_translation + kinetic_rotation; }
  [[nodiscard]] double elastic() const { return elastic_normal + elastic_rolling + elastic_sliding + elastic_twisting; }
  [[nodiscard]] double dissipated() const {
    return dissipated_rolling + dissipated_sliding + dissipated_twisting + dissipated_breaking +
           dissipated_breaking_extra + dissipated_first_contact + dissipated_damping + dissipated_relaxation;
  }
  /// Conserved: kinetic + elastic + dissipated.
  [[nodiscard]] double total() const { return kinetic() + elastic() + dissipated(); }
};

class System {
 public:
  /// Throws sand::Error for an invalid material or a time step above the stability limit.
  System(const Material& material, const EngineOptions& options);
  ~System();
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  void reserve(std::size_t n);
  /// Adds a monomer (radius = material radius) at x [cm] with velocity v [cm/s], spin omega [rad/s].
  std::size_t add_particle(const Vec3& x, const Vec3& v = {}, const Vec3& omega = {});
  [[nodiscard]] std::size_t size() const;

  /// Makes every pair closer than 2 r0 (1 + relative_tolerance) a contact with unstrained
  /// springs; these count as "already touched" (no first-contact dissipation). Returns the count.
  std::size_t bond_touching_pairs(double relative_tolerance = 1e-6);

  /// Advances one time step / n steps. Throws sand::Error naming the step, time and particle
  /// if a position or velocity stops being finite.
  void step();
  void run(std::uint64_t steps);

  [[nodiscard]] double time() const;  // [s]
  [[nodiscard]] double dt() const;    // [s]
  [[nodiscard]] std::uint64_t step_count() const;

  [[nodiscard]] std::span<const Vec3> positions() const;
  [[nodiscard]] std::span<const Vec3> velocities() const;
  [[nodiscard]] std::span<const Vec3> angular_velocities() const;
  void set_velocity(std::size_t i, const Vec3& v);
  void set_angular_velocity(std::size_t i, const Vec3& omega);

  /// Current contacts as index pairs (i < j).
  [[nodiscard]] std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts() const;
  [[nodiscard]] std::size_t contact_count() const;
  [[nodiscard]] std::uint64_t contacts_made() const;    // cumulative since construction
  [[nodiscard]] std::uint64_t contacts_broken() const;  // cumulative since construction
  /// Breaks that the contact model refused (the pair held less than the break cost and was
  /// sent back into contact: on_contact_broken), cumulative; they count in contacts_broken as well.
  [[nodiscard]] std::uint64_t breaks_refused() const;

  [[nodiscard]] EnergyBudget energy() const;
  [[nodiscard]] Vec3 momentum() const;          // [g cm/s]
  [[nodiscard]] Vec3 angular_momentum() const;  // about the origin, orbital + spin [g cm^2/s]

  /// Artificial damping force -rate m v and torque -rate I omega [rate in 1/s]; 0 = off.
  /// Only for relaxing freshly generated aggregates; its loss goes to dissipated_relaxation.
  void set_relaxation_damping(double rate);
  /// Resets all dissipated-energy channels to zero (e.g. after relaxation, before a collision).
  void reset_dissipation_counters();

  [[nodiscard]] const Material& material() const;
  [[nodiscard]] const DerivedConstants& constants() const;
  [[nodiscard]] const EngineOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sand::physics
