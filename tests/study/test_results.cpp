// The results file: torn-line recovery, no duplicates, reduce; the thread-pool sweep with a fake
// runner.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "sand/analysis/analysis.hpp"
#include "sand/core/error.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/study/results.hpp"
#include "sand/study/study.hpp"
#include "sand/study/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string tmp_path(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sand-study-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  const fs::path p = d / name;
  fs::remove(p);
  return p.string();
}

std::size_t count_lines(const std::string& path) {
  std::ifstream f(path);
  std::size_t n = 0;
  for (std::string l; std::getline(f, l);) ++n;
  return n;
}

json rec(const std::string& id, int index) { return {{"task", {{"id", id}, {"index", index}}}, {"x", index}}; }

TEST(Results, AppendsOnceAndCutsATornLine) {
  const std::string p = tmp_path("a.jsonl");
  {
    sand::study::ResultsFile r(p);
    EXPECT_TRUE(r.append(rec("a", 0)));
    EXPECT_TRUE(r.append(rec("b", 1)));
    EXPECT_FALSE(r.append(rec("a", 0)));  // never duplicated
  }
  {  // a sweep killed in the middle of a write leaves a line without newline
    std::ofstream f(p, std::ios::app);
    f << R"({"task":{"id":"c","ind)";
  }
  sand::study::ResultsFile r(p);
  EXPECT_EQ(r.truncated_bytes(), std::string(R"({"task":{"id":"c","ind)").size());
  EXPECT_EQ(r.finished_count(), 2u);
  EXPECT_TRUE(r.finished("a"));
  EXPECT_FALSE(r.finished("c"));
  EXPECT_TRUE(r.append(rec("c", 2)));
  EXPECT_EQ(count_lines(p), 3u);
  const auto all = sand::study::read_results(p);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[2]["task"]["id"], "c");
}

TEST(Results, TwoWritersOnOneFileNeverDuplicate) {
  const std::string p = tmp_path("two.jsonl");
  sand::study::ResultsFile a(p), b(p);  // e.g. two sweeps started on the same file by mistake
  EXPECT_TRUE(a.append(rec("x", 0)));
  EXPECT_FALSE(b.append(rec("x", 0)));  // b sees a's line before writing
  EXPECT_TRUE(b.append(rec("y", 1)));
  EXPECT_FALSE(a.append(rec("y", 1)));
  EXPECT_EQ(count_lines(p), 2u);
}

TEST(Results, CorruptCompleteLineIsAnErrorWithLine) {
  const std::string p = tmp_path("bad.jsonl");
  {
    std::ofstream f(p);
    f << rec("a", 0).dump() << "\nnot json\n";
  }
  try {
    sand::study::ResultsFile r(p);
    FAIL() << "no error";
  } catch (const sand::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.jsonl:2"), std::string::npos) << e.what();
  }
}

TEST(Results, ReduceMergesWithoutDuplicatesInTaskOrder) {
  const std::string a = tmp_path("s0.jsonl"), b = tmp_path("s1.jsonl"), out = tmp_path("all.jsonl");
  {
    sand::study::ResultsFile ra(a), rb(b);
    ra.append(rec("z", 2));
    ra.append(rec("x", 0));
    rb.append(rec("y", 1));
    rb.append(rec("x", 0));  // the same task in two shares (e.g. a share that was rerun)
  }
  const auto st = sand::study::reduce_results(out, {a, b});
  EXPECT_EQ(st.lines, 4u);
  EXPECT_EQ(st.duplicates, 1u);
  EXPECT_EQ(st.written, 3u);
  const auto all = sand::study::read_results(out);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0]["task"]["id"], "x");
  EXPECT_EQ(all[1]["task"]["id"], "y");
  EXPECT_EQ(all[2]["task"]["id"], "z");
}

const char* kFakeStudy = R"(name = "pool"
seed = 3
orientations = 4
velocities = [10.0, 100.0, 1000.0]
b_frac = [0.0, 0.5, 0.9]
[[aggregate]]
name = "a"
n = 20
)";

TEST(Sweep, ThreadPoolRunsEveryTaskOnceAndResumes) {
  const auto st = sand::study::parse_study(kFakeStudy, "pool.toml");
  const auto tasks = sand::study::expand(st);
  const std::string p = tmp_path("pool.jsonl");
  std::atomic<int> calls{0};
  auto fake = sand::study::fake_runner(0.0);
  // The first pass fails every fifth collision (as a crashing collision would).
  sand::study::Runner flaky = [&](const sand::collision::CollisionSpec& s) {
    if (calls.fetch_add(1) % 5 == 4) throw sand::Error("boom");
    return fake(s);
  };
  sand::study::SweepOptions o;
  o.jobs = 4;
  o.log = std::fopen("/dev/null", "w");
  sand::study::SweepStats s1;
  {
    sand::study::ResultsFile r(p);
    s1 = sand::study::run_sweep(st, tasks, flaky, r, o);
  }
  EXPECT_EQ(s1.total, tasks.size());
  EXPECT_EQ(s1.done + s1.failed, tasks.size());
  EXPECT_GT(s1.failed, 0u);
  EXPECT_EQ(count_lines(p), s1.done);
  sand::study::ResultsFile r(p);
  const auto s2 = sand::study::run_sweep(st, tasks, fake, r, o);
  EXPECT_EQ(s2.skipped, s1.done);
  EXPECT_EQ(s2.done, s1.failed);
  EXPECT_EQ(s2.failed, 0u);
  std::fclose(o.log);
  const auto all = sand::study::read_results(p);
  ASSERT_EQ(all.size(), tasks.size());
  std::set<std::string> ids;
  for (const auto& j : all) ids.insert(j["task"]["id"].get<std::string>());
  EXPECT_EQ(ids.size(), tasks.size());
  for (const auto& t : tasks) EXPECT_TRUE(ids.count(t.id));
  // Each record carries its task and the program.
  EXPECT_TRUE(all[0].contains("program"));
  EXPECT_EQ(all[0]["task"]["study"], "pool");
}

}  // namespace

