#pragma once
/// \file setup.hpp
/// Set-up of one collision: aggregates loaded or generated, randomly oriented from the seed,
/// placed just out of contact in the centre-of-mass frame with zero total momentum, relaxed
/// with artificial damping so that the contacts sit at the JKR equilibrium, then given their
/// approach velocities. The aggregates' own contacts are bonded before the run, so they are not
/// "first contacts" (no first-contact dissipation for them).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <span>
#include <vector>

#include "sand/aggregate/structure.hpp"
#include "sand/collision/classify.hpp"
#include "sand/collision/collision.hpp"
#include "sand/physics/system.hpp"

namespace sand::collision {

struct SetUp {
  std::unique_ptr<physics::System> system;  // projectile monomers first (0..n1-1), then target
  std::size_t n1 = 0, n2 = 0;
  aggregate::Structure projectile_structure, target_structure;  // before the collision
  std::vector<Vec3> start_positions;  // after placement, before relaxation [cm]
  double impact_parameter = 0;  // b [cm]
  double b_max = 0;             // R_out,1 + R_out,2 [cm]
  bool will_touch = false;      // straight-line paths bring two monomers into contact
  ShapeSummary touching_shape;  // the two aggregates placed at first touch
  std::uint64_t relax_steps = 0;
  double relax_time = 0;        // [s]
  double prepare_seconds = 0;   // wall time: loading, measures, orientation and placement [s]
  double relax_seconds = 0;     // wall time: bonding the touching pairs and the relaxation [s]
  std::size_t measure_orientations = 128;
};

/// Pairs of monomers whose centres are within 2a (1 + kBondTolerance) are bonded by set_up.
inline constexpr double kBondTolerance = 1e-6;
/// A file's pairs with gaps up to kSnapTolerance of 2a are near-contacts: load_source closes them
/// (a file written with 6 significant digits has gaps of ~4e-6); farther apart is another piece.
inline constexpr double kSnapTolerance = 1e-4;

/// The aggregate a source describes (generated with the material's radius; a generator seed of 0
/// is replaced by one derived from `seed` and `salt`). A file must hold one connected aggregate:
/// near-contacts are closed (warning on stderr), several pieces are refused. Throws sand::Error.
[[nodiscard]] aggregate::Aggregate load_source(const AggregateSource& source, const Material& material,
                                               std::uint64_t seed, std::uint64_t salt);

/// Smallest separation X of the centres of mass along +x (projectile at -X, offset b along y)
/// at which no projectile monomer overlaps a target monomer (distance >= 2r); nullopt-like:
/// returns a negative value if the straight-line paths never bring two monomers within 2r.
[[nodiscard]] double touching_separation(std::span<const Vec3> projectile, std::span<const Vec3> target, double b,
                                         double radius);

/// The straight-line geometry of a collision, without running it: the aggregates loaded or
/// generated and oriented exactly as set_up does (same seed, same rotations), b_max and whether
/// the paths bring two monomers into contact. Below sticking energies this alone sets the
/// outcome (a hit sticks, a miss leaves two bodies), so the b-weighted miss fraction f of a
/// class predicts the low-energy M_G = 1 - f/2 before any dynamics is run (docs/reproduction.md).
struct Geometry {
  std::size_t n1 = 0, n2 = 0;
  double phi1 = 0, phi2 = 0;      // phi_sigma of projectile and target (exact area, as set_up)
  double r_out1 = 0, r_out2 = 0;  // [cm]
  double b_max = 0, impact_parameter = 0;  // [cm]
  bool will_touch = false;
};
[[nodiscard]] Geometry geometry(const CollisionSpec& spec);

/// Moves the monomers of a tree aggregate (contacts within 2a (1 + kBondTolerance), exactly
/// N - 1 of them, one piece) so that every contact sits at the JKR equilibrium overlap delta_0:
/// the set-up then bonds contacts that carry no force, and no pull-in energy is released before
/// the collision. Returns the contacts placed, or 0 with x unchanged for an aggregate with loops
/// or several pieces. A pair just out of contact can end within bonding reach (the shifts add up
/// along the tree); the set-up then bonds it, as the pull-in would have.
std::size_t place_contacts_at_equilibrium(std::vector<Vec3>& x, double radius, double delta_0);

/// Throws sand::Error naming the aggregate, its pieces' sizes and the collision seed when the
/// projectile (monomers 0..n1-1) or the target (n1..n1+n2-1) is not one connected piece of the
/// contact graph. set_up calls it after the relaxation: an aggregate never splits silently.
void require_whole(std::span<const std::pair<std::uint32_t, std::uint32_t>> contacts, std::size_t n1, std::size_t n2,
                   const CollisionSpec& spec);

[[nodiscard]] SetUp set_up(const CollisionSpec& spec);

/// Before/after pictures (PREFIX-before.png, PREFIX-after.png, PREFIX-panel.png).
void write_pictures(const CollisionSpec& spec, const SetUp& set, const physics::System& sys,
                    std::span<const int> labels);

}  // namespace sand::collision
