// The engine options that no other test ran: viscoelastic normal damping, the rolling /
// sliding / twisting stiffness modifiers, and event_energy_correction = false. Each against an
// analytic value or a conservation law on a bonded pair (two monomers at the JKR equilibrium
// overlap delta_0, unstrained springs), in the small-amplitude limit where every mode is linear.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "sand/core/material.hpp"
#include "sand/physics/system.hpp"

namespace {

using namespace sand;
using namespace sand::physics;

/// Two monomers along x at the equilibrium overlap, bonded; the pair's centre at the origin.
System bonded_pair(const EngineOptions& o) {
  System s(Material{}, o);
  const double x = Material{}.radius - 0.5 * s.constants().delta_0;
  s.add_particle({-x, 0, 0});
  s.add_particle({x, 0, 0});
  EXPECT_EQ(s.bond_touching_pairs(), 1u);
  return s;
}

struct Peak {
  double time = 0;   // [s] of the first maximum
  double value = 0;  // [erg]
};

/// Steps until `channel` passes its first maximum (quarter period of a mode started from rest
/// at zero strain).
template <class F>
Peak first_peak(System& s, F channel, std::uint64_t max_steps) {
  Peak p;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    s.step();
    const double e = channel(s.energy());
    if (e < p.value) return p;
    p = {s.time(), e};
  }
  ADD_FAILURE() << "no maximum within " << max_steps << " steps";
  return p;
}

EngineOptions elastic(double dt_fraction = 0.01) {
  EngineOptions o;
  o.model = ContactModel::jkr;
  o.inelastic = false;  // springs never slip: each mode is a harmonic oscillator
  o.dt_fraction = dt_fraction;
  return o;
}

}  // namespace

// Counter-rotation about z is the pure rolling mode: E = 1/2 k_r R^2 |n1 + n2|^2 = 2 k_r R^2 theta^2
// against I theta'^2 of kinetic energy, so omega = sqrt(2 k_r R^2 / I) (R the reduced radius),
// and all of I w^2 is in the spring at the turning point. The modifier multiplies k_r.
TEST(EngineOptions, RollingModifierScalesTheRollingStiffness) {
  for (double mod : {1.0, 4.0}) {
    EngineOptions o = elastic();
    o.rolling_modifier = mod;
    System s = bonded_pair(o);
    const auto& d = s.constants();
    const double w = 1e-3 / d.t_c;
    s.set_angular_velocity(0, {0, 0, w});
    s.set_angular_velocity(1, {0, 0, -w});
    const Peak p = first_peak(s, [](const EnergyBudget& b) { return b.elastic_rolling; }, 100000);
    const double quarter = 0.5 * M_PI / std::sqrt(2.0 * mod * d.k_r * d.reduced_radius * d.reduced_radius / d.moment_of_inertia);
    EXPECT_NEAR(p.time / quarter, 1.0, 0.01) << "modifier " << mod;
    EXPECT_NEAR(p.value / (d.moment_of_inertia * w * w), 1.0, 1e-4) << "modifier " << mod;
    EXPECT_EQ(s.energy().elastic_twisting, 0.0);
  }
}

// Counter-rotation about the pair's axis is the pure twisting mode: E = 1/2 k_t (2 theta)^2,
// omega = sqrt(2 k_t / I).
TEST(EngineOptions, TwistingModifierScalesTheTwistingStiffness) {
  for (double mod : {1.0, 4.0}) {
    EngineOptions o = elastic();
    o.twisting_modifier = mod;
    System s = bonded_pair(o);
    const auto& d = s.constants();
    const double w = 1e-3 / d.t_c;
    s.set_angular_velocity(0, {w, 0, 0});
    s.set_angular_velocity(1, {-w, 0, 0});
    const Peak p = first_peak(s, [](const EnergyBudget& b) { return b.elastic_twisting; }, 100000);
    const double quarter = 0.5 * M_PI / std::sqrt(2.0 * mod * d.k_t / d.moment_of_inertia);
    EXPECT_NEAR(p.time / quarter, 1.0, 0.01) << "modifier " << mod;
    EXPECT_NEAR(p.value / (d.moment_of_inertia * w * w), 1.0, 1e-4) << "modifier " << mod;
    EXPECT_EQ(s.energy().elastic_rolling, 0.0);
  }
}

// Opposite velocities across the axis (+-u along y) strain the sliding spring; its force turns
// both spheres the same way (no rolling), and the contact points' relative displacement s obeys
// s'' = -k_s s (2/m + 2 r^2/I) = -7 k_s s / m (I = 2/5 m r^2). Of the m u^2 of kinetic energy,
// the s-mode holds 1/2 (m/7) (2u)^2 = 2/7 m u^2: the spring's energy at the turning point.
TEST(EngineOptions, SlidingModifierScalesTheSlidingStiffness) {
  for (double mod : {1.0, 4.0}) {
    EngineOptions o = elastic(0.0005);
    o.sliding_modifier = mod;
    System s = bonded_pair(o);
    const auto& d = s.constants();
    const double u = 1e-4 * d.delta_c / d.t_c;
    s.set_velocity(0, {0, u, 0});
    s.set_velocity(1, {0, -u, 0});
    const Peak p = first_peak(s, [](const EnergyBudget& b) { return b.elastic_sliding; }, 100000);
    const double quarter = 0.5 * M_PI / std::sqrt(7.0 * mod * d.k_s / d.mass);
    EXPECT_NEAR(p.time / quarter, 1.0, 0.01) << "modifier " << mod;
    EXPECT_NEAR(p.value / (2.0 / 7.0 * d.mass * u * u), 1.0, 5e-3) << "modifier " << mod;
    EXPECT_LT(s.energy().elastic_rolling, 1e-6 * p.value);
  }
}