// The committed calibration study (docs/calibration.md) parses, holds every preset's 32
// collisions from one program version, and supports the choice of the default: at the seed's
// benchmark point (head-on PCA at 3.66 N E_br, largest fragment ~15% in the seed) pd09 keeps
// 5-30% of the mass in the largest fragment, break-scaled more than half, first-contact less.
TEST(CommittedResults, CalibrationStudyParsesAndSupportsTheDefault) {
  const auto records = sand::study::read_results(std::string(SAND_SOURCE_DIR) + "/data/studies/results/calibration-n1000.jsonl");
  ASSERT_EQ(records.size(), 128u);
  auto largest_head_on = [&](const std::string& model) {
    sand::analysis::FitOptions o;
    o.model = model;
    const auto a = sand::analysis::analyse(records, o);
    EXPECT_EQ(a.records, 32u) << model;
    for (const auto& p : a.per_b)
      if (p.class_name == "pca" && p.b_frac == 0.0 && p.velocity == 400.0) return p.fit.largest_fraction;
    ADD_FAILURE() << model << ": no head-on pca point at 4 m/s";
    return -1.0;
  };
  const double pd09 = largest_head_on(std::string(sand::physics::name(sand::physics::default_contact_model())));
  EXPECT_GT(pd09, 0.05);
  EXPECT_LT(pd09, 0.30);
  EXPECT_GT(largest_head_on("break-scaled"), 0.5);
  EXPECT_LT(largest_head_on("first-contact"), 0.1);
}

// Several files for the analysis: in order, the study named by the first record that has one,
// one-line errors for no files and for files without records.
TEST(Results, SeveralFilesInOrderWithTheirStudyName) {
  const std::string a = tmp_path("several_a.jsonl"), b = tmp_path("several_b.jsonl"), e = tmp_path("several_e.jsonl");
  std::ofstream(a) << R"({"x":1})" "\n" R"({"task":{"id":"t1","study":"first"},"x":2})" "\n";
  std::ofstream(b) << R"({"task":{"id":"t2","study":"second"},"x":3})" "\n";
  std::ofstream(e) << "";
  std::string study;
  const auto records = sand::study::read_results(std::vector<std::string>{a, b}, &study);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0]["x"], 1);
  EXPECT_EQ(records[2]["x"], 3);
  EXPECT_EQ(study, "first");
  EXPECT_EQ(sand::study::read_results(std::vector<std::string>{b, a}, &study).size(), 3u);
  EXPECT_EQ(study, "first");  // already named: kept
  std::string fresh;
  (void)sand::study::read_results(std::vector<std::string>{b, a}, &fresh);
  EXPECT_EQ(fresh, "second");
  EXPECT_THROW((void)sand::study::read_results(std::vector<std::string>{}), sand::Error);
  try {
    (void)sand::study::read_results(std::vector<std::string>{e});
    FAIL() << "an empty results file must be refused";
  } catch (const sand::Error& err) {
    EXPECT_NE(std::string(err.what()).find("no results yet"), std::string::npos) << err.what();
  }
}

// The fake runner's record goes through the record's one serializer too, holds only the keys it
// always had (with "fake" among the untyped ones) and reads back to the same line.
TEST(Sweep, FakeRecordsReadBackToTheSameLine) {
  const auto st = sand::study::parse_study(kFakeStudy, "pool.toml");
  const auto tasks = sand::study::expand(st);
  const nlohmann::json j = sand::study::make_record(st, tasks.at(5), sand::study::fake_runner(0.0)(tasks.at(5).spec));
  EXPECT_EQ(j["fake"], true);
  EXPECT_EQ(j["task"]["id"], tasks.at(5).id);
  EXPECT_TRUE(j.contains("program"));
  for (const char* k : {"settling", "timing", "touched", "inputs", "model"}) EXPECT_FALSE(j.contains(k)) << k;
  EXPECT_EQ(j["energy"].size(), 1u);  // "impact" only
  EXPECT_EQ(sand::record::to_json(sand::record::record_from_json(j)).dump(), j.dump());
  EXPECT_EQ(sand::analysis::collision_from_record(j).fake, true);
}
