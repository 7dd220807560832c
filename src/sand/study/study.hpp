#pragma once
/// \file study.hpp
/// A parameter study: one TOML file -> a deterministic list of collision tasks.
///
/// The seed (Paszun & Dominik 2009, section "Parameter space", Table "parameter-space") samples
/// the relative velocity v, the aggregate class (its filling factor phi_sigma), the impact
/// parameter b/b_max (b_max = R_out,1 + R_out,2) and the mass ratio m1/m2, with six orientations
/// per parameter point. A study file lists these axes; expand() forms their product
///   class x contact model x mass ratio x velocity x b/b_max x realisation x orientation
/// in that order. Each task gets a stable id (64-bit FNV-1a hash of its canonical inputs, as 16
/// hex digits) and a seed derived from the study seed and the task's *values* (not its position),
/// so adding a velocity to a study does not change the ids or seeds of the existing tasks.
/// The file format is documented in docs/study.md.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/collision/collision.hpp"
#include "sand/core/material.hpp"
#include "sand/physics/system.hpp"

namespace sand::study {

/// One aggregate class of the study (a generator spec, or files).
struct AggregateClass {
  std::string name;
  aggregate::GeneratorSpec generator;  // used when file is empty; n is the target's size
  std::string file;                    // target (and projectile unless projectile_file) from a file
  std::string projectile_file;         // optional projectile file for file classes
  double phi = 0.0;                    // nominal phi_sigma for tables; 0 = use the measured one
  std::uint64_t seed = 0;              // generator seed of the class (derived when not given)
};

struct Study {
  std::string name;
  std::string path;                    // the TOML file ("" when parsed from a string)
  std::uint64_t seed = 1;
  int orientations = 6;                // per parameter point (the seed uses 6)
  bool aggregate_per_orientation = false;  // new aggregates (not only orientations) per orientation
  /// Aggregate realisations per class: each realisation is a new pair of generated aggregates
  /// (new generator seeds), run at every orientation. Replicates of a cell = realisations x
  /// orientations; the bootstrap treats each (realisation, orientation) as one replicate.
  int realisations = 1;
  /// true: a replicate's orientation seed does not depend on the velocity, so every velocity of a
  /// class sees the same geometry (the seed's low-energy M_G rows repeat to the digit, as if it
  /// did); false (older studies): a seed per task.
  bool shared_orientations = false;
  std::string material_spec = "quartz";
  Material material = Material::quartz();
  physics::EngineOptions engine;       // threads is always 1: one collision per core
  double max_sim_time = 0.0;           // [s] per collision; 0 = automatic
  double max_wall_seconds = 0.0;       // [s] per collision; 0 = none
  std::vector<double> velocities;      // [cm/s]
  std::vector<double> b_fracs;         // b / b_max in [0, 1)
  std::vector<double> mass_ratios;     // m_projectile / m_target in (0, 1]
  std::vector<physics::ContactModel> models;  // contact-model axis (default: one, pd09 or the material's)
  std::vector<AggregateClass> classes;
};

struct Task {
  std::size_t index = 0;               // position in the expansion
  std::string id;                      // 16 hex digits, hash of the inputs
  std::string class_name;
  double phi = 0.0;                    // nominal phi_sigma of the class (0 = measured)
  std::optional<double> mass_ratio;    // nominal m_p/m_t; empty for file classes
  double velocity = 0.0;               // [cm/s]
  double b_frac = 0.0;
  int orientation = 0;
  int realisation = 0;                 // aggregate realisation (0 when the study has one)
  physics::ContactModel model = physics::default_contact_model();
  std::uint64_t seed = 0;
  std::size_t n_projectile = 0, n_target = 0;  // 0 when read from files (known after the run)
  collision::CollisionSpec spec;

  /// The "task" object stored with each result line.
  [[nodiscard]] nlohmann::json to_json(const Study& study) const;
};

/// Parses a study file. Throws sand::Error "FILE:LINE: ..." naming the key and the bad value for
/// unknown keys, wrong types, bad units and out-of-range values.
[[nodiscard]] Study load_study(const std::string& path);
/// Same from a string; `source` names it in messages; relative file paths are resolved
/// against `base_dir`.
[[nodiscard]] Study parse_study(const std::string& text, const std::string& source, const std::string& base_dir = ".");

/// All tasks of the study, in the documented order, with ids and seeds.
[[nodiscard]] std::vector<Task> expand(const Study& study);

/// The deterministic share I of K (job arrays): tasks with index % K == I, in order.
[[nodiscard]] std::vector<Task> share(const std::vector<Task>& tasks, std::size_t index, std::size_t count);

/// Canonical JSON of a collision spec: everything that determines the outcome (the engine's
/// options from their table, physics/engine_options.hpp; every material input; the aggregate
/// sources). What the first studies hashed is always in it; anything added since only when it
/// differs from its default, so that the ids of committed results (resumed by id) never change.
[[nodiscard]] nlohmann::json spec_json(const collision::CollisionSpec& spec);
/// A task's id: 16 hex digits of the 64-bit FNV-1a hash of spec_json(spec) with the class name.
[[nodiscard]] std::string task_id(const collision::CollisionSpec& spec, const std::string& class_name);

}  // namespace sand::study
