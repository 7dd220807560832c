#pragma once
/// \file sweep.hpp
/// Running the tasks of a study: a thread pool on one machine (one collision per thread, each
/// collision single-threaded), progress with ETA, results appended to a ResultsFile. The
/// collision itself is injected (Runner), so the machinery is tested with a cheap fake runner and
/// the MPI driver in the CLI reuses make_record() and the Progress printer.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/collision/collision.hpp"
#include "sand/study/results.hpp"
#include "sand/study/study.hpp"

namespace sand::study {

/// Runs one collision and returns its record (sand::collision::collide in production).
using Runner = std::function<record::CollisionRecord(const collision::CollisionSpec&)>;

/// The result line of a task: the runner's record plus "task" (Task::to_json, kept in the
/// record's extra keys) and, if the runner did not set them, "program" and "seed"; as JSON from
/// the record's one serializer (record::to_json).
[[nodiscard]] nlohmann::json make_record(const Study& study, const Task& task, record::CollisionRecord result);

/// A toy stand-in for collide() used by tests and `sand sweep --fake SECONDS`: sleeps
/// `seconds` x (0.5 ... 1.5) (a deterministic spread, so tasks differ in cost) and returns a
/// record with the keys of a real one ("fake": true) whose fragments follow a simple
/// energy-dependent break-up rule. Not physics.
[[nodiscard]] Runner fake_runner(double seconds);

/// Progress: a bar with ETA on a terminal, plain lines every `interval` seconds otherwise.
class Progress {
 public:
  Progress(std::size_t total, std::size_t already_done, bool tty, double interval_seconds, std::FILE* out = stderr);
  /// Counts one finished task (thread-safe by the caller's lock) and prints if due.
  void tick(bool failed = false);
  void finish();

 private:
  void print(bool final);
  std::size_t total_, done_ = 0, skipped_, failed_ = 0, printed_done_ = SIZE_MAX;
  bool tty_;
  double interval_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_;
};

struct SweepOptions {
  int jobs = 1;                  // threads; each runs one collision at a time
  bool tty = false;              // progress bar (true) or plain lines
  double progress_interval = 10; // [s] between plain progress lines
  std::FILE* log = stderr;
  std::string errors_path;       // failed tasks are appended here as JSON lines ("" = stderr only)
};

struct SweepStats {
  std::size_t total = 0, skipped = 0, done = 0, failed = 0;
  double seconds = 0;
};

/// Runs every task not yet in `results`. A runner exception marks the task failed (reported,
/// written to errors_path, not to the results): a rerun retries it.
SweepStats run_sweep(const Study& study, const std::vector<Task>& tasks, const Runner& runner, ResultsFile& results,
                     const SweepOptions& options);

/// "1h02m03s" style.
[[nodiscard]] std::string format_duration(double seconds);

}  // namespace sand::study
