// The System: construction checks, bonding, contact bookkeeping, NaN detection, and the
// physics validations (the same code as `sand validate`).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>
#include <string>

#include <gtest/gtest.h>

#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/physics/system.hpp"
#include "sand/physics/validation.hpp"

namespace {

using namespace sand;
using namespace sand::physics;

TEST(System, RejectsBadMaterialAndOptions) {
  Material m;
  m.youngs_modulus = 0.0;
  EXPECT_THROW(System(m, EngineOptions{}), sand::Error);
  m = Material{};
  m.density = -1.0;
  EXPECT_THROW(System(m, EngineOptions{}), sand::Error);
  EngineOptions o;
  o.threads = 0;
  EXPECT_THROW(System(Material{}, o), sand::Error);
  // Above the stability limit 0.05 * 2 pi sqrt(m0/k_s) (about 0.26 t_c for quartz).
  o = EngineOptions{};
  o.dt_fraction = 0.3;
  EXPECT_THROW(System(Material{}, o), sand::Error);
  o = EngineOptions{};
  o.dt = 1e-8;
  try {
    System s(Material{}, o);
    FAIL();
  } catch (const sand::Error& e) {
    EXPECT_NE(std::string(e.what()).find("stability"), std::string::npos);
  }
  o.dt = -1.0;
  EXPECT_THROW(System(Material{}, o), sand::Error);
}

TEST(System, AutomaticTimeStepIsAFractionOfTc) {
  EngineOptions o;
  o.dt_fraction = 0.05;
  System s(Material{}, o);
  EXPECT_DOUBLE_EQ(s.dt(), 0.05 * derive(Material{}).t_c);
  s.run(7);
  EXPECT_EQ(s.step_count(), 7u);
  EXPECT_DOUBLE_EQ(s.time(), 7 * s.dt());
}

TEST(System, BondsTouchingPairsAndKeepsTheEquilibrium) {
  System s(Material{}, EngineOptions{});
  const auto& d = s.constants();
  const auto x = random_tree_cluster(50, Material{}.radius, d.delta_0, 3);
  for (const auto& p : x) s.add_particle(p);
  EXPECT_EQ(s.bond_touching_pairs(), 49u);
  EXPECT_EQ(s.contact_count(), 49u);
  s.run(200);
  // At the JKR equilibrium with unstrained springs nothing moves.
  double vmax = 0;
  for (const auto& v : s.velocities()) vmax = std::max(vmax, norm(v));
  EXPECT_LT(vmax, 1e-6);
  EXPECT_EQ(s.contacts_broken(), 0u);
  EXPECT_EQ(s.contacts_made(), 0u);  // bonded pairs are not "made" during the run
  for (const auto& [i, j] : s.contacts()) EXPECT_LT(i, j);
  // Bonded contacts count as touched: no first-contact dissipation.
  EXPECT_EQ(s.energy().dissipated_first_contact, 0.0);
}

TEST(System, FirstContactIsAppliedOnceAndBooked) {
  EngineOptions o;
  o.model = ContactModel::first_contact;
  System s(Material{}, o);
  const double r = Material{}.radius, v = 300.0;  // 3 m/s: bounces
  s.add_particle({-r - 1e-7, 0, 0}, {0.5 * v, 0, 0});
  s.add_particle({r + 1e-7, 0, 0}, {-0.5 * v, 0, 0});
  s.run(3000);
  EXPECT_EQ(s.contacts_made(), 1u);
  EXPECT_EQ(s.contacts_broken(), 1u);
  EXPECT_DOUBLE_EQ(s.energy().dissipated_first_contact, s.constants().first_contact_energy);
  // Send them back together: a second touch costs no first-contact energy.
  s.set_velocity(0, {0.5 * v, 0, 0});
  s.set_velocity(1, {-0.5 * v, 0, 0});
  s.run(6000);
  EXPECT_EQ(s.contacts_made(), 2u);
  EXPECT_DOUBLE_EQ(s.energy().dissipated_first_contact, s.constants().first_contact_energy);
}

TEST(System, NonFiniteStateStopsWithAMessage) {
  for (const int threads : {1, 2}) {
    EngineOptions o;
    o.threads = threads;
    System s(Material{}, o);
    s.add_particle({0, 0, 0});
    s.add_particle({1.3e-4, 0, 0});
    EXPECT_THROW(s.set_velocity(1, {std::numeric_limits<double>::quiet_NaN(), 0, 0}), sand::Error);
    EXPECT_THROW(s.add_particle({std::numeric_limits<double>::infinity(), 0, 0}), sand::Error);
    // Two monomers at the same place: the contact normal is 0/0 and NaN spreads to the state.
    s.add_particle({5e-4, 0, 0});
    s.add_particle({5e-4, 0, 0});
    try {
      s.run(10);
      FAIL() << "no error on " << threads << " thread(s)";
    } catch (const sand::Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("particle"), std::string::npos) << msg;
      EXPECT_NE(msg.find("step 1 "), std::string::npos) << msg;  // found in the step it appeared
    }
  }
}

