#pragma once
/// \file fragments.hpp
/// Fragments are the connected components of the contact graph. Pure functions of positions,
/// velocities and contacts, so they can be tested without running the engine.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sand/core/vec3.hpp"

namespace sand::collision {

/// Component label of every monomer (0..k-1, ordered by the smallest monomer index in each,
/// so labels are deterministic).
[[nodiscard]] std::vector<int> connected_components(
    std::size_t n, std::span<const std::pair<std::uint32_t, std::uint32_t>> contacts);

struct FragmentMotion {
  std::size_t n = 0;
  Vec3 centre;                   // centre of mass [cm]
  Vec3 velocity;                 // centre-of-mass velocity [cm/s]
  double internal_kinetic = 0;   // kinetic energy in the frame co-moving and co-rotating with it [erg]
  double extent = 0;             // largest distance of a member's centre from the centre of mass [cm]
  Vec3 spin;                     // rigid-body angular velocity, I^-1 L about the centre of mass [rad/s]
};

/// Centre of mass, velocity and internal kinetic energy (total minus translation minus rigid
/// rotation, from the fragment's angular momentum and inertia tensor) of every component.
[[nodiscard]] std::vector<FragmentMotion> fragment_motion(std::span<const int> labels, std::span<const Vec3> x,
                                                          std::span<const Vec3> v, std::span<const Vec3> omega,
                                                          double monomer_mass, double monomer_inertia);

/// True when no pair of fragments can meet again: every pair recedes, (x_a - x_b) . (v_a - v_b) >= 0,
/// or, moving on straight lines, passes with its centres farther apart at closest approach
/// than extent_a + extent_b + contact_distance (then the two cannot touch).
[[nodiscard]] bool all_receding(std::span<const FragmentMotion> fragments, double contact_distance);

/// Number of fragment pairs that, moving on straight lines, come within
/// extent_a + extent_b + contact_distance of each other (centre to centre) within `horizon` [s]
/// from now (approaching pairs already that close count; receding pairs never do, as in
/// all_receding). 0 means no two fragments can meet before then.
[[nodiscard]] std::size_t pairs_that_can_meet(std::span<const FragmentMotion> fragments, double contact_distance,
                                              double horizon);

/// Number of pairs among the fragments `which` (labels, e.g. the large ones) that recede
/// ((x_a - x_b) . (v_a - v_b) >= 0) while their extents still overlap, and whose nearest
/// monomers (centres x, labelled by `labels`) are closer than contact_distance plus what the
/// pair's rigid motion can close in `window` [s]: |v_a - v_b| + |spin_a| extent_a + |spin_b|
/// extent_b, times the window. A fluffy fragment's arms can catch a smaller one that leaves
/// through them (docs/collision.md), which the straight-line test of pairs_that_can_meet
/// cannot see. `motion` is fragment_motion's result for the same labels.
[[nodiscard]] std::size_t receding_pairs_in_reach(std::span<const int> labels, std::span<const Vec3> x,
                                                  std::span<const FragmentMotion> motion, std::span<const int> which,
                                                  double contact_distance, double window);

/// A filling factor phi = N (a / R_sigma)^3 of a fragment that does not change when the fragment
/// turns: sigma is averaged over `directions` fixed in its principal-axes frame. For the
/// settling test, not for the reported structure (which uses aggregate::measure).
[[nodiscard]] double body_frame_phi(std::span<const Vec3> x, double monomer_radius, std::size_t directions = 32,
                                    int threads = 1);

/// Principal values (descending) of the gyration tensor of a set of points [cm^2].
[[nodiscard]] std::array<double, 3> gyration_eigenvalues(std::span<const Vec3> x);

}  // namespace sand::collision
