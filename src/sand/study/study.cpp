#include "sand/study/study.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/rng.hpp"
#include "sand/core/units.hpp"
#include "sand/aggregate/generate.hpp"
#include "sand/physics/engine_options.hpp"

namespace sand::study {
namespace {

namespace fs = std::filesystem;

/// Error context: "FILE:LINE: " for a node.
class Ctx {
 public:
  explicit Ctx(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const toml::source_region& where, const std::string& msg) const {
    if (where.begin.line > 0) throw Error(fmt::format("{}:{}: {}", source_, where.begin.line, msg));
    throw Error(fmt::format("{}: {}", source_, msg));
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& msg) const { fail(n.source(), msg); }

  /// Unknown keys are errors naming the key, its line and the allowed keys.
  void check_keys(const toml::table& t, const std::set<std::string>& allowed, const std::string& where) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(k.source(), fmt::format("unknown key '{}' in {} (allowed: {})", key, where, list));
      }
    }
  }

  /// A number, or a string with a unit ("1m/s"); converted to cgs.
  double quantity(const toml::node& n, units::Dimension d, const std::string& key) const {
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point()) {
      if (!std::isfinite(f->get())) fail(n, fmt::format("key '{}': value must be finite, got {}", key, f->get()));
      return f->get();
    }
    if (auto s = n.as_string()) {
      try {
        return units::parse(s->get(), d, key);
      } catch (const Error& e) {
        fail(n, fmt::format("key '{}': {}", key, e.what()));
      }
    }
    fail(n, fmt::format("key '{}': expected a number or a quantity string such as \"1m/s\"", key));
  }

  double number(const toml::node& n, const std::string& key) const {
    return quantity(n, units::Dimension::dimensionless, key);
  }

  std::int64_t integer(const toml::node& n, const std::string& key) const {
    if (auto i = n.as_integer()) return i->get();
    fail(n, fmt::format("key '{}': expected an integer", key));
  }

  bool boolean(const toml::node& n, const std::string& key) const {
    if (auto b = n.as_boolean()) return b->get();
    fail(n, fmt::format("key '{}': expected true or false", key));
  }

  std::string string(const toml::node& n, const std::string& key) const {
    if (auto s = n.as_string()) return s->get();
    fail(n, fmt::format("key '{}': expected a string", key));
  }

  /// A list of quantities (a single value counts as a list of one).
  std::vector<double> quantities(const toml::node& n, units::Dimension d, const std::string& key) const {
    std::vector<double> out;
    if (auto a = n.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) out.push_back(quantity(*a->get(i), d, fmt::format("{}[{}]", key, i)));
      if (out.empty()) fail(n, fmt::format("key '{}': the list is empty", key));
    } else {
      out.push_back(quantity(n, d, key));
    }
    return out;
  }

 private:
  std::string source_;
};

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

std::uint64_t string_seed(std::uint64_t seed, const std::string& s) { return Rng::mix(seed, fnv1a64(s)); }

/// Round-trip text of a double, for ids and canonical keys.
std::string num(double x) { return nlohmann::json(x).dump(); }

// The keys of the first studies' ids: always hashed. Anything added since joins an id only when
// it differs from its default, so that the ids of the committed results (resumed by id) stay.
constexpr std::array<std::string_view, 7> kFirstMaterialKeys{
    "radius", "density", "surface_energy", "youngs_modulus", "poisson_ratio", "xi_crit", "first_contact_energy"};

bool first_material_key(std::string_view k) {
  return std::find(kFirstMaterialKeys.begin(), kFirstMaterialKeys.end(), k) != kFirstMaterialKeys.end();
}

nlohmann::json source_id_json(const collision::AggregateSource& a) {
  if (!a.file.empty()) return {{"file", a.file}};
  const auto& g = a.generator;
  nlohmann::json j = {{"method", g.method}, {"n", g.n}, {"df", g.df}, {"kf", g.kf},
                      {"monomer_radius", g.monomer_radius}, {"seed", g.seed}};
  const aggregate::GeneratorSpec def;
  if (g.rg_convention != def.rg_convention) j["rg_convention"] = g.rg_convention;
  if (g.target_phi != def.target_phi) j["target_phi"] = g.target_phi;
  if (g.max_restarts != def.max_restarts) j["max_restarts"] = g.max_restarts;
  return j;
}