// Viscoelastic damping F_d = 2 E* t_vis a delta' (damping.hpp) on the pair's normal vibration:
// a damped oscillator of reduced mass m/2 and coefficient c = 2 E* t_vis a0, whose energy decays
// as exp(-c t / (m/2)) when lightly damped. Off (t_vis = 0) it takes nothing; on, what it takes
// is booked, and the budget closes.
TEST(EngineOptions, ViscoelasticDampingDecaysTheNormalVibrationAtItsRate) {
  const Material mat;
  const DerivedConstants d = derive(mat);
  const double v = 1e-2 * d.delta_0 / d.t_c;  // amplitude ~1e-2 delta_0: nearly linear
  const double mu = 0.5 * d.mass;
  const double gamma = 0.015 / d.t_c;         // energy decay rate; ~0.01 of the vibration's
  for (double tvis : {0.0, gamma * mu / (2.0 * d.e_star * d.a0)}) {
    EngineOptions o = elastic();
    o.viscoelastic_tvis = tvis;
    System s = bonded_pair(o);
    s.set_velocity(0, {-0.5 * v, 0, 0});
    s.set_velocity(1, {0.5 * v, 0, 0});
    const double e0 = s.energy().total(), k0 = s.energy().kinetic();
    // The kinetic energy at its maxima (the pair passing its equilibrium) over ~10 vibrations.
    double prev = k0, rising = false, t_last = 0, k_last = k0;
    int maxima = 0;
    while (s.time() < 45.0 * d.t_c) {
      s.step();
      const double k = s.energy().kinetic();
      if (rising && k < prev) {
        ++maxima;
        t_last = s.time() - s.dt();
        k_last = prev;
      }
      rising = k > prev;
      prev = k;
    }
    ASSERT_GE(maxima, 8);
    const auto b = s.energy();
    EXPECT_NEAR(b.total(), e0, 1e-3 * k0);  // Verlet's own (omega dt)^2 ~ 2e-4 ripple
    if (tvis == 0.0) {
      EXPECT_EQ(b.dissipated_damping, 0.0);
      EXPECT_NEAR(k_last / k0, 1.0, 1e-3);
    } else {
      EXPECT_NEAR(std::log(k0 / k_last) / (gamma * t_last), 1.0, 0.02);
      EXPECT_NEAR(b.dissipated_damping / k0, 1.0 - std::exp(-gamma * s.time()), 0.02);
    }
  }
}

// The JKR force jumps when a contact forms or breaks inside a step; event_energy_correction
// takes back the kinetic energy the step makes up there (contact_law.hpp). Off, that error
// stays: bouncing pairs (one contact made and broken each) close their budget several times
// worse at the same step, and the error falls as the step does (first order).
TEST(EngineOptions, WithoutTheEventCorrectionTheBudgetCarriesTheStepError) {
  const auto mean_error = [](double dt_fraction, bool correction) {
    double sum = 0;
    for (double v : {50.0, 80.0, 130.0, 210.0, 340.0}) {  // cm/s, all above sticking
      EngineOptions o;
      o.model = ContactModel::jkr;
      o.dt_fraction = dt_fraction;
      o.event_energy_correction = correction;
      System s(Material{}, o);
      const double r = Material{}.radius;
      s.add_particle({-r - 1e-7, 0, 0}, {0.5 * v, 0, 0});
      s.add_particle({r + 1e-7, 0, 0}, {-0.5 * v, 0, 0});
      const double e0 = s.energy().total(), k0 = s.energy().kinetic();
      s.run(static_cast<std::uint64_t>(300 / dt_fraction));
      EXPECT_EQ(s.contacts_made(), 1u);
      EXPECT_EQ(s.contacts_broken(), 1u);
      if (!correction) EXPECT_EQ(s.energy().event_energy_pending, 0.0);
      sum += std::abs(s.energy().total() - e0) / k0;
    }
    return sum / 5;
  };
  const double on_1 = mean_error(0.1, true), off_1 = mean_error(0.1, false);
  const double on_2 = mean_error(0.05, true), off_2 = mean_error(0.05, false);
  RecordProperty("mean_closure_error_on_off_dt0.1", std::to_string(on_1) + " " + std::to_string(off_1));
  EXPECT_GT(off_1, 2.5 * on_1);
  EXPECT_GT(off_2, 2.5 * on_2);
  EXPECT_LT(off_2, 0.7 * off_1);  // 5.2e-3 -> 2.7e-3 here
  EXPECT_GT(off_2, 0.3 * off_1);
}
