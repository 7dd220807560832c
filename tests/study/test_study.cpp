// Study files: expansion, ids, seeds, shares and the error messages.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "sand/core/error.hpp"
#include "sand/study/study.hpp"

namespace {

using sand::study::expand;
using sand::study::parse_study;

const char* kStudy = R"(name = "t"
seed = 7
orientations = 3
velocities = ["1m/s", 250.0]
b_frac = [0.0, 0.5]
mass_ratios = [1.0, 0.1]

[[aggregate]]
name = "a"
method = "tpca"
n = 20
df = 2.0
phi = 0.155

[[aggregate]]
name = "b"
method = "pca"
n = 30
)";

std::string error_of(const std::string& text) {
  try {
    (void)parse_study(text, "s.toml");
  } catch (const sand::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Study, ExpandsTheProductInOrder) {
  const auto st = parse_study(kStudy, "s.toml");
  const auto tasks = expand(st);
  // classes x ratios x velocities x b x orientations
  ASSERT_EQ(tasks.size(), 2u * 2u * 2u * 2u * 3u);
  EXPECT_DOUBLE_EQ(tasks[0].velocity, 100.0);  // "1m/s" in cm/s
  EXPECT_DOUBLE_EQ(tasks[6].velocity, 250.0);
  EXPECT_EQ(tasks[0].class_name, "a");
  EXPECT_EQ(tasks.back().class_name, "b");
  EXPECT_EQ(tasks[1].orientation, 1);
  EXPECT_DOUBLE_EQ(tasks[3].b_frac, 0.5);
  for (std::size_t i = 0; i < tasks.size(); ++i) EXPECT_EQ(tasks[i].index, i);
  // mass ratio 0.1 of 20 monomers -> a 2-monomer projectile; ratio 1 -> equal sizes
  EXPECT_EQ(tasks[0].spec.projectile.generator.n, 20u);
  EXPECT_EQ(tasks[12].spec.projectile.generator.n, 2u);
  EXPECT_EQ(tasks[12].spec.target.generator.n, 20u);
  EXPECT_EQ(tasks[0].spec.engine.threads, 1);
}

TEST(Study, IdsAndSeedsAreUniqueAndDeterministic) {
  const auto a = expand(parse_study(kStudy, "s.toml"));
  const auto b = expand(parse_study(kStudy, "s.toml"));
  std::set<std::string> ids;
  std::set<std::uint64_t> seeds;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].id.size(), 16u);
    ids.insert(a[i].id);
    seeds.insert(a[i].seed);
  }
  EXPECT_EQ(ids.size(), a.size());
  EXPECT_EQ(seeds.size(), a.size());
}

TEST(Study, IdsDependOnValuesNotPositions) {
  // Adding a velocity in front must not change the ids of the other tasks.
  std::string more = kStudy;
  more.replace(more.find("velocities = [\"1m/s\", 250.0]"), 28, "velocities = [50.0, \"1m/s\", 250.0]");
  const auto a = expand(parse_study(kStudy, "s.toml"));
  const auto b = expand(parse_study(more, "s.toml"));
  std::set<std::string> ids_b;
  for (const auto& t : b) ids_b.insert(t.id);
  for (const auto& t : a) EXPECT_TRUE(ids_b.count(t.id)) << t.index;
  // A different study seed changes every id.
  std::string other = kStudy;
  other.replace(other.find("seed = 7"), 8, "seed = 8");
  const auto c = expand(parse_study(other, "s.toml"));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i].id, c[i].id);
}

TEST(Study, OrientationsShareAggregatesUnlessAskedOtherwise) {
  const auto t = expand(parse_study(kStudy, "s.toml"));
  EXPECT_EQ(t[0].spec.target.generator.seed, t[1].spec.target.generator.seed);
  EXPECT_NE(t[0].spec.seed, t[1].spec.seed);
  EXPECT_NE(t[0].spec.target.generator.seed, t[0].spec.projectile.generator.seed);
  std::string per = std::string("aggregate_per_orientation = true\n") + kStudy;
  const auto u = expand(parse_study(per, "s.toml"));
  EXPECT_NE(u[0].spec.target.generator.seed, u[1].spec.target.generator.seed);
}

TEST(Study, RealisationsAreNewAggregatesAtTheSameOrientations) {
  const auto one = expand(parse_study(kStudy, "s.toml"));
  const auto three = expand(parse_study(std::string("realisations = 3\n") + kStudy, "s.toml"));
  ASSERT_EQ(three.size(), 3 * one.size());
  // Innermost: orientation, then realisation. Realisation 0 keeps the one-realisation aggregates.
  const int k = 3;  // orientations
  EXPECT_EQ(three[0].realisation, 0);
  EXPECT_EQ(three[k].realisation, 1);
  EXPECT_EQ(three[k].orientation, 0);
  EXPECT_EQ(three[0].spec.target.generator.seed, one[0].spec.target.generator.seed);
  std::set<std::uint64_t> targets, projectiles;
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(three[r * k].spec.target.generator.seed, three[r * k + 1].spec.target.generator.seed);
    targets.insert(three[r * k].spec.target.generator.seed);
    projectiles.insert(three[r * k].spec.projectile.generator.seed);
  }
  EXPECT_EQ(targets.size(), 3u);
  EXPECT_EQ(projectiles.size(), 3u);
  std::set<std::string> ids;
  for (const auto& t : three) ids.insert(t.id);
  EXPECT_EQ(ids.size(), three.size());
  // A study that says realisations = 1 is the study that says nothing: same ids and seeds.
  const auto explicit_one = expand(parse_study(std::string("realisations = 1\n") + kStudy, "s.toml"));
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(explicit_one[i].id, one[i].id);
    EXPECT_EQ(explicit_one[i].seed, one[i].seed);
  }
  EXPECT_NE(error_of(std::string("realisations = 0\n") + kStudy).find("realisations"), std::string::npos);
}

