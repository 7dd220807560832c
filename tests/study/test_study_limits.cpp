// A study whose axes multiply to millions of collisions is refused before anything is allocated.
#include <gtest/gtest.h>

#include <string>

#include "sand/core/error.hpp"
#include "sand/study/study.hpp"

using namespace sand;

namespace {

std::string study_text(int orientations, int n_velocities) {
  std::string v;
  for (int k = 0; k < n_velocities; ++k) v += (k ? ", " : "") + std::to_string(1 + k) + ".0";
  return "name = \"big\"\norientations = " + std::to_string(orientations) + "\nvelocities = [" + v +
         "]\nb_frac = [0.0]\nmass_ratios = [1.0]\n[[aggregate]]\nname = \"a\"\nmethod = \"pca\"\nn = 20\n";
}

}  // namespace

TEST(StudyLimits, TooManyCollisionsAreRefused) {
  const study::Study big = study::parse_study(study_text(100000, 20), "big.toml");  // 2e6 collisions
  try {
    (void)study::expand(big);
    FAIL() << "expanded 2e6 tasks";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2e+06 collisions"), std::string::npos) << e.what();
  }
  // a study at the limit's scale still expands, with its exact count
  const study::Study ok = study::parse_study(study_text(100, 3), "ok.toml");
  EXPECT_EQ(study::expand(ok).size(), 300u);
}
