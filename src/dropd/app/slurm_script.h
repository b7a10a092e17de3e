#pragma once

// The text `dropd batch --scheduler slurm` hands to Slurm: the --array spec of the jobs still to
// run and the batch script whose array task i runs plan job i through `dropd batch --only-job i`,
// the same BatchRunner code as a local batch, so job folders and done markers are identical.

#include <filesystem>
#include <string>
#include <vector>

namespace dropd::app {

// Sorted, distinct job indices as Slurm ranges: {0,1,2,3,7,9,10} -> "0-3,7,9-10".
std::string ArrayRanges(std::vector<int> indices);

// ArrayRanges plus the "%N" throttle when max_parallel > 0.
std::string ArraySpec(const std::vector<int>& indices, int max_parallel);

struct SbatchScriptInputs {
  std::filesystem::path dropd;  // the dropd binary the tasks run (absolute)
  std::filesystem::path plan;   // absolute
  std::filesystem::path out;    // absolute
  bool resume = true;           // false: tasks rerun jobs that are already done (--no-resume)
  std::vector<std::string> sbatch_command;  // recorded in a comment, for a human resubmitting
};

// A POSIX sh script; every path is shell-quoted, the task index comes from SLURM_ARRAY_TASK_ID.
std::string SbatchScript(const SbatchScriptInputs& inputs);

// "<out>/slurm/logs/<array job id>_<task>.log": where sbatch --output=<folder>/%A_%a.log puts the
// output of one task.
std::filesystem::path SlurmTaskLog(const std::filesystem::path& out, const std::string& job_id,
                                   int task);
// The same as an sbatch --output pattern.
std::string SlurmTaskLogPattern(const std::filesystem::path& out);

// Where the Slurm files of a batch live: OUT/slurm (script, jobs.tsv, submission.json, logs/).
std::filesystem::path SlurmFolder(const std::filesystem::path& out);

}  // namespace dropd::app
