// The collision recipe of Paszun & Dominik 2009 on numpy arrays, bound into a module (sand._sand.recipe,
// which sand.recipe wraps, and the compatibility module sand_recipe).
// Every call takes arrays (or scalars; they broadcast like numpy) and returns arrays, so a
// coagulation code evaluates a whole kernel grid in one call. Units are cgs (g, cm/s).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/rng.hpp"
#include "sand/recipe/recipe.hpp"
#include "sand/recipe/table.hpp"
#include "bindings.hpp"

namespace py = pybind11;
namespace sr = sand::recipe;

namespace {

using darray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The five inputs broadcast to one shape, as contiguous double arrays.
struct Inputs {
  std::vector<darray> a;
  std::vector<py::ssize_t> shape;
  py::ssize_t n = 0;
};

Inputs broadcast(const std::vector<py::object>& xs) {
  py::object np = py::module_::import("numpy");
  py::tuple b = np.attr("broadcast_arrays")(*py::tuple(py::cast(xs)));
  Inputs in;
  for (auto item : b) in.a.push_back(darray::ensure(np.attr("ascontiguousarray")(item, "float64")));
  for (py::ssize_t k = 0; k < in.a[0].ndim(); ++k) in.shape.push_back(in.a[0].shape(k));
  in.n = in.a[0].size();
  return in;
}

/// The seed's tables when none are named: the package's sand.recipe.table_dir() ($SAND_RECIPE_TABLES,
/// else the copy installed with the package, else the source tree's), the same folder for
/// sand.recipe and sand_recipe; the library's default where the package cannot be imported.
std::string default_tables() {
  try {
    return py::module_::import("sand.recipe").attr("table_dir")().cast<std::string>();
  } catch (const py::error_already_set&) {
    return sr::default_table_dir();
  }
}

class PyRecipe {
 public:
  PyRecipe(const std::string& material, const std::string& tables, const std::string& branch)
      : r_(sand::Material::resolve(material), tables.empty() ? default_tables() : tables,
           sr::parse_branch_rule(branch, "branch")) {}

  py::dict evaluate(py::object m1, py::object m2, py::object phi1, py::object phi2, py::object v) const {
    Inputs in = broadcast({m1, m2, phi1, phi2, v});
    const double* p[5];
    for (int k = 0; k < 5; ++k) p[k] = in.a[k].data();
    static const char* names[] = {"E",     "E_over_Eroll", "E_over_N_Ebr", "E_over_N_Eroll", "E_over_Nmu_Ebr",
                                  "phi_mean", "mass_ratio", "q",   "M_r",  "M_G", "sigma_G", "phi_ratio",
                                  "phi_large", "ejected_mass", "ejected_over_projectile"};
    constexpr int nd = 15;
    std::vector<darray> out;
    std::vector<double*> o(nd);
    for (int k = 0; k < nd; ++k) {
      out.emplace_back(in.shape);
      o[k] = out.back().mutable_data();
    }
    py::array_t<std::int8_t> branch(in.shape);
    py::array_t<bool> in_domain(in.shape);
    std::int8_t* br = branch.mutable_data();
    bool* dom = in_domain.mutable_data();
    const py::ssize_t n = in.n;
    // The registered quantities beyond the seed's keys above (NaN where the branch has no table).
    std::vector<std::size_t> extra;
    for (const auto& q : sr::kQuantities)
      if (q.id > sr::Quantity::ejected_mass) extra.push_back(sr::index(q.id));
    std::vector<darray> out_extra;
    std::vector<double*> oe;
    for (std::size_t k = 0; k < extra.size(); ++k) {
      out_extra.emplace_back(in.shape);
      oe.push_back(out_extra.back().mutable_data());
    }
    {
      py::gil_scoped_release nogil;
      for (py::ssize_t i = 0; i < n; ++i) {
        const sr::Collision c{p[0][i], p[1][i], p[2][i], p[3][i], p[4][i]};
        try {
          r_.check(c);
        } catch (const sand::Error& e) {
          throw sand::Error(fmt::format("element {}: {}", i, e.what()));
        }
        const sr::Outcome r = r_.evaluate_unchecked(c);
        const auto& e = r.energies;
        o[0][i] = e.E;
        o[1][i] = e.E_over_Eroll;
        o[2][i] = e.E_over_N_Ebr;
        o[3][i] = e.E_over_N_Eroll;
        o[4][i] = e.E_over_Nmu_Ebr;
        o[5][i] = r.phi_mean;
        o[6][i] = r.mass_ratio;
        o[7][i] = r.q;
        o[8][i] = r.M_r;
        o[9][i] = r.M_G;
        o[10][i] = r.sigma_G;
        o[11][i] = r.phi_ratio;
        o[12][i] = r.phi_large;
        o[13][i] = r.ejected_mass;
        o[14][i] = r.ejected_over_projectile;
        br[i] = static_cast<std::int8_t>(r.branch);
        dom[i] = r.in_domain;
        for (std::size_t k = 0; k < extra.size(); ++k) oe[k][i] = r.quantities[extra[k]];
      }
    }
    py::dict d;
    d["branch"] = branch;
    d["in_domain"] = in_domain;
    for (int k = 0; k < nd; ++k) d[names[k]] = out[k];
    for (std::size_t k = 0; k < extra.size(); ++k) d[py::str(std::string(sr::kQuantities[extra[k]].name))] = out_extra[k];
    return d;
  }

