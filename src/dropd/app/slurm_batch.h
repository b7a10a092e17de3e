#pragma once

// `dropd batch --scheduler slurm`: the jobs of a plan as one Slurm job array. Only jobs without a
// done marker are submitted (so a rerun resumes, as a local batch does); array task i runs plan
// job i through `dropd batch --only-job i`, i.e. the local BatchRunner on one job, so folders,
// logs, done markers and error.txt are the same as a local run's. After the array ends, Collect
// reads the results back from the job folders for the usual summary. Everything Slurm-specific
// goes to OUT/slurm: jobs.tsv (index, name, folder), batch.sbatch, submission.json, logs/.

#include <filesystem>
#include <string>
#include <vector>

#include "dropd/app/batch_runner.h"
#include "dropd/app/slurm_options.h"

namespace dropd::app {

class SlurmBatch {
 public:
  struct Options {
    std::filesystem::path plan;  // the plan file the tasks re-read (made absolute)
    std::filesystem::path out;   // the batch's output root (made absolute)
    // The dropd binary the tasks run; the default is the running process itself. The cluster's
    // nodes must see it (and plan, datasets, out) at the same paths: a shared file system.
    std::filesystem::path executable = "/proc/self/exe";
    bool resume = true;  // false: submit (and rerun) every job, done or not
    SlurmOptions slurm;
    void Check() const;  // SlurmOptions::Check, and --out without Slurm's '%' patterns
  };

  struct Submission {
    std::string job_id;      // the array's job id; "" when every job was already done
    std::vector<int> tasks;  // the plan job indices submitted (= array task ids)
  };

  // Throws InputError when sbatch is not on $PATH.
  explicit SlurmBatch(Options options);

  // Indices of the jobs still to run: those without a done marker (all of them without resume).
  std::vector<int> PendingJobs(const std::vector<BatchJob>& jobs) const;

  // Writes OUT/slurm/{jobs.tsv, batch.sbatch, submission.json} and submits the pending jobs with
  // `sbatch --parsable --array=...`. Submits nothing when no job is pending. Throws InputError if
  // sbatch fails or the array of an earlier submission into OUT is still queued or running.
  Submission Submit(const std::vector<BatchJob>& jobs) const;

  // Returns once squeue no longer lists `job_id`, polling every slurm.poll_seconds. Throws
  // InputError when squeue keeps failing (the controller is unreachable).
  void Wait(const std::string& job_id) const;

  // True while squeue lists `job_id` (pending, running or completing).
  bool IsActive(const std::string& job_id) const;

  // One result per job, read from its folder: done marker -> done (skipped when it was not in
  // the last submission), else failed, with error.txt's first line or why there is none and the
  // Slurm log of its task.
  static std::vector<BatchJobResult> Collect(const std::vector<BatchJob>& jobs,
                                             const std::filesystem::path& out);

  static constexpr const char* kScriptFile = "batch.sbatch";
  static constexpr const char* kJobsFile = "jobs.tsv";
  static constexpr const char* kSubmissionFile = "submission.json";

 private:
  std::vector<std::string> SbatchCommand(const std::vector<int>& tasks) const;
  void RefuseWhileEarlierArrayRuns() const;

  Options options_;
};

}  // namespace dropd::app
