#include "sand/cli/collide_common.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "sand/analysis/hdf5_out.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/material_option.hpp"
#include "sand/core/error.hpp"
#include "sand/core/units.hpp"
#include "sand/physics/engine_options.hpp"

namespace sand::cli {

void add_engine_number_options(CLI::App* cmd, std::map<std::string, std::string>& values) {
  for (const auto& e : physics::engine_options()) {
    if (e.cli.empty() || e.kind != physics::EngineOption::Kind::number || e.key == "break_cost") continue;
    cmd->add_option(fmt::format("--{}", e.cli), values[std::string(e.key)],
                    fmt::format("{}{}; {} (default {})", e.description,
                                e.unit.empty() ? "" : fmt::format(" [{}, or with a unit]", e.unit), range_text(e),
                                e.get(physics::EngineOptions{}).dump()));
  }
}

void apply_engine_number_options(const std::map<std::string, std::string>& values, physics::EngineOptions& engine) {
  for (const auto& [key, text] : values) {
    if (text.empty()) continue;
    const auto& e = physics::engine_option(key);
    const std::string flag = fmt::format("--{}", e.cli);
    physics::set_number(engine, e, units::parse(text, e.dimension, flag), flag);
  }
}

void add_collide_options(CLI::App* cmd, CollideOptions& o, bool velocity_required) {
  auto* v = cmd->add_option("--v,--velocity", o.velocity, "relative velocity (cgs cm/s, or with a unit: 1m/s)");
  if (velocity_required) v->required();
  cmd->add_option("--b-frac", o.b_frac, "impact parameter b / (R_out,1 + R_out,2), in [0, 1)")
      ->check(real_in(0.0, 1.0, false, true));
  cmd->add_option("--seed", o.seed, "seed for orientations (and generated aggregates)")->transform(seed_value());
  cmd->add_flag("--json", o.json, "print the outcome record as JSON");
  cmd->add_option("-o,--out", o.out_dir, "write collision.json, pictures and frames into this folder");
  cmd->add_flag("--frames", o.frames, "with -o: write the trajectory DIR/frames.xyz (extended XYZ, OVITO)");
  cmd->add_flag("--hdf5", o.hdf5, "with -o and --frames: also write the trajectory as DIR/frames.h5 (HDF5)");
  cmd->add_flag("!--no-pictures", o.pictures, "with -o: do not write the before/after pictures");
  cmd->add_option("--threads", o.threads, "OpenMP threads for the engine")->transform(integer_in(1, 1024));
  add_engine_number_options(cmd, o.engine);
  cmd->add_option("--model", o.model, "contact-model preset: " + physics::contact_model_names() +
                                         " (default: the material file's `model`, else pd09; docs/contact-models.md)");
  cmd->add_option("--break-cost", o.break_cost,
                  "with --model break-cost: the share beta in [0, 1] of E_br - E_break_jkr a break costs")
      ->check(real_in(0.0, 1.0));
  cmd->add_option("--first-contact", o.first_contact,
                  "with --model break-cost: the first-contact loss at every contact formation or once per pair")
      ->check(CLI::IsMember({"every", "once"}));
  add_material_option(cmd, o.material, "--material-file");
  cmd->add_option("--max-time", o.max_time, "simulated-time limit (s or with a unit); default automatic");
  cmd->add_option("--max-wall", o.max_wall, "wall-clock limit [s]; 0 = none")->check(real_in(0.0, 1e9));
}

void apply_collide_options(const CollideOptions& o, collision::CollisionSpec& spec) {
  spec.velocity = units::parse(o.velocity, units::Dimension::velocity, "--v");
  spec.b_frac = o.b_frac;
  spec.seed = o.seed;
  spec.material = Material::resolve(o.material);
  spec.engine.threads = o.threads;
  apply_engine_number_options(o.engine, spec.engine);
  spec.engine.model = physics::resolve_contact_model(o.model, spec.material, "--model");
  spec.engine.break_cost = physics::break_cost_from_options(spec.engine.model, o.break_cost, o.first_contact, "");
  spec.max_sim_time = o.max_time.empty() ? 0.0 : units::parse(o.max_time, units::Dimension::time, "--max-time");
  if (!o.max_time.empty()) require_positive(spec.max_sim_time, "--max-time", o.max_time);
  spec.max_wall_seconds = o.max_wall;
  if (o.hdf5 && (o.out_dir.empty() || !o.frames)) throw Error("--hdf5 needs -o DIR and --frames");
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) throw Error("-o: cannot create folder '" + o.out_dir + "': " + ec.message());
    if (o.frames) spec.frames_file = o.out_dir + "/frames.xyz";
    if (o.pictures) spec.pictures_prefix = o.out_dir + "/collision";
  }
}

int run_and_report(const CollideOptions& o, collision::CollisionSpec& spec) {
  const record::CollisionRecord r = collision::collide(spec);
  const nlohmann::json j = record::to_json(r);
  if (o.hdf5) analysis::write_frames_hdf5(spec.frames_file, o.out_dir + "/frames.h5");
  if (!o.out_dir.empty()) {
    const std::string path = o.out_dir + "/collision.json";
    std::ofstream f(path);
    if (!f) throw Error("cannot write '" + path + "'");
    f << j.dump(2) << '\n';
  }
  if (o.json) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  // collide fills every field of the record.
  const record::Budget& e = r.energy.value().final.value();
  std::printf("collision: N1 = %zu (phi_sigma %.3f), N2 = %zu (phi_sigma %.3f), v = %.4g cm/s, b = %.3g b_max\n",
              r.N1, r.projectile_phi_sigma.value(), r.N2, r.target_phi_sigma.value(), spec.velocity, spec.b_frac);
  std::printf("contact model: %s%s (docs/contact-models.md)\n", r.model["description"].get<std::string>().c_str(),
              spec.engine.model == physics::default_contact_model() ? " (pd09, the default)" : "");
  std::printf("impact energy E = %.4g erg = %.4g N E_br = %.4g N E_roll\n", r.E.value(), r.E_over_N_Ebr.value(),
              r.E_over_N_Eroll.value());
  std::printf("outcome: %s, %zu fragment(s), largest holds %.1f%% of the mass (phi_sigma %.3f)\n",
              r.classification.value().c_str(), r.n_fragments.value(), 100.0 * r.largest_fraction.value(),
              r.fragments.front().phi_sigma.value());
  std::printf("%s after %.4g s simulated (%llu steps of %.3g s), %.1f s wall\n", r.settle_reason.value().c_str(),
              r.sim_time.value(), static_cast<unsigned long long>(r.steps.value()), r.dt.value(),
              r.timing.value().wall_seconds);
  std::printf("energy [erg]: rolling %.3g, sliding %.3g, twisting %.3g, breaking %.3g (+ %.3g break cost), "
              "first contact %.3g; budget closes to %.1e of E\n",
              e.dissipated_rolling, e.dissipated_sliding, e.dissipated_twisting, e.dissipated_breaking,
              e.dissipated_breaking_extra, e.dissipated_first_contact, r.energy->closure.value());
  if (!o.out_dir.empty()) std::printf("wrote %s/collision.json%s\n", o.out_dir.c_str(),
                                      spec.pictures_prefix.empty() ? "" : " and the pictures");
  return 0;
}

}  // namespace sand::cli