  /// Mass [g] in each bin of the grid with the given edges, per collision: shape (..., n_bins).
  darray bin_masses(py::object m1, py::object m2, py::object phi1, py::object phi2, py::object v,
                    const darray& edges) const {
    Inputs in = broadcast({m1, m2, phi1, phi2, v});
    if (edges.ndim() != 1 || edges.size() < 2) throw sand::Error("edges must be a 1-d array of at least 2 values");
    const double* e = edges.data();
    const std::size_t ne = static_cast<std::size_t>(edges.size());
    for (std::size_t k = 0; k < ne; ++k)
      if (!std::isfinite(e[k]) || (k > 0 && !(e[k] > e[k - 1])))
        throw sand::Error(fmt::format("edges must be finite and strictly increasing (value {})", k));
    std::vector<py::ssize_t> shape = in.shape;
    shape.push_back(static_cast<py::ssize_t>(ne - 1));
    darray out(shape);
    double* po = out.mutable_data();
    const double* p[5];
    for (int k = 0; k < 5; ++k) p[k] = in.a[k].data();
    {
      py::gil_scoped_release nogil;
      for (py::ssize_t i = 0; i < in.n; ++i) {
        const sr::Collision c{p[0][i], p[1][i], p[2][i], p[3][i], p[4][i]};
        try {
          r_.check(c);
        } catch (const sand::Error& x) {
          throw sand::Error(fmt::format("element {}: {}", i, x.what()));
        }
        sr::bin_masses(r_.evaluate_unchecked(c).distribution, e, ne, po + static_cast<std::size_t>(i) * (ne - 1));
      }
    }
    return out;
  }

  /// Kernel on a grid of bin centres: (K[n,n,n] in g, branch[n,n], in_domain[n,n]).
  py::tuple kernel(const darray& centres, py::object phi, py::object v) const {
    if (centres.ndim() != 1) throw sand::Error("m_grid must be a 1-d array of bin centres");
    const std::size_t n = static_cast<std::size_t>(centres.size());
    std::vector<double> c(centres.data(), centres.data() + n);
    darray ph = darray::ensure(py::module_::import("numpy").attr("ravel")(phi));
    darray vv = darray::ensure(py::module_::import("numpy").attr("ravel")(v));
    std::vector<double> phis(ph.data(), ph.data() + ph.size()), vs(vv.data(), vv.data() + vv.size());
    sr::Kernel K;
    {
      py::gil_scoped_release nogil;
      K = sr::kernel(r_, c, phis, vs);
    }
    const auto sn = static_cast<py::ssize_t>(n);
    darray mass({sn, sn, sn});
    std::copy(K.mass.begin(), K.mass.end(), mass.mutable_data());
    py::array_t<std::int8_t> branch({sn, sn});
    std::copy(K.branch.begin(), K.branch.end(), branch.mutable_data());
    py::array_t<bool> dom({sn, sn});
    for (std::size_t k = 0; k < n * n; ++k) dom.mutable_data()[k] = K.in_domain[k] != 0;
    return py::make_tuple(mass, branch, dom);
  }