nlohmann::json material_id_json(const Material& m) {
  const Material def;
  nlohmann::json j = {{"name", m.name}};
  for (const auto& f : material_fields())
    if (first_material_key(f.key) || !(m.*(f.member) == def.*(f.member))) j[std::string(f.key)] = m.*(f.member);
  if (m.contact_model != def.contact_model) j["model"] = m.contact_model;
  return j;
}

}  // namespace

nlohmann::json spec_json(const collision::CollisionSpec& s) {
  return {{"projectile", source_id_json(s.projectile)},
          {"target", source_id_json(s.target)},
          {"velocity", s.velocity},
          {"b_frac", s.b_frac},
          {"seed", s.seed},
          {"material", material_id_json(s.material)},
          {"engine", physics::engine_id_json(s.engine)},
          {"max_sim_time", s.max_sim_time},
          {"max_wall_seconds", s.max_wall_seconds}};
}

std::string task_id(const collision::CollisionSpec& spec, const std::string& class_name) {
  nlohmann::json ident = spec_json(spec);
  ident["class"] = class_name;
  return fmt::format("{:016x}", fnv1a64(ident.dump()));
}

nlohmann::json Task::to_json(const Study& study) const {
  const DerivedConstants d = derive(spec.material);
  nlohmann::json j = {{"id", id},
                      {"index", index},
                      {"study", study.name},
                      {"class", class_name},
                      {"phi", phi},
                      {"velocity", velocity},
                      {"b_frac", b_frac},
                      {"orientation", orientation},
                      {"realisation", realisation},
                      {"model", physics::describe(model, spec.engine.break_cost)},
                      {"seed", seed}};
  // The scales the analysis reads from each record (names of derived_fields()).
  for (const char* k : {"m0", "E_br", "E_roll"}) j[k] = d.*(derived_field(k).member);
  j["mass_ratio"] = mass_ratio ? nlohmann::json(*mass_ratio) : nlohmann::json(nullptr);
  j["N1"] = n_projectile ? nlohmann::json(n_projectile) : nlohmann::json(nullptr);
  j["N2"] = n_target ? nlohmann::json(n_target) : nlohmann::json(nullptr);
  return j;
}