TEST(Study, SharedOrientationsGiveEveryVelocityTheSameGeometry) {
  const auto per = expand(parse_study(kStudy, "s.toml"));
  const auto shared = expand(parse_study(std::string("shared_orientations = true\n") + kStudy, "s.toml"));
  ASSERT_EQ(per.size(), shared.size());
  // Same class, ratio, b and orientation at the two velocities: one seed when shared, two when not.
  auto find = [](const std::vector<sand::study::Task>& ts, double v, double b, int k) {
    for (const auto& t : ts)
      if (t.class_name == "a" && t.mass_ratio == 1.0 && t.velocity == v && t.b_frac == b && t.orientation == k) return t;
    throw std::runtime_error("no such task");
  };
  EXPECT_EQ(find(shared, 100.0, 0.5, 1).seed, find(shared, 250.0, 0.5, 1).seed);
  EXPECT_NE(find(shared, 100.0, 0.5, 1).id, find(shared, 250.0, 0.5, 1).id);
  EXPECT_NE(find(shared, 100.0, 0.5, 1).seed, find(shared, 100.0, 0.5, 2).seed);
  EXPECT_NE(find(shared, 100.0, 0.0, 1).seed, find(shared, 100.0, 0.5, 1).seed);
  EXPECT_NE(find(per, 100.0, 0.5, 1).seed, find(per, 250.0, 0.5, 1).seed);
}

TEST(Study, BreakCostFamilyTakesItsParametersAndKeepsOtherIds) {
  const std::string fam = std::string("[engine]\nmodel = \"break-cost\"\nbreak_cost = 0.2\nfirst_contact = \"once\"\n");
  const auto a = expand(parse_study(kStudy + fam, "s.toml"));
  EXPECT_EQ(a[0].spec.engine.model, sand::physics::ContactModel::break_cost);
  EXPECT_EQ(a[0].spec.engine.break_cost.beta, 0.2);
  EXPECT_FALSE(a[0].spec.engine.break_cost.every);
  EXPECT_EQ(a[0].to_json(parse_study(kStudy + fam, "s.toml"))["model"], "break-cost beta=0.2 once");
  std::string other = fam;
  other.replace(other.find("0.2"), 3, "0.4");
  const auto b = expand(parse_study(kStudy + other, "s.toml"));
  EXPECT_NE(a[0].id, b[0].id);    // another beta, another collision
  EXPECT_EQ(a[0].seed, b[0].seed);  // ... with the same orientations
  // Every other model keeps the ids it had before the family existed.
  const auto plain = expand(parse_study(kStudy, "s.toml"));
  const auto pd09 = expand(parse_study(kStudy + std::string("[engine]\nmodel = \"pd09\"\n"), "s.toml"));
  EXPECT_EQ(plain[0].id, pd09[0].id);
  EXPECT_NE(error_of(kStudy + std::string("[engine]\nmodel = \"break-cost\"\n")).find("break_cost"), std::string::npos);
  EXPECT_NE(error_of(kStudy + std::string("[engine]\nmodel = \"jkr\"\nbreak_cost = 0.5\n")).find("break-cost"),
            std::string::npos);
  EXPECT_NE(error_of(kStudy + std::string("[engine]\nmodel = \"break-cost\"\nbreak_cost = 1.5\n")).find("[0, 1]"),
            std::string::npos);
}

TEST(Study, SharesPartitionTheTasks) {
  const auto tasks = expand(parse_study(kStudy, "s.toml"));
  std::multiset<std::string> all;
  for (std::size_t i = 0; i < 5; ++i)
    for (const auto& t : sand::study::share(tasks, i, 5)) all.insert(t.id);
  EXPECT_EQ(all.size(), tasks.size());
  for (const auto& t : tasks) EXPECT_EQ(all.count(t.id), 1u);
  EXPECT_THROW((void)sand::study::share(tasks, 5, 5), sand::Error);
}

