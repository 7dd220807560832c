#pragma once
// Shared by the libFuzzer targets (tests/fuzz/README.md): a parser may refuse its input only with
// sand::Error; any other exception escapes, aborts and is reported as a finding, as are crashes,
// sanitizer reports, hangs (-timeout) and huge allocations (-malloc_limit_mb).
#include <cstddef>
#include <cstdint>
#include <string>

#include "sand/core/error.hpp"

namespace sand::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

template <class F>
int refuse_only_with_sand_error(F&& f) {
  try {
    f();
  } catch (const sand::Error&) {
  }
  return 0;
}

}  // namespace sand::fuzz