namespace {

// The steps of parse_study, in the order of the file's documentation (docs/study.md).

const toml::node& need(const toml::table& root, const char* key, const std::string& source) {
  auto n = root.get(key);
  if (!n) throw Error(fmt::format("{}: missing key '{}'", source, key));
  return *n;
}

/// name, seed, orientations, aggregate_per_orientation, material, the limits.
void parse_settings(const toml::table& root, Ctx& ctx, Study& st, const std::string& source, const std::string& base_dir) {
  st.name = fs::path(source).stem().string();
  if (auto n = root.get("name")) st.name = ctx.string(*n, "name");
  if (auto n = root.get("seed")) {
    const auto s = ctx.integer(*n, "seed");
    if (s < 0) ctx.fail(*n, fmt::format("key 'seed': must be >= 0, got {}", s));
    st.seed = static_cast<std::uint64_t>(s);
  }
  if (auto n = root.get("orientations")) {
    const auto k = ctx.integer(*n, "orientations");
    if (k < 1 || k > 100000) ctx.fail(*n, fmt::format("key 'orientations': must be in [1, 100000], got {}", k));
    st.orientations = static_cast<int>(k);
  }
  if (auto n = root.get("aggregate_per_orientation")) st.aggregate_per_orientation = ctx.boolean(*n, "aggregate_per_orientation");
  if (auto n = root.get("realisations")) {
    const auto k = ctx.integer(*n, "realisations");
    if (k < 1 || k > 10000) ctx.fail(*n, fmt::format("key 'realisations': must be in [1, 10000], got {}", k));
    st.realisations = static_cast<int>(k);
  }
  if (auto n = root.get("shared_orientations")) st.shared_orientations = ctx.boolean(*n, "shared_orientations");
  if (auto n = root.get("material")) {
    st.material_spec = ctx.string(*n, "material");
    try {
      st.material = Material::resolve(st.material_spec, base_dir);
    } catch (const Error& e) {
      ctx.fail(*n, fmt::format("key 'material': {}", e.what()));
    }
  }
  if (auto n = root.get("max_sim_time")) {
    st.max_sim_time = ctx.quantity(*n, units::Dimension::time, "max_sim_time");
    if (st.max_sim_time < 0) ctx.fail(*n, fmt::format("key 'max_sim_time': must be >= 0, got {}", st.max_sim_time));
  }
  if (auto n = root.get("max_wall_seconds")) {
    st.max_wall_seconds = ctx.quantity(*n, units::Dimension::time, "max_wall_seconds");
    if (st.max_wall_seconds < 0)
      ctx.fail(*n, fmt::format("key 'max_wall_seconds': must be >= 0, got {}", st.max_wall_seconds));
  }

}

/// The axes velocities, b_frac, mass_ratios (each value once).
void parse_axes(const toml::table& root, Ctx& ctx, Study& st, const std::string& source, const std::string& base_dir) {
  {
    const auto& n = need(root, "velocities", source);
    st.velocities = ctx.quantities(n, units::Dimension::velocity, "velocities");
    for (double v : st.velocities)
      if (!(v > 0)) ctx.fail(n, fmt::format("key 'velocities': every velocity must be > 0, got {}", v));
  }
  if (auto n = root.get("b_frac")) {
    st.b_fracs = ctx.quantities(*n, units::Dimension::dimensionless, "b_frac");
    for (double b : st.b_fracs)
      if (!(b >= 0 && b < 1)) ctx.fail(*n, fmt::format("key 'b_frac': values must be in [0, 1), got {}", b));
  } else {
    st.b_fracs = {0.0};
  }
  if (auto n = root.get("mass_ratios")) {
    st.mass_ratios = ctx.quantities(*n, units::Dimension::dimensionless, "mass_ratios");
    for (double r : st.mass_ratios)
      if (!(r > 0 && r <= 1)) ctx.fail(*n, fmt::format("key 'mass_ratios': values must be in (0, 1], got {}", r));
  } else {
    st.mass_ratios = {1.0};
  }
  // A value listed twice would give two tasks with the same id.
  auto unique = [&](const std::vector<double>& v, const char* key) {
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    if (std::adjacent_find(s.begin(), s.end()) != s.end())
      ctx.fail(*root.get(key), fmt::format("key '{}': a value is listed twice", key));
  };
  unique(st.velocities, "velocities");
  if (root.get("b_frac")) unique(st.b_fracs, "b_frac");
  if (root.get("mass_ratios")) unique(st.mass_ratios, "mass_ratios");

}

/// [engine] and the contact-model axis `models`.
void parse_engine_and_models(const toml::table& root, Ctx& ctx, Study& st, const std::string& source, const std::string& base_dir) {
  if (auto n = root.get("engine")) {
    auto t = n->as_table();
    if (!t) ctx.fail(*n, "key 'engine' must be a table [engine]");
    // The keys and their ranges come from the table of engine options (physics/engine_options.hpp).
    std::set<std::string> allowed;
    for (const auto& o : physics::engine_options())
      if (o.in_study) allowed.insert(std::string(o.key));
    ctx.check_keys(*t, allowed, "[engine]");
    auto& e = st.engine;
    using Kind = physics::EngineOption::Kind;
    for (const auto& o : physics::engine_options()) {
      // model, break_cost and first_contact: below, with the axis `models`.
      if (!o.in_study || o.kind == Kind::model || o.kind == Kind::choice || o.key == "break_cost") continue;
      auto v = t->get(o.key);
      if (!v) continue;
      const std::string key = fmt::format("engine.{}", o.key);
      if (o.kind == Kind::flag) {
        physics::set_flag(e, o, ctx.boolean(*v, key));
        continue;
      }
      const double x = ctx.quantity(*v, o.dimension, key);
      try {
        physics::set_number(e, o, x, fmt::format("key '{}'", key));
      } catch (const Error& err) {
        ctx.fail(*v, err.what());
      }
    }
    if (auto v = t->get("model")) {
      if (root.get("models")) ctx.fail(*v, "key 'engine.model': give either engine.model or the axis 'models', not both");
      try {
        st.models = {physics::parse_contact_model(ctx.string(*v, "engine.model"), "key 'engine.model'")};
      } catch (const Error& err) {
        ctx.fail(*v, err.what());
      }
    }
    // The break-cost family's parameters (contact_model.hpp), with engine.model = "break-cost" only.
    const bool family = st.models.size() == 1 && physics::contact_model_info(st.models.front()).family;
    if (auto v = t->get("break_cost")) {
      if (!family) ctx.fail(*v, "key 'engine.break_cost': needs engine.model = \"break-cost\"");
      const double beta = ctx.quantity(*v, units::Dimension::dimensionless, "engine.break_cost");
      try {
        physics::set_number(e, physics::engine_option("break_cost"), beta, "key 'engine.break_cost'");
      } catch (const Error& err) {
        ctx.fail(*v, err.what());
      }
    } else if (family) {
      ctx.fail(*n, "[engine]: model \"break-cost\" needs break_cost = beta (in [0, 1])");
    }
    if (auto v = t->get("first_contact")) {
      if (!family) ctx.fail(*v, "key 'engine.first_contact': needs engine.model = \"break-cost\"");
      const std::string f = ctx.string(*v, "engine.first_contact");
      if (f != "once" && f != "every") ctx.fail(*v, fmt::format("key 'engine.first_contact': expected once or every, got '{}'", f));
      e.break_cost.every = f == "every";
    }
  }
  st.engine.threads = 1;
  if (auto n = root.get("models")) {
    if (auto e = root.get("engine"); e && e->as_table() && (e->as_table()->get("break_cost") || e->as_table()->get("first_contact")))
      ctx.fail(*n, "key 'models': engine.break_cost and engine.first_contact go with engine.model = \"break-cost\" alone");
    auto a = n->as_array();
    if (!a || a->empty()) ctx.fail(*n, "key 'models': expected a non-empty list of contact-model names");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string key = fmt::format("models[{}]", i);
      const std::string name = ctx.string(*a->get(i), key);
      try {
        st.models.push_back(physics::parse_contact_model(name, "key '" + key + "'"));
      } catch (const Error& err) {
        ctx.fail(*a->get(i), err.what());
      }
    }
    auto sorted = st.models;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      ctx.fail(*n, "key 'models': a model is listed twice (pd09 is the same as the preset it names)");
  }
  if (st.models.empty()) {
    try {
      st.models = {physics::resolve_contact_model("", st.material, "key 'material'")};
    } catch (const Error& err) {
      throw Error(fmt::format("{}: {}", source, err.what()));
    }
  }
  st.engine.model = st.models.front();

}

