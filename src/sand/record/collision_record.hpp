#pragma once
/// \file collision_record.hpp
/// The record of one collision as a value type, with its one serializer and its one reader.
///
/// `sand::collision::collide` fills a CollisionRecord; `to_json` makes the JSON that
/// `sand collide --json` prints, a sweep appends as one line of its results file and Python
/// gets as a dict; `record_from_json` reads such a line back, for the analysis and for tools.
/// The keys are documented in docs/collision.md ("The record") and docs/file-format.md.
///
/// Every record ever committed reads back and writes again to the same JSON
/// (`to_json(record_from_json(j))` dumps to the same text as `j`): the task ids and the resume
/// of the committed results depend on it (tests/collision/test_record.cpp checks committed
/// files). So a field that older records (or the fake runner's) lack is std::optional and is
/// written only when present; what collide writes is always present. Keys that the record does
/// not type (the study's "task", the "compacted" note of scripts/compact_results.py, the fake
/// runner's "fake") are kept in `extra` at the top level; inside the typed blocks an unknown key
/// is an error, since writing the record again would lose it.
///
/// This stage needs only core: the analysis reads records without the engine.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/core/vec3.hpp"

namespace sand::record {

/// One fragment at the end, largest first. collide writes every field; a compacted record
/// (scripts/compact_results.py) keeps only n, phi_sigma and from_projectile beyond its ten
/// largest fragments, and lists equal ones once with their number in `count`.
struct FragmentRecord {
  std::size_t n = 0;                          // monomers (required)
  std::optional<double> phi_sigma;            // always written by collide
  std::optional<std::size_t> from_projectile; // monomers that came from the projectile; always written by collide
  std::optional<double> mass;                 // [g]
  std::optional<double> r_out, r_g, r_sigma;  // [cm]
  std::optional<Vec3> velocity;               // centre-of-mass velocity [cm/s]
  std::optional<double> speed;                // |velocity| [cm/s]
  std::size_t count = 1;                      // equal fragments this entry stands for; written only when > 1
};

/// physics::EnergyBudget as the record writes it [erg]: the channels and the total (which also
/// holds the relaxation's artificial loss, not written as a channel of its own).
struct Budget {
  double kinetic_translation = 0, kinetic_rotation = 0;
  double elastic_normal = 0, elastic_rolling = 0, elastic_sliding = 0, elastic_twisting = 0;
  double dissipated_rolling = 0, dissipated_sliding = 0, dissipated_twisting = 0;
  double dissipated_breaking = 0, dissipated_breaking_extra = 0, dissipated_first_contact = 0, dissipated_damping = 0;
  double event_energy_pending = 0;
  double total = 0;
};

/// "energy" [erg]. The flat dissipated_* copies of the record (for sweeps and tables) are not
/// stored: they are written from `final`.
struct Energy {
  std::optional<double> impact;
  std::optional<Budget> initial, final;
  std::optional<double> internal_kinetic;  // of the fragments about their centres of mass
  std::optional<double> closure;           // (final total - initial total) / impact
};

/// "settling": the criteria of the run until the outcome has settled [s].
struct Settling {
  double quiet_window = 0, phi_tolerance = 0, large_fraction = 0, large_mass_tolerance = 0, count_tolerance = 0;
  std::optional<double> small_mass_tolerance;  // absent in records older than it
  double max_sim_time = 0;
  std::uint64_t pairs_meeting_after_limit = 0;
  std::string units = "s";
};

/// "conservation": drifts relative to the impact's momentum (and times R_out,1 + R_out,2).
struct Conservation {
  double momentum_drift = 0, angular_momentum_drift = 0;
};

/// "timing": where the wall time went [s]. The parts are absent in records older than them.
struct Timing {
  double wall_seconds = 0;
  std::optional<double> set_up_seconds, relax_seconds, step_seconds, settle_check_seconds, final_fragments_seconds,
      pictures_seconds;
  std::uint64_t relax_steps = 0;
  double monomer_steps_per_second = 0;
  std::optional<std::string> units;
};

struct CollisionRecord {
  // Provenance, JSON made in one place each (null: absent): program_info(), material_json(),
  // physics::model_json() (the contact model's registry row), collision::to_json(CollisionSpec).
  nlohmann::json program, material, model, inputs;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> units;

  std::size_t N1 = 0, N2 = 0;  // projectile and target monomers (required)
  std::optional<double> projectile_phi_sigma, target_phi_sigma, projectile_r_out, target_r_out;
  std::optional<std::string> phi_sigma_convention;
  std::optional<double> b, b_max;  // impact parameter and its maximum [cm]
  std::optional<double> E;         // impact energy [erg]
  std::optional<double> E_over_N_Ebr, E_over_N_Eroll, E_over_Nmu_Ebr, E_over_Eroll;

  std::vector<FragmentRecord> fragments;  // largest first (required, not empty)
  std::optional<std::size_t> n_fragments; // fragments at the end (the sum of the counts)
  std::optional<double> largest_fraction;
  std::optional<std::string> classification;
  std::optional<bool> touched, settled;
  std::optional<std::string> settle_reason;
  std::optional<Settling> settling;
  std::optional<double> touching_phi_sigma;
  std::optional<double> sim_time, relax_time, dt;  // [s]
  std::optional<std::uint64_t> steps, contacts_made, contacts_broken, breaks_refused;
  std::optional<Energy> energy;
  std::optional<Conservation> conservation;
  std::optional<Timing> timing;

  /// The keys the record does not type (an object; null when there are none): "task" (the
  /// study's), "compacted", "fake", and any other a writer added.
  nlohmann::json extra;

  /// extra["task"]["id"] when there is one, else "".
  [[nodiscard]] std::string task_id() const;
};

/// The record's JSON: the one serializer.
[[nodiscard]] nlohmann::json to_json(const CollisionRecord& record);

/// Reads a record back. Throws sand::Error, one line naming the record (its task id where it has
/// one) and the missing or malformed key, e.g. "results record 0c39...: fragment 3 has no
/// monomer count n". Required: N1 and N2 (whole numbers >= 1) and a non-empty "fragments" whose
/// every entry has n (and a count, where given, that is a whole number >= 1).
[[nodiscard]] CollisionRecord record_from_json(const nlohmann::json& j);

}  // namespace sand::record
