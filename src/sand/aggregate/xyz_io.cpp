// Extended XYZ reader and writer for aggregates (format: docs/file-format.md).
//
//   line 1      N (number of monomers, > 0)
//   line 2      key=value pairs; Properties=species:S:1:pos:R:3:radius:R:1 and units=cm are required
//               by this writer; the reader accepts any column order that includes pos:R:3 and
//               radius:R:1, units cm|mm|um|nm|m (missing: cm)
//   lines 3..   one monomer per line, columns as declared in Properties
//
// Every error names FILE:LINE and the reason; nothing malformed is accepted silently.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "sand/aggregate/aggregate.hpp"
#include "sand/core/cell_grid.hpp"
#include "sand/core/error.hpp"
#include "sand/core/units.hpp"

namespace sand::aggregate {
namespace {

constexpr double kMinRadius = 1e-10;  // [cm], 1e-3 nm
constexpr double kMaxRadius = 1e5;    // [cm]
constexpr double kMaxCentre = 1e9;    // [monomer radii]

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& why) {
  throw Error(fmt::format("{}:{}: {}", name, line, why));
}

void split_ws(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  split_ws(s, out);
  return out;
}

/// key=value pairs of the comment line; values may be double-quoted (backslash escapes \" and \\).
std::vector<std::pair<std::string, std::string>> parse_header(std::string_view s, const std::string& name) {
  std::vector<std::pair<std::string, std::string>> kv;
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && s[j] != '=' && s[j] != ' ' && s[j] != '\t') ++j;
    std::string key(s.substr(i, j - i));
    if (j >= s.size() || s[j] != '=') fail(name, 2, fmt::format("header entry '{}' is not key=value", key));
    ++j;
    std::string value;
    if (j < s.size() && s[j] == '"') {
      ++j;
      bool closed = false;
      while (j < s.size()) {
        if (s[j] == '\\' && j + 1 < s.size()) { value += s[j + 1]; j += 2; continue; }
        if (s[j] == '"') { closed = true; ++j; break; }
        value += s[j++];
      }
      if (!closed) fail(name, 2, fmt::format("header value of '{}' has no closing quote", key));
    } else {
      const std::size_t k = j;
      while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
      value = std::string(s.substr(k, j - k));
    }
    kv.emplace_back(std::move(key), std::move(value));
    i = j;
  }
  return kv;
}

bool parse_double(std::string_view tok, double& out) {
  // The common token (a plain decimal): from_chars, without strtod's locale and copy (a 1e5-
  // monomer file has 3e5 of them). Anything it does not take whole and cleanly (a leading '+',
  // hex, out of range, a subnormal result) goes to strtod below, whose verdict is the rule.
  {
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
    if (ec == std::errc{} && end == tok.data() + tok.size() && !tok.empty() &&
        std::fpclassify(out) != FP_SUBNORMAL)
      return true;
  }
  // strtod needs a terminated string: a stack copy for the usual short token
  char small[64];
  std::string large;
  const char* t = small;
  if (tok.size() < sizeof small) {
    std::copy(tok.begin(), tok.end(), small);
    small[tok.size()] = '\0';
  } else {
    large.assign(tok);
    t = large.c_str();
  }
  char* end = nullptr;
  errno = 0;
  out = std::strtod(t, &end);
  return end == t + tok.size() && !tok.empty() && errno != ERANGE;
}

nlohmann::json header_value(const std::string& v) {
  double d = 0;
  if (parse_double(v, d) && std::isfinite(d)) {
    if (v.find_first_of(".eE") == std::string::npos && std::abs(d) < 9e15) return static_cast<std::int64_t>(d);
    return d;
  }
  if (v == "T" || v == "true") return true;
  if (v == "F" || v == "false") return false;
  return v;
}

std::string quote(const std::string& v) {
  if (!v.empty() && v.find_first_of(" \t\"\\=") == std::string::npos) return v;
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n' || c == '\r') c = ' ';
    out += c;
  }
  return out + "\"";
}

std::string header_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "T" : "F";
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number()) return fmt::format("{:.17g}", v.get<double>());
  if (v.is_array() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); })) {
    std::string s;
    for (const auto& e : v) {
      if (!s.empty()) s += ' ';
      s += fmt::format("{:.17g}", e.template get<double>());
    }
    return s;
  }
  return v.dump();  // nested values: compact JSON, quoted by quote()
}

double unit_scale(const std::string& u, const std::string& name) {
  // The program's unit table (core/units.hpp), plus the format's lower-case "a" for angstrom.
  if (const auto s = units::unit_to_cgs(u == "a" ? std::string("angstrom") : u, units::Dimension::length)) return *s;
  fail(name, 2, fmt::format("unknown units '{}' (expected cm, mm, um, nm, m or angstrom)", u));
}

}  // namespace

