#include "sand/analysis/hdf5_out.hpp"

#include "sand/recipe/quantities.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "sand/analysis/tables.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/recipe/table.hpp"

#if defined(SAND_HAVE_HDF5)
#include <hdf5.h>
#include <unistd.h>
#endif

namespace sand::analysis {

#if !defined(SAND_HAVE_HDF5)

bool have_hdf5() { return false; }
void write_analysis_hdf5(const std::string& path, const nlohmann::json&, const Analysis&) {
  throw Error("hdf5 '" + path + "': this sand was built without HDF5 (apt-get install libhdf5-dev, then rebuild)");
}
std::size_t write_frames_hdf5(const std::string&, const std::string& path) {
  throw Error("hdf5 '" + path + "': this sand was built without HDF5 (apt-get install libhdf5-dev, then rebuild)");
}

#else

bool have_hdf5() { return true; }

namespace {

namespace fs = std::filesystem;

/// An HDF5 identifier closed by its own close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw Error("HDF5: " + what + " failed");
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  operator hid_t() const { return id_; }  // NOLINT: used as the hid_t it wraps

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw Error("HDF5: " + what + " failed");
}

Handle vlen_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(t, H5T_VARIABLE), "string size");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "string charset");
  return t;
}

void attr_string(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = vlen_string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle a(H5Acreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute " + name);
  const char* p = value.c_str();
  check(H5Awrite(a, type, &p), "attribute " + name);
}

void attr_double(hid_t loc, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Handle a(H5Acreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           "attribute " + name);
  check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), "attribute " + name);
}

