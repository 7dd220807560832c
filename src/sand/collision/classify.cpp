#include "sand/collision/classify.hpp"

#include <algorithm>
#include <functional>

namespace sand::collision {

std::string classify(const ClassifyInput& in) {
  if (!in.touched) return "miss";
  const double n = static_cast<double>(in.n_total);
  if (in.fragment_sizes.size() == 1) {
    // A remnant (or touching pair) with no second axis, such as two monomers, has no shape to
    // compare: the ratios below would be 0/0.
    if (!(in.final.gyration[1] > 0.0) || !(in.touching.gyration[1] > 0.0) || !(in.touching.phi_sigma > 0.0))
      return "hit-and-stick";
    const double phi_gain = in.final.phi_sigma / in.touching.phi_sigma;
    const double flat_before = in.touching.gyration[2] / in.touching.gyration[1];
    const double flat_after = in.final.gyration[2] / in.final.gyration[1];
    const double long_before = in.touching.gyration[0] / in.touching.gyration[1];
    const double long_after = in.final.gyration[0] / in.final.gyration[1];
    if (phi_gain > 1.05) return "compaction";
    if (flat_after < 0.8 * flat_before) return "flattening";
    if (long_after > 1.2 * long_before) return "stretching";
    return "hit-and-stick";
  }
  const std::size_t largest = *std::max_element(in.fragment_sizes.begin(), in.fragment_sizes.end());
  const double f_largest = static_cast<double>(largest) / n;
  std::size_t large = 0, small_mass = 0;
  for (const std::size_t s : in.fragment_sizes) {
    if (static_cast<double>(s) >= 0.05 * n) {
      ++large;
    } else {
      small_mass += s;
    }
  }
  if (f_largest < 0.1) return "catastrophic-destruction";
  if (large == 2 && static_cast<double>(small_mass) < 0.01 * n) {
    if (in.from_projectile.size() != in.fragment_sizes.size()) return "bouncing";
    // Each large fragment mostly one aggregate's, and not both the same one's.
    int side[2] = {-1, -1};
    int k = 0;
    for (std::size_t f = 0; f < in.fragment_sizes.size(); ++f) {
      const double s = static_cast<double>(in.fragment_sizes[f]);
      if (s < 0.05 * n) continue;
      const double p = static_cast<double>(in.from_projectile[f]) / s;
      side[k++] = p >= 0.9 ? 1 : (p <= 0.1 ? 0 : -1);
    }
    if (side[0] >= 0 && side[1] >= 0 && side[0] != side[1]) return "bouncing";
    return "erosion";
  }
  // Two big remnants that kept most of the mass: the seed calls this erosion, not fragmentation.
  std::vector<std::size_t> sorted = in.fragment_sizes;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  if (sorted.size() >= 2 && static_cast<double>(sorted[0] + sorted[1]) >= 0.9 * n) return "erosion";
  if (f_largest < 0.5) return "fragmentation";
  return "erosion";
}

}  // namespace sand::collision