Vec3 centre_of_mass(const Aggregate& agg) {
  Vec3 c{};
  for (const auto& p : agg.positions) c += p;
  return agg.positions.empty() ? c : c / static_cast<double>(agg.positions.size());
}

Aggregate parse_xyz(const std::string& text, const std::string& name, const ReadOptions& opt) {
  std::vector<std::string_view> lines;
  {
    std::string_view s(text);
    std::size_t i = 0;
    while (i <= s.size()) {
      const std::size_t j = s.find('\n', i);
      if (j == std::string_view::npos) {
        if (i < s.size()) lines.push_back(s.substr(i));
        break;
      }
      lines.push_back(s.substr(i, j - i));
      i = j + 1;
    }
  }
  if (lines.empty()) fail(name, 1, "empty file (expected the number of monomers)");
  const auto first = split_ws(lines[0]);
  if (first.size() != 1) fail(name, 1, fmt::format("expected one integer (number of monomers), got '{}'", lines[0]));
  const std::string ntext(first[0]);
  if (ntext.find_first_not_of("0123456789") != std::string::npos)
    fail(name, 1, fmt::format("number of monomers '{}' is not a non-negative integer", ntext));
  if (ntext.size() > 12) fail(name, 1, fmt::format("number of monomers '{}' is too large", ntext));
  const std::size_t n = std::stoull(ntext);
  if (n == 0) fail(name, 1, "zero monomers: an aggregate needs at least one");
  if (lines.size() < 2) fail(name, 2, "missing the header line (Properties=... units=...)");

  Aggregate agg;
  agg.info = nlohmann::json::object();
  std::string properties, units = "cm";
  for (auto& [k, v] : parse_header(lines[1], name)) {
    std::string lower = k;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == "properties") properties = v;
    else if (lower == "units") units = v;
    else agg.info[k] = header_value(v);
  }
  if (properties.empty()) fail(name, 2, "header has no Properties=... (need pos:R:3 and radius:R:1)");
  const double scale = unit_scale(units, name);

  // Properties: name:type:count triples -> column of x and of the radius.
  std::size_t columns = 0, col_pos = SIZE_MAX, col_radius = SIZE_MAX;
  {
    std::vector<std::string> f;
    std::stringstream ss(properties);
    for (std::string item; std::getline(ss, item, ':');) f.push_back(item);
    if (f.size() % 3 != 0) fail(name, 2, fmt::format("Properties '{}' is not a list of name:type:count", properties));
    for (std::size_t i = 0; i < f.size(); i += 3) {
      std::string pname = f[i];
      std::transform(pname.begin(), pname.end(), pname.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      const std::string& type = f[i + 1];
      int count = 0;
      try { count = std::stoi(f[i + 2]); } catch (...) { count = 0; }
      if (count < 1 || (type != "S" && type != "R" && type != "I" && type != "L"))
        fail(name, 2, fmt::format("Properties entry '{}:{}:{}' is malformed", f[i], type, f[i + 2]));
      if (pname == "pos") {
        if (type != "R" || count != 3) fail(name, 2, "Properties: pos must be pos:R:3");
        col_pos = columns;
      } else if (pname == "radius") {
        if (type != "R" || count != 1) fail(name, 2, "Properties: radius must be radius:R:1");
        col_radius = columns;
      }
      columns += static_cast<std::size_t>(count);
    }
    if (col_pos == SIZE_MAX) fail(name, 2, fmt::format("Properties '{}' has no pos:R:3", properties));
    if (col_radius == SIZE_MAX) fail(name, 2, fmt::format("Properties '{}' has no radius:R:1", properties));
  }

  if (lines.size() < n + 2)
    fail(name, lines.size() + 1, fmt::format("file ends after {} of {} monomer lines", lines.size() - 2, n));
  agg.positions.reserve(n);
  double radius = 0;
  std::vector<std::string_view> tok;  // one line's tokens, the buffer reused
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lineno = i + 3;
    split_ws(lines[i + 2], tok);
    if (tok.size() != columns)
      fail(name, lineno, fmt::format("expected {} columns (Properties={}), got {}", columns, properties, tok.size()));
    double v[4];
    const std::size_t cols[4] = {col_pos, col_pos + 1, col_pos + 2, col_radius};
    for (int c = 0; c < 4; ++c) {
      if (!parse_double(tok[cols[c]], v[c]))
        fail(name, lineno, fmt::format("column {} '{}' is not a number", cols[c] + 1, tok[cols[c]]));
      if (!std::isfinite(v[c])) fail(name, lineno, fmt::format("column {} is '{}' (not finite)", cols[c] + 1, tok[cols[c]]));
    }
    if (v[3] <= 0) fail(name, lineno, fmt::format("radius {} is not positive", tok[col_radius]));
    const double r = v[3] * scale;
    // The neighbour grid (cell 2a) indexes cells with 64-bit integers: a radius near 0 or a
    // centre ~1e300 radii out would overflow it (undefined behaviour), and neither is an aggregate.
    if (!(r >= kMinRadius && r <= kMaxRadius))
      fail(name, lineno, fmt::format("radius {} is outside [{:g}, {:g}] cm", tok[col_radius], kMinRadius, kMaxRadius));
    for (int c = 0; c < 3; ++c)
      if (!(std::abs(v[c] * scale) <= kMaxCentre * r))
        fail(name, lineno, fmt::format("column {} '{}' is more than {:g} monomer radii from the origin", cols[c] + 1,
                                       tok[cols[c]], kMaxCentre));
    if (i == 0) radius = r;
    else if (std::abs(r - radius) > 1e-9 * radius)
      fail(name, lineno, fmt::format("radius {} differs from the first monomer's {} (equal monomers only)", tok[col_radius],
                                     radius / scale));
    agg.positions.push_back(Vec3{v[0], v[1], v[2]} * scale);
  }
  for (std::size_t l = n + 2; l < lines.size(); ++l)
    if (!split_ws(lines[l]).empty())
      fail(name, l + 1, fmt::format("unexpected content after the {} monomer lines (one frame per file)", n));
  agg.monomer_radius = radius;

  // Overlaps and duplicates: every pair closer than 2a (1 - max_overlap).
  CellGrid grid(2.0 * radius);
  grid.reserve(n);
  const double dup2 = std::pow(opt.duplicate_distance * radius, 2);
  const double min_d = 2.0 * radius * (1.0 - opt.max_overlap);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3 p = agg.positions[i];
    grid.for_each_near(p, [&](std::uint32_t j) {
      const double d2 = norm2(p - agg.positions[j]);
      if (d2 <= dup2)
        fail(name, i + 3, fmt::format("monomer {} duplicates monomer {} (line {}): same centre", i + 1, j + 1, j + 3));
      if (d2 < min_d * min_d)
        fail(name, i + 3,
             fmt::format("monomer {} overlaps monomer {} (line {}): centre distance {:.6g} < 2a = {:.6g} by more than {:g} of 2a",
                         i + 1, j + 1, j + 3, std::sqrt(d2) / scale, 2 * radius / scale, opt.max_overlap));
    });
    grid.insert(i, p);
  }
  return agg;
}

