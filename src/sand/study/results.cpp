#include "sand/study/results.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "sand/core/error.hpp"

namespace sand::study {
namespace {

std::string read_all(int fd, const std::string& path) {
  std::string data;
  if (::lseek(fd, 0, SEEK_SET) < 0) throw Error(fmt::format("results file '{}': {}", path, std::strerror(errno)));
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("results file '{}': read failed: {}", path, std::strerror(errno)));
    }
    if (r == 0) break;
    data.append(buf, static_cast<std::size_t>(r));
  }
  return data;
}

/// Parses complete lines; returns the length of the clean prefix (up to the last newline).
std::size_t parse_lines(const std::string& data, const std::string& path, std::vector<nlohmann::json>& out) {
  std::size_t pos = 0, line = 0;
  while (pos < data.size()) {
    const std::size_t nl = data.find('\n', pos);
    if (nl == std::string::npos) break;  // torn tail
    ++line;
    std::string_view text(data.data() + pos, nl - pos);
    if (!text.empty()) {
      nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_discarded() || !j.is_object())
        throw Error(fmt::format("{}:{}: not a JSON object (a corrupt results line; fix or remove it)", path, line));
      out.push_back(std::move(j));
    }
    pos = nl + 1;
  }
  return pos;
}

void write_fully(int fd, const std::string& s, const std::string& path) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t w = ::write(fd, s.data() + off, s.size() - off);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("results file '{}': write failed: {}", path, std::strerror(errno)));
    }
    off += static_cast<std::size_t>(w);
  }
}

}  // namespace

std::string record_id(const nlohmann::json& r) {
  auto t = r.find("task");
  if (t == r.end() || !t->is_object() || !t->contains("id") || !(*t)["id"].is_string())
    throw Error("results record without task.id");
  return (*t)["id"].get<std::string>();
}

ResultsFile::ResultsFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(fmt::format("results file '{}': cannot open: {}", path, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX) != 0) throw Error(fmt::format("results file '{}': cannot lock: {}", path, std::strerror(errno)));
  try {
    const std::string data = read_all(fd_, path);
    std::vector<nlohmann::json> records;
    const std::size_t clean = parse_lines(data, path, records);
    if (clean < data.size()) {
      truncated_ = data.size() - clean;
      if (::ftruncate(fd_, static_cast<off_t>(clean)) != 0 || ::fsync(fd_) != 0)
        throw Error(fmt::format("results file '{}': cannot cut the torn last line: {}", path, std::strerror(errno)));
    }
    known_size_ = clean;
    std::size_t line = 0;
    for (const auto& r : records) {
      ++line;
      std::string id;
      try {
        id = record_id(r);
      } catch (const Error&) {
        throw Error(fmt::format("{}: record {} has no task.id", path, line));
      }
      if (!ids_.insert(id).second) ++duplicates_;
    }
  } catch (...) {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
    throw;
  }
  ::flock(fd_, LOCK_UN);
}

ResultsFile::~ResultsFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool ResultsFile::finished(const std::string& id) const {
  std::lock_guard lock(mutex_);
  return ids_.count(id) != 0;
}

std::size_t ResultsFile::finished_count() const {
  std::lock_guard lock(mutex_);
  return ids_.size();
}

