// `sand sweep STUDY --list` gives the tasks the ids stored in the committed results files: a
// sweep resumes them by id, so a changed id would run a finished collision again (and one left
// out of the id would skip a different collision as done).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "run_sand.hpp"

namespace {

/// The ids of the tasks `sand sweep STUDY --list` prints.
std::set<std::string> listed(const std::string& study) {
  const auto r = sand_test::run_sand("sweep " + std::string(SAND_SOURCE_DIR) + "/" + study + " --list", 120, "2>/dev/null");
  EXPECT_EQ(r.code, 0) << study;
  std::set<std::string> ids;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) ids.insert(nlohmann::json::parse(line).at("id").get<std::string>());
  return ids;
}

/// Every record of a committed results file: its task's id is one the list gives (an id depends
/// on the task's values, not its position, so a study that gained a velocity keeps the others').
void expect_same_ids(const std::string& study, const std::string& results) {
  const auto ids = listed(study);
  ASSERT_FALSE(ids.empty()) << study;
  std::ifstream in(std::string(SAND_SOURCE_DIR) + "/" + results);
  ASSERT_TRUE(in) << results;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const auto task = nlohmann::json::parse(line).at("task");
    EXPECT_TRUE(ids.count(task.at("id").get<std::string>())) << results << ": task " << task.at("index") << ", id "
                                                             << task.at("id");
    ++n;
  }
  EXPECT_GT(n, 100) << results;
}

TEST(CliTaskIds, ListReproducesTheCommittedIds) {
  expect_same_ids("data/studies/seed-local-classes.toml", "data/studies/results/seed-local-classes.jsonl");
  // the break-cost family's parameters, in the id since it has them
  expect_same_ids("data/studies/seed-local-classes-beta1-every.toml",
                  "data/studies/results/seed-local-classes-beta1-every.jsonl");
  // a model axis
  expect_same_ids("data/studies/calibration-n1000.toml", "data/studies/results/calibration-n1000.jsonl");
  // a study that gained velocities after its first results (the ids are not positions)
  expect_same_ids("data/studies/quartz-growth-pd09.toml", "data/studies/results/quartz-growth-pd09.jsonl");
}

}  // namespace
