// The break-cost family (issue 23) through whole collisions: its ends are today's presets.
#include <gtest/gtest.h>

#include "sand/collision/collision.hpp"

using namespace sand;
using namespace sand::collision;

// The break-cost family at its ends runs the collisions of today's presets, to the bit.
TEST(BreakCostCollision, EndsGiveThePresetsCollisionsToTheBit) {
  auto spec_of = [](physics::ContactModel m, physics::BreakCost p) {
    CollisionSpec s;
    for (auto* src : {&s.projectile, &s.target}) {
      src->generator.method = "tpca";
      src->generator.n = 30;
      src->generator.df = 2.0;
      src->generator.kf = 1.6;
    }
    s.velocity = 300.0;  // 3 m/s: contacts break and form
    s.seed = 5;
    s.engine.model = m;
    s.engine.break_cost = p;
    return s;
  };
  auto same = [](const nlohmann::json& a, const nlohmann::json& b) {
    EXPECT_EQ(a["energy"].dump(), b["energy"].dump());
    EXPECT_EQ(a["fragments"].dump(), b["fragments"].dump());
    EXPECT_EQ(a["contacts_broken"], b["contacts_broken"]);
    EXPECT_GT(a["contacts_broken"].get<int>(), 0);
  };
  same(collide_json(spec_of(physics::ContactModel::first_contact_every, {})),
       collide_json(spec_of(physics::ContactModel::break_cost, {0.0, true})));
  const auto scaled = collide_json(spec_of(physics::ContactModel::break_scaled, {}));
  same(scaled, collide_json(spec_of(physics::ContactModel::break_cost, {1.0, false})));
  // ... and a beta inside is another collision, named as such.
  const auto mid = collide_json(spec_of(physics::ContactModel::break_cost, {0.3, true}));
  EXPECT_NE(mid["energy"].dump(), scaled["energy"].dump());
  EXPECT_EQ(mid["model"]["description"], "break-cost beta=0.3 every");
  EXPECT_EQ(mid["inputs"]["engine"]["break_cost"], 0.3);
}
