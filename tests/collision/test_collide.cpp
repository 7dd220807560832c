// Collisions at small N, run through the engine: conservation, the energy budget, the outcome
// classes at the seed's energy thresholds, determinism, and a relaxed aggregate left alone.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "small_spec.hpp"
#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/collision/collision.hpp"
#include "sand/collision/fragments.hpp"
#include "sand/collision/setup.hpp"
#include "sand/core/error.hpp"

using namespace sand;
using namespace sand::collision;

namespace {

using sand::test::small_spec;

// Velocity of two equal aggregates of n monomers each at which E = x N E_br (N = 2n):
// E = 1/2 (n m0 / 2) v^2 = x 2n E_br  ->  v = sqrt(8 x E_br / m0).
double velocity_for(double x_times_n_ebr) {
  const auto d = derive(Material::quartz());
  return std::sqrt(8.0 * x_times_n_ebr * d.E_br / d.mass);
}

}  // namespace

// The budget's error is the integrator's energy error at contact events, falling as dt^2:
// 1e-3 of the impact energy needs dt <= 0.03 t_c (docs/collision.md gives the figures at 0.1).
constexpr double kClosureDtFraction = 0.03;

TEST(Collide, ConservesMomentumAndClosesTheEnergyBudget) {
  auto spec = small_spec(40, velocity_for(1.0), 0.3);
  spec.engine.dt_fraction = kClosureDtFraction;
  const auto r = collide_json(spec);
  EXPECT_TRUE(r["touched"].get<bool>());
  EXPECT_TRUE(r["settled"].get<bool>()) << r["settle_reason"];
  EXPECT_LT(r["conservation"]["momentum_drift"].get<double>(), 1e-10);
  EXPECT_LT(r["conservation"]["angular_momentum_drift"].get<double>(), 1e-10);
  EXPECT_LT(std::abs(r["energy"]["closure"].get<double>()), 1e-3);
  // Fragments account for every monomer.
  std::size_t total = 0;
  for (const auto& f : r["fragments"]) total += f["n"].get<std::size_t>();
  EXPECT_EQ(total, 80u);
}

TEST(Collide, GentleCollisionSticksWithoutRestructuring) {
  // E well below 5 E_roll: one fragment, structure almost unchanged.
  const auto d = derive(Material::quartz());
  const double mu = 30 * d.mass / 2.0;
  const double v = std::sqrt(2.0 * 0.5 * d.E_roll / mu);  // E = 0.5 E_roll
  const auto r = collide_json(small_spec(30, v));
  EXPECT_TRUE(r["settled"].get<bool>()) << r["settle_reason"];
  EXPECT_EQ(r["n_fragments"].get<std::size_t>(), 1u);
  EXPECT_EQ(r["classification"].get<std::string>(), "hit-and-stick");
  EXPECT_NEAR(r["fragments"][0]["phi_sigma"].get<double>() / r["touching_phi_sigma"].get<double>(), 1.0, 0.05);
  EXPECT_LT(r["energy"]["dissipated_rolling"].get<double>(), 5.0 * d.E_roll);
}

TEST(Collide, HeadOnAtSeveralNEbrShatters) {
  // The seed: shattering above about N E_br; at 8 N E_br the largest remnant is below half.
  auto spec = small_spec(40, velocity_for(8.0));
  spec.engine.dt_fraction = kClosureDtFraction;
  const auto r = collide_json(spec);
  EXPECT_GT(r["n_fragments"].get<std::size_t>(), 5u);
  EXPECT_LT(r["largest_fraction"].get<double>(), 0.5);
  EXPECT_LT(std::abs(r["energy"]["closure"].get<double>()), 1e-3);
}

TEST(Collide, SameInputsAndSeedGiveTheSameOutcome) {
  auto a = collide_json(small_spec(25, velocity_for(0.5), 0.25, 11));
  auto b = collide_json(small_spec(25, velocity_for(0.5), 0.25, 11));
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a.dump(), b.dump());
  auto c = collide_json(small_spec(25, velocity_for(0.5), 0.25, 12));
  c.erase("timing");
  EXPECT_NE(a.dump(), c.dump());  // another seed: other orientations
}

