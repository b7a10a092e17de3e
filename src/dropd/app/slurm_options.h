#pragma once

// What `dropd batch --scheduler slurm` asks Slurm for (the --slurm-* flags, docs/benchmarking.md)
// and how it waits for the array. Empty strings leave a setting to the cluster's defaults, which
// site administrators usually tune better than a tool can guess.

#include <string>
#include <vector>

namespace dropd::app {

struct SlurmOptions {
  std::string partition;  // --partition; "" = the cluster's default partition
  std::string time;       // --time per array task (Slurm's formats); "" = the partition's limit
  // --cpus-per-task: a `dropd run` runs its three networks and the back end in parallel threads.
  int cpus_per_task = 4;
  std::string mem;       // --mem per task, e.g. "8G"; "" = the partition's default
  int max_parallel = 0;  // array tasks running at once (the %N of --array); 0 = no limit
  std::string job_name = "dropd-batch";
  std::vector<std::string> extra;  // further sbatch options, passed as they are
  double poll_seconds = 10.0;      // squeue interval while waiting for the array to end

  // Throws ConfigError naming the --slurm-* flag of the first bad value.
  void Check() const;

  // The sbatch options these settings stand for ("--cpus-per-task=4", ...), without --array.
  std::vector<std::string> SbatchOptions() const;
};

}  // namespace dropd::app
