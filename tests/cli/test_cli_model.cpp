// --model as a user meets it: every command that runs the engine takes it, names it in its
// output, and refuses an unknown name with one line.
#include <gtest/gtest.h>

#include "run_sand.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/wait.h>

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

TEST(CliModel, ValidateModelsChecksEveryPreset) {
  const auto r = run_sand("validate models");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* m : {"jkr", "first-contact]", "first-contact-every", "break-scaled"})
    EXPECT_NE(r.out.find(std::string("sticking_velocity[") + m), std::string::npos) << m;
}
