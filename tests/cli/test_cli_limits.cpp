// Every numeric option is checked before use (docs/cli-limits.md): a corpus of bad command
// lines, each of which must end with exit code 1 (not a signal, not a hang), exactly one line on
// stderr starting with "sand: error:" and naming the option, and in well under a second.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>

#include "sand/cli/checks.hpp"

#include "run_sand.hpp"

namespace {

using sand_test::count_lines;

// stderr only, stdout dropped.
sand_test::CliResult run(const std::string& args) { return sand_test::run_sand(args, 20, "2>&1 >/dev/null"); }

struct Case {
  const char* args;
  const char* says;  // a piece of the message: the option, usually
};

constexpr const char* kPair = "collide tpca:n=3 tpca:n=3 --v 1 ";

}  // namespace

TEST(CliLimits, BadCommandLinesGiveOneLineAndExitOne) {
  const std::string pair = kPair;
  const std::string bad_cases[][2] = {
      // CLI11's own errors
      {"", "subcommand"},
      {"frobnicate", "frobnicate"},
      {pair + "--no-such-option", "--no-such-option"},
      {"collide tpca:n=3 tpca:n=3 --v", "--v"},
      {"collide tpca:n=3", "B"},
      // validate
      {"validate energy --energy-steps -1", "--energy-steps"},
      {"validate energy --energy-steps 0", "--energy-steps"},
      {"validate energy --energy-steps 0x10", "--energy-steps"},
      {"validate energy --energy-steps 1e3", "--energy-steps"},
      {"validate energy --energy-steps 99999999999999999999999", "--energy-steps"},
      {"validate energy --energy-steps 1000000000", "--energy-steps"},
      {"validate energy --threads 0", "--threads"},
      {"validate energy --threads -2", "--threads"},
      {"validate energy --dt-fraction nan", "--dt-fraction"},
      {"validate energy --dt-fraction 0", "--dt-fraction"},
      {"validate energy --seed -1", "--seed"},
      {"validate energy --seed 18446744073709551616", "--seed"},
      // models
      {"models --material granite", "granite"},
      {"models --json --no-such-option", "--no-such-option"},
      // collide and demo (collide_common.cpp)
      {pair + "--max-time -1", "--max-time"},
      {pair + "--max-time 0", "--max-time"},
      {pair + "--max-wall -1", "--max-wall"},
      {pair + "--max-wall nan", "--max-wall"},
      {pair + "--dt=-1s", "--dt"},
      {pair + "--dt-fraction inf", "--dt-fraction"},
      {pair + "--b-frac nan", "--b-frac"},
      {pair + "--b-frac 1", "--b-frac"},
      {pair + "--b-frac -0.1", "--b-frac"},
      {pair + "--seed -1", "--seed"},
      {pair + "--threads 0", "--threads"},
      {pair + "--threads 4096", "--threads"},
      {pair + "--tvis -1", "--tvis"},
      {"collide tpca:n=1e300 tpca:n=3 --v 1", "key n"},
      {"collide tpca:n=-1 tpca:n=3 --v 1", "key n"},
      {"collide tpca:n=3,seed=-1 tpca:n=3 --v 1", "key seed"},
      {"collide tpca:n=3,seed=1e30 tpca:n=3 --v 1", "key seed"},
      {"demo -n -1", "-n"},
      {"demo -n 0", "-n"},
      {"demo -n 1000000", "-n"},
      {"demo --df 5", "--df"},
      {"demo --max-wall -5", "--max-wall"},
      // generate
      {"generate -n -1 --seed 1 -o /dev/null", "-n"},
      {"generate -n 100000000 --seed 1 -o /dev/null", "-n"},
      {"generate -n 10 --seed -1 -o /dev/null", "--seed"},
      {"generate -n 10 --seed 1 --kf 0 -o /dev/null", "--kf"},
      {"generate -n 10 --seed 1 --df nan -o /dev/null", "--df"},
      {"generate -n 10 --seed 1 --target-phi 1 -o /dev/null", "--target-phi"},
      {"generate -n 10 --seed 1 --max-restarts -1 -o /dev/null", "--max-restarts"},
      {"generate -n 10 --seed 1 --radius=-1um -o /dev/null", "--radius"},
      // measure, render
      {"measure x.xyz --orientations -1", "--orientations"},
      {"measure x.xyz --orientations 0", "--orientations"},
      {"measure x.xyz --pixel-size -1", "--pixel-size"},
      {"measure x.xyz --seed 0x5", "--seed"},
      {"render x.xyz -o x.png --size -5", "--size"},
      {"render x.xyz -o x.png --size 100000", "--size"},
      {"render x.xyz -o x.png --height -1", "--height"},
      {"render x.xyz -o x.png --columns -1", "--columns"},
      {"render x.xyz -o x.png --scale-bar-um nan", "--scale-bar-um"},
      {"render x.xyz -o x.png --orientations -1", "--orientations"},
      // sweep, analyse
      {"sweep s.toml --jobs 0", "--jobs"},
      {"sweep s.toml --jobs -1", "--jobs"},
      {"sweep s.toml --task-index -1 --task-count 2", "--task-index"},
      {"sweep s.toml --task-index 0 --task-count 0", "--task-count"},
      {"sweep s.toml --fake nan", "--fake"},
      {"sweep s.toml --progress-interval 0", "--progress-interval"},
      {"analyse r.jsonl --bins-per-decade 0", "--bins-per-decade"},
      {"analyse r.jsonl --min-bins 010x", "--min-bins"},
      {"analyse r.jsonl --split 2", "--split"},
      {"analyse r.jsonl --split nan", "--split"},
      {"growth r.jsonl --bootstrap -1", "--bootstrap"},
      {"growth r.jsonl --interval 2", "--interval"},
      {"growth missing-file.jsonl", "missing-file.jsonl"},
      {"recipe --m1 1 --m2 1 --phi1 0.3 --phi2 0.3 --v 1 --branch global", "--branch"},
      // recipe
      {"recipe --kernel /dev/null --grid 1e-12:1e-6:2000 --v 1", "--grid"},
      {"recipe --kernel /dev/null --grid 1e-12:1e-6:-1 --v 1", "--grid"},
      {"recipe --kernel /dev/null --grid 1e-12:inf:10 --v 1", "--grid"},
      {"recipe --m1 1 --m2 1 --phi1 nan --phi2 0.3 --v 1", "--phi1"},
      {"recipe --m1 1 --m2 1 --phi1 0 --phi2 0.3 --v 1", "--phi1"},
      {"recipe --m1 1 --m2 1 --phi1 0.3 --phi2 1.5 --v 1", "--phi2"},
      {"recipe --m1 1 --m2 1 --phi1 0.3 --phi2 0.3 --v 1 --sample --seed -1", "--seed"},
  };
  // Four at a time: each is a process start, and the suite has to stay fast on two cores.
  const std::size_t n = std::size(bad_cases);
  std::vector<sand_test::CliResult> results(n);
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> team;
  for (int t = 0; t < 4; ++t)
    team.emplace_back([&] {
      for (std::size_t k = next++; k < n; k = next++) results[k] = run(bad_cases[k][0]);
    });
  for (auto& t : team) t.join();
  double total = 0, worst = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& c = bad_cases[k];
    const sand_test::CliResult& r = results[k];
    total += r.seconds;
    worst = std::max(worst, r.seconds);
    EXPECT_FALSE(r.signalled) << c[0];
    EXPECT_EQ(r.code, 1) << "sand " << c[0] << "\n" << r.out;
    EXPECT_EQ(count_lines(r.out), 1) << "sand " << c[0] << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("sand: error: ", 0), 0u) << "sand " << c[0] << "\n" << r.out;
    EXPECT_NE(r.out.find(c[1]), std::string::npos) << "sand " << c[0] << "\n" << r.out;
    EXPECT_LT(r.seconds, 5.0) << "sand " << c[0];
  }
  std::printf("%zu bad command lines, %.2f s of runs in all, slowest %.2f s\n", n, total, worst);
}