bool ResultsFile::append(const nlohmann::json& record) {
  const std::string id = record_id(record);
  std::string line = record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  line.push_back('\n');
  std::lock_guard lock(mutex_);
  if (ids_.count(id)) return false;
  if (::flock(fd_, LOCK_EX) != 0) throw Error(fmt::format("results file '{}': cannot lock: {}", path_, std::strerror(errno)));
  try {
    // Another process (a second sweep on the same file) may have appended since: read its
    // lines first, so that a task it finished is not written again.
    struct stat sb {};
    if (::fstat(fd_, &sb) != 0) throw Error(fmt::format("results file '{}': {}", path_, std::strerror(errno)));
    auto size = static_cast<std::size_t>(sb.st_size);
    if (size < known_size_) known_size_ = 0;  // cut by someone else: reread everything
    if (size > known_size_) {
      std::string tail(size - known_size_, '\0');
      const ssize_t r = ::pread(fd_, tail.data(), tail.size(), static_cast<off_t>(known_size_));
      if (r == static_cast<ssize_t>(tail.size())) {
        std::vector<nlohmann::json> more;
        const std::size_t clean = parse_lines(tail, path_, more);
        if (clean < tail.size()) {  // torn by a writer that died (we hold the lock): cut it
          size = known_size_ + clean;
          if (::ftruncate(fd_, static_cast<off_t>(size)) != 0)
            throw Error(fmt::format("results file '{}': cannot cut a torn line: {}", path_, std::strerror(errno)));
          truncated_ += tail.size() - clean;
        }
        for (const auto& m : more)
          if (m.contains("task") && m["task"].is_object() && m["task"].contains("id") && m["task"]["id"].is_string())
            ids_.insert(m["task"]["id"].get<std::string>());
      }
    }
    if (ids_.count(id)) {
      known_size_ = size;
      ::flock(fd_, LOCK_UN);
      return false;
    }
    write_fully(fd_, line, path_);  // O_APPEND: one write() for the whole line
    if (::fsync(fd_) != 0) throw Error(fmt::format("results file '{}': fsync failed: {}", path_, std::strerror(errno)));
    known_size_ = size + line.size();
  } catch (...) {
    ::flock(fd_, LOCK_UN);
    throw;
  }
  ::flock(fd_, LOCK_UN);
  ids_.insert(id);
  return true;
}

std::vector<nlohmann::json> read_results(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("results file '{}': cannot be read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  std::vector<nlohmann::json> out;
  const std::size_t clean = parse_lines(data, path, out);
  if (clean < data.size())
    std::fprintf(stderr, "sand: warning: %s: skipping a torn last line (%zu bytes; a sweep may still be running)\n",
                 path.c_str(), data.size() - clean);
  return out;
}

std::vector<nlohmann::json> read_results(const std::vector<std::string>& paths, std::string* study_name) {
  if (paths.empty()) throw Error("results: give at least one results file");
  std::vector<nlohmann::json> records;
  for (const auto& path : paths)
    for (auto& r : read_results(path)) {
      if (study_name && study_name->empty() && r.contains("task")) *study_name = r["task"].value("study", std::string());
      records.push_back(std::move(r));
    }
  if (records.empty()) throw Error(fmt::format("'{}': no results yet", paths.front()));
  return records;
}

ReduceStats reduce_results(const std::string& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw Error("--reduce: no input files given");
  ReduceStats st;
  std::map<std::string, nlohmann::json> by_id;
  for (const auto& in : inputs) {
    ++st.inputs;
    std::size_t line = 0;
    for (auto& r : read_results(in)) {
      ++line;
      ++st.lines;
      std::string id;
      try {
        id = record_id(r);
      } catch (const Error&) {
        throw Error(fmt::format("{}: record {} has no task.id", in, line));
      }
      if (by_id.count(id)) {
        ++st.duplicates;
        continue;
      }
      by_id.emplace(id, std::move(r));
    }
  }
  std::vector<const nlohmann::json*> order;
  for (const auto& [id, r] : by_id) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const nlohmann::json* a, const nlohmann::json* b) {
    return (*a)["task"].value("index", std::size_t{0}) < (*b)["task"].value("index", std::size_t{0});
  });
  const std::string tmp = out + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(fmt::format("--reduce: cannot write '{}': {}", tmp, std::strerror(errno)));
  std::string buf;
  for (const auto* r : order) {
    buf += r->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    buf += '\n';
    if (buf.size() > (1u << 20)) {
      write_fully(fd, buf, tmp);
      buf.clear();
    }
  }
  write_fully(fd, buf, tmp);
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw Error(fmt::format("--reduce: cannot sync '{}'", tmp));
  if (std::rename(tmp.c_str(), out.c_str()) != 0)
    throw Error(fmt::format("--reduce: cannot rename '{}' to '{}': {}", tmp, out, std::strerror(errno)));
  st.written = order.size();
  return st;
}

}  // namespace sand::study