  /// Fragments of one collision: dict of arrays monomers (int64), phi, component (int8).
  py::dict sample(double m1, double m2, double phi1, double phi2, double v, std::uint64_t seed) const {
    const sr::Outcome o = r_.evaluate({m1, m2, phi1, phi2, v});
    const auto f = r_.sample(o, seed);
    const auto n = static_cast<py::ssize_t>(f.size());
    py::array_t<std::int64_t> k(n);
    darray phi(n);
    py::array_t<std::int8_t> comp(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      k.mutable_data()[i] = f[static_cast<std::size_t>(i)].monomers;
      phi.mutable_data()[i] = f[static_cast<std::size_t>(i)].phi;
      comp.mutable_data()[i] = static_cast<std::int8_t>(f[static_cast<std::size_t>(i)].component);
    }
    py::dict d;
    d["monomers"] = k;
    d["phi"] = phi;
    d["component"] = comp;
    d["branch"] = std::string(sr::branch_name(o.branch));
    return d;
  }

  /// Fragments of many collisions (inputs broadcast), collision k drawn with seed + k, in one
  /// call with the GIL released: flat arrays collision, monomers, phi, component; branch per
  /// collision.
  py::dict sample_many(py::object m1, py::object m2, py::object phi1, py::object phi2, py::object v,
                       std::uint64_t seed) const {
    Inputs in = broadcast({m1, m2, phi1, phi2, v});
    const double* p[5];
    for (int k = 0; k < 5; ++k) p[k] = in.a[k].data();
    std::vector<std::int64_t> coll, mono;
    std::vector<double> phi;
    std::vector<std::int8_t> comp;
    py::array_t<std::int8_t> branch(in.shape);
    std::int8_t* br = branch.mutable_data();
    {
      py::gil_scoped_release nogil;
      for (py::ssize_t i = 0; i < in.n; ++i) {
        const sr::Collision c{p[0][i], p[1][i], p[2][i], p[3][i], p[4][i]};
        try {
          r_.check(c);
        } catch (const sand::Error& e) {
          throw sand::Error(fmt::format("element {}: {}", i, e.what()));
        }
        const sr::Outcome o = r_.evaluate_unchecked(c);
        br[i] = static_cast<std::int8_t>(o.branch);
        for (const auto& f : r_.sample(o, seed + static_cast<std::uint64_t>(i))) {
          coll.push_back(static_cast<std::int64_t>(i));
          mono.push_back(f.monomers);
          phi.push_back(f.phi);
          comp.push_back(static_cast<std::int8_t>(f.component));
        }
      }
    }
    const auto n = static_cast<py::ssize_t>(mono.size());
    py::dict d;
    d["collision"] = py::array_t<std::int64_t>(n, coll.data());
    d["monomers"] = py::array_t<std::int64_t>(n, mono.data());
    d["phi"] = darray(n, phi.data());
    d["component"] = py::array_t<std::int8_t>(n, comp.data());
    d["branch"] = branch;
    return d;
  }

  [[nodiscard]] const sr::Recipe& recipe() const { return r_; }

