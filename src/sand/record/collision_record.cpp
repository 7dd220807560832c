#include "sand/record/collision_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>

#include <fmt/format.h>

#include "sand/core/error.hpp"

namespace sand::record {
namespace {

using nlohmann::json;

// ---- writing ---------------------------------------------------------------------------------

template <class T>
void put(json& o, const char* key, const std::optional<T>& v) {
  if (v) o[key] = *v;
}

json vec_json(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

json budget_json(const Budget& b) {
  return {{"kinetic_translation", b.kinetic_translation},
          {"kinetic_rotation", b.kinetic_rotation},
          {"elastic_normal", b.elastic_normal},
          {"elastic_rolling", b.elastic_rolling},
          {"elastic_sliding", b.elastic_sliding},
          {"elastic_twisting", b.elastic_twisting},
          {"dissipated_rolling", b.dissipated_rolling},
          {"dissipated_sliding", b.dissipated_sliding},
          {"dissipated_twisting", b.dissipated_twisting},
          {"dissipated_breaking", b.dissipated_breaking},
          {"dissipated_breaking_extra", b.dissipated_breaking_extra},
          {"dissipated_first_contact", b.dissipated_first_contact},
          {"dissipated_damping", b.dissipated_damping},
          {"event_energy_pending", b.event_energy_pending},
          {"total", b.total}};
}

// The dissipated channels the record also writes flat in "energy", copied from "final".
struct FlatChannel {
  const char* key;
  double Budget::*field;
};
constexpr FlatChannel kFlatChannels[] = {
    {"dissipated_rolling", &Budget::dissipated_rolling},
    {"dissipated_sliding", &Budget::dissipated_sliding},
    {"dissipated_twisting", &Budget::dissipated_twisting},
    {"dissipated_breaking", &Budget::dissipated_breaking},
    {"dissipated_breaking_extra", &Budget::dissipated_breaking_extra},
    {"dissipated_first_contact", &Budget::dissipated_first_contact},
    {"dissipated_damping", &Budget::dissipated_damping},
};

json fragment_json(const FragmentRecord& f) {
  json o = json::object();
  o["n"] = f.n;
  put(o, "phi_sigma", f.phi_sigma);
  put(o, "from_projectile", f.from_projectile);
  put(o, "mass", f.mass);
  put(o, "r_out", f.r_out);
  put(o, "r_g", f.r_g);
  put(o, "r_sigma", f.r_sigma);
  if (f.velocity) o["velocity"] = vec_json(*f.velocity);
  put(o, "speed", f.speed);
  if (f.count > 1) o["count"] = f.count;
  return o;
}

json energy_json(const Energy& e) {
  json o = json::object();
  put(o, "impact", e.impact);
  if (e.initial) o["initial"] = budget_json(*e.initial);
  if (e.final) {
    o["final"] = budget_json(*e.final);
    for (const auto& c : kFlatChannels) o[c.key] = (*e.final).*c.field;
  }
  put(o, "internal_kinetic", e.internal_kinetic);
  put(o, "closure", e.closure);
  return o;
}

json settling_json(const Settling& s) {
  json o = {{"quiet_window", s.quiet_window},
            {"phi_tolerance", s.phi_tolerance},
            {"large_fraction", s.large_fraction},
            {"large_mass_tolerance", s.large_mass_tolerance},
            {"count_tolerance", s.count_tolerance},
            {"max_sim_time", s.max_sim_time},
            {"pairs_meeting_after_limit", s.pairs_meeting_after_limit},
            {"units", s.units}};
  put(o, "small_mass_tolerance", s.small_mass_tolerance);
  return o;
}

json timing_json(const Timing& t) {
  json o = {{"wall_seconds", t.wall_seconds},
            {"relax_steps", t.relax_steps},
            {"monomer_steps_per_second", t.monomer_steps_per_second}};
  put(o, "set_up_seconds", t.set_up_seconds);
  put(o, "relax_seconds", t.relax_seconds);
  put(o, "step_seconds", t.step_seconds);
  put(o, "settle_check_seconds", t.settle_check_seconds);
  put(o, "final_fragments_seconds", t.final_fragments_seconds);
  put(o, "pictures_seconds", t.pictures_seconds);
  put(o, "units", t.units);
  return o;
}

// ---- reading ---------------------------------------------------------------------------------

// The keys of the record's top level that the record types; the others go to `extra`.
constexpr const char* kTopKeys[] = {
    "program",  "material", "model", "inputs", "seed", "units", "N1", "N2", "projectile_phi_sigma",
    "target_phi_sigma", "projectile_r_out", "target_r_out", "phi_sigma_convention", "b", "b_max", "E",
    "E_over_N_Ebr", "E_over_N_Eroll", "E_over_Nmu_Ebr", "E_over_Eroll", "fragments", "n_fragments",
    "largest_fraction", "classification", "touched", "settled", "settle_reason", "settling",
    "touching_phi_sigma", "sim_time", "relax_time", "dt", "steps", "contacts_made", "contacts_broken",
    "breaks_refused", "energy", "conservation", "timing"};

bool is_top_key(const std::string& k) {
  return std::any_of(std::begin(kTopKeys), std::end(kTopKeys), [&](const char* t) { return k == t; });
}

/// Reads the keys of one JSON object; every error names the record (`who`) and the object
/// (`where`, e.g. "energy.final").
class Block {
 public:
  Block(const json& o, const std::string& who, std::string where) : o_(o), who_(who), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(who_ + what); }

  [[nodiscard]] std::string name(const char* key) const {
    return where_.empty() ? fmt::format("\"{}\"", key) : fmt::format("\"{}.{}\"", where_, key);
  }

  [[nodiscard]] const json* find(const char* key) const {
    const auto it = o_.find(key);
    return it == o_.end() ? nullptr : &*it;
  }

  /// Inside a typed block every key must be one the record knows (writing again would lose it).
  void only(std::initializer_list<const char*> keys) const {
    for (const auto& [k, v] : o_.items()) {
      if (std::none_of(keys.begin(), keys.end(), [&](const char* t) { return k == t; }))
        fail(fmt::format("unknown key \"{}.{}\" (the record has no field for it)", where_, k));
    }
  }

  [[nodiscard]] std::optional<double> opt_double(const char* key) const {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (v->is_null()) return std::numeric_limits<double>::quiet_NaN();  // a NaN, as dump() writes it
    if (!v->is_number()) fail(fmt::format("{} must be a number, got {}", name(key), v->dump()));
    return v->get<double>();
  }
  [[nodiscard]] double req_double(const char* key) const {
    const auto v = opt_double(key);
    if (!v) fail(fmt::format("{} is missing", name(key)));
    return *v;
  }

  [[nodiscard]] std::optional<std::uint64_t> opt_uint(const char* key) const {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (v->is_number_unsigned()) return v->get<std::uint64_t>();
    if (v->is_number_integer() && v->get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v->get<std::int64_t>());
    fail(fmt::format("{} must be a whole number >= 0, got {}", name(key), v->dump()));
  }
  [[nodiscard]] std::uint64_t req_uint(const char* key) const {
    const auto v = opt_uint(key);
    if (!v) fail(fmt::format("{} is missing", name(key)));
    return *v;
  }

  [[nodiscard]] std::optional<std::string> opt_string(const char* key) const {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) fail(fmt::format("{} must be a string, got {}", name(key), v->dump()));
    return v->get<std::string>();
  }
  [[nodiscard]] std::string req_string(const char* key) const {
    auto v = opt_string(key);
    if (!v) fail(fmt::format("{} is missing", name(key)));
    return std::move(*v);
  }

