#pragma once
/// \file quantities.hpp
/// The one registry of the recipe's outcome quantities and table axes. The analysis (fits,
/// intervals, JSON, CSV), the table writer, the recipe reader, the comparison, the CLI and the
/// Python binding iterate this list; adding a quantity is an entry here and its computation in
/// the analysis (analysis/analysis_fit.cpp, fit_weighted and fit_value).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "sand/recipe/table.hpp"

namespace sand::recipe {

enum class Quantity : std::uint8_t {
  q,                    // the seed's five global quantities and its local ejected mass
  M_r,
  M_G,
  sigma_G,
  phi_ratio,
  ejected_mass,
  largest_fraction,     // beyond the seed (issue 26)
  largest_over_target,
  transferred_mass,
  growth_efficiency,
  p_sticking,
  p_bouncing,
  p_erosion,
  p_fragmentation,
  p_miss,
};

struct QuantityInfo {
  Quantity id;
  std::string_view name;         // file names, JSON keys, Python keys
  std::string_view unit;         // "1" = dimensionless
  std::string_view axis;         // the energy axis of its tables
  std::string_view description;
  bool seed = false;             // one of the seed's tables (global_* / local_*)
};

inline constexpr std::array kQuantities{
    QuantityInfo{Quantity::q, "q", "1", "E_over_N_Ebr",
                 "slope q of the power-law component, F(m) = f(m) m^2 ~ m^q; 0 where too few small fragments", true},
    QuantityInfo{Quantity::M_r, "M_r", "1", "E_over_N_Ebr", "mass in the power-law component / mass in the Gaussian component", true},
    QuantityInfo{Quantity::M_G, "M_G", "1", "E_over_N_Ebr", "mass-weighted mean mass of the Gaussian component / total mass", true},
    QuantityInfo{Quantity::sigma_G, "sigma_G", "1", "E_over_N_Ebr",
                 "mass-weighted width of the Gaussian component / total mass", true},
    QuantityInfo{Quantity::phi_ratio, "phi_ratio", "1", "E_over_N_Eroll",
                 "phi_sigma of the large (Gaussian) fragments / mass-weighted initial phi_sigma", true},
    QuantityInfo{Quantity::ejected_mass, "ejected_mass", "1", "E_over_Nmu_Ebr",
                 "(total mass - largest fragment) / projectile mass", true},
    QuantityInfo{Quantity::largest_fraction, "largest_fraction", "1", "E_over_N_Ebr", "largest fragment / total mass"},
    QuantityInfo{Quantity::largest_over_target, "largest_over_target", "1", "E_over_Nmu_Ebr",
                 "largest fragment / mass of the target (the larger aggregate)"},
    QuantityInfo{Quantity::transferred_mass, "transferred_mass", "1", "E_over_Nmu_Ebr",
                 "target monomers in the projectile's remnant / projectile mass (0 where the two remnants are one)"},
    QuantityInfo{Quantity::growth_efficiency, "growth_efficiency", "1", "E_over_Nmu_Ebr",
                 "f_gro = (largest fragment - target mass) / projectile mass"},
    QuantityInfo{Quantity::p_sticking, "p_sticking", "1", "E_over_Nmu_Ebr",
                 "probability of sticking (classes hit-and-stick, compaction, flattening, stretching)"},
    QuantityInfo{Quantity::p_bouncing, "p_bouncing", "1", "E_over_Nmu_Ebr", "probability of bouncing (class bouncing)"},
    QuantityInfo{Quantity::p_erosion, "p_erosion", "1", "E_over_Nmu_Ebr", "probability of erosion (class erosion)"},
    QuantityInfo{Quantity::p_fragmentation, "p_fragmentation", "1", "E_over_Nmu_Ebr",
                 "probability of fragmentation (classes fragmentation, catastrophic-destruction)"},
    QuantityInfo{Quantity::p_miss, "p_miss", "1", "E_over_Nmu_Ebr", "probability that the aggregates never touch (class miss)"},
};
inline constexpr std::size_t kQuantityCount = kQuantities.size();

[[nodiscard]] constexpr const QuantityInfo& info(Quantity q) { return kQuantities[static_cast<std::size_t>(q)]; }
[[nodiscard]] constexpr std::size_t index(Quantity q) { return static_cast<std::size_t>(q); }
/// The quantity of a name, if any.
[[nodiscard]] constexpr std::optional<Quantity> find_quantity(std::string_view name) {
  for (const auto& q : kQuantities)
    if (q.name == name) return q.id;
  return std::nullopt;
}
static_assert([] {
  for (std::size_t i = 0; i < kQuantities.size(); ++i)
    if (static_cast<std::size_t>(kQuantities[i].id) != i) return false;
  return true;
}(), "kQuantities must list the quantities in enum order");

/// The outcome class a collision's classification counts for (p_* quantities), or nullopt.
[[nodiscard]] constexpr std::optional<Quantity> outcome_class(std::string_view classification) {
  if (classification == "hit-and-stick" || classification == "compaction" || classification == "flattening" ||
      classification == "stretching")
    return Quantity::p_sticking;
  if (classification == "bouncing") return Quantity::p_bouncing;
  if (classification == "erosion") return Quantity::p_erosion;
  if (classification == "fragmentation" || classification == "catastrophic-destruction") return Quantity::p_fragmentation;
  if (classification == "miss") return Quantity::p_miss;
  return std::nullopt;
}

/// The axes a recipe table may have.
struct AxisInfo {
  std::string_view name, unit;
  AxisScale scale;
  std::string_view description;
};
inline constexpr std::array kAxes{
    AxisInfo{"E_over_N_Ebr", "1", AxisScale::log, "E / (N E_br), N = N1 + N2 (the seed's global energy)"},
    AxisInfo{"E_over_N_Eroll", "1", AxisScale::log, "E / (N E_roll) (the seed's phi_ratio energy)"},
    AxisInfo{"E_over_Nmu_Ebr", "1", AxisScale::log,
             "E / (N_mu E_br), N_mu = N1 N2 / (N1 + N2) (the seed's local energy; m0 v^2 / (2 E_br) whatever the mass ratio)"},
    AxisInfo{"phi_ini", "1", AxisScale::linear, "initial filling factor (N1 phi1 + N2 phi2) / (N1 + N2)"},
    AxisInfo{"mass_ratio", "1", AxisScale::log, "m_p / m_t, projectile over target mass (<= 1)"},
    AxisInfo{"velocity", "cm/s", AxisScale::log, "collision velocity"},
};
[[nodiscard]] constexpr const AxisInfo* find_axis(std::string_view name) {
  for (const auto& a : kAxes)
    if (a.name == name) return &a;
  return nullptr;
}

}  // namespace sand::recipe
