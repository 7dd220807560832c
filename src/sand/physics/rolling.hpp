#pragma once
/// \file rolling.hpp
/// Rolling resistance through contact pointers (Dominik & Tielens 1995; Wada et al. 2007).
/// n1, n2: unit pointers fixed in each monomer's body frame, pointing from its centre towards
/// the contact (n1 = -n_c, n2 = +n_c at creation). Equal radii r, R = r/2:
/// \f[ \xi = R (n_1 + n_2), \quad U_r = \tfrac12 k_r |\xi|^2, \quad
///     M_1 = -k_r R^2 (n_1\times n_2) = -M_2, \f]
/// the exact gradient of U_r under rotations of each pointer (no force). Beyond |xi| > xi_crit
/// the pointers are moved back (Wada et al. 2007, appendix): Delta xi = (1 - xi_crit/|xi|) xi,
/// n_i <- n_i - alpha_i Delta xi / r with alpha_i = 1/(1 - (n_i . Delta xi^)^2), renormalised.
/// A 90 degree roll then dissipates k_r xi_crit pi R / 2 = 6 pi^2 gamma R xi_crit = E_roll.
#include "sand/core/vec3.hpp"
#include "sand/physics/pointer_slip.hpp"

namespace sand::physics::rolling {

/// V: Vec3, or a SIMD lane pack's 3-vector (pair_batch.hpp), here and below.
template <class V>
[[nodiscard]] inline V displacement(const V& n1, const V& n2, double R) { return R * (n1 + n2); }
template <class V>
[[nodiscard]] inline auto energy(const V& n1, const V& n2, double R, double k_r) {
  return 0.5 * k_r * norm2(displacement(n1, n2, R));
}
/// Torque on monomer 1 (monomer 2 gets the negative) [dyn cm].
template <class V>
[[nodiscard]] inline V torque1(const V& n1, const V& n2, double R, double k_r) {
  return (-(k_r * R * R)) * cross(n1, n2);
}

/// Moves the pointers back so that |xi| returns to xi_crit if it exceeds it. Returns the
/// excess |xi| - xi_crit before the correction (0 if none).
inline double correct(Vec3& n1, Vec3& n2, double R, double r, double xi_crit) {
  return pointer_slip::pull_back(n1, n2, displacement(n1, n2, R), xi_crit, r, r);
}

}  // namespace sand::physics::rolling