/// A dataset at `name` below `loc` (intermediate groups created) of `type` and shape `dims`.
void dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims, const void* data,
             const std::string& units = "") {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "link property list");
  check(H5Pset_create_intermediate_group(lcpl, 1), "intermediate groups");
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose, "space of " + name);
  Handle d(H5Dcreate2(loc, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, "dataset " + name);
  bool empty = false;
  for (const hsize_t n : dims) empty = empty || n == 0;
  if (!empty) check(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
  if (!units.empty()) attr_string(d, "units", units);
}

void doubles(hid_t loc, const std::string& name, const std::vector<double>& x, std::vector<hsize_t> dims,
             const std::string& units = "") {
  dataset(loc, name, H5T_NATIVE_DOUBLE, dims, x.data(), units);
}

void strings(hid_t loc, const std::string& name, const std::vector<std::string>& s) {
  std::vector<const char*> p;
  for (const auto& x : s) p.push_back(x.c_str());
  Handle type = vlen_string_type();
  dataset(loc, name, type, {s.size()}, p.data());
}

void bools(hid_t loc, const std::string& name, const std::vector<std::int8_t>& b) {
  // numpy's bool as h5py writes it: an enum of int8 {FALSE = 0, TRUE = 1}
  Handle type(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose, "bool type");
  const std::int8_t f = 0, t = 1;
  check(H5Tenum_insert(type, "FALSE", &f), "bool type");
  check(H5Tenum_insert(type, "TRUE", &t), "bool type");
  dataset(loc, name, type, {b.size()}, b.data());
}

/// Units of the analysis keys (docs/study.md); keys not listed are written without units.
std::string units_of(std::string_view key) {
  if (key == "velocity") return "cm/s";
  if (key == "F_m_over_m0") return "m0 (monomer masses)";
  if (key == "F") return "1 (mass fraction per ln m)";
  if (key == "b_frac" || key == "b_values") return "1 (b / (R_out,1 + R_out,2)); NaN = averaged over b";
  if (key == "M_G" || key == "sigma_G") return "1 (of the total mass)";
  if (key == "ejected_mass") return "1 (of the projectile mass)";
  if (key == "largest_fraction") return "1 (of the total mass)";
  if (key == "mass_ratio") return "1 (m_projectile / m_target)";
  if (key.starts_with("E_over_") || key == "q" || key == "M_r" || key == "phi_ratio" || key == "phi_axis" ||
      key == "phi_ini")
    return "1";
  if (const auto q = recipe::find_quantity(key)) return fmt::format("{} ({})", recipe::info(*q).unit, recipe::info(*q).description);
  return "";
}

/// One group of points (the "points" or "per_b" list of the JSON): a column per key.
void write_points(hid_t file, const std::string& group, const nlohmann::json& points) {
  Handle g(H5Gcreate2(file, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group " + group);
  attr_string(g, "count", std::to_string(points.size()));
  if (points.empty()) return;
  const std::size_t n = points.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [key, first] : points.front().items()) {
    const std::string u = units_of(key);
    if (first.is_object()) {
      // The bootstrap interval, {quantity: [lo, hi]}: one (n, 2) dataset per quantity in key/.
      for (const auto& [sub, unused] : first.items()) {
        std::vector<double> x(2 * n, nan);
        for (std::size_t i = 0; i < n; ++i) {
          const auto it = points[i].at(key).find(sub);
          if (it == points[i].at(key).end()) continue;
          for (std::size_t k = 0; k < 2; ++k) x[2 * i + k] = (*it)[k].is_number() ? (*it)[k].get<double>() : nan;
        }
        doubles(g, key + "/" + sub, x, {n, 2}, units_of(sub));
      }
    } else if (first.is_array()) {
      std::size_t width = 0;
      for (const auto& p : points) width = std::max(width, p.at(key).size());
      std::vector<double> x(n * width, nan);
      std::vector<std::int64_t> len(n);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& a = points[i].at(key);
        len[i] = static_cast<std::int64_t>(a.size());
        for (std::size_t k = 0; k < a.size(); ++k) x[i * width + k] = a[k].is_number() ? a[k].get<double>() : nan;
      }
      doubles(g, key, x, {n, width}, u);
      dataset(g, key + "_len", H5T_NATIVE_INT64, {n}, len.data());
    } else if (first.is_string() && key != "b_frac") {
      std::vector<std::string> s;
      for (const auto& p : points) s.push_back(p.at(key).is_string() ? p.at(key).get<std::string>() : p.at(key).dump());
      strings(g, key, s);
    } else if (first.is_boolean()) {
      std::vector<std::int8_t> b;
      for (const auto& p : points) b.push_back(p.at(key).get<bool>() ? 1 : 0);
      bools(g, key, b);
    } else if (first.is_number_integer()) {
      std::vector<std::int64_t> v;
      for (const auto& p : points) v.push_back(p.at(key).get<std::int64_t>());
      dataset(g, key, H5T_NATIVE_INT64, {n}, v.data(), u);
    } else {
      std::vector<double> v;
      for (const auto& p : points) v.push_back(p.at(key).is_number() ? p.at(key).get<double>() : nan);
      doubles(g, key, v, {n}, u);
    }
  }
}

std::string scale_name(recipe::AxisScale s) { return s == recipe::AxisScale::log ? "log" : "linear"; }

}  // namespace

