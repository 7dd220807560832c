// libFuzzer target: the extended-XYZ reader (src/sand/aggregate/xyz_io.cpp) and the contact checks
// applied to what it accepts (src/sand/aggregate/contacts.cpp).
#include <cmath>

#include "fuzz_common.hpp"
#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/contacts.hpp"
#include "sand/aggregate/structure.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sand::fuzz::refuse_only_with_sand_error([&] {
    sand::aggregate::Aggregate agg = sand::aggregate::parse_xyz(sand::fuzz::text_of(data, size), "fuzz.xyz");
    if (!(agg.monomer_radius > 0) || !std::isfinite(agg.monomer_radius)) __builtin_trap();
    for (const auto& p : agg.positions)
      if (!sand::is_finite(p)) __builtin_trap();
    (void)sand::aggregate::touching_components(agg);
    (void)sand::aggregate::snap_near_contacts(agg);
    (void)sand::aggregate::format_xyz(agg);
  });
}
