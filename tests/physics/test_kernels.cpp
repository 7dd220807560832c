// Unit tests of the contact channels: closed-form JKR points, force = dU/d(delta) for every
// conservative channel, Newton's third law and torque balance about the contact.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sand/core/material.hpp"
#include "sand/core/quaternion.hpp"
#include "sand/core/rng.hpp"
#include "sand/physics/contact_law.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/pair_batch.hpp"

#include "pair_batch_check.hpp"

namespace {

using namespace sand;
using namespace sand::physics;

const double kIc = 1.0 / std::cbrt(6.0);
using batch_test::quartz_params;

TEST(Jkr, SpecialPoints) {
  const double sb = jkr::s_break();
  // Equilibrium x = 1: delta = 2 6^(1/3)/3 delta_c, F = 0.
  EXPECT_NEAR(jkr::solve_s(2.0 * std::cbrt(6.0) / 3.0, 0.8, kIc, sb), 1.0, 1e-13);
  EXPECT_NEAR(jkr::force_scaled(1.0), 0.0, 1e-15);
  // Touching delta = 0: x = (2/3)^(2/3), F = -8/9 F_c, U = -0.84661 F_c delta_c.
  const double s0 = jkr::solve_s(0.0, 1.0, kIc, sb);
  EXPECT_NEAR(s0 * s0, std::pow(2.0 / 3.0, 2.0 / 3.0), 1e-13);
  EXPECT_NEAR(jkr::force_scaled(s0), -8.0 / 9.0, 1e-12);
  EXPECT_NEAR(jkr::energy_scaled(s0), -0.84661, 1e-5);
  // Force minimum -F_c at x = 2^(-2/3), delta = -0.4807 delta_c.
  const double sm = std::sqrt(std::pow(2.0, -2.0 / 3.0));
  EXPECT_NEAR(jkr::force_scaled(sm), -1.0, 1e-14);
  EXPECT_NEAR(jkr::delta_scaled(sm), -0.4807, 1e-4);
  // Break x = 6^(-2/3): delta = -delta_c, F = -5/9 F_c, U = 4/45 F_c delta_c.
  EXPECT_NEAR(jkr::delta_scaled(sb), -1.0, 1e-14);
  EXPECT_NEAR(jkr::force_scaled(sb), -5.0 / 9.0, 1e-14);
  EXPECT_NEAR(jkr::energy_scaled(sb), 4.0 / 45.0, 1e-13);
  EXPECT_DOUBLE_EQ(jkr::solve_s(-1.5, 1.0, kIc, sb), sb);
}

TEST(Jkr, NewtonSolvesTheCurveFromAnyWarmStart) {
  const double sb = jkr::s_break();
  for (double d = -0.999; d < 20.0; d += 0.0371) {
    for (double guess : {sb, 0.7, 1.0, 2.0, 5.0}) {
      const double s = jkr::solve_s(d, guess, kIc, sb);
      EXPECT_NEAR(jkr::delta_scaled(s), d, 1e-11 * std::max(1.0, std::abs(d))) << "d=" << d << " guess=" << guess;
    }
  }
}

TEST(Jkr, ForceIsTheDerivativeOfTheEnergy) {
  const double sb = jkr::s_break();
  for (double d = -0.95; d < 10.0; d += 0.173) {
    const double h = 1e-6;
    const double up = jkr::energy_scaled(jkr::solve_s(d + h, 1.0, kIc, sb));
    const double dn = jkr::energy_scaled(jkr::solve_s(d - h, 1.0, kIc, sb));
    EXPECT_NEAR((up - dn) / (2 * h), jkr::force_scaled(jkr::solve_s(d, 1.0, kIc, sb)), 1e-6) << d;
  }
}

struct Config {
  Vec3 x1, x2;
  Quaternion q1, q2;  // rotations applied to the stored (lab-frame) pointers
  PairState st;
};

/// The pair state with its pointers turned by q1, q2 (as if the monomers had turned).
PairState turned(const PairState& st, const Quaternion& q1, const Quaternion& q2) {
  PairState t = st;
  t.b1 = rotate(q1, st.b1);
  t.b2 = rotate(q2, st.b2);
  return t;
}

/// A strained but unslipped contact: pointers set at creation, then bodies turned a little.
Config strained(const ContactParams& p, Rng& rng) {
  Config c;
  c.x1 = {0, 0, 0};
  c.x2 = rotate(rng.rotation(), Vec3{2 * p.r - 0.9 * p.delta_c, 0, 0});
  PairForce f{};
  PairTally t;
  c.st = PairState{0, 1, 0, 0, p.s_touch, 0, 0, 0, 0, {}, {}};
  evaluate_pair(p, c.st, c.x1, c.x2, {}, {}, {}, {}, 2.4e-12, 3.5e-21, false, f, t);
  // Rotate both bodies by small angles and move monomer 2 sideways.
  c.q1 = from_axis_angle(rng.unit_vector(), 2e-3);
  c.q2 = from_axis_angle(rng.unit_vector(), 3e-3);
  c.x2 += 3e-8 * rng.unit_vector();
  c.st.phi = 0.5 * p.phi_crit;
  return c;
}

double total_elastic(const ContactParams& p, const Config& c, const Vec3& x1, const Vec3& x2, const Quaternion& q1,
                     const Quaternion& q2) {
  PairState st = turned(c.st, q1, q2);
  st.s = jkr::solve_s((2 * p.r - norm(x1 - x2)) * p.inv_delta_c, 1.0, p.inv_cbrt6, p.s_break);
  const PairEnergy e = pair_energy(p, st, x1, x2);
  return e.normal + e.rolling + e.sliding + e.twisting;
}

// The springs' energy written twice (contact_law.hpp): spring_energy from the pointer geometry
// (what a pair holds, st.energy) and pair_energy's channels from the channel headers (what the
// budget and a break book). The same 1/2 k x^2 to rounding, and the normal part is jkr_energy.
TEST(ContactLaw, SpringEnergyIsThePairEnergysChannels) {
  const ContactParams p = quartz_params(false);
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Config c = strained(p, rng);
    PairState st = turned(c.st, c.q1, c.q2);
    st.phi = (trial % 3 - 1) * 0.7 * p.phi_crit;
    const Vec3 dx = c.x1 - c.x2;
    const Vec3 nc = dx / norm(dx);
    const double springs = spring_energy(p, st.phi, pointers(st.b1, st.b2, nc));
    const PairEnergy e = pair_energy(p, st, c.x1, c.x2);
    EXPECT_GT(e.rolling, 0.0);
    EXPECT_GT(e.sliding, 0.0);
    EXPECT_NEAR(springs, e.rolling + e.sliding + e.twisting, 1e-13 * springs) << trial;
    EXPECT_NEAR(pointer_spring_energy(p, pointers(st.b1, st.b2, nc)), pointer_spring_energy(p, st.b1, st.b2, nc),
                1e-13 * springs);
    EXPECT_EQ(e.twisting, twisting::energy(st.phi, p.k_t));
    EXPECT_EQ(e.normal, jkr_energy(p, st.s));
  }
}

