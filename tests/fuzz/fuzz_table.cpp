// libFuzzer target: the recipe table loader (sand::recipe::parse_table) and a few lookups in what
// it accepts.
#include "fuzz_common.hpp"
#include "sand/recipe/table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sand::fuzz::refuse_only_with_sand_error([&] {
    const sand::recipe::Table t = sand::recipe::parse_table(sand::fuzz::text_of(data, size), "fuzz.table");
    for (double x : {1e-3, 1.0, 1e3})
      for (double y : {0.1, 0.3}) (void)t.interpolate(x, y);
  });
}
