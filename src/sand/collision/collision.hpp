#pragma once
/// \file collision.hpp
/// One collision of two aggregates: set-up, run to a settled outcome, fragments. The result is
/// a record (record/collision_record.hpp), whose one serializer makes the JSON of
/// `sand collide --json` and of a sweep's results line; its keys are documented in
/// docs/collision.md.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/aggregate/generate.hpp"
#include "sand/core/material.hpp"
#include "sand/physics/system.hpp"
#include "sand/record/collision_record.hpp"

namespace sand::collision {

/// An aggregate from a file or from a generator.
struct AggregateSource {
  std::string file;                    // extended XYZ; used when not empty
  aggregate::GeneratorSpec generator;  // used when file is empty
  /// In memory (library callers such as the Python package); used before file and generator.
  std::optional<aggregate::Aggregate> monomers;
};

struct CollisionSpec {
  AggregateSource projectile, target;
  double velocity = 100.0;     // relative velocity [cm/s]
  double b_frac = 0.0;         // impact parameter / (R_out,1 + R_out,2), in [0, 1)
  std::uint64_t seed = 1;      // orientations (and generation where a generator has seed 0)
  Material material = Material::quartz();
  physics::EngineOptions engine;
  double max_sim_time = 0.0;   // [s]; 0 = automatic from the crossing time
  double max_wall_seconds = 0.0;  // 0 = no wall-clock limit
  std::string frames_file;     // optional trajectory (extended XYZ, OVITO) written here
  std::size_t frame_every = 0; // steps between frames; 0 = automatic
  std::string pictures_prefix; // optional before/after PNGs: PREFIX-before.png, PREFIX-after.png
};

/// The spec as JSON (the "inputs" of a record).
[[nodiscard]] nlohmann::json to_json(const CollisionSpec& spec);

/// Runs the collision and returns its record. Throws sand::Error on bad input.
[[nodiscard]] record::CollisionRecord collide(const CollisionSpec& spec);
/// The same as its JSON: record::to_json(collide(spec)).
[[nodiscard]] nlohmann::json collide_json(const CollisionSpec& spec);

/// Optional hooks for library callers (the Python package); the CLI and sweeps use none.
struct CollideHooks {
  /// Called after every settling check with the simulated time since the approach began and
  /// the time limit [s]; returning false stops the run ("not settled: stopped by the caller").
  std::function<bool(double t, double t_max)> progress;
  /// Filled when set, projectile monomers first: the positions at the start of the approach
  /// (after relaxation) [cm], the final positions [cm] and velocities [cm/s], and the fragment
  /// of each monomer as an index into the record's "fragments" (0 = the largest).
  std::vector<Vec3>* initial_positions = nullptr;
  std::vector<Vec3>* final_positions = nullptr;
  std::vector<Vec3>* final_velocities = nullptr;
  std::vector<int>* fragment_of = nullptr;
};
[[nodiscard]] record::CollisionRecord collide(const CollisionSpec& spec, const CollideHooks& hooks);

}  // namespace sand::collision