void write_analysis_hdf5(const std::string& path, const nlohmann::json& j, const Analysis& a) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our own messages, not the library's stack dumps
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "hdf5: creating '" + path + "'");
  attr_string(file, "format", "sand-analysis 1");
  attr_string(file, "program", j.value("program", nlohmann::json::object()).dump());
  attr_string(file, "inputs", j.value("inputs", nlohmann::json::object()).dump());
  const std::string study = j.contains("inputs") ? j["inputs"].value("study", std::string()) : std::string();
  attr_string(file, "study", study);
  attr_string(file, "units", "cgs: velocity cm/s, masses in m0 (monomer masses) or as fractions; see each dataset's "
                             "units attribute");
  attr_double(file, "collisions", j.value("collisions", 0.0));
  attr_double(file, "duplicates", j.value("duplicates", 0.0));
  write_points(file, "points", j.value("points", nlohmann::json::array()));
  write_points(file, "per_b", j.value("per_b", nlohmann::json::array()));

  // The recipe tables, as write_tables writes them (then read back through the table reader).
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path() /
                       fmt::format("sand-hdf5-{}-{}", ::getpid(), reinterpret_cast<std::uintptr_t>(&a));
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) throw Error("hdf5: cannot create a temporary folder '" + tmp.string() + "': " + ec.message());
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(p, e);
    }
  } cleanup{tmp};
  const auto files = write_tables(a, tmp.string(), table_provenance(j));
  Handle tables(H5Gcreate2(file, "tables", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group tables");
  for (const auto& f : files) {
    const recipe::Table t = recipe::read_table(f);
    std::string rel = fs::relative(fs::path(f), tmp).string();
    if (rel.ends_with(".csv")) rel.resize(rel.size() - 4);
    doubles(tables, rel + "/values", t.values, {t.n_rows(), t.n_cols()}, t.unit);
    doubles(tables, rel + "/rows", t.rows.values, {t.n_rows()}, t.rows.unit);
    doubles(tables, rel + "/cols", t.cols.values, {t.n_cols()}, t.cols.unit);
    Handle g(H5Gopen2(tables, rel.c_str(), H5P_DEFAULT), H5Gclose, "group tables/" + rel);
    attr_string(g, "quantity", t.quantity);
    attr_string(g, "unit", t.unit);
    attr_string(g, "row_axis", t.rows.name);
    attr_string(g, "col_axis", t.cols.name);
    attr_string(g, "row_scale", scale_name(t.rows.scale));
    attr_string(g, "col_scale", scale_name(t.cols.scale));
    for (const auto& [k, v] : t.meta)
      if (H5Aexists(g, k.c_str()) <= 0) attr_string(g, k, v);
  }
}

std::size_t write_frames_hdf5(const std::string& xyz_frames, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::ifstream in(xyz_frames);
  if (!in) throw Error("hdf5: cannot read the frames '" + xyz_frames + "'");
  std::vector<double> time, pos;
  std::vector<std::int64_t> fragment, origin;
  double radius = 0;
  std::size_t n = 0, frames = 0;
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::size_t count = std::stoul(line);
    if (frames == 0) n = count;
    if (count != n) throw Error(fmt::format("{}:{}: frame with {} monomers, the first had {}", xyz_frames, lineno, count, n));
    if (!std::getline(in, line)) throw Error(fmt::format("{}:{}: missing frame header", xyz_frames, lineno));
    ++lineno;
    const auto at = line.find("Time=");
    if (at == std::string::npos) throw Error(fmt::format("{}:{}: frame header without Time=", xyz_frames, lineno));
    time.push_back(std::stod(line.substr(at + 5)));
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::getline(in, line)) throw Error(fmt::format("{}:{}: frame ends early", xyz_frames, lineno));
      ++lineno;
      std::istringstream s(line);
      std::string species;
      double x, y, z, r;
      std::int64_t o, f;
      if (!(s >> species >> x >> y >> z >> r >> o >> f))
        throw Error(fmt::format("{}:{}: expected 'Si x y z radius origin fragment'", xyz_frames, lineno));
      pos.insert(pos.end(), {x, y, z});
      fragment.push_back(f);
      if (frames == 0) {
        origin.push_back(o);
        radius = r;
      }
    }
    ++frames;
  }
  if (frames == 0) throw Error("hdf5: no frames in '" + xyz_frames + "'");
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "hdf5: creating '" + path + "'");
  attr_string(file, "format", "sand-trajectory 1");
  attr_string(file, "program", program_info().dump());
  attr_string(file, "source", xyz_frames);
  attr_string(file, "units", "cgs: time s, positions cm, radius cm");
  attr_double(file, "radius", radius);
  doubles(file, "time", time, {frames}, "s");
  doubles(file, "positions", pos, {frames, n, 3}, "cm");
  dataset(file, "fragment", H5T_NATIVE_INT64, {frames, n}, fragment.data());
  dataset(file, "origin", H5T_NATIVE_INT64, {n}, origin.data());
  return frames;
}

#endif

}  // namespace sand::analysis
