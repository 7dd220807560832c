#include "sand/cli/checks.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "sand/core/error.hpp"

namespace sand::cli {
namespace {

std::string bound_text(double x) {
  if (x == std::numeric_limits<double>::max()) return "inf";
  return fmt::format("{:g}", x);
}

}  // namespace

CLI::Validator integer_in(std::int64_t lo, std::uint64_t hi) {
  const std::string desc = fmt::format("INT in [{}, {}]", lo, hi);
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const std::string expect = fmt::format("expected a decimal integer in [{}, {}], got '{}'", lo, hi, text);
        std::size_t k = 0;
        bool negative = false;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) negative = text[k++] == '-';
        if (k == text.size() || text.size() > 40) return expect;
        for (std::size_t i = k; i < text.size(); ++i)
          if (text[i] < '0' || text[i] > '9') return expect;
        std::uint64_t mag = 0;
        const auto [end, ec] = std::from_chars(text.data() + k, text.data() + text.size(), mag, 10);
        if (ec != std::errc() || end != text.data() + text.size()) return expect;  // too large for 64 bits
        if (mag == 0) negative = false;
        bool ok = false;
        if (negative) {
          ok = lo < 0 && mag <= static_cast<std::uint64_t>(-(lo + 1)) + 1;
        } else {
          ok = mag <= hi && (lo <= 0 || mag >= static_cast<std::uint64_t>(lo));
        }
        if (!ok) return expect;
        text = (negative ? "-" : "") + std::to_string(mag);  // canonical decimal: CLI11 reads no octal or hex
        return {};
      },
      desc);
}

CLI::Validator seed_value() { return integer_in(0, std::numeric_limits<std::uint64_t>::max()); }

CLI::Validator real_in(double lo, double hi, bool open_lo, bool open_hi) {
  const std::string range = fmt::format("{}{}, {}{}", open_lo ? "(" : "[", bound_text(lo), bound_text(hi), open_hi ? ")" : "]");
  return CLI::Validator(
      [lo, hi, open_lo, open_hi, range](std::string& text) -> std::string {
        const std::string expect = fmt::format("expected a finite number in {}, got '{}'", range, text);
        // Decimal only: digits, sign, point, exponent. Refuses nan, inf and hex floats.
        if (text.empty() || text.size() > 64) return expect;
        for (char c : text)
          if (!((c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E')) return expect;
        const char* first = text.data() + (text[0] == '+' ? 1 : 0);  // from_chars takes no '+'
        double x = 0;
        const auto [end, ec] = std::from_chars(first, text.data() + text.size(), x, std::chars_format::general);
        if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) return expect;
        const bool ok = (open_lo ? x > lo : x >= lo) && (open_hi ? x < hi : x <= hi);
        if (!ok) return expect;
        return {};
      },
      "NUMBER in " + range);
}

void require_positive(double x, const char* option, const std::string& text) {
  if (!std::isfinite(x) || !(x > 0)) throw Error(fmt::format("{}: must be positive and finite, got '{}'", option, text));
}

void require_non_negative(double x, const char* option, const std::string& text) {
  if (!std::isfinite(x) || !(x >= 0)) throw Error(fmt::format("{}: must be >= 0 and finite, got '{}'", option, text));
}

}  // namespace sand::cli
