// A small collision for the collision tests: two tpca aggregates (D_f 2, k_f 1.6) of n monomers
// each, generated with seed 0, at v [cm/s] and b_frac.
#pragma once

#include <cstddef>
#include <cstdint>

#include "sand/collision/collision.hpp"

namespace sand::test {

inline collision::CollisionSpec small_spec(std::size_t n, double v_cm_s, double b_frac = 0.0, std::uint64_t seed = 3) {
  collision::CollisionSpec s;
  for (auto* src : {&s.projectile, &s.target}) {
    src->generator.method = "tpca";
    src->generator.n = n;
    src->generator.df = 2.0;
    src->generator.kf = 1.6;
    src->generator.seed = 0;
  }
  s.velocity = v_cm_s;
  s.b_frac = b_frac;
  s.seed = seed;
  return s;
}

}  // namespace sand::test
