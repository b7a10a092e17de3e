#include "app/dropd_cli.h"

#include "dropd/io/tum_trajectory_io.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

extern char** environ;

namespace dropd::testing {

pid_t SpawnDropd(const std::vector<std::string>& args, const std::filesystem::path& dir) {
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
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, raw[0], &files, &attributes, raw.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
  return rc == 0 ? pid : -1;
}

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

CliResult RunDropd(const std::string& args, const std::filesystem::path& dir) {
  const std::string binary = std::string(DROPD_BINARY_DIR) + "/bin/dropd";
  const auto out = dir / "stdout.txt";
  const auto err = dir / "stderr.txt";
  const std::string command = Quote(binary) + " " + args + " > " + Quote(out.string()) + " 2> " +
                              Quote(err.string()) + " < /dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadAll(out);
  result.err = ReadAll(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

double FrozenCameraAte(const std::filesystem::path& groundtruth, double begin, double end) {
  io::Trajectory truth;
  for (const auto& pose : io::ReadTumTrajectory(groundtruth)) {
    if (pose.timestamp >= begin && pose.timestamp <= end) truth.push_back(pose);
  }
  if (truth.empty()) return 0.0;
  Vec3d mean = Vec3d::Zero();
  for (const auto& pose : truth) mean += pose.T_world_cam.translation();
  mean /= static_cast<double>(truth.size());
  double sum_sq = 0.0;
  for (const auto& pose : truth) sum_sq += (pose.T_world_cam.translation() - mean).squaredNorm();
  return std::sqrt(sum_sq / static_cast<double>(truth.size()));
}

std::pair<double, double> ListTimeSpan(const std::filesystem::path& list) {
  std::ifstream in(list);
  std::string line;
  double first = 0.0, last = 0.0;
  bool any = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const double t = std::stod(line);
    if (!any) first = t;
    last = t;
    any = true;
  }
  return {first, last};
}

std::filesystem::path ProcessScratchDir(const std::string& suite) {
  const auto dir = std::filesystem::path(DROPD_BINARY_DIR) / "test_scratch" /
                   (suite + "." + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CliResult RenderTinySequence(const std::filesystem::path& root, int frames) {
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  return RunDropd("sim --scenario static_room --size 160x120 --frames " + std::to_string(frames) +
                      " --out " + Quote((root / "seq").string()),
                  root);
}

}  // namespace dropd::testing
