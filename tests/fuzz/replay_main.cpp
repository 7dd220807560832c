// A main() for the fuzz targets in the ordinary build (no clang, no libFuzzer), so that ctest runs
// each target briefly on every build: every corpus file once, then mutants of them (bit flips,
// byte insertions and deletions, repeated chunks, splices of two files, tokens that parsers trip
// on) for the given seconds, deterministically for a seed. A finding is what it is under
// libFuzzer: a crash, a trap, an escaping exception other than sand::Error (std::terminate), or a
// hang (ctest's timeout). The sanitizers and coverage guidance are scripts/fuzz's part.
// Usage: fuzz_replay_<name> CORPUS_DIR [SECONDS] [SEED]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

void run(const Bytes& b) { (void)LLVMFuzzerTestOneInput(b.data(), b.size()); }

Bytes mutate(const std::vector<Bytes>& corpus, std::mt19937_64& rng) {
  static const char* kTokens[] = {"nan", "inf", "-1", "0", "1e308", "1e-320", "=", "\"", "[", "]", "\n", ",",
                                  "#",   "um",  "m/s", "[[aggregate]]", "99999999999999999999", "\t", "\\", "{}"};
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1)); };
  Bytes b = corpus[pick(corpus.size())];
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 6) {
      case 0:  // flip a bit
        if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 1:  // insert a random byte
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), static_cast<std::uint8_t>(rng()));
        break;
      case 2:  // delete a run
        if (!b.empty()) {
          const std::size_t at = pick(b.size()), n = std::min(b.size() - at, 1 + pick(16));
          b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
        }
        break;
      case 3:  // repeat a chunk
        if (!b.empty() && b.size() < (1u << 16)) {
          const std::size_t at = pick(b.size()), n = std::min(b.size() - at, 1 + pick(64));
          const Bytes chunk(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
          b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), chunk.begin(), chunk.end());
        }
        break;
      case 4: {  // splice the head of this file with the tail of another
        const Bytes& o = corpus[pick(corpus.size())];
        b.resize(pick(b.size() + 1));
        b.insert(b.end(), o.begin() + static_cast<std::ptrdiff_t>(pick(o.size() + 1)), o.end());
        break;
      }
      default: {  // a token parsers trip on
        const std::string t = kTokens[pick(std::size(kTokens))];
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), t.begin(), t.end());
      }
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [SECONDS] [SEED]\n", argv[0]);
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 2.0;
  std::mt19937_64 rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1);
  std::vector<Bytes> corpus;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(argv[1]))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());  // the same order everywhere, for the seed
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (corpus.empty()) {
    std::fprintf(stderr, "%s: no corpus files in %s\n", argv[0], argv[1]);
    return 2;
  }
  for (const auto& b : corpus) run(b);
  run({});
  std::size_t executions = corpus.size() + 1;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
    for (int i = 0; i < 64; ++i) run(mutate(corpus, rng));
    executions += 64;
  }
  std::printf("%s: %zu corpus files, %zu executions in %.1f s, no finding\n", argv[0], corpus.size(), executions, seconds);
  return 0;
}
