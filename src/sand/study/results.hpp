#pragma once
/// \file results.hpp
/// The append-only JSON-lines results file of a sweep.
///
/// One line = one finished collision: a JSON object with a "task" object whose "id" names the
/// task. Each line is written with a single write() of the whole line (newline included),
/// followed by fsync(), under a mutex (threads) and an flock() (processes). A sweep killed at
/// any moment therefore leaves complete lines plus at most one torn last line (no newline);
/// opening the file for a resumed sweep truncates that torn tail and reports it, and the
/// finished ids are skipped. A line is never written twice for one id, even by two sweeps
/// appending to the same file at once: each append first reads what others appended.
#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

namespace sand::study {

class ResultsFile {
 public:
  /// Opens (creates) the file for appending, truncates a torn last line, reads the finished ids.
  /// Throws sand::Error naming the file and line for a corrupt complete line.
  explicit ResultsFile(const std::string& path);
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  [[nodiscard]] bool finished(const std::string& id) const;
  [[nodiscard]] std::size_t finished_count() const;
  /// Bytes of a torn last line that were cut off on opening (0 if the file was clean).
  [[nodiscard]] std::size_t truncated_bytes() const { return truncated_; }
  /// Duplicate lines found on opening (e.g. files concatenated by hand); they are not rewritten.
  [[nodiscard]] std::size_t duplicates() const { return duplicates_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// Appends one record (must hold task.id) as one line: single write(), fsync. Thread-safe.
  /// Returns false (and writes nothing) if the id is already in the file.
  bool append(const nlohmann::json& record);

 private:
  std::string path_;
  int fd_ = -1;
  std::size_t truncated_ = 0, duplicates_ = 0;
  std::size_t known_size_ = 0;  // bytes of the file already read or written by us
  std::unordered_set<std::string> ids_;
  mutable std::mutex mutex_;
};

/// Reads all complete lines of a results file (a torn last line is skipped with a warning on
/// stderr). Throws sand::Error "FILE:LINE: ..." for a corrupt complete line.
[[nodiscard]] std::vector<nlohmann::json> read_results(const std::string& path);

/// The records of several results files in order (each read as above), for the analysis: throws
/// sand::Error for an empty list or when no file holds a record yet. `study_name`, if given,
/// gets the "task"."study" of the first record that has one ("" if none does).
[[nodiscard]] std::vector<nlohmann::json> read_results(const std::vector<std::string>& paths,
                                                       std::string* study_name = nullptr);

struct ReduceStats {
  std::size_t inputs = 0, lines = 0, written = 0, duplicates = 0;
};

/// Merges result files (shares of a job array) into `out`: every id once (the first seen),
/// sorted by task index then id, written to a temporary file, synced and renamed.
ReduceStats reduce_results(const std::string& out, const std::vector<std::string>& inputs);

/// The id of a record ("task"."id"); throws sand::Error if absent.
[[nodiscard]] std::string record_id(const nlohmann::json& record);

}  // namespace sand::study
