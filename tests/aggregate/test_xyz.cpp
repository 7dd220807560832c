// Extended XYZ reader/writer: round trip and every malformed-input error (FILE:LINE: reason).
#include <gtest/gtest.h>

#include "sand/core/units.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/generate.hpp"
#include "sand/core/error.hpp"

namespace sa = sand::aggregate;

namespace {

const std::string kHeader = "Properties=species:S:1:pos:R:3:radius:R:1 units=cm\n";

/// Expects parse_xyz(text) to throw a sand::Error whose message starts with "t.xyz:LINE:" and
/// contains `needle`.
void expect_error(const std::string& text, int line, const std::string& needle) {
  try {
    (void)sa::parse_xyz(text, "t.xyz");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const sand::Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("t.xyz:" + std::to_string(line) + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
}

}  // namespace

TEST(Xyz, RoundTripIsExact) {
  sa::GeneratorSpec spec;
  spec.method = "tpca";
  spec.n = 60;
  spec.seed = 7;
  const sa::Aggregate a = sa::generate(spec);
  const auto path = (std::filesystem::temp_directory_path() / "sand_test_roundtrip.xyz").string();
  sa::write_xyz(path, a);
  const sa::Aggregate b = sa::read_xyz(path);
  ASSERT_EQ(b.size(), a.size());
  EXPECT_EQ(b.monomer_radius, a.monomer_radius);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(b.positions[i], a.positions[i]) << i;  // %.17g is exact
  EXPECT_EQ(b.info.at("generator"), "tpca");
  EXPECT_EQ(b.info.at("seed"), 7);
  EXPECT_DOUBLE_EQ(b.info.at("df").get<double>(), spec.df);
  std::filesystem::remove(path);
}

TEST(Xyz, UnitsAndColumnOrder) {
  // micrometres, and the radius column before pos: both declared in the header
  const std::string text = "2\nProperties=radius:R:1:species:S:1:pos:R:3 units=um note=\"a b\"\n"
                           "0.6 Si 0 0 0\n0.6 Si 1.2 0 0\n";
  const sa::Aggregate a = sa::parse_xyz(text, "t.xyz");
  EXPECT_DOUBLE_EQ(a.monomer_radius, 0.6e-4);
  EXPECT_DOUBLE_EQ(a.positions[1].x, 1.2e-4);
  EXPECT_EQ(a.info.at("note"), "a b");
}

TEST(Xyz, LengthUnitsComeFromTheProgramsUnitTable) {
  for (const char* u : {"angstrom", "a", "A", "nm", "mm", "cm", "m", "micron"}) {
    const double scale = std::string(u) == "a" ? 1e-8 : *sand::units::unit_to_cgs(u, sand::units::Dimension::length);
    const std::string text = std::string("1\nProperties=species:S:1:pos:R:3:radius:R:1 units=") + u + "\nSi 2 0 0 1\n";
    const sa::Aggregate a = sa::parse_xyz(text, "t.xyz");
    EXPECT_DOUBLE_EQ(a.positions[0].x, 2 * scale) << u;
  }
  expect_error("1\nProperties=species:S:1:pos:R:3:radius:R:1 units=m/s\nSi 0 0 0 1\n", 2, "unknown units 'm/s'");
}

TEST(Xyz, MalformedInputNamesFileLineAndReason) {
  expect_error("0\n" + kHeader, 1, "zero monomers");
  expect_error("abc\n" + kHeader, 1, "not a non-negative integer");
  expect_error("2\n" + kHeader + "Si 0 0 0 1\n", 4, "file ends after 1 of 2");
  expect_error("1\nunits=cm\nSi 0 0 0 1\n", 2, "no Properties");
  expect_error("1\n" + kHeader + "Si 0 0 0\n", 3, "expected 5 columns");
  expect_error("1\n" + kHeader + "Si 0 0 0 1 7\n", 3, "expected 5 columns");
  expect_error("1\n" + kHeader + "Si 0 zero 0 1\n", 3, "'zero' is not a number");
  expect_error("1\n" + kHeader + "Si 0 nan 0 1\n", 3, "not finite");
  expect_error("1\n" + kHeader + "Si 0 0 inf 1\n", 3, "not finite");
  expect_error("1\n" + kHeader + "Si 0 0 0 -1\n", 3, "radius -1 is not positive");
  expect_error("1\n" + kHeader + "Si 0 0 0 0\n", 3, "radius 0 is not positive");
  expect_error("2\n" + kHeader + "Si 0 0 0 1\nSi 0 0 0 1\n", 4, "duplicates monomer 1");
  expect_error("2\n" + kHeader + "Si 0 0 0 1\nSi 1.5 0 0 1\n", 4, "overlaps monomer 1");
  expect_error("2\n" + kHeader + "Si 0 0 0 1\nSi 3 0 0 2\n", 4, "differs from the first");
  expect_error("1\n" + kHeader + "Si 0 0 0 1\nSi 5 0 0 1\n", 4, "unexpected content");
  expect_error("1\nProperties=species:S:1:pos:R:3:radius:R:1 units=furlong\nSi 0 0 0 1\n", 2, "unknown units");
}

TEST(Xyz, NumbersReadAsStrtodReadsThem) {
  // The fast path (from_chars) hands strtod what it does not take cleanly: a '+' sign, hex,
  // out-of-range values. Each must read, or fail, as strtod alone decides.
  const sa::Aggregate a = sa::parse_xyz("1\n" + kHeader + "Si +1.5 0x1p1 -2.5e-3 1\n", "t.xyz");
  EXPECT_EQ(a.positions[0].x, 1.5);
  EXPECT_EQ(a.positions[0].y, 2.0);
  EXPECT_EQ(a.positions[0].z, -2.5e-3);
  expect_error("1\n" + kHeader + "Si 1e999 0 0 1\n", 3, "is not a number");
  expect_error("1\n" + kHeader + "Si 1e-320 0 0 1\n", 3, "is not a number");
  expect_error("1\n" + kHeader + "Si 1.5x 0 0 1\n", 3, "is not a number");
}

TEST(Xyz, ContactOverlapWithinToleranceIsAccepted) {
  // a JKR-like overlap of 1e-4 of the diameter reads; 2e-2 does not
  EXPECT_NO_THROW((void)sa::parse_xyz("2\n" + kHeader + "Si 0 0 0 1\nSi 1.9998 0 0 1\n", "t.xyz"));
  expect_error("2\n" + kHeader + "Si 0 0 0 1\nSi 1.96 0 0 1\n", 4, "overlaps");
}

TEST(Xyz, MissingFileIsAUserError) {
  EXPECT_THROW((void)sa::read_xyz("/nonexistent/dir/none.xyz"), sand::Error);
}
