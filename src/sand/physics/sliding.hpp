#pragma once
/// \file sliding.hpp
/// Sliding resistance through contact pointers (Dominik & Tielens 1996; Wada et al. 2007).
/// Equal radii r, contact normal n_c = (x1 - x2)/d:
/// \f[ \Delta n = n_1 - n_2,\quad \Delta n_\perp = \Delta n - (\Delta n\cdot n_c) n_c,\quad
///     \zeta = r \Delta n_\perp,\quad U_s = \tfrac12 k_s |\zeta|^2, \f]
/// \f[ F_1 = k_s r^2 \frac{\Delta n\cdot n_c}{d} \Delta n_\perp = -F_2,\quad
///     M_1 = -k_s r^2 (n_1\times\Delta n_\perp),\quad M_2 = +k_s r^2 (n_2\times\Delta n_\perp), \f]
/// the exact gradients of U_s (so energy and angular momentum are conserved by the elastic
/// part). Beyond |zeta| > zeta_crit (Wada et al. 2007): Delta zeta = (1 - zeta_crit/|zeta|) zeta,
/// n1 <- n1 - alpha_1 Delta zeta/(2r), n2 <- n2 + alpha_2 Delta zeta/(2r), renormalised.
#include "sand/core/vec3.hpp"
#include "sand/physics/pointer_slip.hpp"

namespace sand::physics::sliding {

/// V: Vec3, or a SIMD lane pack's 3-vector (pair_batch.hpp).
template <class V>
[[nodiscard]] inline V dn_perp(const V& n1, const V& n2, const V& nc) {
  const V dn = n1 - n2;
  return dn - dot(dn, nc) * nc;
}
template <class V>
[[nodiscard]] inline auto energy(const V& n1, const V& n2, const V& nc, double r, double k_s) {
  return 0.5 * k_s * r * r * norm2(dn_perp(n1, n2, nc));
}

/// Force on monomer 1 (monomer 2 gets the negative) and the torques, from the pointer geometry
/// the composer has at hand: dnn = Delta n . n_c, dp = Delta n_perp, inv_d = 1/d. T, V: double
/// and Vec3, or a SIMD lane pack and its 3-vector (pair_batch.hpp; contact_law.hpp calls it for
/// both).
template <class V>
struct Result {
  V force1;   // force on monomer 1 [dyn]
  V torque1;  // [dyn cm]
  V torque2;  // [dyn cm]
};
template <class T, class V>
[[nodiscard]] inline Result<V> forces(const V& n1, const V& n2, const T& dnn, const V& dp, const T& inv_d, double r,
                                      double k_s) {
  const double kr2 = k_s * r * r;
  return {(kr2 * dnn * inv_d) * dp, (-kr2) * cross(n1, dp), kr2 * cross(n2, dp)};
}

/// Moves the pointers back so that |zeta| returns to zeta_crit if it exceeds it. Returns the
/// excess |zeta| - zeta_crit before the correction (0 if none).
inline double correct(Vec3& n1, Vec3& n2, const Vec3& nc, double r, double zeta_crit) {
  return pointer_slip::pull_back(n1, n2, r * dn_perp(n1, n2, nc), zeta_crit, 2.0 * r, -(2.0 * r));
}

}  // namespace sand::physics::sliding
