#pragma once
/// \file classify.hpp
/// The outcome classes of one collision and the criteria that pick them (docs/collision.md).
///
/// With N the total monomer count, a fragment is "large" when it holds at least 5% of N, and
///   miss              the aggregates never touched;
///   one fragment      (everything stuck together):
///     compaction      phi_sigma rose by more than 5% over the two aggregates placed touching,
///     flattening      else the smallest gyration axis ratio lambda3/lambda2 fell by more than 20%,
///     stretching      else the largest ratio lambda1/lambda2 rose by more than 20%,
///     hit-and-stick   otherwise (sticking with little restructuring), and always when the
///                     remnant or the touching pair has no second gyration axis (e.g. two
///                     monomers: the shape ratios would be 0/0);
///   catastrophic-destruction  the largest fragment holds less than 10% of N;
///   bouncing          exactly two large fragments and less than 1% of N in small ones, each
///                     large fragment at least 90% from one aggregate and the two from
///                     different ones (a split of mixed material is not a bounce: erosion);
///   erosion           the two largest fragments hold at least 90% of N (the seed's
///                     "two large fragments remain ... classified as erosion");
///   fragmentation     else the largest fragment holds less than half of N;
///   erosion           otherwise (one large remnant plus small fragments).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace sand::collision {

struct ShapeSummary {
  double phi_sigma = 0;
  std::array<double, 3> gyration{};  // descending principal values [cm^2]
};

struct ClassifyInput {
  std::size_t n_total = 0;
  bool touched = false;
  std::vector<std::size_t> fragment_sizes;  // monomers per fragment, any order
  /// Monomers of each fragment (same order) that came from the projectile; empty = unknown
  /// (then two large fragments with little debris count as bouncing, as before).
  std::vector<std::size_t> from_projectile;
  ShapeSummary touching;  // the two aggregates as placed at first touch
  ShapeSummary final;     // the single remnant (used when everything stuck)
};

[[nodiscard]] std::string classify(const ClassifyInput& in);

}  // namespace sand::collision
