// libFuzzer target: the material TOML (sand::Material::from_toml_string) and the derived constants
// of what it accepts.
#include "fuzz_common.hpp"
#include "sand/core/material.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sand::fuzz::refuse_only_with_sand_error([&] {
    const sand::Material m = sand::Material::from_toml_string(sand::fuzz::text_of(data, size), "fuzz.toml");
    (void)sand::derive(m);
  });
}
