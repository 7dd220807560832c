#pragma once
/// \file normal_jkr.hpp
/// JKR normal force between two equal spheres (Johnson, Kendall & Roberts 1971), in the
/// dimensionless form of Wada et al. (2007) with x = a/a0 and s = sqrt(x):
/// \f[ \delta/\delta_c = 6^{1/3} (2 s^4 - \tfrac43 s), \qquad F/F_c = 4 (s^6 - s^3), \f]
/// \f[ U/(F_c\delta_c) = 4\cdot 6^{1/3} (\tfrac45 s^{10} - \tfrac43 s^7 + \tfrac13 s^4) \quad (U(a{=}0)=0), \f]
/// with dU/d(delta) = F (F > 0 repulsive). Special points: equilibrium s = 1 (delta = delta_0 =
/// 1.2114 delta_c); touching delta = 0 at x = (2/3)^(2/3); force minimum -F_c at x = 2^(-2/3)
/// (delta = -0.4807 delta_c); break point x = 6^(-2/3) (delta = -delta_c, F = -5/9 F_c), the
/// minimum of delta(s), below which the upper branch has no solution.
/// The engine stores the energy with the zero at touching (U - U(touch)), so that forming a
/// contact at delta = 0 costs nothing and breaking it releases the whole cycle loss
/// U(break) - U(touch) = 0.9355 F_c delta_c into dissipated_breaking.
#include <algorithm>
#include <cmath>

namespace sand::physics::jkr {

/// s at the break point: x = 6^(-2/3).
inline double s_break() { return 1.0 / std::cbrt(6.0); }
/// s at touching (delta = 0): x = (2/3)^(2/3).
inline double s_touch() { return std::cbrt(2.0 / 3.0); }

/// delta/delta_c as a function of s = sqrt(a/a0).
inline double delta_scaled(double s) { return std::cbrt(6.0) * (2.0 * s * s * s * s - (4.0 / 3.0) * s); }
/// F/F_c as a function of s (T: double, or a SIMD lane pack in pair_batch.hpp).
template <class T>
constexpr T force_scaled(const T& s) {
  const T s3 = s * s * s;
  return 4.0 * (s3 * s3 - s3);
}
/// 6^(1/3).
inline constexpr double kCbrt6 = 1.8171205928321397;
/// U/(F_c delta_c) as a function of s, zero at a = 0 (T: double, or a SIMD lane pack).
template <class T>
constexpr T energy_scaled(const T& s) {
  const T s2 = s * s, s4 = s2 * s2;
  return 4.0 * kCbrt6 * (0.8 * s4 * s4 * s2 - (4.0 / 3.0) * s4 * s2 * s + (1.0 / 3.0) * s4);
}

/// One Halley step on h(s) = 2 s^4 - 4/3 s - target, clamped at the break point sb; returns the
/// step taken. T is double here and a SIMD lane pack in pair_batch.hpp (max found by lookup).
template <class T>
T halley_step(T& s, const T& target, double sb) {
  using std::max;
  const T s2 = s * s;
  const T s3 = s2 * s;
  const T h = 2.0 * s3 * s - (4.0 / 3.0) * s - target;
  const T dh = 8.0 * s3 - 4.0 / 3.0;
  const T step = 2.0 * h * dh / (2.0 * dh * dh - 24.0 * s2 * h);
  s -= step;
  s = max(s, T(sb));
  return step;
}

/// Upper-branch root s of delta_scaled(s) = d (d = delta/delta_c >= -1) by Halley's method
/// on h(s) = 2 s^4 - 4/3 s - d/6^(1/3), warm-started at `guess` (the previous step's root, a
/// small change per step). Convergence is cubic: once a step is below 1e-6 s the remaining
/// error is of order 1e-18, so the loop stops there (usually after 1 or 2 iterations). Returns
/// s_break() for d <= -1. `inv_cbrt6` = 6^(-1/3) and `sb` = s_break() are passed in so the hot
/// loop computes no cube roots.
inline double solve_s(double d, double guess, double inv_cbrt6, double sb) {
  if (d <= -1.0) return sb;
  const double target = d * inv_cbrt6;  // 2 s^4 - 4/3 s = target
  const double s_min = sb * 1.0001;
  double s = guess > s_min ? guess : s_min;
  // The first iteration unconditionally (the usual case needs one or two; fewer mispredicted
  // branches), then until converged.
  halley_step(s, target, sb);
  for (int it = 0; it < 60; ++it) {
    const double step = halley_step(s, target, sb);
    if (std::abs(step) <= 1e-6 * s) break;
  }
  return s;
}

}  // namespace sand::physics::jkr
