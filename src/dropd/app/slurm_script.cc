#include "dropd/app/slurm_script.h"

#include <algorithm>

#include "dropd/app/external_command.h"

namespace dropd::app {

namespace fs = std::filesystem;

std::string ArrayRanges(std::vector<int> indices) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  std::string spec;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!spec.empty()) spec += ",";
    spec += std::to_string(indices[i]);
    if (j > i) {
      spec += '-';
      spec += std::to_string(indices[j]);
    }
    i = j + 1;
  }
  return spec;
}

std::string ArraySpec(const std::vector<int>& indices, int max_parallel) {
  std::string spec = ArrayRanges(indices);
  if (max_parallel > 0) {
    spec += '%';  // the throttle: at most this many tasks at once
    spec += std::to_string(max_parallel);
  }
  return spec;
}

std::string SbatchScript(const SbatchScriptInputs& inputs) {
  std::string submitted;
  for (const std::string& arg : inputs.sbatch_command) {
    submitted += ' ';
    submitted += ShellQuote(arg);
  }
  std::string script =
      "#!/bin/sh\n"
      "# Written by `dropd batch --scheduler slurm`. Array task i runs job i of the plan (index i\n"
      "# in jobs.tsv) exactly as a local `dropd batch` runs it: same folder, log.txt, done\n"
      "# marker and error.txt. Only jobs without a done marker were submitted.\n"
      "# Submitted as:" +
      submitted +
      "\n"
      "set -e\n"
      "exec " +
      ShellQuote(inputs.dropd.string()) + " batch --plan " + ShellQuote(inputs.plan.string()) +
      " --out " + ShellQuote(inputs.out.string()) + " --only-job \"$SLURM_ARRAY_TASK_ID\"";
  if (!inputs.resume) script += " --no-resume";
  return script + "\n";
}

fs::path SlurmFolder(const fs::path& out) { return out / "slurm"; }

fs::path SlurmTaskLog(const fs::path& out, const std::string& job_id, int task) {
  return SlurmFolder(out) / "logs" / (job_id + "_" + std::to_string(task) + ".log");
}

std::string SlurmTaskLogPattern(const fs::path& out) {
  return (SlurmFolder(out) / "logs" / "%A_%a.log").string();
}

}  // namespace dropd::app
