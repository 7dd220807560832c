// `sand recipe`: the JSON keys of the issue, sampling totals and errors naming the argument.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct CliRun {
  int rc;
  std::string out;  // stdout and stderr together
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(SAND_BINARY) + " recipe " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WEXITSTATUS(status), out};
}

}  // namespace

TEST(RecipeCli, JsonHasTheKeysOfEachBranch) {
  // 2400 g-ish units: masses of ~1000 quartz monomers (m0 = 2.398e-12 g)
  for (const auto& [v, branch] : {std::pair{"1cm/s", "hit-and-stick"}, std::pair{"2m/s", "global"}}) {
    const CliRun r = run(std::string("--m1 2.398e-9 --m2 2.398e-9g --phi1 0.155 --phi2 0.155 --v ") + v + " --json --branch seed");
    ASSERT_EQ(r.rc, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["branch"], branch);
    for (const char* k : {"E", "E_over_N_Ebr", "E_over_N_Eroll", "in_domain", "q", "M_r", "M_G", "sigma_G",
                          "phi_ratio", "ejected_mass", "program", "inputs"})
      EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["inputs"]["material"]["name"], "quartz");
  }
  const CliRun l = run("--m1 2.398e-12 --m2 2.398e-9 --phi1 0.09 --phi2 0.09 --v 4m/s --json --branch seed");
  ASSERT_EQ(l.rc, 0) << l.out;
  const auto j = nlohmann::json::parse(l.out);
  EXPECT_EQ(j["branch"], "local");
  EXPECT_NEAR(j["ejected_over_projectile"].get<double>(), 109.3, 0.2);
  // By default the shipped tables over the mass ratio (data/recipe/mass-ratio) come first.
  const CliRun m = run("--m1 2.398e-9 --m2 2.398e-9g --phi1 0.155 --phi2 0.155 --v 2m/s --json");
  ASSERT_EQ(m.rc, 0) << m.out;
  const auto jm = nlohmann::json::parse(m.out);
  EXPECT_EQ(jm["branch"], "mass-ratio");
  for (const char* k : {"largest_over_target", "transferred_mass", "p_sticking", "p_fragmentation"})
    EXPECT_TRUE(jm["quantities"].contains(k)) << k;
  EXPECT_DOUBLE_EQ(jm["inputs"]["mass_ratio_tables"]["mass_ratio_min"].get<double>(), 0.001);
}

TEST(RecipeCli, SampleConservesMonomers) {
  const CliRun r = run("--m1 2.398e-9 --m2 1.199e-9 --phi1 0.13 --phi2 0.2 --v 8m/s --sample --seed 5 --json");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  long long total = 0;
  for (const auto& f : j["fragments"]) total += f["monomers"].get<long long>();
  EXPECT_EQ(total, 1000 + 500);
  EXPECT_EQ(j["fragments_total_monomers"], 1500);
  EXPECT_EQ(j["inputs"]["seed"], 5);
  EXPECT_EQ(run("--m1 2.398e-9 --m2 1.199e-9 --phi1 0.13 --phi2 0.2 --v 8m/s --sample --seed 5 --json").out, r.out);
}

TEST(RecipeCli, KernelNeedsPhi1) {
  // phi has no default: a kernel at a phi the user never chose was written without a word.
  const std::string out = ::testing::TempDir() + "sand_recipe_no_phi.npy";
  const CliRun r = run("--kernel " + out + " --grid 1e-9:1e-6:4 --v 300");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("--kernel needs --phi1"), std::string::npos) << r.out;
  EXPECT_FALSE(std::ifstream(out).good());
}

TEST(RecipeCli, KernelBelowAMonomerIsRefusedOrSaid) {
  const std::string out = ::testing::TempDir() + "sand_recipe_below_k.npy";
  const CliRun refused = run("--kernel " + out + " --grid 1e-12:1e-9:8 --phi1 0.155 --v 300");
  EXPECT_EQ(refused.rc, 1);
  EXPECT_NE(refused.out.find("below one monomer mass"), std::string::npos) << refused.out;
  EXPECT_NE(refused.out.find("--below-monomer monomer"), std::string::npos) << refused.out;
  const CliRun text = run("--kernel " + out + " --grid 1e-12:1e-9:8 --phi1 0.155 --v 300 --below-monomer monomer");
  EXPECT_EQ(text.rc, 0) << text.out;
  EXPECT_NE(text.out.find("1 bins below one monomer mass"), std::string::npos) << text.out;
  const CliRun js = run("--kernel " + out + " --grid 1e-12:1e-9:8 --phi1 0.155 --v 300 --below-monomer monomer --json");
  ASSERT_EQ(js.rc, 0) << js.out;
  const auto j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["below_monomer_bins"], 1);
  EXPECT_EQ(j["inputs"]["below_monomer"], "monomer");
  const CliRun bad = run("--kernel " + out + " --grid 1e-12:1e-9:8 --phi1 0.155 --v 300 --below-monomer drop");
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.out.find("--below-monomer"), std::string::npos) << bad.out;
  std::remove(out.c_str());
  std::string branch = out.substr(0, out.size() - 4) + "_branch.npy";
  std::remove(branch.c_str());
}

TEST(RecipeCli, BadInputNamesTheArgument) {
  const std::string ok = " --phi2 0.1 --v 1m/s";
  const CliRun neg = run("--m1 -1 --m2 1e-9 --phi1 0.1" + ok);
  EXPECT_EQ(neg.rc, 1);
  EXPECT_NE(neg.out.find("--m1"), std::string::npos) << neg.out;
  const CliRun phi = run("--m1 1e-9 --m2 1e-9 --phi1 1.5" + ok);
  EXPECT_EQ(phi.rc, 1);
  EXPECT_NE(phi.out.find("--phi1"), std::string::npos) << phi.out;
  const CliRun nan = run("--m1 1e-9 --m2 1e-9 --phi1 0.1 --phi2 0.1 --v nan");
  EXPECT_EQ(nan.rc, 1);
  EXPECT_NE(nan.out.find("--v"), std::string::npos) << nan.out;
  const CliRun mat = run("--m1 1e-9 --m2 1e-9 --phi1 0.1" + ok + " --material marble");
  EXPECT_EQ(mat.rc, 1);
  EXPECT_NE(mat.out.find("marble"), std::string::npos) << mat.out;
  const CliRun tab = run("--m1 1e-9 --m2 1e-9 --phi1 0.1" + ok + " --tables /nonexistent");
  EXPECT_EQ(tab.rc, 1);
  EXPECT_NE(tab.out.find("/nonexistent/global_q.csv"), std::string::npos) << tab.out;
  const CliRun missing = run("--m1 1e-9");
  EXPECT_EQ(missing.rc, 1);
}