  [[nodiscard]] std::optional<bool> opt_bool(const char* key) const {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_boolean()) fail(fmt::format("{} must be true or false, got {}", name(key), v->dump()));
    return v->get<bool>();
  }

  /// A sub-object, or nullptr when absent.
  [[nodiscard]] const json* opt_object(const char* key) const {
    const json* v = find(key);
    if (v && !v->is_object()) fail(fmt::format("{} must be an object, got {}", name(key), v->dump()));
    return v;
  }

  [[nodiscard]] const std::string& who() const { return who_; }
  [[nodiscard]] const std::string& where() const { return where_; }

 private:
  const json& o_;
  const std::string& who_;
  std::string where_;
};

Budget read_budget(const json& o, const std::string& who, const std::string& where) {
  const Block b(o, who, where);
  b.only({"kinetic_translation", "kinetic_rotation", "elastic_normal", "elastic_rolling", "elastic_sliding",
          "elastic_twisting", "dissipated_rolling", "dissipated_sliding", "dissipated_twisting", "dissipated_breaking",
          "dissipated_breaking_extra", "dissipated_first_contact", "dissipated_damping", "event_energy_pending",
          "total"});
  Budget e;
  e.kinetic_translation = b.req_double("kinetic_translation");
  e.kinetic_rotation = b.req_double("kinetic_rotation");
  e.elastic_normal = b.req_double("elastic_normal");
  e.elastic_rolling = b.req_double("elastic_rolling");
  e.elastic_sliding = b.req_double("elastic_sliding");
  e.elastic_twisting = b.req_double("elastic_twisting");
  e.dissipated_rolling = b.req_double("dissipated_rolling");
  e.dissipated_sliding = b.req_double("dissipated_sliding");
  e.dissipated_twisting = b.req_double("dissipated_twisting");
  e.dissipated_breaking = b.req_double("dissipated_breaking");
  e.dissipated_breaking_extra = b.req_double("dissipated_breaking_extra");
  e.dissipated_first_contact = b.req_double("dissipated_first_contact");
  e.dissipated_damping = b.req_double("dissipated_damping");
  e.event_energy_pending = b.req_double("event_energy_pending");
  e.total = b.req_double("total");
  return e;
}

