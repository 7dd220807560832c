#pragma once
/// \file checks.hpp
/// Checks for the numeric options of the subcommands (limits in docs/cli-limits.md).
///
/// CLI11 2.1 (Debian 12) reads integers with strtoull/strtoll in base 0: "-1" wraps to 2^64 - 1
/// for an unsigned option, "010" is octal 8 and "0x10" is 16, and CLI::Range lets NaN through.
/// These validators run on the text before CLI11 converts it: they accept decimal numbers only,
/// check the sign and the range, and hand CLI11 the canonical decimal text (so "010" is 10).
/// A failed check is a one-line CLI::ValidationError "--option: ... got 'TEXT'". Attach the
/// integer ones with ->transform() (CLI11's ->check() hands the validator a copy of the text).
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace sand::cli {

/// A decimal integer in [lo, hi] (no base prefixes; leading zeros are decimal).
[[nodiscard]] CLI::Validator integer_in(std::int64_t lo, std::uint64_t hi);
/// Any seed: a decimal integer in [0, 2^64 - 1].
[[nodiscard]] CLI::Validator seed_value();
/// A finite decimal number in [lo, hi] (in (lo, hi] when open_lo, in [lo, hi) when open_hi).
[[nodiscard]] CLI::Validator real_in(double lo, double hi, bool open_lo = false, bool open_hi = false);

/// The same from a library's limit (a value with lo and hi, e.g. analysis::limits), so that the
/// command line checks what the library checks.
template <class Limit>
[[nodiscard]] CLI::Validator integer_in(const Limit& limit) {
  return integer_in(static_cast<std::int64_t>(limit.lo), static_cast<std::uint64_t>(limit.hi));
}
template <class Limit>
[[nodiscard]] CLI::Validator real_in(const Limit& limit) {
  return real_in(limit.lo, limit.hi);
}

/// Throws sand::Error "OPTION must be ...: got 'TEXT'" unless lo < x <= hi (x already in cgs).
void require_positive(double x, const char* option, const std::string& text);
/// Throws unless 0 <= x (finite).
void require_non_negative(double x, const char* option, const std::string& text);

}  // namespace sand::cli