TEST(ContactLaw, ForcesAndTorquesAreMinusTheEnergyGradient) {
  const ContactParams p = quartz_params(false);
  Rng rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Config c = strained(p, rng);
    PairState st = turned(c.st, c.q1, c.q2);
    PairForce f{};
    PairTally t;
    evaluate_pair(p, st, c.x1, c.x2, {}, {}, {}, {}, 2.4e-12, 3.5e-21, false, f, t);
    // Force on 1: -dU/dx1 by central differences.
    const double h = 1e-11;
    for (int a = 0; a < 3; ++a) {
      Vec3 e{};
      (a == 0 ? e.x : a == 1 ? e.y : e.z) = h;
      const double num = -(total_elastic(p, c, c.x1 + e, c.x2, c.q1, c.q2) - total_elastic(p, c, c.x1 - e, c.x2, c.q1, c.q2)) / (2 * h);
      EXPECT_NEAR(f.f[a], num, 1e-6 * p.F_c) << "trial " << trial << " axis " << a;
    }
    // Torque on 1 and 2: -dU/dtheta for small lab-frame rotations (twist held fixed).
    const double th = 1e-7;
    for (int a = 0; a < 3; ++a) {
      Vec3 axis{};
      (a == 0 ? axis.x : a == 1 ? axis.y : axis.z) = 1.0;
      auto u1 = [&](double ang) { return total_elastic(p, c, c.x1, c.x2, normalized(from_axis_angle(axis, ang) * c.q1), c.q2); };
      auto u2 = [&](double ang) { return total_elastic(p, c, c.x1, c.x2, c.q1, normalized(from_axis_angle(axis, ang) * c.q2)); };
      const double tscale = p.k_s * p.r * p.r * 1e-3;
      // The twist angle is a history variable, not a function of the orientations: remove its torque.
      const Vec3 nc = normalized(c.x1 - c.x2);
      const Vec3 twist = twisting::torque1(st.phi, nc, p.k_t);
      EXPECT_NEAR(f.t1[a] - twist[a], -(u1(th) - u1(-th)) / (2 * th), 1e-5 * tscale) << a;
      EXPECT_NEAR(f.t2[a] + twist[a], -(u2(th) - u2(-th)) / (2 * th), 1e-5 * tscale) << a;
    }
  }
}

