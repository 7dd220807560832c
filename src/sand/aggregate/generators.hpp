#pragma once
/// \file generators.hpp
/// The individual generators behind sand::aggregate::generate() (internal to the stage).
/// They work in units of the monomer radius (a = 1) and return monomer centres; generate()
/// scales them to cm, centres them on the centre of mass and records the provenance.
#include <cstdint>
#include <string>
#include <vector>

#include "sand/aggregate/generate.hpp"
#include "sand/core/rng.hpp"
#include "sand/core/vec3.hpp"

namespace sand::aggregate::detail {

/// Tunable particle-cluster aggregation (Filippov, Zurita & Rosner 2000). See tpca.cpp.
std::vector<Vec3> tpca(const GeneratorSpec& spec, nlohmann::json& info);

/// Ballistic particle-cluster aggregation with `migrations` = 0 (BPCA), 1 (BAM1) or 2 (BAM2)
/// extra contacts sought by rolling after the first contact (Shen, Draine & Johnson 2008).
/// brute_force: find each trajectory's first hit and R_max by trying every monomer, O(N) each,
/// instead of through the neighbour grid: the reference the tests compare to, bit for bit.
std::vector<Vec3> ballistic_pca(std::size_t n, int migrations, Rng& rng, nlohmann::json& info, bool brute_force = false);

/// Ballistic cluster-cluster aggregation, hierarchical, equal-size pairs. See bcca.cpp.
std::vector<Vec3> bcca(std::size_t n, Rng& rng, nlohmann::json& info);

/// Orthonormal pair (e1, e2) perpendicular to the unit vector u.
inline void perpendicular_basis(const Vec3& u, Vec3& e1, Vec3& e2) {
  const Vec3 t = std::abs(u.x) < 0.6 ? Vec3{1, 0, 0} : (std::abs(u.y) < 0.6 ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  e1 = normalized(cross(u, t));
  e2 = cross(u, e1);
}

/// Contact tolerance of the generators: a distance within [2, 2 (1 + kContactTol)] a counts as
/// touching (as in touching_components and count_contacts, which use 1e-6); generators keep
/// non-contacting monomers farther than 2 (1 + kClearance) a so that the contact count is exact.
inline constexpr double kClearance = 2e-6;

}  // namespace sand::aggregate::detail
