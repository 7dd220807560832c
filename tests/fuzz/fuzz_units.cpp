// libFuzzer target: the unit parser (sand::units::parse). The first byte picks the dimension.
#include <cmath>

#include "fuzz_common.hpp"
#include "sand/core/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto d = static_cast<sand::units::Dimension>(data[0] % 9);  // the nine Dimension values
  return sand::fuzz::refuse_only_with_sand_error(
      [&] {
        const double x = sand::units::parse(sand::fuzz::text_of(data + 1, size - 1), d, "fuzz");
        if (!std::isfinite(x)) __builtin_trap();  // an accepted value is finite in cgs, too
      });
}
