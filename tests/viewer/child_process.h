#pragma once

// A `dropd` child process for end-to-end tests: started in its own process group with its output
// in files, and killed (the whole group) when the object goes, so a failing test never leaves a
// server running that would hold the port or the CPU.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dropd::testing {

class ChildProcess {
 public:
  // Starts build/bin/dropd with `args`; stdout and stderr go to `dir`/stdout.txt, stderr.txt.
  ChildProcess(const std::vector<std::string>& args, const std::filesystem::path& dir);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  std::string Stderr() const;

  // Waits until stderr holds `marker`, returning the rest of that line; nullopt when the child
  // exits or `limit` passes first.
  std::optional<std::string> WaitForLine(const std::string& marker,
                                         std::chrono::milliseconds limit);

  // SIGKILL to the group, then reaps the child. Idempotent.
  void Kill();

 private:
  bool Exited();

  pid_t pid_ = -1;
  std::filesystem::path dir_;
};

}  // namespace dropd::testing
