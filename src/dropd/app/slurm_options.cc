#include "dropd/app/slurm_options.h"

#include <cmath>
#include <regex>

#include "dropd/core/errors.h"

namespace dropd::app {
namespace {

// Slurm's time formats: minutes, minutes:seconds, hours:minutes:seconds, days-hours,
// days-hours:minutes, days-hours:minutes:seconds, or no limit.
const std::regex kTimePattern(
    R"(\d+(:\d{1,2}){0,2}|\d+-\d{1,2}(:\d{1,2}){0,2}|INFINITE|UNLIMITED|infinite|unlimited)");
// A size in megabytes, or with a K/M/G/T suffix.
const std::regex kMemPattern(R"(\d+[KMGTkmgt]?)");
// One partition name or a comma-separated list of them.
const std::regex kPartitionPattern(R"([A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*)");
const std::regex kJobNamePattern(R"([A-Za-z0-9_.+-]+)");

// sbatch options that `dropd batch` sets itself; passing them again would break the mapping
// from array task to job folder or the output it parses.
constexpr const char* kReservedOptions[] = {"--array", "-a", "--parsable", "--output", "-o",
                                            "--error", "-e", "--chdir",    "-D",       "--wrap"};

bool StartsWithOption(const std::string& arg, const std::string& option) {
  if (arg.rfind(option, 0) != 0) return false;
  // "-a" must not match "-account"-like spellings: exactly the option, "=value" or a glued short
  // option value ("-a0-3").
  return arg.size() == option.size() || arg[option.size()] == '=' ||
         (option.size() == 2 && option[1] != '-');
}

void CheckExtra(const std::vector<std::string>& extra) {
  for (const std::string& arg : extra) {
    if (arg.empty() || arg[0] != '-') {
      throw ConfigError("--slurm-extra",
                        "'" + arg + "' is not an sbatch option (write --slurm-extra=--qos=low)");
    }
    for (const char* reserved : kReservedOptions) {
      if (StartsWithOption(arg, reserved)) {
        throw ConfigError("--slurm-extra", "'" + arg + "': dropd batch sets " + reserved +
                                               " itself (array tasks must map to plan jobs)");
      }
    }
  }
}

}  // namespace

void SlurmOptions::Check() const {
  if (!partition.empty() && !std::regex_match(partition, kPartitionPattern)) {
    throw ConfigError("--slurm-partition", "'" + partition + "' is not a partition name");
  }
  if (!time.empty() && !std::regex_match(time, kTimePattern)) {
    throw ConfigError("--slurm-time",
                      "'" + time + "' is not a Slurm time (MIN, HH:MM:SS, D-HH:MM, ...)");
  }
  if (cpus_per_task < 1) {
    throw ConfigError("--slurm-cpus-per-task",
                      "needs at least 1 CPU, got " + std::to_string(cpus_per_task));
  }
  if (!mem.empty() && !std::regex_match(mem, kMemPattern)) {
    throw ConfigError("--slurm-mem", "'" + mem + "' is not a size (e.g. 8G, 4000M, 4000)");
  }
  if (max_parallel < 0) {
    throw ConfigError("--slurm-max-parallel",
                      "must be >= 0 (0 = no limit), got " + std::to_string(max_parallel));
  }
  if (!std::regex_match(job_name, kJobNamePattern)) {
    throw ConfigError("--slurm-job-name",
                      "'" + job_name + "' must be letters, digits and _ . + - only");
  }
  if (!std::isfinite(poll_seconds) || poll_seconds <= 0.0) {
    throw ConfigError("--slurm-poll-s", "must be > 0 seconds");
  }
  CheckExtra(extra);
}

std::vector<std::string> SlurmOptions::SbatchOptions() const {
  std::vector<std::string> options = {"--job-name=" + job_name,
                                      "--cpus-per-task=" + std::to_string(cpus_per_task)};
  if (!partition.empty()) options.push_back("--partition=" + partition);
  if (!time.empty()) options.push_back("--time=" + time);
  if (!mem.empty()) options.push_back("--mem=" + mem);
  options.insert(options.end(), extra.begin(), extra.end());
  return options;
}

}  // namespace dropd::app
