#pragma once
/// \file settling.hpp
/// When a collision's outcome has stopped changing (docs/collision.md, "When the outcome has
/// settled"): the comparison of two fragment-size lists that the settling loop of collision.cpp
/// makes at each check, and its tolerances (written into every record's `settling`).
#include <cstddef>
#include <vector>

namespace sand::collision::settling {

inline constexpr double kPhiTolerance = 0.01;        // relative change of a large fragment's phi
inline constexpr double kLargeFraction = 0.01;       // a "large" fragment holds at least this share of N
inline constexpr double kLargeMassTolerance = 0.02;  // relative change of a large fragment's mass
inline constexpr double kCountTolerance = 0.01;      // relative change of the number of fragments
inline constexpr double kSmallMassTolerance = 0.001; // change of the mass in small fragments, share of N

/// Whether two outcomes (fragment sizes in monomers, descending) are the same for what the seed
/// measures: the same large fragments (>= 1% of N each) with masses within 2% (or one
/// monomer), and the small fragments unchanged in number (within 1%, or one) or in total mass
/// (within 0.1% of N, or one monomer). So a monomer chipped off or caught by a cloud of
/// hundreds of small fragments is no change, and neither is a slow erosion that moves less than
/// 0.1% of the mass per quiet window (without the mass rule a 2 x 5e4 collision never settles:
/// docs/performance-engine.md, session 6).
[[nodiscard]] bool same_outcome(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b);

}  // namespace sand::collision::settling