TEST(System, KeepsTheCallersNumberingWhateverItsInternalOrder) {
  // Monomers added far from the spatial order the engine keeps internally (a line walked
  // backwards and forwards): free flight, a bonded chain and set_velocity must all speak of
  // the caller's indices.
  const Material m;
  System s(m, EngineOptions{});
  const double step = 2.0 * m.radius;
  const std::size_t n = 40;
  std::vector<Vec3> x0;
  for (std::size_t k = 0; k < n; ++k) {
    // Pairs (2k, 2k + 1) touch; pairs are 20 r apart, placed at alternating ends of the line.
    const double base = (k / 2 % 2 == 0 ? 1.0 : -1.0) * 20.0 * m.radius * static_cast<double>(k / 2 + 1);
    x0.push_back({base + static_cast<double>(k % 2) * step, 0, 0});
    EXPECT_EQ(s.add_particle(x0.back()), k);
  }
  EXPECT_EQ(s.bond_touching_pairs(), n / 2);
  const auto c = s.contacts();
  ASSERT_EQ(c.size(), n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) EXPECT_EQ(c[k], (std::pair<std::uint32_t, std::uint32_t>(2 * k, 2 * k + 1)));
  // Give every pair its own drift velocity (the same for both monomers: no strain).
  for (std::size_t k = 0; k < n; ++k) s.set_velocity(k, {0, 10.0 * static_cast<double>(k / 2 + 1), 0});
  s.run(100);
  const auto x = s.positions();
  const auto v = s.velocities();
  const double t = s.time();
  for (std::size_t k = 0; k < n; ++k) {
    const double vy = 10.0 * static_cast<double>(k / 2 + 1);
    EXPECT_DOUBLE_EQ(v[k].y, vy) << k;
    EXPECT_NEAR(x[k].y, vy * t, 1e-9 * m.radius) << k;
    EXPECT_NEAR(x[k].x, x0[k].x, 1e-3 * m.radius) << k;
  }
  EXPECT_EQ(s.contacts().size(), n / 2);
}

TEST(System, AParticleAddedLaterKeepsEveryContactsState) {
  // A vibrating bonded chain (zig-zag in x, long in y) runs, then a far monomer is added: the
  // engine re-sorts along the new longest extent (x), renumbering the pairs and swapping the
  // sides of some. The chain must go on as in a system that held the far monomer from the
  // start: same contacts, same energy in every channel (a pointer left on the wrong side would
  // show as a jump of the spring energies), same motion. That system ran in another internal
  // order, so the two differ by round-off, which this vibration amplifies: compare soon after.
  const Material m;
  const double d = 2.0 * m.radius;
  auto chain = [&](System& s) {
    for (int k = 0; k < 6; ++k) {
      const double zig = (k % 2 == 0 ? 0.3 : -0.3) * d;
      s.add_particle({zig, static_cast<double>(k) * 0.8 * d, 0}, {0, 0, (k % 3 - 1) * 3.0},
                     {0, 0, (k % 2 == 0 ? 1.0 : -1.0) * 1e4});
    }
  };
  const Vec3 far{-200.0 * d, 0, 0};
  EngineOptions o;
  o.inelastic = false;
  System late(m, o), early(m, o);
  chain(late);
  chain(early);
  early.add_particle(far);
  ASSERT_EQ(late.bond_touching_pairs(), 5u);
  ASSERT_EQ(early.bond_touching_pairs(), 5u);
  late.run(1000);
  early.run(1000);
  const auto contacts = late.contacts();
  EXPECT_EQ(late.add_particle(far), 6u);
  late.run(200);
  early.run(200);
  EXPECT_EQ(late.contacts(), contacts);
  EXPECT_EQ(late.contacts(), early.contacts());
  const auto e = late.energy(), ref = early.energy();
  const double tol = 1e-8 * ref.total();
  EXPECT_GT(e.elastic_rolling + e.elastic_sliding + e.elastic_twisting, 1e-3 * ref.total());  // strained
  EXPECT_NEAR(e.elastic_normal, ref.elastic_normal, tol);
  EXPECT_NEAR(e.elastic_rolling, ref.elastic_rolling, tol);
  EXPECT_NEAR(e.elastic_sliding, ref.elastic_sliding, tol);
  EXPECT_NEAR(e.elastic_twisting, ref.elastic_twisting, tol);
  EXPECT_NEAR(e.kinetic(), ref.kinetic(), tol);
  double w_max = 0.0;
  for (const Vec3& w : early.angular_velocities()) w_max = std::max(w_max, norm(w));
  for (std::size_t i = 0; i < late.size(); ++i) {
    EXPECT_NEAR(norm(late.positions()[i] - early.positions()[i]), 0.0, 1e-9 * m.radius) << i;
    EXPECT_NEAR(norm(late.angular_velocities()[i] - early.angular_velocities()[i]), 0.0, 1e-6 * w_max) << i;
  }
}