TEST(Study, UnknownKeyNamesKeyAndLine) {
  const std::string e = error_of("name = \"x\"\nvelocities = [1.0]\nvelocty = 3\n[[aggregate]]\nname=\"a\"\nn=5\n");
  EXPECT_NE(e.find("s.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("velocty"), std::string::npos) << e;
}

TEST(Study, UnknownKeyInAggregateNamesLine) {
  const std::string e = error_of("velocities = [1.0]\n[[aggregate]]\nname=\"a\"\nn=5\nfractal = 2\n");
  EXPECT_NE(e.find("s.toml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("fractal"), std::string::npos) << e;
}

TEST(Study, BadValuesNameKeyLineAndValue) {
  std::string e = error_of("velocities = [\"1m/s\", \"3 parsec\"]\n[[aggregate]]\nname=\"a\"\nn=5\n");
  EXPECT_NE(e.find("s.toml:1"), std::string::npos) << e;
  EXPECT_NE(e.find("velocities[1]"), std::string::npos) << e;
  e = error_of("velocities = [1.0]\nb_frac = [0.0, 1.2]\n[[aggregate]]\nname=\"a\"\nn=5\n");
  EXPECT_NE(e.find("s.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("1.2"), std::string::npos) << e;
  e = error_of("velocities = [1.0]\n[[aggregate]]\nname=\"a\"\nn=0\n");
  EXPECT_NE(e.find("s.toml:4"), std::string::npos) << e;
  e = error_of("velocities = [1.0, 1.0]\n[[aggregate]]\nname=\"a\"\nn=3\n");
  EXPECT_NE(e.find("twice"), std::string::npos) << e;
  e = error_of("velocities = [1.0]\n[[aggregate]]\nname=\"a\"\nn=3\n[[aggregate]]\nname=\"a\"\nn=4\n");
  EXPECT_NE(e.find("s.toml:6"), std::string::npos) << e;
  e = error_of("velocities = [1.0]\n[[aggregate]]\nname=\"a\"\nmethod = \"blob\"\nn=3\n");
  EXPECT_NE(e.find("s.toml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("blob"), std::string::npos) << e;
  e = error_of("[[aggregate]]\nname=\"a\"\nn=3\n");
  EXPECT_NE(e.find("velocities"), std::string::npos) << e;
  e = error_of("velocities = [1.0\n");  // TOML syntax error
  EXPECT_NE(e.find("s.toml:"), std::string::npos) << e;
}

TEST(Study, ShippedStudyFilesParse) {
  for (const char* f : {"/data/studies/tiny.toml", "/data/studies/seed-global-reduced.toml", "/data/studies/fake.toml",
                        "/data/studies/seed-global-quick.toml", "/data/studies/seed-local-reduced.toml",
                        "/data/studies/calibration-n1000.toml", "/data/studies/seed-global-n1000.toml",
                        "/data/studies/seed-local-n1000.toml", "/data/studies/seed-local-n1000-phi-matched.toml"}) {
    const auto st = sand::study::load_study(std::string(SAND_SOURCE_DIR) + f);
    EXPECT_FALSE(expand(st).empty()) << f;
  }
}

}  // namespace

namespace {

TEST(Study, ModelsAxisComparesPresetsOnTheSameCollisions) {
  const std::string with_models =
      std::string(R"(models = ["jkr", "break-scaled"]
)") + kStudy;
  const auto one = expand(parse_study(kStudy, "s.toml"));
  const auto two = expand(parse_study(with_models, "s.toml"));
  ASSERT_EQ(two.size(), 2 * one.size());
  std::set<std::string> ids;
  for (const auto& t : two) ids.insert(t.id);
  EXPECT_EQ(ids.size(), two.size());  // the model is part of the id
  // class x model x ratio x v x b x orientation: within a class the first model's tasks come
  // first; each task of the second model has the seed and aggregates of the matching first one.
  const std::size_t per_class_model = one.size() / 2;  // two classes in kStudy
  for (std::size_t k = 0; k < per_class_model; ++k) {
    const auto& a = two[k];
    const auto& b = two[per_class_model + k];
    EXPECT_EQ(a.model, sand::physics::ContactModel::jkr);
    EXPECT_EQ(b.model, sand::physics::ContactModel::break_scaled);
    EXPECT_EQ(b.spec.engine.model, sand::physics::ContactModel::break_scaled);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.spec.target.generator.seed, b.spec.target.generator.seed);
    EXPECT_EQ(a.seed, one[k].seed);  // and the same as without the axis
  }
  // Default: one model, pd09.
  for (const auto& t : one) EXPECT_EQ(t.model, sand::physics::default_contact_model());
}

TEST(Study, ModelErrorsNameTheKey) {
  EXPECT_NE(error_of(std::string(R"(models = ["jkr", "nope"]
)") + kStudy).find("models[1]"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(R"(models = ["pd09", "first-contact-every"]
)") + kStudy).find("listed twice"),
            std::string::npos)
      << "pd09 names first-contact-every";
  EXPECT_NE(error_of(std::string(R"(models = ["jkr"]
)") + kStudy + "\n[engine]\nmodel = \"jkr\"\n").find("not both"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kStudy) + "\n[engine]\nmodel = \"soft\"\n").find("unknown contact model 'soft'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kStudy) + "\n[engine]\nfirst_contact_dissipation = false\n").find("first_contact_dissipation"),
            std::string::npos);
}

}  // namespace
