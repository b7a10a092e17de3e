#include "dropd/app/batch_runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"
#include "dropd/io/atomic_file_writer.h"

extern char** environ;

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

std::string TailLines(const fs::path& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    // Progress bars redraw with carriage returns; keep only the last state of such a line.
    const std::size_t cr = line.find_last_of('\r', line.size() >= 2 ? line.size() - 2 : 0);
    if (cr != std::string::npos && cr + 1 < line.size()) line = line.substr(cr + 1);
    tail.push_back(line);
    if (static_cast<int>(tail.size()) > lines) tail.pop_front();
  }
  std::string text;
  for (const std::string& l : tail) text += l + "\n";
  return text;
}

std::string JoinArgs(const std::vector<std::string>& argv) {
  std::string joined;
  for (const std::string& a : argv) joined += " " + a;
  return joined;
}

}  // namespace

int SpawnAndWait(const std::vector<std::string>& argv, const fs::path& stdout_file,
                 const fs::path& stderr_file) {
  DROPD_ASSERT(!argv.empty(), "SpawnAndWait needs a program");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (stderr_file.empty()) {
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  } else {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw InputError(argv[0], std::string("cannot start: ") + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw InputError(argv[0], std::string("waitpid: ") + std::strerror(errno));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace {

void SetDotted(YAML::Node root, const std::string& key, const std::string& value) {
  if (root[key]) {  // the file already spells this key dotted: replace it there
    root[key] = value;
    return;
  }
  YAML::Node node = root;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = key.find('.', begin);
    const std::string part =
        key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (dot == std::string::npos) {
      node[part] = value;
      return;
    }
    if (!node[part] || !node[part].IsMap()) node[part] = YAML::Node(YAML::NodeType::Map);
    YAML::Node child = node[part];
    node.reset(child);  // rebind (operator= would assign the contents)
    begin = dot + 1;
  }
}

}  // namespace

std::string ToString(BatchJobResult::Status status) {
  switch (status) {
    case BatchJobResult::Status::kDone:
      return "done";
    case BatchJobResult::Status::kSkipped:
      return "skipped";
    case BatchJobResult::Status::kFailed:
      return "failed";
  }
  return "?";
}

void BatchRunner::Options::Check() const {
  if (jobs < 1) throw ConfigError("--jobs", "needs at least 1 worker, got " + std::to_string(jobs));
  if (error_tail_lines < 0) throw ConfigError("batch.error_tail_lines", "must be >= 0");
}

BatchRunner::BatchRunner(Options options) : options_(std::move(options)) {
  options_.Check();
  std::error_code ec;  // "/proc/self/exe" -> the binary's path, which error.txt then names
  const fs::path resolved = fs::canonical(options_.executable, ec);
  if (!ec) options_.executable = resolved;
}

bool BatchRunner::IsDone(const fs::path& out_dir) {
  return fs::exists(out_dir / kDoneMarker) && ReadJsonFile(out_dir / "metrics.json").has_value();
}

std::string ApplyConfigOverrides(const fs::path& base_config,
                                 const std::map<std::string, std::string>& overrides) {
  YAML::Node root(YAML::NodeType::Map);
  if (!base_config.empty()) {
    try {
      root = YAML::Load(ReadRegularFile(base_config, kMaxConfigFileBytes));
    } catch (const YAML::Exception& e) {
      throw InputError(base_config.string(), std::string("cannot read config: ") + e.what());
    }
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) throw InputError(base_config.string(), "a config file must be a YAML map");
  }
  for (const auto& [key, value] : overrides) SetDotted(root, key, value);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

double MetricsAte(const nlohmann::json& metrics, const std::string& alignment) {
  const std::string key = "ate_" + alignment;
  if (!metrics.is_object() || !metrics.contains(key) || !metrics[key].is_object() ||
      !metrics[key].contains("rmse") || !metrics[key]["rmse"].is_number()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return metrics[key]["rmse"].get<double>();
}

BatchJobResult BatchRunner::RunOne(const BatchJob& job) const {
  BatchJobResult result;
  result.name = job.name;
  result.out_dir = job.out_dir;
  if (options_.resume && IsDone(job.out_dir)) {
    result.status = BatchJobResult::Status::kSkipped;
    result.exit_code = 0;
    result.metrics = *ReadJsonFile(job.out_dir / "metrics.json");
    return result;
  }
  fs::create_directories(job.out_dir);
  fs::remove(job.out_dir / kDoneMarker);
  fs::remove(job.out_dir / kErrorFile);
  std::vector<std::string> argv = {options_.executable.string(), "run"};
  argv.insert(argv.end(), job.run_args.begin(), job.run_args.end());
  if (!job.overrides.empty()) {
    const fs::path config = job.out_dir / kJobConfigFile;
    io::WriteFileAtomically(config, ApplyConfigOverrides(job.base_config, job.overrides));
    argv.insert(argv.end(), {"--config", config.string()});
  } else if (!job.base_config.empty()) {
    argv.insert(argv.end(), {"--config", job.base_config.string()});
  }
  // The job owns its folder: a rerun replaces whatever an earlier, unfinished attempt left there.
  argv.insert(argv.end(), {"--out", job.out_dir.string(), "--overwrite"});
  const auto start = std::chrono::steady_clock::now();
  try {
    result.exit_code = SpawnAndWait(argv, job.out_dir / kLogFile);
  } catch (const Error& e) {
    result.error = e.what();
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto metrics = ReadJsonFile(job.out_dir / "metrics.json");
  if (result.error.empty() && result.exit_code != 0) {
    result.error = "dropd run exited with status " + std::to_string(result.exit_code);
  } else if (result.error.empty() && !metrics) {
    result.error = "dropd run exited 0 but left no readable metrics.json";
  }
  nlohmann::json marker = {{"name", job.name},
                           {"args", argv},
                           {"exit_code", result.exit_code},
                           {"wall_seconds", result.wall_seconds}};
  if (!result.error.empty()) {
    const std::string tail = TailLines(job.out_dir / kLogFile, options_.error_tail_lines);
    io::WriteFileAtomically(job.out_dir / kErrorFile, result.error + "\ncommand:" + JoinArgs(argv) +
                                                          "\n--- end of " + kLogFile + " ---\n" +
                                                          tail);
    return result;
  }
  result.status = BatchJobResult::Status::kDone;
  result.metrics = *metrics;
  io::WriteFileAtomically(job.out_dir / kDoneMarker, marker.dump(2) + "\n");
  return result;
}

std::vector<BatchJobResult> BatchRunner::Run(
    const std::vector<BatchJob>& jobs,
    const std::function<void(const BatchJobResult&)>& on_finish) const {
  std::set<fs::path> folders;
  for (const BatchJob& job : jobs) {
    if (!folders.insert(fs::weakly_canonical(job.out_dir)).second) {
      throw InputError(job.out_dir.string(), "two batch jobs write to the same folder");
    }
  }
  std::vector<BatchJobResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      try {
        results[i] = RunOne(jobs[i]);
      } catch (
          const std::exception& e) {  // e.g. an unwritable folder: this job fails, not the batch
        results[i].name = jobs[i].name;
        results[i].out_dir = jobs[i].out_dir;
        results[i].error = e.what();
      }
      std::lock_guard<std::mutex> lock(report_mutex);
      if (results[i].status == BatchJobResult::Status::kFailed) {
        spdlog::warn("batch: {} failed: {} (see {})", results[i].name, results[i].error,
                     (results[i].out_dir / kErrorFile).string());
      } else {
        spdlog::info("batch: {} {} ({:.1f} s)", results[i].name, ToString(results[i].status),
                     results[i].wall_seconds);
      }
      if (on_finish) on_finish(results[i]);
    }
  };
  const std::size_t workers = std::min<std::size_t>(options_.jobs, jobs.size());
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < workers; ++w) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  return results;
}

std::optional<nlohmann::json> ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace dropd::app