bool same_number(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

Energy read_energy(const json& o, const std::string& who) {
  const Block b(o, who, "energy");
  b.only({"impact", "initial", "final", "internal_kinetic", "closure", "dissipated_rolling", "dissipated_sliding",
          "dissipated_twisting", "dissipated_breaking", "dissipated_breaking_extra", "dissipated_first_contact",
          "dissipated_damping"});
  Energy e;
  e.impact = b.opt_double("impact");
  if (const json* v = b.opt_object("initial")) e.initial = read_budget(*v, who, "energy.initial");
  if (const json* v = b.opt_object("final")) e.final = read_budget(*v, who, "energy.final");
  e.internal_kinetic = b.opt_double("internal_kinetic");
  e.closure = b.opt_double("closure");
  for (const auto& c : kFlatChannels) {
    const auto flat = b.opt_double(c.key);
    if (!flat) continue;
    if (!e.final) b.fail(fmt::format("\"energy.{}\" without \"energy.final\", which it is a copy of", c.key));
    if (!same_number(*flat, (*e.final).*c.field))
      b.fail(fmt::format("\"energy.{0}\" ({1}) differs from \"energy.final.{0}\" ({2})", c.key, *flat,
                         (*e.final).*c.field));
  }
  return e;
}

Settling read_settling(const json& o, const std::string& who) {
  const Block b(o, who, "settling");
  b.only({"quiet_window", "phi_tolerance", "large_fraction", "large_mass_tolerance", "count_tolerance",
          "small_mass_tolerance", "max_sim_time", "pairs_meeting_after_limit", "units"});
  Settling s;
  s.quiet_window = b.req_double("quiet_window");
  s.phi_tolerance = b.req_double("phi_tolerance");
  s.large_fraction = b.req_double("large_fraction");
  s.large_mass_tolerance = b.req_double("large_mass_tolerance");
  s.count_tolerance = b.req_double("count_tolerance");
  s.small_mass_tolerance = b.opt_double("small_mass_tolerance");
  s.max_sim_time = b.req_double("max_sim_time");
  s.pairs_meeting_after_limit = b.req_uint("pairs_meeting_after_limit");
  s.units = b.req_string("units");
  return s;
}

Conservation read_conservation(const json& o, const std::string& who) {
  const Block b(o, who, "conservation");
  b.only({"momentum_drift", "angular_momentum_drift"});
  return {b.req_double("momentum_drift"), b.req_double("angular_momentum_drift")};
}

Timing read_timing(const json& o, const std::string& who) {
  const Block b(o, who, "timing");
  b.only({"wall_seconds", "set_up_seconds", "relax_seconds", "step_seconds", "settle_check_seconds",
          "final_fragments_seconds", "pictures_seconds", "relax_steps", "monomer_steps_per_second", "units"});
  Timing t;
  t.wall_seconds = b.req_double("wall_seconds");
  t.set_up_seconds = b.opt_double("set_up_seconds");
  t.relax_seconds = b.opt_double("relax_seconds");
  t.step_seconds = b.opt_double("step_seconds");
  t.settle_check_seconds = b.opt_double("settle_check_seconds");
  t.final_fragments_seconds = b.opt_double("final_fragments_seconds");
  t.pictures_seconds = b.opt_double("pictures_seconds");
  t.relax_steps = b.req_uint("relax_steps");
  t.monomer_steps_per_second = b.req_double("monomer_steps_per_second");
  t.units = b.opt_string("units");
  return t;
}

FragmentRecord read_fragment(const json& o, std::size_t index, const std::string& who) {
  const std::string where = fmt::format("fragments[{}]", index);
  if (!o.is_object()) throw Error(fmt::format("{}fragment {} is not an object, got {}", who, index, o.dump()));
  const Block b(o, who, where);
  b.only({"n", "phi_sigma", "from_projectile", "mass", "r_out", "r_g", "r_sigma", "velocity", "speed", "count"});
  FragmentRecord f;
  const json* n = b.find("n");
  if (!n) b.fail(fmt::format("fragment {} (counting from 0) has no monomer count n", index));
  const auto count_n = b.opt_uint("n");
  if (*count_n == 0) b.fail(fmt::format("fragment {} (counting from 0) has n = 0 monomers", index));
  f.n = static_cast<std::size_t>(*count_n);
  f.phi_sigma = b.opt_double("phi_sigma");
  if (const auto v = b.opt_uint("from_projectile")) f.from_projectile = static_cast<std::size_t>(*v);
  f.mass = b.opt_double("mass");
  f.r_out = b.opt_double("r_out");
  f.r_g = b.opt_double("r_g");
  f.r_sigma = b.opt_double("r_sigma");
  if (const json* v = b.find("velocity")) {
    if (!v->is_array() || v->size() != 3 || !std::all_of(v->begin(), v->end(), [](const json& x) { return x.is_number(); }))
      b.fail(fmt::format("{} must be an array of 3 numbers, got {}", b.name("velocity"), v->dump()));
    f.velocity = Vec3((*v)[0].get<double>(), (*v)[1].get<double>(), (*v)[2].get<double>());
  }
  f.speed = b.opt_double("speed");
  if (const json* c = b.find("count")) {
    const bool whole = c->is_number_unsigned() || (c->is_number_integer() && c->get<std::int64_t>() >= 1);
    if (!whole || c->get<std::int64_t>() < 1)
      b.fail(fmt::format("fragment {} (counting from 0): its count must be a whole number >= 1, got {}", index,
                         c->dump()));
    f.count = c->get<std::size_t>();
  }
  return f;
}

}  // namespace

