// Energy scaling: the seed's first columns come back to the printed digits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sand/core/material.hpp"
#include "sand/recipe/energy.hpp"

namespace sr = sand::recipe;

namespace {

/// Half a unit of the last printed digit of `printed` ("5.72e-4" -> 0.005e-4, "0.00034" -> 5e-6).
double half_unit(const std::string& printed) {
  const auto e = printed.find_first_of("eE");
  const std::string mant = printed.substr(0, e);
  const int exponent = e == std::string::npos ? 0 : std::stoi(printed.substr(e + 1));
  const auto dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals);
}

void expect_printed(double computed, const std::string& printed, const std::string& what) {
  const double p = std::stod(printed);
  EXPECT_LE(std::abs(computed - p), half_unit(printed) * (1 + 1e-9))
      << what << ": computed " << computed << ", the seed prints " << printed;
}

const sand::Material kQuartz{};  // the defaults are the seed's quartz

}  // namespace

TEST(RecipeEnergy, MaterialScalesFromTheirFormulas) {
  const sr::MaterialScales s = sr::material_scales(kQuartz);
  const double pi = std::numbers::pi;
  const double R = 3e-5, gamma = 25.0, E_star = 5.4e11 / (2 * (1 - 0.17 * 0.17));
  EXPECT_DOUBLE_EQ(s.m0, 4.0 / 3.0 * pi * std::pow(6e-5, 3) * 2.65);
  EXPECT_DOUBLE_EQ(s.E_roll, 6 * pi * pi * gamma * R * 2e-7);
  EXPECT_NEAR(s.E_br, 2.8e3 * std::pow(gamma, 5.0 / 3) * std::pow(R, 4.0 / 3) / std::pow(E_star, 2.0 / 3), 1e-22);
  // the seed's Table material-properties prints E* = 2.78e11
  EXPECT_NEAR(E_star, 2.78e11, 0.005e11);
  // docs/recipe.md and docs/engine.md: E_br(scaled) = 1.310e-8 erg, E_roll = 8.883e-9 erg
  EXPECT_NEAR(s.E_br, 1.310e-8, 0.0005e-8);
  EXPECT_NEAR(s.E_roll, 8.883e-9, 0.0005e-9);
}

TEST(RecipeEnergy, SameAsDerive) {
  const sr::MaterialScales s = sr::material_scales(kQuartz);
  const sand::DerivedConstants d = sand::derive(kQuartz);
  EXPECT_NEAR(s.E_br / d.E_br, 1.0, 1e-12);
  EXPECT_NEAR(s.E_roll / d.E_roll, 1.0, 1e-12);
  EXPECT_NEAR(s.m0 / d.mass, 1.0, 1e-12);
}

TEST(RecipeEnergy, GlobalFirstColumnsOfTheSeed) {
  const sr::MaterialScales s = sr::material_scales(kQuartz);
  const std::vector<double> v_ms{0.05, 0.3, 0.5, 0.75, 1, 2, 4, 6, 8};
  const std::vector<std::string> br{"5.72e-4", "2.06e-2", "5.72e-2", "1.29e-1", "2.29e-1",
                                    "9.15e-1", "3.66e0",  "8.24e0",  "1.46e1"};
  const std::vector<std::string> roll{"8.44e-4", "3.04e-2", "8.44e-2", "1.90e-1", "3.37e-1",
                                      "1.35e0",  "5.40e0",  "1.21e1",  "2.16e1"};
  const double m = 1000 * s.m0;  // two equal 1000-monomer aggregates
  for (std::size_t k = 0; k < v_ms.size(); ++k) {
    const sr::Energies e = sr::scale_energies(s, m, m, v_ms[k] * 100.0);
    EXPECT_DOUBLE_EQ(e.N, 2000.0);
    EXPECT_DOUBLE_EQ(e.E, 0.5 * (m / 2) * std::pow(v_ms[k] * 100.0, 2));
    expect_printed(e.E_over_N_Ebr, br[k], "E/(N E_br) at " + std::to_string(v_ms[k]) + " m/s");
    expect_printed(e.E_over_N_Eroll, roll[k], "E/(N E_roll) at " + std::to_string(v_ms[k]) + " m/s");
  }
}

TEST(RecipeEnergy, LocalFirstColumnsOfTheSeed) {
  const sr::MaterialScales s = sr::material_scales(kQuartz);
  const std::vector<double> v_ms{0.5, 1, 2, 4, 6, 8};
  const std::vector<std::string> br{"0.23", "0.92", "3.66", "14.6", "33.0", "58.6"};
  const std::vector<std::string> roll{"0.00034", "0.00135", "0.00539", "0.02155", "0.04849", "0.08620"};
  for (std::size_t k = 0; k < v_ms.size(); ++k) {
    const sr::Energies e = sr::scale_energies(s, s.m0, 1000 * s.m0, v_ms[k] * 100.0);  // monomer onto 1000
    EXPECT_DOUBLE_EQ(e.N_mu, 1000.0 / 1001.0);
    expect_printed(e.E_over_Nmu_Ebr, br[k], "E/(N_mu E_br) at " + std::to_string(v_ms[k]) + " m/s");
    expect_printed(e.E_over_N_Eroll, roll[k], "E/(N E_roll) at " + std::to_string(v_ms[k]) + " m/s");
  }
}

TEST(RecipeEnergy, BadMaterialIsNamed) {
  sand::Material m;
  m.surface_energy = -1;
  try {
    (void)sr::material_scales(m);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("surface_energy"), std::string::npos) << e.what();
  }
  m = sand::Material{};
  m.poisson_ratio = 0.7;
  EXPECT_THROW((void)sr::material_scales(m), std::exception);
}