TEST(ContactLaw, ThirdLawAndTorqueBalance) {
  const ContactParams p = quartz_params(false);
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Config c = strained(p, rng);
    PairState st = turned(c.st, c.q1, c.q2);
    PairForce f{};
    PairTally t;
    evaluate_pair(p, st, c.x1, c.x2, {}, {}, {}, {}, 2.4e-12, 3.5e-21, false, f, t);
    // F_21 = -F_12 by construction; the total angular momentum change vanishes:
    // x1 x F + x2 x (-F) + M1 + M2 = 0.
    const Vec3 l = cross(c.x1 - c.x2, f.f) + f.t1 + f.t2;
    const double scale = p.r * (norm(f.f) + 1e-3 * p.F_c);
    EXPECT_LT(norm(l), 1e-12 * scale) << trial;
  }
}

TEST(ContactLaw, SlipDissipatesAndReturnsToTheCriticalDisplacement) {
  const ContactParams p = quartz_params(true);
  Rng rng(3);
  Config c;
  c.x1 = {0, 0, 0};
  c.x2 = {2 * p.r - p.delta_c, 0, 0};
  c.q1 = c.q2 = Quaternion{};
  PairForce f{};
  PairTally t;
  c.st = PairState{0, 1, 0, 0, p.s_touch, 0, 0, 0, 0, {}, {}};
  evaluate_pair(p, c.st, c.x1, c.x2, {}, {}, {}, {}, 2.4e-12, 3.5e-21, false, f, t);
  // Pure rolling (no sliding): turn monomer 1 by +theta and monomer 2 by -theta about z, so
  // that |xi| = r sin(theta) = 2 xi_crit.
  const double ang = std::asin(2.0 * p.xi_crit / p.r);
  const Quaternion q1 = from_axis_angle({0, 0, 1}, ang);
  c.q2 = from_axis_angle({0, 0, 1}, -ang);
  const double before = rolling::energy(rotate(q1, c.st.b1), rotate(c.q2, c.st.b2), p.R, p.k_r);
  EXPECT_NEAR(sliding::energy(rotate(q1, c.st.b1), rotate(c.q2, c.st.b2), {-1, 0, 0}, p.r, p.k_s), 0.0, 1e-12 * before);
  const double excess = norm(rolling::displacement(rotate(q1, c.st.b1), rotate(c.q2, c.st.b2), p.R)) - p.xi_crit;
  ASSERT_GT(excess, 0.5 * p.xi_crit);
  c.st = turned(c.st, q1, c.q2);
  evaluate_pair(p, c.st, c.x1, c.x2, {}, {}, {}, {}, 2.4e-12, 3.5e-21, false, f, t);
  const Vec3 n1 = c.st.b1, n2 = c.st.b2;
  EXPECT_NEAR(norm(rolling::displacement(n1, n2, p.R)), p.xi_crit, 1e-3 * p.xi_crit);
  EXPECT_GT(t.rolling, 0.0);
  // Booked: the drop of the spring energy less the step artefact 1/2 k_r excess^2, which is
  // k_r xi_crit excess when the pointers return exactly to xi_crit.
  EXPECT_NEAR(t.rolling + rolling::energy(n1, n2, p.R, p.k_r) + sliding::energy(n1, n2, {-1, 0, 0}, p.r, p.k_s) +
                  0.5 * p.k_r * excess * excess,
              before, 1e-9 * before);
  EXPECT_NEAR(t.rolling, p.k_r * p.xi_crit * excess, 2e-3 * t.rolling);
  // Twisting slips for negative angles too (|phi|).
  double phi = -3.0 * p.phi_crit;
  const double e = twisting::correct(phi, p.phi_crit, p.k_t);
  EXPECT_DOUBLE_EQ(phi, -p.phi_crit);
  EXPECT_NEAR(e, p.k_t * p.phi_crit * 2.0 * p.phi_crit, 1e-12 * e);
}