std::string CollisionRecord::task_id() const {
  if (!extra.is_object()) return {};
  const auto t = extra.find("task");
  if (t == extra.end() || !t->is_object()) return {};
  const auto id = t->find("id");
  return id != t->end() && id->is_string() ? id->get<std::string>() : std::string();
}

json to_json(const CollisionRecord& r) {
  json o = json::object();
  if (!r.program.is_null()) o["program"] = r.program;
  if (!r.material.is_null()) o["material"] = r.material;
  if (!r.model.is_null()) o["model"] = r.model;
  if (!r.inputs.is_null()) o["inputs"] = r.inputs;
  put(o, "seed", r.seed);
  put(o, "units", r.units);
  o["N1"] = r.N1;
  o["N2"] = r.N2;
  put(o, "projectile_phi_sigma", r.projectile_phi_sigma);
  put(o, "target_phi_sigma", r.target_phi_sigma);
  put(o, "projectile_r_out", r.projectile_r_out);
  put(o, "target_r_out", r.target_r_out);
  put(o, "phi_sigma_convention", r.phi_sigma_convention);
  put(o, "b", r.b);
  put(o, "b_max", r.b_max);
  put(o, "E", r.E);
  put(o, "E_over_N_Ebr", r.E_over_N_Ebr);
  put(o, "E_over_N_Eroll", r.E_over_N_Eroll);
  put(o, "E_over_Nmu_Ebr", r.E_over_Nmu_Ebr);
  put(o, "E_over_Eroll", r.E_over_Eroll);
  json frags = json::array();
  for (const auto& f : r.fragments) frags.push_back(fragment_json(f));
  o["fragments"] = std::move(frags);
  put(o, "n_fragments", r.n_fragments);
  put(o, "largest_fraction", r.largest_fraction);
  put(o, "classification", r.classification);
  put(o, "touched", r.touched);
  put(o, "settled", r.settled);
  put(o, "settle_reason", r.settle_reason);
  if (r.settling) o["settling"] = settling_json(*r.settling);
  put(o, "touching_phi_sigma", r.touching_phi_sigma);
  put(o, "sim_time", r.sim_time);
  put(o, "relax_time", r.relax_time);
  put(o, "dt", r.dt);
  put(o, "steps", r.steps);
  put(o, "contacts_made", r.contacts_made);
  put(o, "contacts_broken", r.contacts_broken);
  put(o, "breaks_refused", r.breaks_refused);
  if (r.energy) o["energy"] = energy_json(*r.energy);
  if (r.conservation)
    o["conservation"] = {{"momentum_drift", r.conservation->momentum_drift},
                         {"angular_momentum_drift", r.conservation->angular_momentum_drift}};
  if (r.timing) o["timing"] = timing_json(*r.timing);
  if (r.extra.is_object()) {
    for (const auto& [k, v] : r.extra.items()) {
      if (is_top_key(k)) throw Error(fmt::format("record: extra key \"{}\" is a field of the record; set the field", k));
      o[k] = v;
    }
  }
  return o;
}

