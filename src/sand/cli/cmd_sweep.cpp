// sand sweep STUDY.toml [-o RESULTS.jsonl] [--jobs K] [--task-index I --task-count K]
// sand sweep --reduce OUT IN1 IN2 ...
// Runs the collisions of a study: threads on one machine, MPI ranks under mpirun (rank 0 is a
// dynamic work queue and the only writer), or one deterministic share of a job array.
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "sand/analysis/analysis.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"
#include "sand/collision/collision.hpp"
#include "sand/collision/setup.hpp"
#include "sand/core/error.hpp"
#include "sand/study/results.hpp"
#include "sand/study/study.hpp"
#include "sand/study/sweep.hpp"

#if defined(SAND_HAVE_MPI)
#include <mpi.h>
#endif

namespace sand::cli {
namespace {

struct SweepArgs {
  std::vector<std::string> positional;
  std::string output;
  int jobs = 0;
  long task_index = -1, task_count = -1;
  bool reduce = false, list = false, mpi_off = false, geometry = false;
  double fake = -1;
  double progress_interval = 10;
};

long env_long(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < 0) throw Error(fmt::format("environment variable {}: expected an integer >= 0, got '{}'", name, v));
  return x;
}

/// Size of the MPI job we were started in (0 when not under mpirun), from the launcher's
/// environment, so that a plain `sand sweep` never initialises MPI.
int launcher_world_size() {
  for (const char* k : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"}) {
    const long s = env_long(k);
    if (s > 0) return static_cast<int>(s);
  }
  return 0;
}

study::Runner make_runner(const SweepArgs& a) {
  if (a.fake >= 0) return study::fake_runner(a.fake);
  return [](const collision::CollisionSpec& spec) { return collision::collide(spec); };
}

std::string default_output(const std::string& study_path, long index, long count) {
  const std::string stem = std::filesystem::path(study_path).stem().string();
  if (count > 0) return fmt::format("{}.share-{}-of-{}.jsonl", stem, index, count);
  return stem + ".jsonl";
}

void print_stats(const study::SweepStats& s, const std::string& out, const std::string& what) {
  std::fprintf(stderr, "sand sweep: %s: %zu tasks, %zu already done, %zu run, %zu failed, %s -> %s\n", what.c_str(),
               s.total, s.skipped, s.done, s.failed, study::format_duration(s.seconds).c_str(), out.c_str());
}

#if defined(SAND_HAVE_MPI)
constexpr int kTagReady = 1, kTagResult = 2, kTagFail = 3, kTagTask = 4;

void mpi_check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw Error(fmt::format("MPI: {} failed (code {})", what, rc));
}

