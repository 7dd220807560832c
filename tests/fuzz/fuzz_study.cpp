// libFuzzer target: the study TOML parser (sand::study::parse_study). Relative aggregate paths
// are resolved against a folder that does not exist, so no file is read.
#include "fuzz_common.hpp"
#include "sand/study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sand::fuzz::refuse_only_with_sand_error([&] {
    (void)sand::study::parse_study(sand::fuzz::text_of(data, size), "fuzz.toml", "/nonexistent-sand-fuzz");
  });
}
