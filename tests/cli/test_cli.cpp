// The program as a user meets it: help, version, and bad input giving one clear line and a
// non-zero exit (never a crash or a hang).
#include <gtest/gtest.h>

#include "run_sand.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

using sand_test::count_lines;

sand_test::CliResult run(const std::string& args) { return sand_test::run_sand(args, 60); }

}  // namespace

TEST(Cli, HelpListsTheSubcommands) {
  // The names as the first word of the lines under "Subcommands:" (a name found anywhere in the
  // text passed with the subcommand gone: "recipe" is in analyse's line), and each one runs.
  const auto r = run("--help");
  EXPECT_EQ(r.code, 0);
  const std::size_t at = r.out.find("Subcommands:\n");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::set<std::string> listed;
  std::istringstream lines(r.out.substr(at + 13));
  for (std::string line; std::getline(lines, line) && !line.empty();) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (!first.empty() && first.back() == ',') first.pop_back();  // "analyse, analyze"
    listed.insert(first);
  }
  for (const char* c : {"demo", "material", "validate", "models", "generate", "measure", "render", "collide", "sweep",
                        "analyse", "growth", "recipe"}) {
    EXPECT_TRUE(listed.count(c)) << c << " not listed under Subcommands:\n" << r.out;
    EXPECT_EQ(run(std::string(c) + " --help").code, 0) << c;
  }
}

TEST(Cli, VersionNamesTheProgram) {
  const auto r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("sand 0."), std::string::npos);
}

// The revision a record names must be the checkout's HEAD at build time, not at configure time
// (a stale one made records claim an older commit). Skipped outside a git checkout.
TEST(Cli, VersionNamesTheCheckedOutRevision) {
  FILE* p = popen("git -C " SAND_SOURCE_DIR " rev-parse --short=7 HEAD 2>/dev/null", "r");
  ASSERT_NE(p, nullptr);
  char buf[64] = {};
  const bool got = fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  if (!got) GTEST_SKIP() << "not a git checkout";
  std::string head(buf);
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  const auto r = run("--version");
  EXPECT_NE(r.out.find("(" + head), std::string::npos) << r.out << " vs HEAD " << head;
}

// A record must name its build, not only its revision: the same revision built with and without
// -march=native gives different round-off (docs/collision.md, "Reproducibility"), and the
// studies that 2edeccc wrote were run with native builds.
TEST(Cli, VersionAndRecordsNameTheBuild) {
  const auto v = run("--version");
  ASSERT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("\nbuild: " SAND_TEST_COMPILER ", "), std::string::npos) << v.out;
  const auto m = run("material --json");
  ASSERT_EQ(m.code, 0) << m.out;
  const auto build = nlohmann::json::parse(m.out).at("program").at("build");
  EXPECT_EQ(build.at("compiler"), SAND_TEST_COMPILER);
  EXPECT_EQ(build.at("native").get<bool>(), static_cast<bool>(SAND_TEST_BUILT_NATIVE)) << build.dump();
  const std::string march = build.at("march");
  EXPECT_EQ(march.rfind("native", 0) == 0, static_cast<bool>(SAND_TEST_BUILT_NATIVE)) << march;
  EXPECT_FALSE(build.at("type").get<std::string>().empty());
}

TEST(Cli, MaterialTakesMaterialAsEveryCommandDoes) {
  // --material as collide, sweep and validate spell it; --name and --file (the first spellings)
  // are the same option, so giving two of them is an error.
  const auto a = run("material --material ice --json");
  const auto b = run("material --name ice --json");
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(a.out.find("\"ice\""), std::string::npos) << a.out;
  EXPECT_EQ(a.out, b.out);
  const auto both = run("material --material ice --file x.toml");
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.out.find("--material: At Most 1"), std::string::npos) << both.out;
}

TEST(Cli, UnknownSubcommandOrOptionFails) {
  EXPECT_NE(run("frobnicate").code, 0);
  EXPECT_NE(run("collide tpca:n=3 tpca:n=3 --v 1 --no-such-option").code, 0);
}

TEST(Cli, CollideBadInputGivesOneLineAndExitOne) {
  struct Case {
    const char* args;
    const char* says;
  };
  for (const Case& c : {Case{"collide /nonexistent/a.xyz tpca:n=3 --v 1", "does not exist"},
                        Case{"collide tpca:n=3 tpca:n=3 --v nan", "not finite"},
                        Case{"collide tpca:n=3 tpca:n=3 --v 1parsec", "unknown unit"},
                        Case{"collide tpca:n=3 tpca:n=3 --v 1um", "not a unit of"},
                        Case{"collide tpca:n=3 tpca:n=3 --v -5", "velocity"},
                        Case{"collide tpca:n=3 tpca:n=3 --v 100 --b-frac 1.5", "b-frac"},
                        Case{"collide tpca:n=3 tpca:n=3 --v 100 --material unobtainium", "unobtainium"},
                        Case{"collide tpca:n=0 tpca:n=3 --v 100", "n"}}) {
    const auto r = run(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.out;
    EXPECT_EQ(count_lines(r.out), 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find("sand: error:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(Cli, DemoWritesItsRecordAndPictures) {
  const std::string dir = ::testing::TempDir() + "sand_demo_test";
  const auto r = run("demo -n 20 --v 1m/s -o " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("outcome:"), std::string::npos) << r.out;
  for (const char* f : {"/collision.json", "/collision-before.png", "/collision-after.png", "/collision-panel.png"}) {
    FILE* fp = std::fopen((dir + f).c_str(), "rb");
    EXPECT_NE(fp, nullptr) << f;
    if (fp) std::fclose(fp);
  }
  // The record names the program, the material and the seed.
  const auto json = run("demo -n 20 --v 1m/s --json -o " + dir);
  ASSERT_EQ(json.code, 0);
  for (const char* key : {"\"program\"", "\"material\"", "\"seed\"", "\"fragments\"", "\"classification\"",
                          "\"E_over_N_Ebr\"", "\"largest_fraction\""}) {
    EXPECT_NE(json.out.find(key), std::string::npos) << key;
  }
}
