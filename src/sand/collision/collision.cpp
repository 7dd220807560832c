#include "sand/collision/collision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>

#include "sand/aggregate/structure.hpp"
#include "sand/collision/classify.hpp"
#include "sand/collision/fragments.hpp"
#include "sand/collision/settling.hpp"
#include "sand/collision/setup.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/rng.hpp"
#include "sand/core/scaling.hpp"
#include "sand/physics/engine_options.hpp"

namespace sand::collision {
namespace {

nlohmann::json source_json(const AggregateSource& s) {
  if (s.monomers) return {{"in_memory", true}, {"n", s.monomers->size()}, {"monomer_radius", s.monomers->monomer_radius},
                          {"info", s.monomers->info}};
  if (!s.file.empty()) return {{"file", s.file}};
  const auto& g = s.generator;
  return {{"method", g.method}, {"n", g.n}, {"df", g.df}, {"kf", g.kf}, {"monomer_radius", g.monomer_radius},
          {"seed", g.seed}};
}

record::Budget budget_record(const physics::EnergyBudget& b) {
  record::Budget r;
  r.kinetic_translation = b.kinetic_translation;
  r.kinetic_rotation = b.kinetic_rotation;
  r.elastic_normal = b.elastic_normal;
  r.elastic_rolling = b.elastic_rolling;
  r.elastic_sliding = b.elastic_sliding;
  r.elastic_twisting = b.elastic_twisting;
  r.dissipated_rolling = b.dissipated_rolling;
  r.dissipated_sliding = b.dissipated_sliding;
  r.dissipated_twisting = b.dissipated_twisting;
  r.dissipated_breaking = b.dissipated_breaking;
  r.dissipated_breaking_extra = b.dissipated_breaking_extra;
  r.dissipated_first_contact = b.dissipated_first_contact;
  r.dissipated_damping = b.dissipated_damping;
  r.event_energy_pending = b.event_energy_pending;
  r.total = b.total();  // with the relaxation's loss, which is not a channel of the record
  return r;
}

void write_frame(std::ofstream& out, const physics::System& sys, std::span<const int> labels, std::size_t n1) {
  const auto x = sys.positions();
  out << x.size() << '\n'
      << "Time=" << sys.time() << " units=cm Properties=species:S:1:pos:R:3:radius:R:1:origin:I:1:fragment:I:1\n";
  const double r = sys.material().radius;
  for (std::size_t i = 0; i < x.size(); ++i) {
    out << "Si " << x[i].x << ' ' << x[i].y << ' ' << x[i].z << ' ' << r << ' ' << (i < n1 ? 0 : 1) << ' '
        << (labels.empty() ? 0 : labels[i]) << '\n';
  }
}

/// The record's inputs and the collision's scales, before anything runs.
record::CollisionRecord record_header(const CollisionSpec& spec, const SetUp& set, const DerivedConstants& dc,
                                      double impact_energy) {
  const std::size_t n1 = set.n1, n2 = set.n2;
  record::CollisionRecord out;
  out.program = program_info();
  out.material = material_json(spec.material);
  out.model = physics::model_json(spec.engine.model, spec.engine.break_cost, dc);  // its registry row
  out.seed = spec.seed;
  out.inputs = to_json(spec);
  out.units = "cgs: cm, g, s, erg, cm/s";
  out.N1 = n1;
  out.N2 = n2;
  out.projectile_phi_sigma = set.projectile_structure.phi_sigma;
  out.target_phi_sigma = set.target_structure.phi_sigma;
  out.projectile_r_out = set.projectile_structure.r_out;
  out.target_r_out = set.target_structure.r_out;
  out.phi_sigma_convention = set.projectile_structure.area_method;
  out.b = set.impact_parameter;
  out.b_max = set.b_max;
  out.E = impact_energy;
  const ScaledEnergies se =
      scale_energy(impact_energy, static_cast<double>(n1), static_cast<double>(n2), dc.E_br, dc.E_roll);
  out.E_over_N_Ebr = se.E_over_N_Ebr;
  out.E_over_N_Eroll = se.E_over_N_Eroll;
  out.E_over_Nmu_Ebr = se.E_over_Nmu_Ebr;
  out.E_over_Eroll = se.E_over_Eroll;
  return out;
}

/// What the run until the outcome has settled (or a limit) found.
struct RunOutcome {
  std::string reason;
  bool touched = false;
  std::size_t pairs_meeting_later = 0;  // large-fragment pairs that can meet only after the time limit
  double step_seconds = 0;              // wall time inside System::run (the stepping itself) [s]
  double run_seconds = 0;               // wall time of the whole run, steps, checks and frames [s]
};

/// Steps the system until the outcome has settled (docs/collision.md, "Settling"), the aggregates
/// missed, or a limit was reached; writes frames on the way.
RunOutcome run_until_settled(physics::System& sys, const CollisionSpec& spec, const SetUp& set,
                             const DerivedConstants& dc, const CollideHooks& hooks, double quiet_window,
                             double max_time, std::ofstream& frames, std::uint64_t frame_every, std::uint64_t made0,
                             const std::function<double()>& wall_seconds) {
  RunOutcome res;
  std::string& settle_reason = res.reason;
  bool& touched = res.touched;
  std::size_t& pairs_meeting_later = res.pairs_meeting_later;
  std::vector<int> labels;
  std::vector<FragmentMotion> motion;
  const std::size_t n1 = set.n1, n2 = set.n2, n = n1 + n2;
  const double dt = sys.dt();
  const double run_start = wall_seconds();
  if (!set.will_touch) {
    settle_reason = "miss: the straight-line paths never bring two monomers into contact";
  } else {
    // Settling (docs/collision.md): the outcome is what the seed measures -- the fragments'
    // masses and the largest fragments' structure. It is final when the list of fragment sizes
    // and the body-frame phi of the (up to) three largest fragments have not changed for the
    // quiet window, and no two fragments can come within reach of each other before the
    // simulated-time limit. Ringing inside a fragment, or a fragment turning, does not hold it.
    const std::uint64_t check_every = std::max<std::uint64_t>(50, static_cast<std::uint64_t>(quiet_window / dt / 20));
    const double phi_every = 0.2 * quiet_window;  // phi is costlier: at most 5 times a window
    const double contact_distance = 2.0 * spec.material.radius;
    std::vector<std::size_t> ref_sizes;
    std::vector<double> ref_phi;
    double last_change = sys.time(), last_phi = -1e300;
    bool phi_ref_valid = false;  // ref_phi measured since the sizes last changed
    const double t_start = sys.time();
    auto largest_phi = [&](const std::vector<int>& lab, const std::vector<std::size_t>& sizes_by_label) {
      std::vector<std::size_t> order(sizes_by_label.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return sizes_by_label[a] > sizes_by_label[b]; });
      std::vector<double> phis;
      const auto xs = sys.positions();
      for (std::size_t r = 0; r < std::min<std::size_t>(3, order.size()); ++r) {
        if (sizes_by_label[order[r]] < 3) break;
        std::vector<Vec3> pts;
        pts.reserve(sizes_by_label[order[r]]);
        for (std::size_t i = 0; i < n; ++i)
          if (static_cast<std::size_t>(lab[i]) == order[r]) pts.push_back(xs[i]);
        phis.push_back(body_frame_phi(pts, spec.material.radius, 32, spec.engine.threads));
      }
      return phis;
    };
    while (true) {
      // Whole blocks of steps (one thread team per block, the common step fused; the same
      // trajectory as single steps), cut at the frames.
      for (std::uint64_t k = 0; k < check_every;) {
        std::uint64_t block = check_every - k;
        if (frames.is_open()) block = std::min(block, frame_every - sys.step_count() % frame_every);
        const double s0 = wall_seconds();
        sys.run(block);
        res.step_seconds += wall_seconds() - s0;
        k += block;
        if (frames.is_open() && sys.step_count() % frame_every == 0) write_frame(frames, sys, labels, n1);
      }
      if (sys.contacts_made() != made0) touched = true;
      const double t = sys.time() - t_start;  // since the approach began
      if (!touched) {
        // Never touched and already past each other: a miss (possible for grazing paths once
        // relaxation has shrunk the aggregates slightly).
        Vec3 c1, c2, u1, u2;
        const auto xs = sys.positions();
        const auto vs = sys.velocities();
        for (std::size_t i = 0; i < n; ++i) {
          (i < n1 ? c1 : c2) += xs[i];
          (i < n1 ? u1 : u2) += vs[i];
        }
        if (dot(c1 / double(n1) - c2 / double(n2), u1 / double(n1) - u2 / double(n2)) > 0.0) {
          settle_reason = "miss: the aggregates passed each other without touching";
          break;
        }
      } else {
        labels = connected_components(n, sys.contacts());
        std::vector<std::size_t> by_label;
        for (const int l : labels) {
          if (static_cast<std::size_t>(l) >= by_label.size()) by_label.resize(static_cast<std::size_t>(l) + 1, 0);
          ++by_label[static_cast<std::size_t>(l)];
        }
        std::vector<std::size_t> sizes = by_label;
        std::sort(sizes.begin(), sizes.end(), std::greater<>());
        if (!settling::same_outcome(sizes, ref_sizes)) {
          // The phi reference is taken at the first phi check after the sizes stopped
          // changing, not now: while fragments still come and go (every check, in an
          // erosion) the phi of the largest three would be measured at each check for nothing.
          ref_sizes = sizes;
          phi_ref_valid = false;
          last_phi = sys.time();
          last_change = sys.time();
        } else if (sys.time() - last_phi >= phi_every) {
          const std::vector<double> phi = largest_phi(labels, by_label);
          last_phi = sys.time();
          bool moved = phi.size() != ref_phi.size();
          for (std::size_t r = 0; !moved && r < phi.size(); ++r)
            moved = std::abs(phi[r] - ref_phi[r]) > settling::kPhiTolerance * ref_phi[r];
          if (moved && phi_ref_valid) {
            ref_sizes = sizes;
            last_change = sys.time();
          }
          ref_phi = phi;
          phi_ref_valid = true;
        }
        if (phi_ref_valid && sys.time() - last_change >= quiet_window) {
          motion = fragment_motion(labels, sys.positions(), sys.velocities(), sys.angular_velocities(), dc.mass,
                                   dc.moment_of_inertia);
          // Only fragments that hold at least 1% of the mass each can change the outcome by meeting.
          std::vector<FragmentMotion> large;
          std::vector<int> large_labels;
          for (std::size_t c = 0; c < motion.size(); ++c) {
            if (static_cast<double>(motion[c].n) < settling::kLargeFraction * static_cast<double>(n)) continue;
            large.push_back(motion[c]);
            large_labels.push_back(static_cast<int>(c));
          }
          const double horizon = std::max(0.0, max_time - t);
          const std::size_t meet_now = pairs_that_can_meet(large, contact_distance, horizon);
          pairs_meeting_later = pairs_that_can_meet(large, contact_distance, 1e300) - meet_now;
          // Receding pairs still inside each other's extent: held while their nearest monomers
          // are within what their motion can close in a quiet window.
          const std::size_t entangled =
              meet_now == 0 ? receding_pairs_in_reach(labels, sys.positions(), motion, large_labels, contact_distance,
                                                      quiet_window)
                            : 0;
          if (meet_now == 0 && entangled == 0) {
            settle_reason = "settled: fragment masses and the largest fragments' phi unchanged for the quiet window, "
                            "no two large fragments can meet before the time limit";
            break;
          }
        }
      }
      if (t >= max_time) {
        settle_reason = "not settled: simulated-time limit reached";
        break;
      }
      if (hooks.progress && !hooks.progress(t, max_time)) {
        settle_reason = "not settled: stopped by the caller";
        break;
      }
      if (spec.max_wall_seconds > 0.0 && wall_seconds() >= spec.max_wall_seconds) {
        settle_reason = "not settled: wall-clock limit reached";
        break;
      }
    }
  }
  res.run_seconds = wall_seconds() - run_start;
  return res;
}

/// The fragments at the end: measured, largest first, classified.
struct FragmentTable {
  std::vector<record::FragmentRecord> fragments;
  std::vector<std::size_t> sizes;  // largest first
  std::vector<int> labels;         // fragment label of every monomer (connected_components order)
  double internal_kinetic = 0.0;   // [erg]
  std::string classification;
};

FragmentTable final_fragments(const physics::System& sys, const CollisionSpec& spec, const SetUp& set,
                              const DerivedConstants& dc, const CollideHooks& hooks, bool touched,
                              std::ofstream& frames) {
  const std::size_t n1 = set.n1, n = set.n1 + set.n2;
  FragmentTable table;
  std::vector<int>& labels = table.labels;
  const auto contacts = sys.contacts();
  labels = connected_components(n, contacts);
  const std::vector<FragmentMotion> motion = fragment_motion(labels, sys.positions(), sys.velocities(), sys.angular_velocities(), dc.mass,
                           dc.moment_of_inertia);
  if (frames.is_open()) write_frame(frames, sys, labels, n1);

  // Fragments, largest first (ties: lowest label, which is deterministic).
  std::vector<std::size_t> order(motion.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return motion[a].n > motion[b].n; });
  std::vector<std::vector<Vec3>> members(motion.size());
  std::vector<std::size_t> from_projectile(motion.size(), 0);
  const auto x = sys.positions();
  for (std::size_t i = 0; i < n; ++i) {
    members[static_cast<std::size_t>(labels[i])].push_back(x[i]);
    if (i < n1) ++from_projectile[static_cast<std::size_t>(labels[i])];
  }
  std::vector<record::FragmentRecord>& fragments = table.fragments;
  std::vector<std::size_t>& sizes = table.sizes;
  std::vector<std::size_t> sizes_from_projectile;
  ShapeSummary final_shape;
  double& internal_kinetic = table.internal_kinetic;
  for (const std::size_t f : order) {
    aggregate::Aggregate piece;
    piece.positions = members[f];
    piece.monomer_radius = spec.material.radius;
    aggregate::MeasureOptions mo;
    mo.orientations = piece.size() > 1 ? set.measure_orientations : 1;
    const auto s = aggregate::measure(piece, mo);
    record::FragmentRecord fr;
    fr.n = motion[f].n;
    fr.mass = static_cast<double>(motion[f].n) * dc.mass;
    fr.phi_sigma = s.phi_sigma;
    fr.r_out = s.r_out;
    fr.r_g = s.r_g;
    fr.r_sigma = s.r_sigma;
    fr.from_projectile = from_projectile[f];
    fr.velocity = motion[f].velocity;
    fr.speed = norm(motion[f].velocity);
    fragments.push_back(fr);
    sizes.push_back(motion[f].n);
    sizes_from_projectile.push_back(from_projectile[f]);
    internal_kinetic += motion[f].internal_kinetic;
    if (sizes.size() == 1) {
      final_shape.phi_sigma = s.phi_sigma;
      final_shape.gyration = gyration_eigenvalues(piece.positions);
    }
  }
  if (hooks.final_positions) hooks.final_positions->assign(x.begin(), x.end());
  if (hooks.final_velocities) hooks.final_velocities->assign(sys.velocities().begin(), sys.velocities().end());
  if (hooks.fragment_of) {
    std::vector<int> rank(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) rank[order[k]] = static_cast<int>(k);
    hooks.fragment_of->resize(n);
    for (std::size_t i = 0; i < n; ++i) (*hooks.fragment_of)[i] = rank[static_cast<std::size_t>(labels[i])];
  }
  ClassifyInput ci;
  ci.n_total = n;
  ci.touched = touched;
  ci.fragment_sizes = sizes;
  ci.from_projectile = sizes_from_projectile;
  ci.touching = set.touching_shape;
  ci.final = final_shape;
  table.classification = classify(ci);
  return table;
}

}  // namespace

