#include "viewer/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace dropd::testing {
namespace {

constexpr auto kPollInterval = std::chrono::milliseconds(20);

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& args, const std::filesystem::path& dir)
    : dir_(dir) {
  std::vector<std::string> argv = {std::string(DROPD_BINARY_DIR) + "/bin/dropd"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, (dir / "stdout.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, (dir / "stderr.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  if (posix_spawn(&pid_, raw[0], &files, &attributes, raw.data(), environ) != 0) pid_ = -1;
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
}

ChildProcess::~ChildProcess() { Kill(); }

std::string ChildProcess::Stderr() const {
  std::ifstream in(dir_ / "stderr.txt");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool ChildProcess::Exited() {
  if (pid_ <= 0) return true;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
  pid_ = -1;
  return true;
}

std::optional<std::string> ChildProcess::WaitForLine(const std::string& marker,
                                                     std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string err = Stderr();
    if (const std::size_t at = err.find(marker); at != std::string::npos) {
      const std::size_t begin = at + marker.size();
      const std::size_t end = err.find('\n', begin);
      if (end != std::string::npos) return err.substr(begin, end - begin);
    }
    if (Exited()) return std::nullopt;
    std::this_thread::sleep_for(kPollInterval);  // a test watching a file: nothing to wait on
  }
  return std::nullopt;
}

void ChildProcess::Kill() {
  if (pid_ <= 0) return;
  kill(-pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

}  // namespace dropd::testing