Aggregate read_xyz(const std::string& path, const ReadOptions& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open aggregate file", path));
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {  // one read into a buffer of the file's size (a pipe or FIFO falls back below)
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), size);
    text.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    in.clear();
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  return parse_xyz(text, path, opt);
}

Aggregate read_xyz(const std::string& path) { return read_xyz(path, ReadOptions{}); }

std::string format_xyz(const Aggregate& agg) {
  if (agg.positions.empty()) throw Error("write_xyz: the aggregate has zero monomers");
  if (!(agg.monomer_radius > 0)) throw Error(fmt::format("write_xyz: monomer radius {} is not positive", agg.monomer_radius));
  std::string out = fmt::format("{}\nProperties=species:S:1:pos:R:3:radius:R:1 units=cm", agg.positions.size());
  if (agg.info.is_object())
    for (const auto& [k, v] : agg.info.items()) {
      std::string key = k;
      std::replace_if(key.begin(), key.end(), [](char c) { return c == ' ' || c == '=' || c == '"' || c == '\t'; }, '_');
      if (key == "properties" || key == "Properties" || key == "units") continue;
      out += " " + key + "=" + quote(header_text(v));
    }
  out += '\n';
  for (const auto& p : agg.positions) {
    if (!is_finite(p)) throw Error("write_xyz: a monomer position is not finite");
    out += fmt::format("Si {:.17g} {:.17g} {:.17g} {:.17g}\n", p.x, p.y, p.z, agg.monomer_radius);
  }
  return out;
}

void write_xyz(const std::string& path, const Aggregate& agg) {
  const std::string text = format_xyz(agg);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(fmt::format("{}: cannot open for writing", path));
  out << text;
  if (!out) throw Error(fmt::format("{}: write failed", path));
}

}  // namespace sand::aggregate
