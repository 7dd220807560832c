// Inputs that reached undefined behaviour in the reader's neighbour grid (64-bit cell indices
// from floor(x / 2a)), found while preparing the fuzz target (docs/fuzzing.md): now refused.
#include <gtest/gtest.h>

#include <string>

#include "sand/aggregate/aggregate.hpp"
#include "sand/core/error.hpp"

using namespace sand;

namespace {

const std::string kHeader = "Properties=species:S:1:pos:R:3:radius:R:1 units=cm\n";

std::string error_of(const std::string& text) {
  try {
    (void)aggregate::parse_xyz(text, "r.xyz");
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(XyzRegressions, FarCentresAndExtremeRadiiAreRefused) {
  EXPECT_NE(error_of("2\n" + kHeader + "Si 0 0 0 1\nSi 1e300 0 0 1\n").find("r.xyz:4: column 2 '1e300' is more than"),
            std::string::npos);
  EXPECT_NE(error_of("2\n" + kHeader + "Si 0 0 0 1e-200\nSi 2e-200 0 0 1e-200\n").find("r.xyz:3: radius 1e-200 is outside"), std::string::npos);
  EXPECT_NE(error_of("1\n" + kHeader + "Si 0 0 0 1e300\n").find("is outside"), std::string::npos);
  // finite in the file but not in cm: 1e307 m
  EXPECT_NE(error_of("1\nProperties=species:S:1:pos:R:3:radius:R:1 units=m\nSi 1e307 0 0 1\n").find("more than"),
            std::string::npos);
  // ordinary values still read
  EXPECT_EQ(error_of("2\n" + kHeader + "Si 0 0 0 6e-5\nSi 1.2e-4 0 0 6e-5\n"), "accepted");
  EXPECT_EQ(error_of("1\n" + kHeader + "Si 5e4 -5e4 0 6e-5\n"), "accepted");
}
