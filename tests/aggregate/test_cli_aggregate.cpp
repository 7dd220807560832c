// `sand generate` and `sand measure`: files, JSON keys, and one-line errors with exit status 1.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct RunResult {
  int status;
  std::string out;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(SAND_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::string tmp(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

}  // namespace

TEST(Cli, GenerateThenMeasureJson) {
  const std::string f = tmp("sand_cli_pca.xyz");
  const RunResult g = run("generate --method pca -n 100 --radius 0.6um --seed 3 -o " + f);
  ASSERT_EQ(g.status, 0) << g.out;
  const RunResult m = run("measure " + f + " --orientations 64 --json");
  ASSERT_EQ(m.status, 0) << m.out;
  const auto j = nlohmann::json::parse(m.out);
  for (const char* k : {"n", "phi_sigma", "r_sigma", "r_out", "r_g", "coordination", "mass", "area_method", "program", "inputs"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["n"], 100);
  EXPECT_DOUBLE_EQ(j["coordination"].get<double>(), 2.0 * 99 / 100);
  EXPECT_DOUBLE_EQ(j["monomer_radius"].get<double>(), 0.6e-4);
  // mass of 100 quartz monomers: N 4/3 pi a^3 rho
  EXPECT_NEAR(j["mass"].get<double>(), 100 * 4.0 / 3.0 * M_PI * std::pow(0.6e-4, 3) * 2.65, 1e-25);
  EXPECT_EQ(j["area_method"], "exact");
  EXPECT_EQ(j["aggregate_info"]["generator"], "pca");
  std::filesystem::remove(f);
}

TEST(Cli, MeasureTakesAGeneratorSpecAsCollideDoes) {
  // The spec's aggregate is the file `generate` writes with the same method, n and seed.
  const std::string f = tmp("sand_cli_pca_spec.xyz");
  ASSERT_EQ(run("generate --method pca -n 50 --radius 0.6um --seed 3 -o " + f).status, 0);
  const RunResult from_file = run("measure " + f + " --orientations 16 --json");
  const RunResult from_spec = run("measure pca:n=50,seed=3 --orientations 16 --json");
  ASSERT_EQ(from_file.status, 0) << from_file.out;
  ASSERT_EQ(from_spec.status, 0) << from_spec.out;
  const auto a = nlohmann::json::parse(from_file.out), b = nlohmann::json::parse(from_spec.out);
  EXPECT_EQ(b["n"], 50);
  for (const char* k : {"phi_sigma", "r_out", "r_g", "coordination"})
    EXPECT_NEAR(a[k].get<double>(), b[k].get<double>(), 1e-9 * std::abs(a[k].get<double>())) << k;
  const RunResult bad = run("measure pca:n=zero");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("n"), std::string::npos) << bad.out;
  std::filesystem::remove(f);
}

TEST(Cli, MeasureOfAMalformedFileFailsWithFileAndLine) {
  const std::string f = tmp("sand_cli_bad.xyz");
  std::ofstream(f) << "2\nProperties=species:S:1:pos:R:3:radius:R:1 units=cm\nSi 0 0 0 1\nSi 0 x 0 1\n";
  const RunResult m = run("measure " + f);
  EXPECT_EQ(m.status, 1);
  EXPECT_NE(m.out.find(f + ":4:"), std::string::npos) << m.out;
  std::filesystem::remove(f);
}

TEST(Cli, GeneratorFailureIsAUserError) {
  const RunResult g = run("generate --method tpca -n 20 --df 2.5 --kf 1.6 --rg-convention filippov --seed 1 -o " + tmp("x.xyz"));
  EXPECT_EQ(g.status, 1);
  EXPECT_NE(g.out.find("monomer 3 cannot be placed"), std::string::npos) << g.out;
}