CollisionRecord record_from_json(const json& j) {
  if (!j.is_object()) throw Error(fmt::format("collision record: not a JSON object: {:.80}", j.dump()));
  std::string who = "collision record: ";
  if (const auto t = j.find("task"); t != j.end() && t->is_object()) {
    if (const auto id = t->find("id"); id != t->end() && id->is_string())
      who = fmt::format("results record {}: ", id->get<std::string>());
  }
  const Block b(j, who, "");
  CollisionRecord r;
  for (const char* key : {"program", "material", "model", "inputs"}) {
    const json* v = b.opt_object(key);
    if (!v) continue;
    if (std::strcmp(key, "program") == 0) r.program = *v;
    else if (std::strcmp(key, "material") == 0) r.material = *v;
    else if (std::strcmp(key, "model") == 0) r.model = *v;
    else r.inputs = *v;
  }
  r.seed = b.opt_uint("seed");
  r.units = b.opt_string("units");
  for (const auto& [key, field] : {std::pair{"N1", &CollisionRecord::N1}, std::pair{"N2", &CollisionRecord::N2}}) {
    const json* v = b.find(key);
    if (!v) b.fail(fmt::format("no monomer count {}", key));
    if (!(v->is_number_unsigned() || v->is_number_integer()) || v->get<std::int64_t>() < 1)
      b.fail(fmt::format("\"{}\" must be a whole number >= 1, got {}", key, v->dump()));
    r.*field = v->get<std::size_t>();
  }
  r.projectile_phi_sigma = b.opt_double("projectile_phi_sigma");
  r.target_phi_sigma = b.opt_double("target_phi_sigma");
  r.projectile_r_out = b.opt_double("projectile_r_out");
  r.target_r_out = b.opt_double("target_r_out");
  r.phi_sigma_convention = b.opt_string("phi_sigma_convention");
  r.b = b.opt_double("b");
  r.b_max = b.opt_double("b_max");
  r.E = b.opt_double("E");
  r.E_over_N_Ebr = b.opt_double("E_over_N_Ebr");
  r.E_over_N_Eroll = b.opt_double("E_over_N_Eroll");
  r.E_over_Nmu_Ebr = b.opt_double("E_over_Nmu_Ebr");
  r.E_over_Eroll = b.opt_double("E_over_Eroll");
  const json* frags = b.find("fragments");
  if (!frags) b.fail("no fragments");
  if (!frags->is_array() || frags->empty())
    b.fail(fmt::format("\"fragments\" must be a non-empty array, got {:.80}", frags->dump()));
  r.fragments.reserve(frags->size());
  for (std::size_t k = 0; k < frags->size(); ++k) r.fragments.push_back(read_fragment((*frags)[k], k, who));
  if (const auto v = b.opt_uint("n_fragments")) r.n_fragments = static_cast<std::size_t>(*v);
  r.largest_fraction = b.opt_double("largest_fraction");
  r.classification = b.opt_string("classification");
  r.touched = b.opt_bool("touched");
  r.settled = b.opt_bool("settled");
  r.settle_reason = b.opt_string("settle_reason");
  if (const json* v = b.opt_object("settling")) r.settling = read_settling(*v, who);
  r.touching_phi_sigma = b.opt_double("touching_phi_sigma");
  r.sim_time = b.opt_double("sim_time");
  r.relax_time = b.opt_double("relax_time");
  r.dt = b.opt_double("dt");
  r.steps = b.opt_uint("steps");
  r.contacts_made = b.opt_uint("contacts_made");
  r.contacts_broken = b.opt_uint("contacts_broken");
  r.breaks_refused = b.opt_uint("breaks_refused");
  if (const json* v = b.opt_object("energy")) r.energy = read_energy(*v, who);
  if (const json* v = b.opt_object("conservation")) r.conservation = read_conservation(*v, who);
  if (const json* v = b.opt_object("timing")) r.timing = read_timing(*v, who);
  for (const auto& [k, v] : j.items()) {
    if (is_top_key(k)) continue;
    if (r.extra.is_null()) r.extra = json::object();
    r.extra[k] = v;
  }
  return r;
}

}  // namespace sand::record