 private:
  sr::Recipe r_;
};

py::dict table_to_dict(const sr::Table& t) {
  py::dict d;
  d["quantity"] = t.quantity;
  d["unit"] = t.unit;
  d["row_axis"] = t.rows.name;
  d["row_scale"] = t.rows.scale == sr::AxisScale::log ? "log" : "linear";
  d["row_tolerance"] = t.rows.tolerance;
  d["col_axis"] = t.cols.name;
  d["col_scale"] = t.cols.scale == sr::AxisScale::log ? "log" : "linear";
  d["rows"] = darray(static_cast<py::ssize_t>(t.n_rows()), t.rows.values.data());
  d["cols"] = darray(static_cast<py::ssize_t>(t.n_cols()), t.cols.values.data());
  // Outer axes (format 2) lead the shape of values: (outer_1, ..., outer_k, rows, cols).
  std::vector<py::ssize_t> shape;
  py::list outer;
  for (const auto& a : t.outer) {
    py::dict ad;
    ad["name"] = a.name;
    ad["unit"] = a.unit;
    ad["scale"] = a.scale == sr::AxisScale::log ? "log" : "linear";
    ad["values"] = darray(static_cast<py::ssize_t>(a.values.size()), a.values.data());
    outer.append(ad);
    shape.push_back(static_cast<py::ssize_t>(a.values.size()));
  }
  d["outer"] = outer;
  shape.push_back(static_cast<py::ssize_t>(t.n_rows()));
  shape.push_back(static_cast<py::ssize_t>(t.n_cols()));
  darray v(shape);
  std::copy(t.values.begin(), t.values.end(), v.mutable_data());
  d["values"] = v;
  py::dict meta;
  for (const auto& [k, val] : t.meta) meta[py::str(k)] = val;
  d["meta"] = meta;
  return d;
}

sr::AxisScale scale_of(const std::string& s, const char* what) {
  if (s == "log") return sr::AxisScale::log;
  if (s == "linear") return sr::AxisScale::linear;
  throw sand::Error(fmt::format("{} must be 'log' or 'linear', got '{}'", what, s));
}

}  // namespace