TEST(ContactLaw, PointersTurnWithTheSpin) {
  // turn() is the rotation by |th| about th: compare with the quaternion rotation.
  Rng rng(9);
  for (double angle : {1e-6, 3e-3, 0.05, 1.0}) {
    const Vec3 axis = rng.unit_vector(), n = rng.unit_vector();
    const Vec3 a = turn(n, angle * axis);
    const Vec3 b = rotate(from_axis_angle(axis, angle), n);
    EXPECT_LT(norm(a - b), 1e-15) << angle;
    EXPECT_NEAR(norm(a), 1.0, 1e-15);
  }
}

TEST(FirstContact, ImpulseRemovesTheEnergyAndKeepsMomentum) {
  const double m = 2.4e-12, e_fc = 1.3e-8;
  const Vec3 nc = normalized(Vec3{1, 2, -0.5});
  const Vec3 v1 = -200.0 * nc + Vec3{3, -1, 2}, v2 = Vec3{10, 20, 5};
  const auto imp = impulse::first_contact(v1, v2, nc, m, e_fc);
  const Vec3 a = v1 + imp.dv1, b = v2 + imp.dv2;
  EXPECT_LT(norm(m * (a + b) - m * (v1 + v2)), 1e-13 * m * 200.0);
  const double ke0 = 0.5 * m * (norm2(v1) + norm2(v2)), ke1 = 0.5 * m * (norm2(a) + norm2(b));
  EXPECT_NEAR(ke0 - ke1, e_fc, 1e-9 * e_fc);
  EXPECT_DOUBLE_EQ(imp.dissipated, e_fc);
  // The impulse is along the normal: tangential relative velocity unchanged.
  const Vec3 rel0 = v1 - v2, rel1 = a - b;
  EXPECT_LT(norm((rel0 - dot(rel0, nc) * nc) - (rel1 - dot(rel1, nc) * nc)), 1e-10);
  // Slow approach: the normal relative motion stops, no more than its energy is taken.
  const auto slow = impulse::first_contact(-1.0 * nc, Vec3{}, nc, m, e_fc);
  EXPECT_NEAR(slow.dissipated, 0.25 * m * 1.0, 1e-20);
  EXPECT_NEAR(dot(-1.0 * nc + slow.dv1 - slow.dv2, nc), 0.0, 1e-12);
  // Separating pairs are left alone.
  EXPECT_EQ(impulse::first_contact(nc, Vec3{}, nc, m, e_fc).dissipated, 0.0);
}

}  // namespace

// The batched kernel (pair_batch.hpp) against the scalar reference, lane by lane, as built
// (GCC contracts a*b + c into FMAs differently in vector and scalar code: roundings apart).
// test_pair_batch_bitwise.cpp runs the same check compiled without contraction, to the bit.
TEST(PairBatch, AgreesWithTheScalarKernelAndHandsBackEveryEvent) { batch_test::check_pair_batch(1e-11); }