TEST(Collide, GrazingPathThatCannotTouchIsAMiss) {
  // At b = 0.97 b_max most orientations of two fluffy aggregates miss. Find a seed whose
  // straight-line paths never bring two monomers within 2r (checked monomer pair by pair by
  // the set-up), then the collision must report a miss without merging anything.
  std::uint64_t seed = 0;
  for (std::uint64_t s = 1; s <= 40 && seed == 0; ++s) {
    if (!set_up(small_spec(20, 100.0, 0.97, s)).will_touch) seed = s;
  }
  ASSERT_NE(seed, 0u) << "no missing orientation among 40 seeds";
  const auto r = collide_json(small_spec(20, 100.0, 0.97, seed));
  EXPECT_FALSE(r["touched"].get<bool>());
  EXPECT_EQ(r["classification"].get<std::string>(), "miss");
  EXPECT_EQ(r["n_fragments"].get<std::size_t>(), 2u);
}

TEST(Collide, RejectsBadInput) {
  EXPECT_THROW((void)collide_json(small_spec(5, -1.0)), Error);
  EXPECT_THROW((void)collide_json(small_spec(5, std::nan(""))), Error);
  EXPECT_THROW((void)collide_json(small_spec(5, 100.0, 1.0)), Error);
  CollisionSpec s = small_spec(5, 100.0);
  s.material.radius = -1.0;
  EXPECT_THROW((void)collide_json(s), Error);
}

TEST(Collide, RelaxedAggregateLeftAloneKeepsItsContactsAndShape) {
  // Set up a collision that will take long to start (1 cm/s), then run the system for as long
  // as a collision lasts without letting the partners meet: no contact may break.
  CollisionSpec s = small_spec(40, 1.0);
  collision::SetUp set = set_up(s);
  physics::System& sys = *set.system;
  for (std::size_t i = 0; i < sys.size(); ++i) sys.set_velocity(i, Vec3{});
  const auto before = sys.contacts();
  const std::vector<Vec3> x0(sys.positions().begin(), sys.positions().end());
  sys.run(20000);
  EXPECT_EQ(sys.contacts_broken(), 0u);
  EXPECT_EQ(sys.contacts(), before);
  double max_move = 0;
  for (std::size_t i = 0; i < sys.size(); ++i) max_move = std::max(max_move, norm(sys.positions()[i] - x0[i]));
  EXPECT_LT(max_move, 0.01 * s.material.radius);
}

TEST(Collide, SimulatedTimeLimitIsReportedNotHidden) {
  // A limit far too short for the aggregates even to meet: the record says so.
  CollisionSpec s = small_spec(20, 100.0);
  s.max_sim_time = 1e-8;
  const auto r = collide_json(s);
  EXPECT_FALSE(r["settled"].get<bool>());
  EXPECT_NE(r["settle_reason"].get<std::string>().find("simulated-time limit"), std::string::npos);
}

TEST(Collide, WritesTrajectoryFramesOvitoCanRead) {
  CollisionSpec s = small_spec(10, 300.0);
  s.frames_file = ::testing::TempDir() + "sand_frames.xyz";
  s.frame_every = 500;
  const auto r = collide_json(s);
  std::ifstream in(s.frames_file);
  ASSERT_TRUE(in.good());
  std::size_t frames = 0;
  std::string line;
  while (std::getline(in, line)) {
    ASSERT_EQ(std::stoul(line), 20u);  // atom count line
    std::string frame = line + '\n';
    std::getline(in, line);
    EXPECT_NE(line.find("Properties=species:S:1:pos:R:3:radius:R:1"), std::string::npos);
    frame += line + '\n';
    for (int i = 0; i < 20; ++i) {
      std::getline(in, line);
      frame += line + '\n';
    }
    // Each frame is a file sand's own reader takes (units=cm, docs/file-format.md), so frames
    // can be rendered; it refused the units=cgs that collide once wrote.
    const auto agg = sand::aggregate::parse_xyz(frame, "frame");
    EXPECT_EQ(agg.size(), 20u);
    EXPECT_NEAR(agg.monomer_radius, s.material.radius, 1e-12 * s.material.radius);
    ++frames;
  }
  EXPECT_GE(frames, 2u);
}
