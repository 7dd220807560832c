#include "sand/collision/settling.hpp"

#include <algorithm>
#include <cmath>

namespace sand::collision::settling {

bool same_outcome(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  std::size_t total = 0;
  for (const std::size_t s : a) total += s;
  const double large = kLargeFraction * static_cast<double>(total);
  std::size_t la = 0, lb = 0;
  while (la < a.size() && static_cast<double>(a[la]) >= large) ++la;
  while (lb < b.size() && static_cast<double>(b[lb]) >= large) ++lb;
  if (la != lb) return false;
  for (std::size_t k = 0; k < la; ++k) {
    const double d = std::abs(static_cast<double>(a[k]) - static_cast<double>(b[k]));
    if (d > std::max(1.0, kLargeMassTolerance * static_cast<double>(b[k]))) return false;
  }
  const double dn = std::abs(static_cast<double>(a.size()) - static_cast<double>(b.size()));
  if (dn <= std::max(1.0, kCountTolerance * static_cast<double>(b.size()))) return true;
  std::size_t small_a = 0, small_b = 0;
  for (std::size_t k = la; k < a.size(); ++k) small_a += a[k];
  for (std::size_t k = lb; k < b.size(); ++k) small_b += b[k];
  const double dm = std::abs(static_cast<double>(small_a) - static_cast<double>(small_b));
  return dm <= std::max(1.0, kSmallMassTolerance * static_cast<double>(total));
}

}  // namespace sand::collision::settling
