#pragma once

// Runs many `dropd run` jobs (benchmarks, ablations, user plans) as child processes of the dropd
// executable, a bounded number at a time. Each job owns one result folder; a job whose folder
// holds a done marker (written atomically after the child exited 0 and left a readable
// metrics.json) is skipped on a rerun, so an interrupted batch resumes where it stopped. A job
// that fails leaves error.txt (exit status and the end of its log) and never stops the others.
// Child processes isolate the jobs from each other's crashes and from process-wide state (model
// caches, OpenCV/libtorch thread pools), which is what makes running them in parallel safe.

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace dropd::app {

// One `dropd run`: its arguments (everything but `run` itself and `--out`), config overrides and
// the folder it writes to.
struct BatchJob {
  std::string name;                   // for logs and summaries, e.g. "fr1_xyz/sensor/run1"
  std::vector<std::string> run_args;  // e.g. {"--dataset", "/d/xyz", "--depth", "sensor"}
  std::filesystem::path base_config;  // optional YAML that the overrides are applied to
  // Dotted config keys -> YAML scalars ("depth.scaling" -> "oracle"). When non-empty the job
  // gets its own job_config.yaml (base config + overrides) in its folder.
  std::map<std::string, std::string> overrides;
  std::filesystem::path out_dir;
};

struct BatchJobResult {
  enum class Status { kDone, kSkipped, kFailed };
  std::string name;
  std::filesystem::path out_dir;
  Status status = Status::kFailed;
  int exit_code = -1;      // the child's exit status; -1 if it did not exit normally
  std::string error;       // why it failed ("" when done or skipped)
  nlohmann::json metrics;  // the job's metrics.json (null when failed)
  double wall_seconds = 0.0;
};

std::string ToString(BatchJobResult::Status status);

class BatchRunner {
 public:
  struct Options {
    int jobs = 1;  // child processes running at the same time, >= 1
    // The dropd binary the children run; the default is the running process itself.
    std::filesystem::path executable = "/proc/self/exe";
    bool resume = true;         // skip jobs that are already done
    int error_tail_lines = 20;  // lines of the child's log copied into error.txt
    void Check() const;
  };

  explicit BatchRunner(Options options);

  // Runs every job (at most options.jobs at once) and returns one result per job, in input order.
  // Throws InputError if two jobs share a folder. `on_finish` (optional) is called after each
  // job, from worker threads but never concurrently.
  std::vector<BatchJobResult> Run(
      const std::vector<BatchJob>& jobs,
      const std::function<void(const BatchJobResult&)>& on_finish = {}) const;

  // A folder whose job already finished successfully.
  static bool IsDone(const std::filesystem::path& out_dir);

  static constexpr const char* kDoneMarker = "batch_done.json";
  static constexpr const char* kErrorFile = "error.txt";
  static constexpr const char* kLogFile = "log.txt";
  static constexpr const char* kJobConfigFile = "job_config.yaml";

 private:
  BatchJobResult RunOne(const BatchJob& job) const;

  Options options_;
};

// Runs `argv` (argv[0] = the program) with stdin from /dev/null, stdout to `stdout_file` and
// stderr to `stderr_file` (empty: the same file); returns its exit status, -1 if a signal ended
// it. Throws InputError if it cannot be started.
int SpawnAndWait(const std::vector<std::string>& argv, const std::filesystem::path& stdout_file,
                 const std::filesystem::path& stderr_file = {});

// The YAML text of `base_config` (empty = none) with `overrides` applied; throws InputError /
// ConfigError for an unreadable base file.
std::string ApplyConfigOverrides(const std::filesystem::path& base_config,
                                 const std::map<std::string, std::string>& overrides);

// The JSON document in `path`; nullopt when it is missing or unreadable (a job that died while
// writing it), which callers treat as "not done".
std::optional<nlohmann::json> ReadJsonFile(const std::filesystem::path& path);

// ATE RMSE (se3 or sim3, metres) of a metrics.json; NaN when the run had no evaluation.
double MetricsAte(const nlohmann::json& metrics, const std::string& alignment);

}  // namespace dropd::app
