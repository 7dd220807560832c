#include "sand/study/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/rng.hpp"
#include "sand/core/scaling.hpp"

namespace sand::study {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const auto t = static_cast<long long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}h{:02}m{:02}s", t / 3600, (t / 60) % 60, t % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

nlohmann::json make_record(const Study& study, const Task& task, record::CollisionRecord result) {
  if (!result.extra.is_object()) result.extra = nlohmann::json::object();
  result.extra["task"] = task.to_json(study);
  if (result.program.is_null()) result.program = program_info();
  if (!result.seed) result.seed = task.seed;
  return record::to_json(result);
}

Runner fake_runner(double seconds) {
  return [seconds](const collision::CollisionSpec& spec) -> record::CollisionRecord {
    Rng rng(spec.seed);
    const double cost = seconds * (0.5 + rng.uniform());
    if (cost > 0) std::this_thread::sleep_for(std::chrono::duration<double>(cost));
    const std::size_t n1 = spec.projectile.file.empty() ? spec.projectile.generator.n : 10;
    const std::size_t n2 = spec.target.file.empty() ? spec.target.generator.n : 10;
    const DerivedConstants d = derive(spec.material);
    const double m1 = static_cast<double>(n1) * d.mass, m2 = static_cast<double>(n2) * d.mass;
    const double mu = m1 * m2 / (m1 + m2);
    const double e = 0.5 * mu * spec.velocity * spec.velocity;
    const double n = static_cast<double>(n1 + n2);
    const ScaledEnergies se = scale_energy(e, static_cast<double>(n1), static_cast<double>(n2), d.E_br, d.E_roll);
    const double x = se.E_over_N_Ebr;
    // Toy rule: a fraction 1 - exp(-x) of the monomers is chipped off as small pieces; grazing
    // impacts (b_frac > 0.6) separate the two aggregates.
    std::size_t left = n1 + n2;
    std::vector<std::size_t> pieces;
    std::size_t chip = static_cast<std::size_t>(std::floor((1.0 - std::exp(-x)) * 0.8 * static_cast<double>(left)));
    while (chip > 0) {
      std::size_t p = 1 + rng.below(std::max<std::size_t>(1, std::min<std::size_t>(chip, left / 8 + 1)));
      p = std::min(p, chip);
      pieces.push_back(p);
      chip -= p;
      left -= p;
    }
    if (spec.b_frac > 0.6 && left >= 2) {
      pieces.push_back(left / 2);
      pieces.push_back(left - left / 2);
    } else {
      pieces.push_back(left);
    }
    std::sort(pieces.rbegin(), pieces.rend());
    record::CollisionRecord r;
    for (std::size_t p : pieces) {
      const double phi = std::min(1.0, std::pow(static_cast<double>(p), -1.0 / 3.0));
      record::FragmentRecord f;
      f.n = p;
      f.mass = static_cast<double>(p) * d.mass;
      f.phi_sigma = phi;
      f.r_out = spec.material.radius * std::cbrt(static_cast<double>(p) / phi);
      f.velocity = Vec3{};
      r.fragments.push_back(f);
    }
    r.extra = {{"fake", true}};
    r.largest_fraction = static_cast<double>(pieces.front()) / n;
    r.classification = x > 1 ? "fragmentation" : (x > 0.05 ? "erosion" : "hit-and-stick");
    r.energy = record::Energy{};
    r.energy->impact = e;
    r.E_over_N_Ebr = x;
    r.E_over_N_Eroll = se.E_over_N_Eroll;
    r.E_over_Nmu_Ebr = se.E_over_Nmu_Ebr;
    r.N1 = n1;
    r.N2 = n2;
    r.projectile_phi_sigma = 0.2;
    r.target_phi_sigma = 0.2;
    r.settled = true;
    r.seed = spec.seed;
    r.material = material_json(spec.material);
    r.program = program_info();
    return r;
  };
}

Progress::Progress(std::size_t total, std::size_t already_done, bool tty, double interval, std::FILE* out)
    : total_(total), skipped_(already_done), tty_(tty), interval_(interval), out_(out),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::tick(bool failed) {
  ++done_;
  if (failed) ++failed_;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (tty_ ? since >= 0.2 : since >= interval_) {
    last_ = now;
    print(false);
  }
}

void Progress::finish() {
  if (!tty_ && printed_done_ == done_ && done_ > 0) return;  // the last line already says it all
  print(true);
}

void Progress::print(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t todo = total_ - skipped_;
  const std::size_t finished = skipped_ + done_;
  const double eta = done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(todo - std::min(todo, done_)) : NAN;
  const double pct = total_ ? 100.0 * static_cast<double>(finished) / static_cast<double>(total_) : 100.0;
  const std::string fail = failed_ ? fmt::format(", {} failed", failed_) : std::string();
  if (tty_) {
    constexpr int width = 30;
    const int fill = static_cast<int>(std::lround(pct / 100.0 * width));
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(width, '.');
    std::fprintf(out_, "\r[%s] %zu/%zu %5.1f%%  elapsed %s  eta %s%s   ", bar.c_str(), finished, total_, pct,
                 format_duration(elapsed).c_str(), final ? "0s" : format_duration(eta).c_str(), fail.c_str());
    if (final) std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "sweep: %zu/%zu done (%.1f%%), elapsed %s, eta %s%s\n", finished, total_, pct,
                 format_duration(elapsed).c_str(), final ? "0s" : format_duration(eta).c_str(), fail.c_str());
  }
  printed_done_ = done_;
  std::fflush(out_);
}

SweepStats run_sweep(const Study& study, const std::vector<Task>& tasks, const Runner& runner, ResultsFile& results,
                     const SweepOptions& opt) {
  SweepStats st;
  st.total = tasks.size();
  std::vector<const Task*> todo;
  for (const auto& t : tasks) {
    if (results.finished(t.id))
      ++st.skipped;
    else
      todo.push_back(&t);
  }
  const auto start = std::chrono::steady_clock::now();
  Progress progress(st.total, st.skipped, opt.tty, opt.progress_interval, opt.log);
  std::mutex mu;  // progress, stats, errors file
  std::atomic<std::size_t> next{0};
  std::FILE* errors = nullptr;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const Task& t = *todo[i];
      std::string error;
      try {
        results.append(make_record(study, t, runner(t.spec)));
      } catch (const std::exception& e) {
        error = e.what();
      }
      std::lock_guard lock(mu);
      if (error.empty()) {
        ++st.done;
      } else {
        ++st.failed;
        std::fprintf(opt.log, "%ssand: task %s (index %zu) failed: %s\n", opt.tty ? "\n" : "", t.id.c_str(), t.index,
                     error.c_str());
        if (!opt.errors_path.empty()) {
          if (!errors) errors = std::fopen(opt.errors_path.c_str(), "a");
          if (errors) {
            const nlohmann::json j = {{"task", t.to_json(study)}, {"error", error}};
            std::fprintf(errors, "%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
            std::fflush(errors);
          }
        }
      }
      progress.tick(!error.empty());
    }
  };
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  std::vector<std::thread> pool;
  for (int k = 1; k < jobs; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (errors) std::fclose(errors);
  progress.finish();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return st;
}

}  // namespace sand::study