nlohmann::json to_json(const CollisionSpec& spec) {
  return {{"projectile", source_json(spec.projectile)},
          {"target", source_json(spec.target)},
          {"velocity", spec.velocity},
          {"b_frac", spec.b_frac},
          {"seed", spec.seed},
          {"engine", physics::engine_json(spec.engine)},
          {"max_sim_time", spec.max_sim_time},
          {"max_wall_seconds", spec.max_wall_seconds}};
}

record::CollisionRecord collide(const CollisionSpec& spec) { return collide(spec, CollideHooks{}); }

nlohmann::json collide_json(const CollisionSpec& spec) { return record::to_json(collide(spec)); }

record::CollisionRecord collide(const CollisionSpec& spec, const CollideHooks& hooks) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall_seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  if (!std::isfinite(spec.velocity) || spec.velocity <= 0.0) {
    throw Error("collide: velocity must be positive and finite, got " + std::to_string(spec.velocity) + " cm/s");
  }
  if (!std::isfinite(spec.b_frac) || spec.b_frac < 0.0 || spec.b_frac >= 1.0) {
    throw Error("collide: b_frac must be in [0, 1), got " + std::to_string(spec.b_frac));
  }
  spec.material.validate();
  const DerivedConstants dc = derive(spec.material);

  SetUp set = set_up(spec);
  const std::size_t n1 = set.n1, n2 = set.n2, n = n1 + n2;
  const double reduced_n = static_cast<double>(n1) * static_cast<double>(n2) / static_cast<double>(n);
  const double mu = dc.mass * reduced_n;
  const double impact_energy = 0.5 * mu * spec.velocity * spec.velocity;  // [erg]

  record::CollisionRecord out = record_header(spec, set, dc, impact_energy);

  physics::System& sys = *set.system;
  const double dt = sys.dt();
  const double r_sum = set.projectile_structure.r_out + set.target_structure.r_out;
  const double crossing_time = r_sum / spec.velocity;
  const double quiet_window = std::max(3000.0 * dt, 0.2 * crossing_time);
  const double max_time = spec.max_sim_time > 0.0 ? spec.max_sim_time : 10.0 * crossing_time + 10.0 * quiet_window;

  const physics::EnergyBudget initial = sys.energy();
  const Vec3 p0 = sys.momentum(), l0 = sys.angular_momentum();
  const std::uint64_t made0 = sys.contacts_made(), broken0 = sys.contacts_broken();
  if (hooks.initial_positions) hooks.initial_positions->assign(sys.positions().begin(), sys.positions().end());

  std::ofstream frames;
  if (!spec.frames_file.empty()) {
    frames.open(spec.frames_file);
    if (!frames) throw Error("collide: cannot write frames file '" + spec.frames_file + "'");
    frames.precision(10);
  }
  const std::uint64_t frame_every =
      spec.frame_every > 0 ? spec.frame_every : std::max<std::uint64_t>(1, static_cast<std::uint64_t>(max_time / dt / 200));

  const RunOutcome run =
      run_until_settled(sys, spec, set, dc, hooks, quiet_window, max_time, frames, frame_every, made0, wall_seconds);
  const bool touched = run.touched;
  const std::string& settle_reason = run.reason;
  const std::size_t pairs_meeting_later = run.pairs_meeting_later;
  const double final_start = wall_seconds();
  const FragmentTable table = final_fragments(sys, spec, set, dc, hooks, touched, frames);
  const double final_seconds = wall_seconds() - final_start;
  const std::vector<int>& labels = table.labels;
  const std::vector<std::size_t>& sizes = table.sizes;

  const physics::EnergyBudget final_budget = sys.energy();
  const Vec3 p1 = sys.momentum(), l1 = sys.angular_momentum();
  const double momentum_scale = mu * spec.velocity;
  out.fragments = table.fragments;
  out.n_fragments = sizes.size();
  out.largest_fraction = static_cast<double>(sizes.front()) / static_cast<double>(n);
  out.classification = table.classification;
  out.touched = touched;
  out.settled = settle_reason.rfind("not settled", 0) != 0;
  out.settle_reason = settle_reason;
  record::Settling& st = out.settling.emplace();
  st.quiet_window = quiet_window;
  st.phi_tolerance = settling::kPhiTolerance;
  st.large_fraction = settling::kLargeFraction;
  st.large_mass_tolerance = settling::kLargeMassTolerance;
  st.count_tolerance = settling::kCountTolerance;
  st.small_mass_tolerance = settling::kSmallMassTolerance;
  st.max_sim_time = max_time;
  st.pairs_meeting_after_limit = pairs_meeting_later;
  st.units = "s";
  out.touching_phi_sigma = set.touching_shape.phi_sigma;
  out.sim_time = sys.time() - set.relax_time;
  out.relax_time = set.relax_time;
  out.dt = dt;
  out.steps = sys.step_count() - set.relax_steps;
  out.contacts_made = sys.contacts_made() - made0;
  out.contacts_broken = sys.contacts_broken() - broken0;
  out.breaks_refused = sys.breaks_refused();
  // The flat copies of the dissipated channels (for sweeps and tables) are written from final.
  out.energy = record::Energy{impact_energy, budget_record(initial), budget_record(final_budget),
                              table.internal_kinetic, (final_budget.total() - initial.total()) / impact_energy};
  out.conservation = record::Conservation{norm(p1 - p0) / momentum_scale,
                                          norm(l1 - l0) / (momentum_scale * std::max(r_sum, 1e-30))};
  double pictures_seconds = 0;
  if (!spec.pictures_prefix.empty()) {
    const double p0w = wall_seconds();
    write_pictures(spec, set, sys, labels);
    pictures_seconds = wall_seconds() - p0w;
  }
  const double wall = wall_seconds();
  // Where the wall time went: set-up (loading, measures, placement), relaxation, the steps
  // themselves, the settling checks between them (fragments, phi, frames), the final fragment
  // table (their measures) and the pictures; the record's own writing comes after this.
  record::Timing& tm = out.timing.emplace();
  tm.wall_seconds = wall;
  tm.set_up_seconds = set.prepare_seconds;
  tm.relax_seconds = set.relax_seconds;
  tm.step_seconds = run.step_seconds;
  tm.settle_check_seconds = run.run_seconds - run.step_seconds;
  tm.final_fragments_seconds = final_seconds;
  tm.pictures_seconds = pictures_seconds;
  tm.relax_steps = set.relax_steps;
  tm.monomer_steps_per_second =
      wall > 0 ? static_cast<double>(n) * static_cast<double>(sys.step_count()) / wall : 0.0;
  tm.units = "s";
  return out;
}

}  // namespace sand::collision
