// `sand sweep --geometry`: the study's own orientations cast without dynamics. Its miss counts
// must be those of the real collisions, and its f and M_G follow from the b weights.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../cli/run_sand.hpp"
#include "sand/analysis/analysis.hpp"

namespace fs = std::filesystem;

namespace {

const char* kStudy = R"(name = "geo"
seed = 5
orientations = 3
realisations = 2
shared_orientations = true
velocities = ["0.05m/s"]
b_frac = [0.0, 0.75, 0.95]

[[aggregate]]
name = "fluffy"
method = "tpca"
n = 24
df = 1.8
)";

}  // namespace

TEST(Geometry, MissCountsAreThoseOfTheCollisionsAndMgFollowsFromTheWeights) {
  const fs::path dir = fs::temp_directory_path() / ("sand-geometry-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path study = dir / "geo.toml";
  std::ofstream(study) << kStudy;
  const auto g = sand_test::run_sand("sweep " + study.string() + " --geometry --jobs 1", 120, "2>/dev/null");
  ASSERT_EQ(g.code, 0) << g.out;
  const nlohmann::json j = nlohmann::json::parse(g.out);
  EXPECT_EQ(j["class"], "fluffy");
  EXPECT_EQ(j["collisions"], 18);  // 3 b x 2 realisations x 3 orientations, one velocity
  const auto share = j["miss_share"].get<std::vector<double>>();
  const auto b = j["b_frac"].get<std::vector<double>>();
  ASSERT_EQ(share.size(), 3u);
  EXPECT_EQ(share[0], 0.0);  // head on always touches
  const std::vector<double> w = sand::analysis::b_weights(b);
  double f = 0;
  for (std::size_t k = 0; k < w.size(); ++k) f += w[k] * share[k];
  EXPECT_NEAR(j["miss_fraction"].get<double>(), f, 1e-14);
  EXPECT_NEAR(j["M_G_low_energy"].get<double>(), 1.0 - 0.5 * f, 1e-14);

  // The real collisions of the same study miss exactly where the geometry says.
  const fs::path out = dir / "geo.jsonl";
  const auto run = sand_test::run_sand("sweep " + study.string() + " -o " + out.string() + " --jobs 2", 300);
  ASSERT_EQ(run.code, 0) << run.out;
  std::map<double, std::pair<int, int>> misses;  // b -> (misses, collisions)
  std::ifstream in(out);
  for (std::string line; std::getline(in, line);) {
    const auto r = nlohmann::json::parse(line);
    auto& [m, n] = misses[r["task"]["b_frac"].get<double>()];
    m += r["classification"] == "miss" ? 1 : 0;
    ++n;
  }
  ASSERT_EQ(misses.size(), 3u);
  std::size_t k = 0;
  for (const auto& [bb, mn] : misses) {
    EXPECT_EQ(mn.second, 6) << bb;
    EXPECT_DOUBLE_EQ(static_cast<double>(mn.first) / mn.second, share[k]) << "b = " << bb;
    ++k;
  }
  fs::remove_all(dir);
}