/// Rank 0: hands out tasks one at a time to whichever worker asks (dynamic load balancing:
/// collisions differ in cost by orders of magnitude) and writes every result.
study::SweepStats mpi_coordinator(const study::Study& st, const std::vector<study::Task>& tasks,
                                  study::ResultsFile& results, const SweepArgs& a, int size) {
  study::SweepStats s;
  s.total = tasks.size();
  std::vector<long> todo;
  for (const auto& t : tasks) {
    if (results.finished(t.id))
      ++s.skipped;
    else
      todo.push_back(static_cast<long>(t.index));
  }
  study::Progress progress(s.total, s.skipped, isatty(2) != 0, a.progress_interval);
  const double t0 = MPI_Wtime();
  std::size_t next = 0;
  int active = size - 1;
  std::vector<long> running(static_cast<std::size_t>(size), -1);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> errors(nullptr, &std::fclose);
  while (active > 0) {
    MPI_Status status;
    mpi_check(MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status), "MPI_Probe");
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string msg(static_cast<std::size_t>(count), '\0');
    mpi_check(MPI_Recv(msg.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
    const int src = status.MPI_SOURCE;
    if (status.MPI_TAG == kTagResult) {
      results.append(nlohmann::json::parse(msg));
      ++s.done;
      progress.tick(false);
    } else if (status.MPI_TAG == kTagFail) {
      ++s.failed;
      const auto& t = tasks.at(static_cast<std::size_t>(running[static_cast<std::size_t>(src)]));
      std::fprintf(stderr, "sand: task %s (index %zu) failed on rank %d: %s\n", t.id.c_str(), t.index, src, msg.c_str());
      if (!errors) errors.reset(std::fopen((results.path() + ".errors.jsonl").c_str(), "a"));
      if (errors) {
        std::fprintf(errors.get(), "%s\n", nlohmann::json({{"task", t.to_json(st)}, {"error", msg}}).dump().c_str());
        std::fflush(errors.get());
      }
      progress.tick(true);
    }
    long job = -1;
    if (next < todo.size()) job = todo[next++];
    running[static_cast<std::size_t>(src)] = job;
    mpi_check(MPI_Send(&job, 1, MPI_LONG, src, kTagTask, MPI_COMM_WORLD), "MPI_Send");
    if (job < 0) --active;
  }
  progress.finish();
  s.seconds = MPI_Wtime() - t0;
  return s;
}

void mpi_worker(const study::Study& st, const std::vector<study::Task>& tasks, const study::Runner& runner) {
  std::string msg;
  int tag = kTagReady;
  for (;;) {
    mpi_check(MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD), "MPI_Send");
    long job = -1;
    mpi_check(MPI_Recv(&job, 1, MPI_LONG, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (job < 0) return;
    const auto& t = tasks.at(static_cast<std::size_t>(job));
    try {
      msg = study::make_record(st, t, runner(t.spec)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      tag = kTagResult;
    } catch (const std::exception& e) {
      msg = e.what();
      tag = kTagFail;
    }
  }
}

/// Returns true if it ran the sweep under MPI.
bool run_mpi(const SweepArgs& a, const study::Study& st, const std::vector<study::Task>& tasks, const std::string& out) {
  int provided = 0;
  mpi_check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided), "MPI_Init");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int failed = 0;
  try {
    if (size < 2) {
      MPI_Finalize();
      return false;
    }
    if (rank == 0) {
      study::ResultsFile results(out);
      if (results.truncated_bytes())
        std::fprintf(stderr, "sand sweep: %s: cut a torn last line (%zu bytes) left by an interrupted sweep\n",
                     out.c_str(), results.truncated_bytes());
      const auto s = mpi_coordinator(st, tasks, results, a, size);
      print_stats(s, out, fmt::format("MPI, {} workers", size - 1));
      failed = s.failed > 0;
    } else {
      mpi_worker(st, tasks, make_runner(a));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sand: error (rank %d): %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  if (failed) throw Error("some collisions failed (see above and " + out + ".errors.jsonl); rerun the sweep to retry them");
  return true;
}
#endif

/// --geometry: the straight-line geometry of every collision of the study (no dynamics), and per
/// class the b-weighted miss fraction f and the M_G it implies below sticking energies, 1 - f/2
/// (a hit sticks into one body of mass 1, a miss leaves two of 0.5). With shared_orientations the
/// geometry is the same at every velocity, so only the first velocity is evaluated.
void print_geometry(const study::Study& st, const std::vector<study::Task>& tasks, int jobs) {
  std::vector<const study::Task*> todo;
  for (const auto& t : tasks)
    if (!st.shared_orientations || t.velocity == st.velocities.front()) todo.push_back(&t);
  std::vector<collision::Geometry> out(todo.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::string> errors(todo.size());
  auto worker = [&] {
    for (std::size_t i; (i = next++) < todo.size();) {
      try {
        out[i] = collision::geometry(todo[i]->spec);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
  };
  const int n_threads = std::max(1, jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int k = 0; k < n_threads; ++k) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  for (std::size_t i = 0; i < todo.size(); ++i)
    if (!errors[i].empty()) throw Error(fmt::format("--geometry: task {} ({}): {}", todo[i]->id, todo[i]->class_name, errors[i]));
  // class|ratio -> b -> (misses, collisions), and the mean phi of the aggregates.
  struct Tally {
    std::map<double, std::pair<int, int>> by_b;
    double phi = 0, r_out_over_b = 0;
    int n = 0;
    std::size_t n_target = 0, n_projectile = 0;
  };
  std::map<std::pair<std::string, double>, Tally> tally;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const study::Task& t = *todo[i];
    Tally& y = tally[{t.class_name, t.mass_ratio.value_or(0.0)}];
    auto& [miss, n] = y.by_b[t.b_frac];
    miss += out[i].will_touch ? 0 : 1;
    ++n;
    y.phi += 0.5 * (out[i].phi1 + out[i].phi2);
    ++y.n;
    y.n_target = out[i].n2;
    y.n_projectile = out[i].n1;
  }
  std::fprintf(stderr, "%-16s %6s %6s %5s  %-40s %7s %8s\n", "class", "ratio", "N", "phi", "misses per b", "f", "M_G(low)");
  for (const auto& [key, y] : tally) {
    std::vector<double> bs, miss_share;
    std::string per_b;
    for (const auto& [b, mn] : y.by_b) {
      bs.push_back(b);
      miss_share.push_back(static_cast<double>(mn.first) / mn.second);
      per_b += fmt::format("{}/{} ", mn.first, mn.second);
    }
    const std::vector<double> w = analysis::b_weights(bs);
    double f = 0;
    for (std::size_t k = 0; k < w.size(); ++k) f += w[k] * miss_share[k];
    nlohmann::json j = {{"class", key.first},        {"mass_ratio", key.second},
                        {"n_target", y.n_target},    {"n_projectile", y.n_projectile},
                        {"phi_sigma_exact_mean", y.phi / y.n},
                        {"b_frac", bs},              {"miss_share", miss_share},
                        {"miss_fraction", f},        {"M_G_low_energy", 1.0 - 0.5 * f},
                        {"collisions", y.n},         {"study", st.name}};
    std::printf("%s\n", j.dump().c_str());
    std::fprintf(stderr, "%-16s %6.3g %6zu %5.3f  %-40s %7.3f %8.3f\n", key.first.c_str(), key.second, y.n_target,
                 y.phi / y.n, per_b.c_str(), f, 1.0 - 0.5 * f);
  }
}

void run(const SweepArgs& a) {
  if (a.reduce) {
    if (a.positional.size() < 2) throw Error("--reduce OUT IN1 [IN2 ...]: give the output and at least one input");
    const std::vector<std::string> in(a.positional.begin() + 1, a.positional.end());
    for (const auto& f : in)
      if (std::filesystem::exists(a.positional[0]) && std::filesystem::equivalent(f, a.positional[0]))
        std::fprintf(stderr, "sand sweep: note: %s is both output and input; it is rewritten with the merge\n", f.c_str());
    const auto s = study::reduce_results(a.positional[0], in);
    std::fprintf(stderr, "sand sweep --reduce: %zu files, %zu lines, %zu duplicates dropped, %zu written to %s\n",
                 s.inputs, s.lines, s.duplicates, s.written, a.positional[0].c_str());
    return;
  }
  if (a.positional.size() != 1) throw Error("sand sweep STUDY.toml: give exactly one study file");
  const study::Study st = study::load_study(a.positional[0]);
  std::vector<study::Task> tasks = study::expand(st);
  long index = a.task_index, count = a.task_count;
  if (count < 0) count = env_long("SLURM_ARRAY_TASK_COUNT");
  if (index < 0) {
    index = env_long("SLURM_ARRAY_TASK_ID");
    const long lo = env_long("SLURM_ARRAY_TASK_MIN");
    if (index >= 0 && lo > 0) index -= lo;  // arrays may start at 1
  }
  if ((index >= 0) != (count >= 0)) throw Error("--task-index and --task-count go together (or SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT)");
  const std::vector<study::Task> mine = count >= 0 ? study::share(tasks, static_cast<std::size_t>(index), static_cast<std::size_t>(count)) : tasks;
  if (a.geometry) {
    print_geometry(st, mine, a.jobs);
    return;
  }
  if (a.list) {
    for (const auto& t : mine) {
      nlohmann::json j = t.to_json(st);
      j["spec"] = study::spec_json(t.spec);
      std::printf("%s\n", j.dump().c_str());
    }
    return;
  }
  const std::string out = a.output.empty() ? default_output(a.positional[0], index, count) : a.output;
#if defined(SAND_HAVE_MPI)
  if (!a.mpi_off && launcher_world_size() > 1) {
    if (count >= 0) throw Error("--task-index/--task-count (job array) and mpirun do not combine: use one or the other");
    if (run_mpi(a, st, tasks, out)) return;
  }
#else
  if (launcher_world_size() > 1) throw Error("this sand was built without MPI (SAND_ENABLE_MPI=OFF or MPI not found)");
#endif
  study::ResultsFile results(out);
  if (results.truncated_bytes())
    std::fprintf(stderr, "sand sweep: %s: cut a torn last line (%zu bytes) left by an interrupted sweep\n", out.c_str(),
                 results.truncated_bytes());
  study::SweepOptions o;
  o.jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.tty = isatty(2) != 0;
  o.progress_interval = a.progress_interval;
  o.errors_path = out + ".errors.jsonl";
  std::fprintf(stderr, "sand sweep: study '%s': %zu tasks%s, %d jobs, results in %s\n", st.name.c_str(), mine.size(),
               count >= 0 ? fmt::format(" (share {} of {} from {})", index, count, tasks.size()).c_str() : "", o.jobs,
               out.c_str());
  const auto s = study::run_sweep(st, mine, make_runner(a), results, o);
  print_stats(s, out, count >= 0 ? fmt::format("share {} of {}", index, count) : std::string("done"));
  if (s.failed) throw Error(fmt::format("{} collisions failed (see {}); rerun the sweep to retry them", s.failed, o.errors_path));
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep",
                                 "run the collisions of a study (TOML): threads, MPI (mpirun -np K sand sweep ...) or a "
                                 "job-array share; results are appended to a JSON-lines file and a rerun resumes");
  cmd->add_option("study", a->positional, "STUDY.toml (with --reduce: OUT IN1 IN2 ...)")->required();
  cmd->add_option("-o,--output", a->output, "results file (JSON lines; default STUDY.jsonl, or STUDY.share-I-of-K.jsonl)");
  cmd->add_option("-j,--jobs", a->jobs, "collisions in parallel on this machine (default: all cores)")->transform(integer_in(1, 4096));
  cmd->add_option("--task-index", a->task_index, "job array: run share I (0-based; default SLURM_ARRAY_TASK_ID)")->transform(integer_in(0, 1000000000));
  cmd->add_option("--task-count", a->task_count, "job array: number of shares K (default SLURM_ARRAY_TASK_COUNT)")->transform(integer_in(1, 1000000000));
  cmd->add_flag("--reduce", a->reduce, "merge result files: sand sweep --reduce OUT IN1 IN2 ... (no duplicates)");
  cmd->add_flag("--list", a->list, "print the tasks (JSON lines with ids, seeds and specs) and exit");
  cmd->add_flag("--geometry", a->geometry,
                "no dynamics: per class the b-weighted miss fraction f of the study's own orientations and the "
                "low-energy M_G = 1 - f/2 it implies (JSON lines on stdout, a table on stderr)");
  cmd->add_flag("--no-mpi", a->mpi_off, "do not use MPI even under mpirun");
  cmd->add_option("--progress-interval", a->progress_interval, "seconds between progress lines when not on a terminal")->check(real_in(0.0, 1e9, true));
  cmd->add_option("--fake", a->fake, "testing: replace each collision by a toy record after SECONDS x (0.5..1.5) of sleep")
      ->check(real_in(0.0, 3600.0));
  cmd->callback([a] { run(*a); });
}

}  // namespace sand::cli
