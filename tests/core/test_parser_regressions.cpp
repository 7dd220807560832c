// Regressions from fuzzing (docs/fuzzing.md) and review of the core parsers: every bad input is a
// one-line sand::Error, never a crash or a non-finite value accepted.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/units.hpp"

using namespace sand;

namespace {

std::string units_error(const std::string& text, units::Dimension d) {
  try {
    const double x = units::parse(text, d, "--x");
    return "accepted " + std::to_string(x);
  } catch (const Error& e) {
    return e.what();
  }
}

}  // namespace

TEST(UnitsRegressions, ValuesThatOverflowInCgsAreRefused) {
  // 1e308 km/s is finite as written but 1e313 cm/s in cgs: it used to come back as inf.
  EXPECT_NE(units_error("1e308 km/s", units::Dimension::velocity).find("out of range"), std::string::npos);
  EXPECT_NE(units_error("1e307GPa", units::Dimension::pressure).find("out of range"), std::string::npos);
  // and a non-zero value that underflows to zero
  EXPECT_NE(units_error("1e-320ns", units::Dimension::time).find("out of range"), std::string::npos);
  // in range: unchanged
  EXPECT_DOUBLE_EQ(units::parse("1e300 cm/s", units::Dimension::velocity), 1e300);
  EXPECT_DOUBLE_EQ(units::parse("0 m/s", units::Dimension::velocity), 0.0);
}

TEST(MaterialRegressions, TomlTextIsReadLikeAFile) {
  const Material m = Material::from_toml_string("radius = \"0.6um\"\nname = \"q\"\n", "m.toml");
  EXPECT_DOUBLE_EQ(m.radius, 0.6e-4);
  EXPECT_EQ(m.name, "q");
  for (const char* bad : {"radius = ", "radius = -1", "radius = \"1e308 m\"", "colour = 3", "radius = [1]",
                          "poisson_ratio = 0.5"}) {
    try {
      (void)Material::from_toml_string(bad, "m.toml");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("material file m.toml", 0), 0u) << e.what();
    }
  }
}
