#pragma once
/// \file pointer_slip.hpp
/// The inelastic correction that rolling and sliding share (Wada et al. 2007, appendix): when
/// a pointer displacement x (xi for rolling, zeta for sliding) exceeds x_crit, the excess is
/// Delta x = (1 - x_crit/|x|) x and each pointer is moved back along it,
/// n_i <- n_i - alpha_i Delta x / l_i with alpha_i = 1/(1 - (n_i . Delta x^)^2), renormalised;
/// l_1 = l_2 = r for rolling, l_1 = 2r = -l_2 for sliding.
#include <cmath>

#include "sand/core/vec3.hpp"

namespace sand::physics::pointer_slip {

/// Moves the pointers back so that |x| returns to x_crit if it exceeds it. Returns the excess
/// |x| - x_crit before the correction (0 if none; then nothing is moved).
inline double pull_back(Vec3& n1, Vec3& n2, const Vec3& x, double x_crit, double l1, double l2) {
  const double x2 = norm2(x);
  if (x2 <= x_crit * x_crit) return 0.0;
  const double len = std::sqrt(x2);
  const Vec3 dx = (1.0 - x_crit / len) * x;
  const Vec3 u = dx / norm(dx);
  const double c1 = dot(n1, u), c2 = dot(n2, u);
  const double a1 = 1.0 / (1.0 - c1 * c1), a2 = 1.0 / (1.0 - c2 * c2);
  n1 = normalized(n1 - (a1 / l1) * dx);
  n2 = normalized(n2 - (a2 / l2) * dx);
  return len - x_crit;
}

}  // namespace sand::physics::pointer_slip
