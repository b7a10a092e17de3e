// `dropd run` stopped by a real signal: SIGTERM (as sent by kill, systemd or a batch scheduler)
// and SIGINT to the whole process group (Ctrl-C, `timeout -s INT`) must both finish the current
// frame, write the trajectory so far and exit with the shell's 128 + signal status.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "app/dropd_cli.h"
#include "common/test_env.h"


namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;
using dropd::testing::SpawnDropd;

// Long enough that the run is still going when the first periodic flush shows up.
constexpr int kFrames = 240;
constexpr auto kStartupLimit = std::chrono::seconds(60);
constexpr auto kPollInterval = std::chrono::milliseconds(5);

bool NonEmpty(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0;
}

int CountLines(const fs::path& path) {
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) lines += !line.empty() && line[0] != '#';
  return lines;
}

class RunSignalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path root = testing::ProcessScratchDir("RunSignalSuite");
    const auto r = testing::RenderTinySequence(root, kFrames);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Flush the trajectory every few frames, so the test sees the run is under way.
    dropd::testing::WriteFile(root / "flush.yaml", "run: {flush_every_frames: 3}\n");
    root_ = new fs::path(root);
  }
  static void TearDownTestSuite() {
    if (root_ != nullptr) fs::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }

  // Runs on the sequence, sends `signal` (to the process group if `to_group`) once the first
  // trajectory flush is on disk, and checks the exit status and what was written.
  void InterruptRun(int signal, bool to_group, bool sequential) {
    ASSERT_NE(root_, nullptr);
    const fs::path dir = dropd::testing::ScratchDir();
    const fs::path out = dir / "run";
    std::vector<std::string> args = {"run",
                                     "--dataset",
                                     (*root_ / "seq").string(),
                                     "--config",
                                     (*root_ / "flush.yaml").string(),
                                     "--depth",
                                     "sensor",
                                     "--keypoints",
                                     "orb",
                                     "--masks",
                                     "none",
                                     "--out",
                                     out.string()};
    if (sequential) args.push_back("--sequential");
    const pid_t pid = SpawnDropd(args, dir);
    ASSERT_GT(pid, 0);
    const auto deadline = std::chrono::steady_clock::now() + kStartupLimit;
    int status = 0;
    bool exited = false;
    while (!NonEmpty(out / "CameraTrajectory.txt") && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(kPollInterval);
    }
    ASSERT_FALSE(exited) << "dropd ended before the signal: " << ReadAll(dir / "stderr.txt");
    ASSERT_EQ(kill(to_group ? -pid : pid, signal), 0);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << ReadAll(dir / "stderr.txt");
    const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
    EXPECT_TRUE(metrics["interrupted"].get<bool>());
    EXPECT_LT(metrics["frames"].get<int>(), kFrames) << "the run was not stopped early";
    EXPECT_GT(metrics["tracked_frames"].get<int>(), 0);
    EXPECT_EQ(CountLines(out / "CameraTrajectory.txt"), metrics["tracked_frames"].get<int>());
  }

  static fs::path* root_;
};

fs::path* RunSignalTest::root_ = nullptr;

TEST_F(RunSignalTest, SigtermWritesTheTrajectoryAndExits143) {
  InterruptRun(SIGTERM, /*to_group=*/false, /*sequential=*/true);
}

TEST_F(RunSignalTest, SigintToTheProcessGroupWritesTheTrajectoryAndExits130) {
  // Threaded and pipelined, as users run it: every thread of the group may see the signal.
  InterruptRun(SIGINT, /*to_group=*/true, /*sequential=*/false);
}

}  // namespace
}  // namespace dropd
