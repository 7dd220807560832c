// --model as a user meets it: every command that runs the engine takes it, names it in its
// output, and refuses an unknown name with one line.
#include <gtest/gtest.h>

#include "run_sand.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

namespace {

sand_test::CliResult run_sand(const std::string& args) { return sand_test::run_sand(args, 120); }

}  // namespace

TEST(CliModel, UnknownModelIsOneLineAndExitOne) {
  for (const char* cmd : {"collide pca:n=5,seed=1 pca:n=5,seed=2 --v 1m/s --model soft", "demo -n 5 --model soft",
                          "validate sticking --model soft"}) {
    const auto r = run_sand(cmd);
    EXPECT_EQ(r.code, 1) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("unknown contact model 'soft'"), std::string::npos) << cmd << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << cmd << "\n" << r.out;
  }
}

TEST(CliModel, CollideRecordsAndPrintsItsModel) {
  const auto r = run_sand("collide pca:n=8,seed=1 pca:n=8,seed=2 --v 3m/s --model break-scaled --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"name\": \"break-scaled\""), std::string::npos);
  EXPECT_NE(r.out.find("\"break_extra_energy\""), std::string::npos);
  EXPECT_NE(r.out.find("\"dissipated_breaking_extra\""), std::string::npos);
  const auto t = run_sand("collide pca:n=8,seed=1 pca:n=8,seed=2 --v 3m/s");
  ASSERT_EQ(t.code, 0) << t.out;
  EXPECT_NE(t.out.find("contact model: first-contact-every (pd09, the default)"), std::string::npos) << t.out;
}

TEST(CliModel, MaterialFileCarriesAModel) {
  const std::string path = ::testing::TempDir() + "/sand-model-material.toml";
  {
    std::ofstream f(path);
    f << "name = \"q\"\nmodel = \"jkr\"\n";
  }
  const auto r = run_sand("collide pca:n=8,seed=1 pca:n=8,seed=2 --v 3m/s --material-file " + path);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("contact model: jkr"), std::string::npos) << r.out;
  const auto o = run_sand("collide pca:n=8,seed=1 pca:n=8,seed=2 --v 3m/s --material-file " + path + " --model first-contact");
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("contact model: first-contact "), std::string::npos) << o.out;
}

// --material NAME_OR_FILE in every command that takes a material; the older spellings
// (--material-file, --name, --file) are the same option.
TEST(CliModel, MaterialTakesAPresetOrAFileEverywhere) {
  const std::string path = ::testing::TempDir() + "/sand-any-material.toml";
  {
    std::ofstream f(path);
    f << "name = \"anyfile\"\nradius = \"0.5um\"\n";
  }
  for (const std::string& cmd : std::vector<std::string>{
           "collide pca:n=4,seed=1 pca:n=4,seed=2 --v 3m/s --json --material " + path,
        "collide pca:n=4,seed=1 pca:n=4,seed=2 --v 3m/s --json --material-file " + path,
        "validate jkr --json --material " + path, "validate jkr --json --material-file " + path,
        "material --json --material " + path, "material --json --file " + path, "material --json --name " + path,
           "recipe --m1 1e-9 --m2 1e-9 --phi1 0.3 --phi2 0.3 --v 1 --json --material " + path}) {
    const auto r = run_sand(cmd);
    EXPECT_EQ(r.code, 0) << cmd << "\n" << r.out;
    EXPECT_TRUE(r.out.find("\"anyfile\"") != std::string::npos || cmd.rfind("recipe", 0) == 0) << cmd << "\n" << r.out;
  }
  const auto ice = run_sand("material --material ice --json");
  ASSERT_EQ(ice.code, 0) << ice.out;
  EXPECT_NE(ice.out.find("\"name\": \"ice\""), std::string::npos) << ice.out;
  const auto bad = run_sand("collide pca:n=4 pca:n=4 --v 1 --material granite");
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find("unknown material 'granite'"), std::string::npos) << bad.out;
}

// The presets as `sand models --json` lists them from the registry (physics/contact_model.hpp).
struct Listed {
  std::vector<std::string> names, descriptions, options;
};
Listed listed_models() {
  const auto r = run_sand("models --json");
  EXPECT_EQ(r.code, 0) << r.out;
  Listed l;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& m : j.at("models")) {
    l.names.push_back(m.at("name"));
    for (const auto& p : m.at("points")) {
      l.descriptions.push_back(p.at("description"));
      l.options.push_back(p.at("command_line"));
    }
  }
  return l;
}

TEST(CliModel, ValidateModelsChecksEveryPreset) {
  const Listed l = listed_models();
  ASSERT_GE(l.names.size(), 5u);
  const auto r = run_sand("validate models");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const std::string& d : l.descriptions) {
    EXPECT_NE(r.out.find("sticking_velocity[" + d + "]"), std::string::npos) << d;
    EXPECT_NE(r.out.find("separation_energy[" + d + "]"), std::string::npos) << d;
  }
}

TEST(CliModel, ModelsListsThePresetsAndTheirOptionsRun) {
  const Listed l = listed_models();
  for (const char* m : {"jkr", "first-contact", "first-contact-every", "break-scaled", "break-cost"})
    EXPECT_NE(std::find(l.names.begin(), l.names.end(), m), l.names.end()) << m;
  const auto text = run_sand("models --material ice");
  ASSERT_EQ(text.code, 0) << text.out;
  EXPECT_NE(text.out.find("Material ice"), std::string::npos) << text.out;
  for (const std::string& d : l.descriptions) EXPECT_NE(text.out.find(d), std::string::npos) << d;
  // --options: one line per point, each a set of options collide takes and names in its output.
  const auto opts = run_sand("models --options");
  ASSERT_EQ(opts.code, 0) << opts.out;
  std::string expected;
  for (const std::string& o : l.options) expected += o + "\n";
  EXPECT_EQ(opts.out, expected);
  for (std::size_t k = 0; k < l.options.size(); ++k) {
    const auto c = run_sand("collide pca:n=3,seed=1 pca:n=3,seed=2 --v 3m/s " + l.options[k]);
    EXPECT_EQ(c.code, 0) << l.options[k] << "\n" << c.out;
    EXPECT_NE(c.out.find("contact model: " + l.descriptions[k]), std::string::npos) << c.out;
  }
}
