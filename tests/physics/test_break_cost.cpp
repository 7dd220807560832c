// The break-cost family (contact_model.hpp, issue 23): its ends are today's presets to the bit,
// and inside it a pair still sticks below 1/2 mu v^2 = E_br while a break costs
// E_break_jkr + beta (E_br - E_break_jkr), both against values computed here from the material.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sand/core/error.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/validation.hpp"

using namespace sand;
using namespace sand::physics;

TEST(BreakCost, EndsAreTodaysPresetsToTheBit) {
  const DerivedConstants d = derive(Material::quartz());
  auto same = [](const ModelEnergies& a, const ModelEnergies& b) {
    EXPECT_EQ(a.first_contact, b.first_contact);
    EXPECT_EQ(a.break_extra, b.break_extra);
    EXPECT_EQ(a.every_contact, b.every_contact);
  };
  same(model_energies(ContactModel::break_cost, d, {0.0, true}), model_energies(ContactModel::first_contact_every, d));
  same(model_energies(ContactModel::break_cost, d, {0.0, false}), model_energies(ContactModel::first_contact, d));
  same(model_energies(ContactModel::break_cost, d, {1.0, false}), model_energies(ContactModel::break_scaled, d));
  // Inside: the break extra is beta of E_br - E_break_jkr, the first touch takes the rest of E_fc.
  const ModelEnergies e = model_energies(ContactModel::break_cost, d, {0.25, true});
  EXPECT_NEAR(e.break_extra, 0.25 * (d.E_br - 1.5426 * d.F_c * d.delta_c), 1e-3 * d.E_br);
  EXPECT_NEAR(e.first_contact + e.break_extra, d.first_contact_energy, 1e-12 * d.E_br);
}

TEST(BreakCost, RefusesABetaOutsideZeroToOne) {
  for (const double beta : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(check_break_cost({beta, true}, "test"), Error) << beta;
  EXPECT_NO_THROW(check_break_cost({0.0, true}, "test"));
  EXPECT_NO_THROW(check_break_cost({1.0, false}, "test"));
  EXPECT_EQ(describe(ContactModel::break_cost, {0.2, false}), "break-cost beta=0.2 once");
  EXPECT_EQ(describe(ContactModel::break_scaled, {0.2, false}), "break-scaled");
  EXPECT_EQ(parse_contact_model("break-cost"), ContactModel::break_cost);
}

TEST(BreakCost, PairSticksBelowEbrAndABreakCostsItsShare) {
  const Material q = Material::quartz();
  const DerivedConstants d = derive(q);
  const double v_stick = std::sqrt(4.0 * d.E_br / d.mass);  // 1/2 (m0/2) v^2 = E_br: 1.48 m/s
  for (const BreakCost p : {BreakCost{0.4, true}, BreakCost{0.4, false}}) {
    EXPECT_NEAR(pair_sticking_velocity(q, ContactModel::break_cost, 0.1, p) / v_stick, 1.0, 0.02) << p.every;
  }
  const double beta = 0.5;
  const double e_break = 1.5426 * d.F_c * d.delta_c + beta * (d.E_br - 1.5426 * d.F_c * d.delta_c);
  EXPECT_NEAR(pair_separation_energy(q, ContactModel::break_cost, 0.1, {beta, true}) / e_break, 1.0, 0.02);
}

TEST(BreakCost, CommandLineParametersGoWithTheFamilyAlone) {
  const BreakCost p = break_cost_from_options(ContactModel::break_cost, 0.3, "once", "");
  EXPECT_EQ(p.beta, 0.3);
  EXPECT_FALSE(p.every);
  EXPECT_TRUE(break_cost_from_options(ContactModel::break_cost, 0.3, "", "").every);
  EXPECT_THROW((void)break_cost_from_options(ContactModel::break_cost, -1, "", ""), Error);   // beta missing
  EXPECT_THROW((void)break_cost_from_options(ContactModel::jkr, 0.3, "", ""), Error);         // with another model
  EXPECT_THROW((void)break_cost_from_options(ContactModel::jkr, -1, "once", ""), Error);
  EXPECT_THROW((void)break_cost_from_options(ContactModel::break_cost, 1.5, "", ""), Error);  // out of [0, 1]
  EXPECT_NO_THROW((void)break_cost_from_options(ContactModel::first_contact_every, -1, "", ""));
}