void bind_recipe(py::module_& m) {
  m.doc() =
      "The collision recipe of Paszun & Dominik 2009 (A&A 507, 1023) on numpy arrays (cgs: g, cm/s).\n"
      "Slopes: the recipe's q is the slope of F(m) = f(m) m^2 = dM/dln m ~ m^q; the number density\n"
      "per unit mass is f(m) ~ m^(q-2) (DustPy-style n(m) ~ m^gamma: gamma = q - 2). See docs/recipe.md.";
  m.attr("BRANCHES") = py::make_tuple("hit-and-stick", "local", "global", "mass-ratio");
  {
    py::list qs;
    for (const auto& q : sr::kQuantities) {
      py::dict d;
      d["name"] = std::string(q.name);
      d["unit"] = std::string(q.unit);
      d["axis"] = std::string(q.axis);
      d["description"] = std::string(q.description);
      d["seed"] = q.seed;
      qs.append(d);
    }
    m.attr("QUANTITIES") = py::tuple(qs);
  }
  m.attr("TABLE_NAMES") = py::cast(std::vector<std::string>(sr::kTableNames.begin(), sr::kTableNames.end()));

  py::class_<PyRecipe>(m, "Recipe")
      .def(py::init<const std::string&, const std::string&, const std::string&>(), py::arg("material") = "quartz",
           py::arg("tables") = "", py::arg("branch") = "auto",
           "material: 'quartz' (the seed's), 'ice' or a material .toml file; tables: directory with the seven "
           "tables (default: the seed's, data/recipe) and, optionally, its mass-ratio/ folder; branch: 'auto' "
           "(the mass-ratio tables where they cover the ratio) or 'seed' (the seed's rule always)")
      .def_property_readonly("mass_ratio_range", [](const PyRecipe& r) -> py::object {
            const auto& t = r.recipe().ratio_tables();
            if (!t.usable() || r.recipe().branch_rule() != sr::BranchRule::automatic) return py::none();
            return py::make_tuple(t.ratio_min, t.ratio_max);
          }, "(min, max) m_small/m_large the mass-ratio tables cover, or None when they are not used")
      .def("evaluate", &PyRecipe::evaluate, py::arg("m1"), py::arg("m2"), py::arg("phi1"), py::arg("phi2"),
           py::arg("v"),
           "Broadcasts the inputs; returns a dict of arrays: branch (0 hit-and-stick, 1 local, 2 global, 3 mass-ratio), "
           "in_domain, E, E_over_Eroll, E_over_N_Ebr, E_over_N_Eroll, E_over_Nmu_Ebr, phi_mean, mass_ratio, q, "
           "M_r, M_G, sigma_G, phi_ratio, phi_large, ejected_mass, ejected_over_projectile, and every other "
           "quantity of QUANTITIES (NaN where the branch has no table for it)")
      .def("bin_masses", &PyRecipe::bin_masses, py::arg("m1"), py::arg("m2"), py::arg("phi1"), py::arg("phi2"),
           py::arg("v"), py::arg("edges"), "mass [g] of the outcome in each bin between edges: shape (..., len(edges)-1)")
      .def("kernel", &PyRecipe::kernel, py::arg("m_grid"), py::arg("phi"), py::arg("v"),
           "(K, branch, in_domain) on log-spaced bin centres m_grid: K[i,j,k] = mass [g] in bin k from one "
           "collision of m_i with m_j; phi: scalar or one per bin; v: scalar or n x n [cm/s]")
      .def("sample", &PyRecipe::sample, py::arg("m1"), py::arg("m2"), py::arg("phi1"), py::arg("phi2"),
           py::arg("v"), py::arg("seed") = 1,
           "discrete fragments: dict monomers (int64, adding up to round(m1/m0)+round(m2/m0)), phi, component "
           "(0 power law, 1 Gaussian, 2 remnant), branch")
      .def("sample_many", &PyRecipe::sample_many, py::arg("m1"), py::arg("m2"), py::arg("phi1"), py::arg("phi2"),
           py::arg("v"), py::arg("seed") = 1,
           "fragments of many collisions (inputs broadcast; collision k uses seed + k, the same fragments as "
           "sample(..., seed=seed+k)): dict of flat arrays collision, monomers, phi, component; branch per collision")
      .def_property_readonly("m0", [](const PyRecipe& r) { return r.recipe().scales().m0; }, "monomer mass [g]")
      .def_property_readonly("E_roll", [](const PyRecipe& r) { return r.recipe().scales().E_roll; }, "[erg]")
      .def_property_readonly("E_br", [](const PyRecipe& r) { return r.recipe().scales().E_br; },
                             "the seed's scaled breaking energy [erg]")
      .def_property_readonly("material", [](const PyRecipe& r) { return r.recipe().material().name; });

  m.def("log_grid_edges", [](const std::vector<double>& c) { return sr::log_grid_edges(c); }, py::arg("centres"),
        "bin edges of a log grid: geometric midpoints, outer edges half a step out");
  m.def("read_table", [](const std::string& path) { return table_to_dict(sr::read_table(path)); }, py::arg("path"),
        "read a recipe table ('sand-recipe-table 1' or 2) into a dict (quantity, row_axis, rows, cols, outer, values, meta, ...)");
  m.def(
      "write_table",
      [](const std::string& path, const std::string& quantity, const std::string& row_axis, const darray& rows,
         const darray& cols, const darray& values, const py::dict& meta, const std::string& row_scale,
         const std::string& col_axis, const std::string& col_scale, const std::string& unit) {
        sr::Table t;
        t.quantity = quantity;
        t.unit = unit;
        t.rows.name = row_axis;
        t.rows.scale = scale_of(row_scale, "row_scale");
        t.rows.values.assign(rows.data(), rows.data() + rows.size());
        t.cols.name = col_axis;
        t.cols.scale = scale_of(col_scale, "col_scale");
        t.cols.values.assign(cols.data(), cols.data() + cols.size());
        if (values.ndim() != 2 || values.shape(0) != rows.size() || values.shape(1) != cols.size())
          throw sand::Error(fmt::format("values must have shape ({}, {})", rows.size(), cols.size()));
        t.values.assign(values.data(), values.data() + values.size());
        for (auto item : meta) t.set_meta(py::str(item.first), py::str(item.second));
        sr::write_table(path, t);
      },
      py::arg("path"), py::arg("quantity"), py::arg("row_axis"), py::arg("rows"), py::arg("cols"), py::arg("values"),
      py::arg("meta") = py::dict(), py::arg("row_scale") = "log", py::arg("col_axis") = "phi_ini",
      py::arg("col_scale") = "linear", py::arg("unit") = "1", "write a 'sand-recipe-table 1' file (validated)");
}
