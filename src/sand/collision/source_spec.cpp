#include "sand/collision/source_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sand/core/error.hpp"
#include "sand/core/units.hpp"

namespace sand::collision {

AggregateSource parse_source(const std::string& text) {
  AggregateSource s;
  const auto colon = text.find(':');
  if (colon == std::string::npos || std::filesystem::exists(text)) {
    if (!std::filesystem::exists(text)) throw Error("aggregate file '" + text + "' does not exist");
    s.file = text;
    return s;
  }
  s.generator.method = text.substr(0, colon);
  s.generator.seed = 0;
  const auto methods = aggregate::generator_methods();
  if (std::find(methods.begin(), methods.end(), s.generator.method) == methods.end()) {
    throw Error("aggregate '" + text + "': unknown generator '" + s.generator.method + "'");
  }
  std::string rest = text.substr(colon + 1);
  std::size_t pos = 0;
  while (pos < rest.size()) {
    std::size_t end = rest.find(',', pos);
    if (end == std::string::npos) end = rest.size();
    const std::string item = rest.substr(pos, end - pos);
    pos = end + 1;
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw Error("aggregate '" + text + "': expected key=value, got '" + item + "'");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const std::string what = "aggregate '" + text + "' key " + key;
    const double x = units::parse(value, units::Dimension::dimensionless, what);
    if (key == "n") {
      // The limit of the generators (generate.cpp); it also keeps the cast below defined.
      if (x < 1 || x > 1e7 || x != std::floor(x))
        throw Error(what + ": must be an integer in [1, 1e7], got " + value);
      s.generator.n = static_cast<std::size_t>(x);
    } else if (key == "df") {
      s.generator.df = x;
    } else if (key == "kf") {
      s.generator.kf = x;
    } else if (key == "seed") {
      // Read as a double: whole numbers up to 2^53 are exact.
      if (x < 0 || x > 9007199254740992.0 || x != std::floor(x))
        throw Error(what + ": must be an integer in [0, 2^53], got " + value);
      s.generator.seed = static_cast<std::uint64_t>(x);
    } else {
      throw Error("aggregate '" + text + "': unknown key '" + key + "' (known: n, df, kf, seed)");
    }
  }
  return s;
}

}  // namespace sand::collision
