#pragma once
/// \file validation.hpp
/// Physics validations of the engine, shared by `sand validate NAME` and tests/physics.
/// Each returns measured and expected values with a tolerance; `pass` says whether they agree.
///
///  jkr       special points of the JKR curve (equilibrium, touching, force minimum -F_c at
///            delta = -0.4807 delta_c, break point -5/9 F_c at -delta_c) and F_c = 3 pi gamma R
///  sticking  head-on monomer pair, bisection on v for the sticking threshold of the contact
///            model, against its registry row's claim (contact_model.hpp, ModelExpectations):
///            jkr sqrt(4 * 0.9355 F_c delta_c / m0) (0.1326 m/s, 1%); the others
///            sqrt(4 E_br(scaled) / m0) (1.48 m/s, 2%); plus the restitution curve
///  rolling   a monomer rolled kinematically around another until it has turned by 90 degrees
///            about its own centre (contact displacement pi R / 2): dissipates E_roll (5%)
///  breaking  a pair pulled apart quasi-statically from equilibrium: work 1.5426 F_c delta_c
///            (the velocity changes the contact forces cause, not the energy formulas) and
///            the largest attraction F_c; and, with the model's losses, the least kinetic
///            energy that separates a bonded pair at rest, against the row's claim: 1.5426 F_c
///            delta_c, E_br(scaled) for break-scaled, in between for break-cost (2%)
///  energy    drift of the total energy of a vibrating 100-monomer cluster with every inelastic
///            channel and breaking off (< 1e-6 over 1e5 steps); budget closure of a collision
///            with all channels on
///  momentum  linear and angular momentum in a collision of two clusters (round-off)
///  threads   the same collision on 1 and 2 threads gives bitwise identical positions
///  models    sticking velocity and separation energy of every row of the contact-model
///            registry, at each of its parameter points (ContactModelInfo::validated)
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/core/material.hpp"
#include "sand/core/vec3.hpp"
#include "sand/physics/system.hpp"

namespace sand::physics {

struct ValidationResult {
  std::string name;
  double measured = 0;
  double expected = 0;
  std::string unit;
  double tolerance = 0;          // relative unless `absolute`
  bool absolute = false;
  bool pass = false;
  nlohmann::json extra;          // details (curves, parameters); may be null
};
[[nodiscard]] nlohmann::json to_json(const ValidationResult& r);

struct ValidationOptions {
  Material material = Material::quartz();
  double dt_fraction = 0.1;        // time step as a fraction of t_c
  ContactModel model = default_contact_model();  // the contact-model preset checked
  BreakCost break_cost;            // with model break-cost: its beta and once / every
  int threads = 2;                 // threads: the count compared with 1
  std::uint64_t seed = 1;          // clusters
  std::uint64_t energy_steps = 100000;  // energy: steps of the drift run
  std::size_t cluster_size = 100;  // energy / momentum / threads: monomers per cluster
};

/// Names of all validations, in the order `all` runs them.
[[nodiscard]] const std::vector<std::string>& validation_names();
/// Runs one validation by name (throws sand::Error for an unknown name). Some return several
/// results (one per checked quantity).
[[nodiscard]] std::vector<ValidationResult> run_validation(const std::string& name, const ValidationOptions& opt);

[[nodiscard]] std::vector<ValidationResult> validate_jkr(const ValidationOptions& opt);
[[nodiscard]] std::vector<ValidationResult> validate_sticking(const ValidationOptions& opt);
[[nodiscard]] std::vector<ValidationResult> validate_rolling(const ValidationOptions& opt);
[[nodiscard]] std::vector<ValidationResult> validate_breaking(const ValidationOptions& opt);
[[nodiscard]] std::vector<ValidationResult> validate_energy(const ValidationOptions& opt);
[[nodiscard]] std::vector<ValidationResult> validate_momentum(const ValidationOptions& opt);
[[nodiscard]] std::vector<ValidationResult> validate_threads(const ValidationOptions& opt);
/// Sticking velocity and separation energy of every contact-model preset.
[[nodiscard]] std::vector<ValidationResult> validate_models(const ValidationOptions& opt);

/// Head-on pair at relative speed v [cm/s]: returns the coefficient of restitution (0 if the
/// pair stuck) under a contact model.
[[nodiscard]] double pair_restitution(const Material& m, double v, ContactModel model, double dt_fraction,
                                      const BreakCost& p = {});
/// Sticking threshold of a head-on pair by bisection [cm/s].
[[nodiscard]] double pair_sticking_velocity(const Material& m, ContactModel model, double dt_fraction,
                                            const BreakCost& p = {});
/// The energy the model claims a head-on pair needs to bounce, 1/2 mu v_stick^2 (its registry
/// row's ModelExpectations; the tests check that it is the JKR touch-to-break cycle plus the
/// model's first-contact and break losses) [erg].
[[nodiscard]] double expected_sticking_energy(const DerivedConstants& d, ContactModel model, const BreakCost& p = {});
/// The least kinetic energy the model claims separates a pair bonded at rest [erg].
[[nodiscard]] double expected_separation_energy(const DerivedConstants& d, ContactModel model,
                                                const BreakCost& p = {});
/// Whether a pair bonded at rest at the JKR equilibrium, given relative kinetic energy e [erg]
/// along the line of centres (apart), ends up separated (no contact, receding).
[[nodiscard]] bool pair_separates(const Material& m, double e, ContactModel model, double dt_fraction,
                                  const BreakCost& p = {});
/// The least such energy, by bisection [erg]: what breaking a contact at rest costs.
[[nodiscard]] double pair_separation_energy(const Material& m, ContactModel model, double dt_fraction,
                                            const BreakCost& p = {});

/// A random tree cluster of n monomers for tests and benchmarks: each new monomer is attached
/// to a random earlier one at centre distance 2 r0 - overlap, in a random direction, and kept
/// only if it is farther than 2.02 r0 from all others (so every contact is a tree edge). Centre
/// of mass at the origin. Not the aggregate stage's generators; just a reproducible test body.
[[nodiscard]] std::vector<Vec3> random_tree_cluster(std::size_t n, double radius, double overlap, std::uint64_t seed);

/// Two such clusters of n monomers each, turned at random, head on along x at relative speed
/// v [cm/s] with impact parameter b (in cluster radii), 0.5 r0 apart; bonded, ready to run.
[[nodiscard]] System make_collision(const Material& m, const EngineOptions& eo, std::size_t n, double v, double b,
                                    std::uint64_t seed);

}  // namespace sand::physics