/// The [[aggregate]] classes.
void parse_classes(const toml::table& root, Ctx& ctx, Study& st, const std::string& source, const std::string& base_dir) {
  const auto& aggs = need(root, "aggregate", source);
  auto arr = aggs.as_array();
  if (!arr || arr->empty()) ctx.fail(aggs, "key 'aggregate': expected one or more [[aggregate]] tables");
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto t = arr->get(i)->as_table();
    if (!t) ctx.fail(*arr->get(i), "each [[aggregate]] entry must be a table");
    ctx.check_keys(*t, {"name", "method", "n", "df", "kf", "radius", "seed", "phi", "file", "projectile_file"},
                   "[[aggregate]]");
    AggregateClass c;
    c.generator.monomer_radius = st.material.radius;
    auto nm = t->get("name");
    if (!nm) ctx.fail(*arr->get(i), "[[aggregate]]: missing key 'name'");
    c.name = ctx.string(*nm, "name");
    if (c.name.empty() || c.name.find_first_of(" \t\"',") != std::string::npos)
      ctx.fail(*nm, fmt::format("key 'name': must be non-empty without spaces, quotes or commas, got '{}'", c.name));
    if (!names.insert(c.name).second) ctx.fail(*nm, fmt::format("key 'name': class '{}' is defined twice", c.name));
    if (auto v = t->get("file")) c.file = resolve(base_dir, ctx.string(*v, "file"));
    if (auto v = t->get("projectile_file")) c.projectile_file = resolve(base_dir, ctx.string(*v, "projectile_file"));
    const bool from_file = !c.file.empty();
    if (!from_file && !c.projectile_file.empty())
      ctx.fail(*t->get("projectile_file"), "key 'projectile_file' needs 'file' (the target) in the same class");
    for (const char* key : {"method", "n", "df", "kf"})
      if (from_file && t->get(key))
        ctx.fail(*t->get(key), fmt::format("key '{}': a class reads its aggregates from 'file' or generates them, not both", key));
    if (auto v = t->get("method")) {
      c.generator.method = ctx.string(*v, "method");
      const auto known = aggregate::generator_methods();
      if (std::find(known.begin(), known.end(), c.generator.method) == known.end()) {
        std::string list;
        for (const auto& m : known) list += (list.empty() ? "" : ", ") + m;
        ctx.fail(*v, fmt::format("key 'method': unknown generator '{}' (known: {})", c.generator.method, list));
      }
    }
    if (!from_file) {
      auto n = t->get("n");
      if (!n) ctx.fail(*arr->get(i), fmt::format("[[aggregate]] '{}': missing key 'n' (or 'file')", c.name));
      const auto nn = ctx.integer(*n, "n");
      if (nn < 1 || nn > 100000000) ctx.fail(*n, fmt::format("key 'n': must be in [1, 1e8], got {}", nn));
      c.generator.n = static_cast<std::size_t>(nn);
    }
    if (auto v = t->get("df")) {
      c.generator.df = ctx.number(*v, "df");
      if (!(c.generator.df >= 1 && c.generator.df <= 3)) ctx.fail(*v, fmt::format("key 'df': must be in [1, 3], got {}", c.generator.df));
    }
    if (auto v = t->get("kf")) {
      c.generator.kf = ctx.number(*v, "kf");
      if (!(c.generator.kf > 0)) ctx.fail(*v, fmt::format("key 'kf': must be > 0, got {}", c.generator.kf));
    }
    if (auto v = t->get("radius")) {
      c.generator.monomer_radius = ctx.quantity(*v, units::Dimension::length, "radius");
      if (!(c.generator.monomer_radius > 0)) ctx.fail(*v, fmt::format("key 'radius': must be > 0, got {}", c.generator.monomer_radius));
    }
    if (auto v = t->get("phi")) {
      c.phi = ctx.number(*v, "phi");
      if (!(c.phi > 0 && c.phi <= 1)) ctx.fail(*v, fmt::format("key 'phi': must be in (0, 1], got {}", c.phi));
    }
    if (auto v = t->get("seed")) {
      const auto s = ctx.integer(*v, "seed");
      if (s < 1) ctx.fail(*v, fmt::format("key 'seed': must be >= 1, got {}", s));
      c.seed = static_cast<std::uint64_t>(s);
    } else {
      c.seed = string_seed(st.seed, "class:" + c.name) | 1ULL;  // never 0 (0 means "collision seed")
    }
    if (from_file && root.get("mass_ratios") && (st.mass_ratios.size() != 1 || st.mass_ratios[0] != 1.0))
      ctx.fail(*root.get("mass_ratios"),
               fmt::format("key 'mass_ratios': class '{}' reads its aggregates from files; its mass ratio is that of the files", c.name));
    st.classes.push_back(std::move(c));
  }
}

}  // namespace

