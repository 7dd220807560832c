#pragma once
/// \file twisting.hpp
/// Twisting resistance (Dominik & Tielens 1996; Wada et al. 2007): the twist angle is the
/// integral of the relative spin about the contact normal,
/// \f[ \phi \mathrel{+}= \Delta t\,(\omega_1 - \omega_2)\cdot n_c, \quad U_t = \tfrac12 k_t \phi^2,
///     \quad M_1 = -k_t \phi\, n_c = -M_2. \f]
/// The increment uses the half-step spins of velocity Verlet, i.e. it is the drift of the
/// twist coordinate. Beyond |phi| > phi_crit (with the absolute value: Seizinger's code tests
/// phi > phi_crit and never slips negative twists) phi is set back to +-phi_crit and
/// k_t phi_crit (|phi| - phi_crit) is dissipated.
#include <cmath>

#include "sand/core/vec3.hpp"

namespace sand::physics::twisting {

[[nodiscard]] constexpr double energy(double phi, double k_t) { return 0.5 * k_t * phi * phi; }
/// Torque on monomer 1 (monomer 2 gets the negative) [dyn cm]; T, V: double and Vec3 or a SIMD
/// lane pack and its 3-vector (pair_batch.hpp).
template <class T, class V>
[[nodiscard]] constexpr V torque1(const T& phi, const V& nc, double k_t) { return (-k_t * phi) * nc; }

/// Clamps |phi| to phi_crit; returns the dissipated energy k_t phi_crit (|phi| - phi_crit)
/// [erg] (the work of the limiting torque; see contact_law.hpp for why not the full drop of
/// 1/2 k_t phi^2).
inline double correct(double& phi, double phi_crit, double k_t) {
  const double a = std::abs(phi);
  if (a <= phi_crit) return 0.0;
  phi = phi > 0 ? phi_crit : -phi_crit;
  return k_t * phi_crit * (a - phi_crit);
}

}  // namespace sand::physics::twisting