TEST(CliLimits, IntegersAreDecimalAndInRange) {
  const CLI::Validator v = sand::cli::integer_in(0, 100);
  std::string s = "010";
  EXPECT_EQ(v(s), "");
  EXPECT_EQ(s, "10");  // decimal, not octal 8
  s = "+7";
  EXPECT_EQ(v(s), "");
  EXPECT_EQ(s, "7");
  s = "-0";
  EXPECT_EQ(v(s), "");
  EXPECT_EQ(s, "0");
  for (const char* bad : {"-1", "101", "0x10", "1e2", "", "+", " 5", "5 ", "1.0", "18446744073709551616"}) {
    std::string t = bad;
    EXPECT_NE(v(t), "") << "'" << bad << "'";
  }
  const CLI::Validator signed_v = sand::cli::integer_in(-10, 10);
  s = "-10";
  EXPECT_EQ(signed_v(s), "");
  s = "-11";
  EXPECT_NE(signed_v(s), "");
  const CLI::Validator seed = sand::cli::seed_value();
  s = "18446744073709551615";
  EXPECT_EQ(seed(s), "");
  s = "18446744073709551616";
  EXPECT_NE(seed(s), "");
}

TEST(CliLimits, RealsAreFiniteAndInRange) {
  const CLI::Validator v = sand::cli::real_in(0.0, 1.0, false, true);  // [0, 1)
  for (const char* good : {"0", "0.5", "+0.25", "1e-3", ".5", "9.99e-1"}) {
    std::string t = good;
    EXPECT_EQ(v(t), "") << good;
  }
  for (const char* bad : {"1", "-0.1", "nan", "inf", "-inf", "0x1p-1", "", "1e400", "0.5x", "1,5"}) {
    std::string t = bad;
    EXPECT_NE(v(t), "") << "'" << bad << "'";
  }
  const CLI::Validator open_lo = sand::cli::real_in(0.0, 1.0, true);  // (0, 1]
  std::string z = "0";
  EXPECT_NE(open_lo(z), "");
  std::string one = "1";
  EXPECT_EQ(open_lo(one), "");
}

TEST(CliLimits, OctalLookingIntegersAreReadAsDecimal) {
  // 010 is ten here (CLI11 alone reads octal 8), and 09, which is no octal number, is nine.
  for (const auto& [text, value] : {std::pair{"010", "10"}, std::pair{"09", "9"}}) {
    const std::string cmd = std::string(SAND_BINARY) +
                            " recipe --m1 1e-9 --m2 1e-9 --phi1 0.3 --phi2 0.3 --v 1 --sample --json --seed " + text;
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), p)) out += buf.data();
    EXPECT_EQ(pclose(p), 0) << cmd;
    EXPECT_NE(out.find(std::string("\"seed\": ") + value), std::string::npos) << text << "\n" << out.substr(0, 400);
  }
}
