// The analysis's option limits, one place for the command line and Python: each is checked by
// the library, with a message naming the option as Python spells it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sand/analysis/analysis.hpp"
#include "sand/analysis/growth.hpp"
#include "sand/core/error.hpp"

namespace {

using sand::analysis::FitOptions;
using sand::analysis::GrowthOptions;
namespace limits = sand::analysis::limits;

std::string error_of(const FitOptions& o) {
  try {
    sand::analysis::check_fit_options(o);
  } catch (const sand::Error& e) {
    return e.what();
  }
  return "";
}

TEST(AnalysisLimits, TheDefaultsPassAndEachLimitIsChecked) {
  EXPECT_EQ(error_of(FitOptions{}), "");
  struct Case {
    const char* name;
    void (*set)(FitOptions&, double);
    sand::analysis::OptionLimit limit;
  };
  const std::vector<Case> cases{
      {"bins_per_decade", [](FitOptions& o, double x) { o.bins_per_decade = static_cast<int>(x); }, limits::bins_per_decade},
      {"min_bins", [](FitOptions& o, double x) { o.min_bins = static_cast<int>(x); }, limits::min_bins},
      {"q_min_M_r", [](FitOptions& o, double x) { o.q_min_M_r = x; }, limits::q_min_M_r},
      {"split", [](FitOptions& o, double x) { o.split = x; }, limits::split},
      {"bootstrap", [](FitOptions& o, double x) { o.bootstrap = static_cast<int>(x); }, limits::bootstrap},
      {"interval", [](FitOptions& o, double x) { o.interval_level = x; }, limits::interval_level},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(c.limit.name, c.name);
    for (double ok : {c.limit.lo, c.limit.hi}) {
      FitOptions o;
      c.set(o, ok);
      EXPECT_EQ(error_of(o), "") << c.name << " = " << ok;
    }
    const double step = c.limit.hi - c.limit.lo < 2 ? 0.005 : 1.0;
    for (double bad : {c.limit.lo - step, c.limit.hi + step}) {
      FitOptions o;
      c.set(o, bad);
      const std::string e = error_of(o);
      EXPECT_NE(e.find(std::string(c.name) + " must be in ["), std::string::npos) << c.name << " = " << bad << ": " << e;
    }
  }
  FitOptions nan;
  nan.split = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(nan).find("split must be in [0, 1], got nan"), std::string::npos) << error_of(nan);
  FitOptions seed;
  seed.bootstrap_seed = 2'000'000'000'000ULL;
  EXPECT_NE(error_of(seed).find("bootstrap_seed"), std::string::npos);
}

TEST(AnalysisLimits, AnalyseAndGrowthCheckBeforeTheyWork) {
  FitOptions o;
  o.bins_per_decade = 0;
  EXPECT_THROW((void)sand::analysis::analyse({}, o), sand::Error);
  GrowthOptions g;
  g.interval_level = 1.5;
  try {
    (void)sand::analysis::growth_curves({}, g);
    FAIL() << "interval 1.5 must be refused";
  } catch (const sand::Error& e) {
    EXPECT_NE(std::string(e.what()).find("interval must be in [0.01, 0.999]"), std::string::npos) << e.what();
  }
  g = GrowthOptions{};
  g.bootstrap = -1;
  EXPECT_THROW(sand::analysis::check_growth_options(g), sand::Error);
}

}  // namespace
