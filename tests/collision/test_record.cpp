// The collision record's one serializer and one reader (record/collision_record.hpp): a record
// read back and written again is the same JSON, for a fresh collide, a compacted record, an old
// record without the newer fields and the committed results; the reader names what is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "small_spec.hpp"
#include "sand/collision/collision.hpp"
#include "sand/core/error.hpp"
#include "sand/record/collision_record.hpp"

using namespace sand;
using nlohmann::json;

namespace {

using sand::test::small_spec;

// One collide record for the whole file (it takes a second): fast enough to break into pieces.
const json& fresh() {
  static const json j = collision::collide_json(small_spec(20, 400.0, 0.2, 5));
  return j;
}

// The text of the record read back and written again.
std::string again(const json& j) { return record::to_json(record::record_from_json(j)).dump(); }

std::string error_of(const json& j) {
  try {
    (void)record::record_from_json(j);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Record, AFreshCollideRecordReadsBackToTheSameJson) {
  const json& j = fresh();
  ASSERT_GE(j["fragments"].size(), 1u);
  EXPECT_EQ(again(j), j.dump());
  // And through its text, as a results line is read.
  EXPECT_EQ(again(json::parse(j.dump())), j.dump());
  // The typed fields are what the JSON holds.
  const record::CollisionRecord r = record::record_from_json(j);
  EXPECT_EQ(r.N1, j["N1"].get<std::size_t>());
  EXPECT_EQ(r.fragments.size(), j["fragments"].size());
  EXPECT_EQ(r.fragments[0].n, j["fragments"][0]["n"].get<std::size_t>());
  ASSERT_TRUE(r.energy && r.energy->final);
  EXPECT_EQ(r.energy->final->dissipated_rolling, j["energy"]["dissipated_rolling"].get<double>());
  EXPECT_EQ(r.energy->final->total, j["energy"]["final"]["total"].get<double>());
  ASSERT_TRUE(r.settling && r.settling->small_mass_tolerance);
  EXPECT_TRUE(r.extra.is_null());  // collide writes only typed keys
  // The flat dissipated copies come from "final" and must agree with it.
  json bad = j;
  bad["energy"]["dissipated_sliding"] = 1.0 + bad["energy"]["final"]["dissipated_sliding"].get<double>();
  EXPECT_NE(error_of(bad).find("\"energy.dissipated_sliding\""), std::string::npos) << error_of(bad);
}

TEST(Record, ACompactedRecordKeepsItsCountsAndNote) {
  // As scripts/compact_results.py leaves it: small fragments with n, phi_sigma, from_projectile
  // only, equal ones once with "count", and its note in "compacted".
  json j = fresh();
  j["fragments"] = json::array({j["fragments"][0],
                                {{"n", 2}, {"phi_sigma", 0.6123}, {"from_projectile", 1}},
                                {{"n", 1}, {"phi_sigma", 1.0}, {"from_projectile", 0}, {"count", 7}}});
  j["compacted"] = "fragments beyond the 10 largest keep n, phi_sigma, from_projectile";
  j["task"] = {{"id", "0c39f00d"}, {"study", "t"}, {"velocity", 400.0}};
  EXPECT_EQ(again(j), j.dump());
  const record::CollisionRecord r = record::record_from_json(j);
  ASSERT_EQ(r.fragments.size(), 3u);
  EXPECT_EQ(r.fragments[2].count, 7u);
  EXPECT_EQ(r.fragments[1].count, 1u);
  EXPECT_FALSE(r.fragments[1].mass.has_value());
  EXPECT_FALSE(r.fragments[1].velocity.has_value());
  EXPECT_EQ(r.task_id(), "0c39f00d");
  EXPECT_EQ(r.extra["compacted"], j["compacted"]);
  // A count is written only when it is more than 1.
  record::CollisionRecord one = r;
  one.fragments[2].count = 1;
  EXPECT_FALSE(record::to_json(one)["fragments"][2].contains("count"));
  // A count must be a whole number >= 1.
  for (const json& c : {json(0.5), json(0), json(-2), json("3")}) {
    json bad = j;
    bad["fragments"][2]["count"] = c;
    EXPECT_NE(error_of(bad).find("results record 0c39f00d: fragment 2 (counting from 0): its count must be a whole number"),
              std::string::npos)
        << error_of(bad);
  }
}

TEST(Record, AnOldRecordWithoutTheNewerFieldsReadsAndWritesAsItWas) {
  json j = fresh();
  j["settling"].erase("small_mass_tolerance");
  for (const char* k : {"set_up_seconds", "relax_seconds", "step_seconds", "settle_check_seconds",
                        "final_fragments_seconds", "pictures_seconds", "units"})
    j["timing"].erase(k);
  for (const char* k : {"touching_phi_sigma", "breaks_refused", "model", "phi_sigma_convention"}) j.erase(k);
  j["fragments"][0].erase("r_sigma");
  EXPECT_EQ(again(j), j.dump());
  const record::CollisionRecord r = record::record_from_json(j);
  EXPECT_FALSE(r.settling->small_mass_tolerance.has_value());
  EXPECT_FALSE(r.timing->step_seconds.has_value());
  EXPECT_FALSE(r.breaks_refused.has_value());
  EXPECT_TRUE(r.model.is_null());
  EXPECT_FALSE(r.fragments[0].r_sigma.has_value());
}

TEST(Record, TheReaderNamesWhatIsMissingOrMalformedInOneLine) {
  json j = fresh();
  j["task"] = {{"id", "0c39f00d"}};
  auto expect = [](const json& bad, const std::string& says) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find(says), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  };
  json no_n1 = j;
  no_n1.erase("N1");
  expect(no_n1, "results record 0c39f00d: no monomer count N1");
  json bad_n2 = j;
  bad_n2["N2"] = 0;
  expect(bad_n2, "results record 0c39f00d: \"N2\" must be a whole number >= 1, got 0");
  json no_n = j;
  no_n["fragments"][0].erase("n");
  expect(no_n, "results record 0c39f00d: fragment 0 (counting from 0) has no monomer count n");
  json float_n = j;
  float_n["fragments"][0]["n"] = 2.5;
  expect(float_n, "\"fragments[0].n\" must be a whole number >= 0, got 2.5");
  json no_frags = j;
  no_frags.erase("fragments");
  expect(no_frags, "results record 0c39f00d: no fragments");
  json not_number = j;
  not_number["b"] = "wide";
  expect(not_number, "\"b\" must be a number, got \"wide\"");
  json no_total = j;
  no_total["energy"]["initial"].erase("total");
  expect(no_total, "\"energy.initial.total\" is missing");
  json unknown = j;
  unknown["timing"]["coffee_seconds"] = 1.0;
  expect(unknown, "unknown key \"timing.coffee_seconds\"");
  // Without a task the record is named as a collision record.
  json fresh_no_n1 = fresh();
  fresh_no_n1.erase("N1");
  expect(fresh_no_n1, "collision record: no monomer count N1");
  // Unknown top-level keys are kept, not lost.
  json more = j;
  more["note"] = {{"by", "hand"}};
  EXPECT_EQ(again(more), more.dump());
}

// Committed results read back and write again to the same JSON: one compacted file of the
// oldest records (with counts) and one file as the sweep wrote it, where the line itself is the
// dump. SAND_RECORD_CHECK_ALL=1 checks every committed file (slow: 50 MB).
TEST(Record, CommittedResultsReadBackToTheSameJson) {
  const std::filesystem::path dir = std::filesystem::path(SAND_SOURCE_DIR) / "data/studies/results";
  std::vector<std::filesystem::path> files = {dir / "calibration-n1000.jsonl", dir / "calibration-scan/beta0.4-local.jsonl"};
  if (const char* all = std::getenv("SAND_RECORD_CHECK_ALL"); all && std::string(all) == "1") {
    files.clear();
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
      if (e.path().extension() == ".jsonl") files.push_back(e.path());
  }
  std::size_t records = 0, verbatim = 0;
  for (const auto& f : files) {
    std::ifstream in(f);
    ASSERT_TRUE(in) << f;
    std::string line;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      const json j = json::parse(line);
      const std::string text = j.dump();
      ASSERT_EQ(again(j), text) << f << ":" << lineno;
      ++records;
      if (!j.contains("compacted")) {
        // Written by the sweep (nlohmann's dump): the serializer gives the line itself.
        EXPECT_EQ(again(j), line) << f << ":" << lineno;
        ++verbatim;
      }
    }
  }
  EXPECT_GT(records, 100u);
  EXPECT_GT(verbatim, 0u);
  std::printf("record round trip: %zu records in %zu files (%zu compared with the line itself)\n", records,
              files.size(), verbatim);
}