Study parse_study(const std::string& text, const std::string& source, const std::string& base_dir) {
  Ctx ctx(source);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    ctx.fail(e.source(), std::string(e.description()));
  }
  ctx.check_keys(root,
                 {"name", "seed", "orientations", "aggregate_per_orientation", "realisations", "shared_orientations", "material", "max_sim_time",
                  "max_wall_seconds", "velocities", "b_frac", "mass_ratios", "models", "engine", "aggregate"},
                 "the study");
  Study st;
  parse_settings(root, ctx, st, source, base_dir);
  parse_axes(root, ctx, st, source, base_dir);
  parse_engine_and_models(root, ctx, st, source, base_dir);
  parse_classes(root, ctx, st, source, base_dir);
  return st;
}

Study load_study(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("study file '{}': cannot be read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  Study st = parse_study(ss.str(), path, fs::path(path).parent_path().string().empty() ? "." : fs::path(path).parent_path().string());
  st.path = path;
  return st;
}

std::vector<Task> expand(const Study& st) {
  // Each task holds a full CollisionSpec (~1 KB): refuse a study whose axes multiply beyond
  // kMaxTasks rather than allocate gigabytes (a product computed in double cannot overflow).
  constexpr double kMaxTasks = 1e6;
  const double count = static_cast<double>(st.classes.size()) * static_cast<double>(st.models.size()) *
                       static_cast<double>(st.mass_ratios.size()) * static_cast<double>(st.velocities.size()) *
                       static_cast<double>(st.b_fracs.size()) * static_cast<double>(st.orientations) *
                       static_cast<double>(st.realisations);
  if (count > kMaxTasks)
    throw Error(fmt::format("{}: the study has {:.4g} collisions (classes x models x mass_ratios x velocities x b_frac x "
                            "realisations x orientations), more than the limit of {:.0g}; split it into several studies",
                            st.path.empty() ? st.name : st.path, count, kMaxTasks));
  std::vector<Task> tasks;
  tasks.reserve(st.classes.size() * st.models.size() * st.mass_ratios.size() * st.velocities.size() * st.b_fracs.size() *
                static_cast<std::size_t>(st.orientations) * static_cast<std::size_t>(st.realisations));
  for (const auto& c : st.classes) {
   for (const physics::ContactModel model : st.models) {
    const bool from_file = !c.file.empty();
    const std::vector<double> ratios = from_file ? std::vector<double>{0.0} : st.mass_ratios;
    for (double ratio : ratios) {
      std::size_t n_p = 0;
      if (!from_file) n_p = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(ratio * static_cast<double>(c.generator.n))));
      for (double v : st.velocities) {
        for (double b : st.b_fracs) {
          for (int r = 0; r < st.realisations; ++r) {
          for (int k = 0; k < st.orientations; ++k) {
            Task t;
            t.index = tasks.size();
            t.class_name = c.name;
            t.phi = c.phi;
            if (!from_file) t.mass_ratio = ratio;
            t.velocity = v;
            t.b_frac = b;
            t.orientation = k;
            t.realisation = r;
            t.model = model;
            // The seed does not depend on the model: every model sees the same orientations; with
            // shared_orientations not on the velocity either. A study of one realisation keeps the
            // keys (and so the seeds and ids) of the studies written before realisations existed.
            const std::string replicate = st.realisations > 1 ? fmt::format("{}|r{}", k, r) : std::to_string(k);
            const std::string key =
                st.shared_orientations
                    ? fmt::format("{}|{}|{}|{}|shared", c.name, from_file ? "file" : num(ratio), num(b), replicate)
                    : fmt::format("{}|{}|{}|{}|{}", c.name, from_file ? "file" : num(ratio), num(v), num(b), replicate);
            t.seed = string_seed(st.seed, "task:" + key) | 1ULL;
            auto& s = t.spec;
            s.velocity = v;
            s.b_frac = b;
            s.seed = t.seed;
            s.material = st.material;
            s.engine = st.engine;
            s.engine.model = model;
            s.max_sim_time = st.max_sim_time;
            s.max_wall_seconds = st.max_wall_seconds;
            if (from_file) {
              s.target.file = c.file;
              s.projectile.file = c.projectile_file.empty() ? c.file : c.projectile_file;
            } else {
              // Same aggregates for every orientation of a realisation unless aggregate_per_orientation.
              const std::uint64_t salt = st.aggregate_per_orientation
                                             ? static_cast<std::uint64_t>(r * st.orientations + k)
                                             : static_cast<std::uint64_t>(r);
              s.target.generator = c.generator;
              s.target.generator.seed = Rng::mix(c.seed, 2 * salt) | 1ULL;
              s.projectile.generator = c.generator;
              s.projectile.generator.n = n_p;
              s.projectile.generator.seed = Rng::mix(c.seed ^ fnv1a64(std::to_string(n_p)), 2 * salt + 1) | 1ULL;
              t.n_projectile = n_p;
              t.n_target = c.generator.n;
            }
            t.id = task_id(s, c.name);
            tasks.push_back(std::move(t));
          }
          }
        }
      }
    }
   }
  }
  return tasks;
}

std::vector<Task> share(const std::vector<Task>& tasks, std::size_t index, std::size_t count) {
  if (count == 0) throw Error("--task-count: must be >= 1, got 0");
  if (index >= count) throw Error(fmt::format("--task-index: must be in [0, {}), got {}", count, index));
  std::vector<Task> out;
  for (const auto& t : tasks)
    if (t.index % count == index) out.push_back(t);
  return out;
}

}  // namespace sand::study
