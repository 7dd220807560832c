#include "sand/physics/spatial_order.hpp"

#include <algorithm>
#include <bit>

namespace sand::physics {
namespace {

/// Bit k of c (21 bits) moved to bit 3k: one coordinate of a 3D Morton code.
std::uint64_t spread_bits(std::uint64_t c) {
  c &= 0x1fffffULL;
  c = (c | c << 32) & 0x1f00000000ffffULL;
  c = (c | c << 16) & 0x1f0000ff0000ffULL;
  c = (c | c << 8) & 0x100f00f00f00f00fULL;
  c = (c | c << 4) & 0x10c30c30c30c30c3ULL;
  c = (c | c << 2) & 0x1249249249249249ULL;
  return c;
}

}  // namespace

std::vector<std::uint64_t> spatial_keys(std::span<const Vec3> x, double cell) {
  std::vector<std::uint64_t> keys(x.size());
  if (x.empty()) return keys;
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 ext = hi - lo;
  const int along = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const int across1 = (along + 1) % 3, across2 = (along + 2) % 3;
  // At most 2^20 cells per axis: three 20-bit coordinates in the Morton code and at most
  // 22 - b bits of slab index fit 64 bits (22 - b + 3b <= 62).
  constexpr int kMaxBits = 20;
  constexpr int kFlatSlab = 2;  // slabs 2^kFlatSlab times thinner than wide (spatial_order.hpp)
  constexpr std::uint64_t kMaxCell = (std::uint64_t{1} << kMaxBits) - 1;
  const double edge = std::max(cell, std::max({ext.x, ext.y, ext.z}) / static_cast<double>(kMaxCell));
  const double inv_edge = 1.0 / edge;
  auto cell_of = [&](const Vec3& p, int a) {
    return std::min<std::uint64_t>(static_cast<std::uint64_t>(std::max(0.0, (p[a] - lo[a]) * inv_edge)), kMaxCell);
  };
  const std::uint64_t across_cells = std::max(cell_of(hi, across1), cell_of(hi, across2)) + 1;
  const int bits = static_cast<int>(std::bit_width(across_cells - 1));  // 2^bits >= across_cells
  const int along_bits = std::max(0, bits - kFlatSlab);
  const std::uint64_t in_slab = (std::uint64_t{1} << along_bits) - 1;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::uint64_t c = cell_of(x[k], along);
    const std::uint64_t morton =
        spread_bits(c & in_slab) << 2 | spread_bits(cell_of(x[k], across1)) << 1 | spread_bits(cell_of(x[k], across2));
    keys[k] = (c >> along_bits) << (3 * bits) | morton;
  }
  return keys;
}

}  // namespace sand::physics
