#pragma once
// Runs the built `sand` with arguments, as a user would from a shell: exit code (128 + signal
// when killed), what it printed, whether a signal ended it, and how long it took. `timeout`
// turns a hang into exit 124. Shared by the CLI tests.
#include <array>
#include <chrono>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace sand_test {

struct CliResult {
  int code = -1;
  bool signalled = false;
  std::string out;  // what the redirection in `streams` kept
  double seconds = 0;
};

/// `streams`: "2>&1" (stdout and stderr together) or "2>&1 >/dev/null" (stderr only).
inline CliResult run_sand(const std::string& args, int timeout_s = 60, const char* streams = "2>&1") {
  const std::string cmd = "timeout " + std::to_string(timeout_s) + " " + SAND_BINARY + " " + args + " " + streams;
  CliResult r;
  const auto t0 = std::chrono::steady_clock::now();
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.signalled = WIFSIGNALED(status);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace sand_test
