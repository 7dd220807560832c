// The analysis's input (analysis.hpp): a results record -> Collision, and the check that a set of
// them may be averaged together (select_compatible).
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <fmt/format.h>

#include "sand/analysis/analysis.hpp"
#include "sand/core/error.hpp"
#include "sand/record/collision_record.hpp"

namespace sand::analysis {
namespace {

double num_or(const nlohmann::json& j, const char* key, double fallback) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return fallback;
  return it->get<double>();
}

}  // namespace

Collision collision_from_record(const nlohmann::json& j) {
  // The record's typed fields through its one reader (record/collision_record.hpp), which names
  // a missing N1, N2 or fragment n; the study's task is among the keys it keeps untyped.
  const record::CollisionRecord r = record::record_from_json(j);
  Collision c;
  const nlohmann::json* task = r.extra.is_object() && r.extra.contains("task") ? &r.extra["task"] : nullptr;
  if (!task || !task->is_object()) throw Error("results record without \"task\"");
  const auto& t = *task;
  c.id = t.value("id", std::string());
  c.class_name = t.value("class", std::string("?"));
  c.phi_label = num_or(t, "phi", 0.0);
  c.velocity = num_or(t, "velocity", NAN);
  c.b_frac = num_or(t, "b_frac", 0.0);
  c.orientation = t.value("orientation", 0);
  c.realisation = t.value("realisation", 0);
  c.classification = r.classification.value_or(std::string());
  c.miss = c.classification == "miss";
  c.settled = r.settled.value_or(true);
  const auto fake = r.extra.find("fake");
  c.fake = fake != r.extra.end() && fake->is_boolean() && fake->get<bool>();
  if (t.contains("model") && t["model"].is_string()) c.model = t["model"].get<std::string>();
  else if (r.model.is_object())  // the family's runs differ by beta: its description
    c.model = r.model.value("description", r.model.value("name", std::string()));
  if (r.program.is_object())
    c.version = r.program.value("version", std::string("?")) + " (" + r.program.value("git", std::string("?")) + ")";
  if (r.material.is_object())
    c.material = fmt::format("{} {:.6g}", r.material.value("name", std::string("?")), num_or(r.material, "radius", NAN));
  c.n1 = static_cast<double>(r.N1);
  c.n2 = static_cast<double>(r.N2);
  c.mass_ratio = num_or(t, "mass_ratio", c.n1 / c.n2);
  if (!std::isfinite(c.velocity)) throw Error(fmt::format("results record {}: no task.velocity", c.id));
  const double p1 = r.projectile_phi_sigma.value_or(NAN), p2 = r.target_phi_sigma.value_or(NAN);
  c.phi_ini = (std::isfinite(p1) && std::isfinite(p2)) ? (c.n1 * p1 + c.n2 * p2) / (c.n1 + c.n2) : NAN;
  c.phi_reference = std::min(c.n1, c.n2) / std::max(c.n1, c.n2) < FitOptions::kLocalMassRatio ? (c.n1 > c.n2 ? p1 : p2)
                                                                                               : c.phi_ini;
  const double m0 = num_or(t, "m0", NAN), e_br = num_or(t, "E_br", NAN), e_roll = num_or(t, "E_roll", NAN);
  if (std::isfinite(m0) && std::isfinite(e_br) && std::isfinite(e_roll)) {
    // E = mu v^2 / 2 with mu = m0 N1 N2 / (N1 + N2) (the seed's and the recipe's definition).
    const double n = c.n1 + c.n2, nmu = c.n1 * c.n2 / n;
    const double e = 0.5 * m0 * nmu * c.velocity * c.velocity;
    c.e_over_n_ebr = e / (n * e_br);
    c.e_over_n_eroll = e / (n * e_roll);
    c.e_over_nmu_ebr = e / (nmu * e_br);
  } else {
    c.e_over_n_ebr = r.E_over_N_Ebr.value_or(NAN);
    c.e_over_n_eroll = r.E_over_N_Eroll.value_or(NAN);
    c.e_over_nmu_ebr = r.E_over_Nmu_Ebr.value_or(NAN);
  }
  for (const auto& f : r.fragments) {
    Fragment fr;
    fr.x = static_cast<double>(f.n);
    fr.phi = f.phi_sigma.value_or(NAN);
    fr.from_projectile = f.from_projectile ? static_cast<double>(*f.from_projectile) : NAN;
    // A compacted record (scripts/compact_results.py) lists equal small fragments once, with
    // their number in "count".
    fr.weight = static_cast<double>(f.count);
    c.fragments.push_back(fr);
  }
  if (!std::isfinite(c.phi_ini)) {  // fall back to the nominal class value
    c.phi_ini = c.phi_label > 0 ? c.phi_label : NAN;
  }
  return c;
}

std::vector<Collision> select_compatible(std::vector<Collision> cs, const FitOptions& o) {
  auto values = [&](auto get) {
    std::set<std::string> v;
    for (const auto& c : cs) v.insert(get(c));
    return v;
  };
  auto list = [](const std::set<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + (x.empty() ? std::string("(none)") : x);
    return out;
  };
  const auto fakes = values([](const Collision& c) { return std::string(c.fake ? "fake" : "engine"); });
  if (fakes.size() > 1) throw Error("analyse: the results mix fake-runner records with engine records; analyse them apart");
  if (!o.model.empty()) {
    std::vector<Collision> keep;
    for (auto& c : cs)
      if (c.model == o.model) keep.push_back(std::move(c));
    if (keep.empty()) throw Error(fmt::format("analyse: --model {}: no record of that model", o.model));
    cs = std::move(keep);
  }
  const auto models = values([](const Collision& c) { return c.model; });
  if (models.size() > 1)
    throw Error(fmt::format("analyse: the results hold {} contact models ({}); choose one with --model", models.size(), list(models)));
  const auto materials = values([](const Collision& c) { return c.material; });
  if (materials.size() > 1)
    throw Error(fmt::format("analyse: the results hold {} materials ({}); analyse them apart", materials.size(), list(materials)));
  const auto versions = values([](const Collision& c) { return c.version; });
  if (versions.size() > 1 && !o.allow_mixed_versions)
    throw Error(fmt::format("analyse: the results were written by {} program versions ({}); rerun them with one, or pass "
                            "--allow-mixed-versions",
                            versions.size(), list(versions)));
  return cs;
}

}  // namespace sand::analysis
