#include "viewer/child_process.h"

#include "app/dropd_cli.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

namespace dropd::testing {
namespace {

constexpr auto kPollInterval = std::chrono::milliseconds(20);

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& args, const std::filesystem::path& dir)
    : dir_(dir) {
  pid_ = SpawnDropd(args, dir);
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