TEST(System, RunOfNStepsIsNStepsOfOne) {
  // Two small clusters colliding (contacts form, break, slip; the list is rebuilt): run(n)
  // takes the fused path, step() never does; both must give the same trajectory, bitwise.
  EngineOptions o;
  o.threads = 2;
  auto make = [&] { return make_collision(Material{}, o, 60, 300.0, 0.3, 5); };
  System blocks = make(), single = make();
  blocks.run(6000);
  for (int k = 0; k < 6000; ++k) single.step();
  ASSERT_GT(blocks.contacts_made(), 0u);  // the clusters met
  EXPECT_EQ(blocks.contacts_made(), single.contacts_made());
  EXPECT_EQ(blocks.contacts_broken(), single.contacts_broken());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    EXPECT_EQ(blocks.positions()[i], single.positions()[i]) << i;
    EXPECT_EQ(blocks.velocities()[i], single.velocities()[i]) << i;
  }
}

TEST(System, TwoThreadsGiveTheBitsOfOneThroughEventsAndRebuilds) {
  // The domain mode (threads > 1): each thread evaluates private copies of the pairs at its
  // boundary, moves its monomers speculatively and, in a step with a contact event anywhere,
  // moves the event monomers again from their saved state. Blocks of 10 steps put events
  // inside blocks (the speculative path), at their ends (the last step's path) and across list
  // rebuilds; every block must leave the bits of one thread. A redo that rounds differently
  // (a second compiled copy of the event arithmetic did, by contracting a multiply-add) shows
  // up here within a few thousand steps.
  EngineOptions one, two;
  one.threads = 1;
  two.threads = 2;
  System a = make_collision(Material{}, one, 300, 300.0, 0.3, 5);
  System b = make_collision(Material{}, two, 300, 300.0, 0.3, 5);
  for (int block = 0; block < 1000; ++block) {
    a.run(10);
    b.run(10);
    bool same = a.contacts_made() == b.contacts_made() && a.contacts_broken() == b.contacts_broken();
    for (std::size_t i = 0; i < a.size() && same; ++i)
      same = a.positions()[i] == b.positions()[i] && a.velocities()[i] == b.velocities()[i] &&
             a.angular_velocities()[i] == b.angular_velocities()[i];
    ASSERT_TRUE(same) << "the two runs part at step " << a.step_count();
  }
  EXPECT_GT(a.contacts_made(), 100u);  // the clusters met: many events, in and at the ends of blocks
  EXPECT_GT(a.contacts_broken(), 50u);
  EXPECT_EQ(a.energy().total(), b.energy().total());
  EXPECT_EQ(a.energy().dissipated_rolling, b.energy().dissipated_rolling);
}

// --- the physics validations (tests/physics budget: these are the slow part) ---------------

void expect_all_pass(const std::vector<ValidationResult>& rs) {
  ASSERT_FALSE(rs.empty());
  for (const auto& r : rs) EXPECT_TRUE(r.pass) << r.name << ": measured " << r.measured << " expected " << r.expected;
}

TEST(Validation, Jkr) { expect_all_pass(validate_jkr(ValidationOptions{})); }

TEST(Validation, StickingEveryModel) {
  for (const auto& info : contact_models()) {
    ValidationOptions o;
    o.model = info.model;
    expect_all_pass(validate_sticking(o));
  }
}

TEST(Validation, ModelsSticksAndSeparatesAsEachPresetSays) { expect_all_pass(validate_models(ValidationOptions{})); }

TEST(Validation, StickingConvergesWithTheTimeStep) {
  // The JKR-only threshold is an exact integrator test: closer at a smaller step.
  const Material m;
  const auto d = derive(m);
  const double exact = std::sqrt(4.0 * 0.935481 * d.F_c * d.delta_c / d.mass);
  const double coarse = pair_sticking_velocity(m, ContactModel::jkr, 0.1);
  const double fine = pair_sticking_velocity(m, ContactModel::jkr, 0.02);
  EXPECT_LT(std::abs(fine - exact), 0.005 * exact);
  EXPECT_LE(std::abs(fine - exact), std::abs(coarse - exact) + 1e-4 * exact);
}

TEST(Validation, Rolling) { expect_all_pass(validate_rolling(ValidationOptions{})); }
TEST(Validation, Breaking) { expect_all_pass(validate_breaking(ValidationOptions{})); }
TEST(Validation, Energy) { expect_all_pass(validate_energy(ValidationOptions{})); }
TEST(Validation, Momentum) { expect_all_pass(validate_momentum(ValidationOptions{})); }
TEST(Validation, Threads) { expect_all_pass(validate_threads(ValidationOptions{})); }

TEST(Validation, UnknownNameIsAnError) {
  EXPECT_THROW((void)run_validation("nonsense", ValidationOptions{}), sand::Error);
  EXPECT_EQ(validation_names().size(), 8u);
}

}  // namespace
