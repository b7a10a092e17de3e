#include "dropd/app/slurm_batch.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <fstream>
#include <optional>
#include <thread>

#include "dropd/app/external_command.h"
#include "dropd/app/slurm_script.h"
#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

// squeue failures in a row (each one poll apart) before waiting gives up: a controller restart
// takes a few seconds, an unreachable controller never ends.
constexpr int kMaxSqueueFailures = 6;

std::string FirstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string Trim(const std::string& text) {
  const auto first = std::find_if_not(text.begin(), text.end(), ::isspace);
  const auto last = std::find_if_not(text.rbegin(), text.rend(), ::isspace).base();
  return first < last ? std::string(first, last) : std::string();
}

// `sbatch --parsable` prints "<job id>" or "<job id>;<cluster>".
std::string ParseJobId(const std::string& out) {
  const std::string id = Trim(out.substr(0, out.find(';')));
  const bool digits = !id.empty() && std::all_of(id.begin(), id.end(), ::isdigit);
  if (!digits) throw InputError("sbatch", "printed no job id: '" + Trim(out) + "'");
  return id;
}

struct LastSubmission {
  std::string job_id;
  std::vector<int> tasks;
};

LastSubmission ReadLastSubmission(const fs::path& out) {
  const auto json = ReadJsonFile(SlurmFolder(out) / SlurmBatch::kSubmissionFile);
  LastSubmission last;
  if (!json || !json->is_object()) return last;
  last.job_id = json->value("job_id", "");
  if (json->contains("tasks") && (*json)["tasks"].is_array()) {
    last.tasks = (*json)["tasks"].get<std::vector<int>>();
  }
  return last;
}

std::string JobsTable(const std::vector<BatchJob>& jobs, const std::vector<int>& pending) {
  std::string table = "index\tname\tfolder\tsubmitted\n";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const bool submitted =
        std::find(pending.begin(), pending.end(), static_cast<int>(i)) != pending.end();
    table += std::to_string(i) + "\t" + jobs[i].name + "\t" + jobs[i].out_dir.string() + "\t" +
             (submitted ? "yes" : "no (done)") + "\n";
  }
  return table;
}

BatchJobResult CollectOne(const BatchJob& job, int index, const LastSubmission& last,
                          const fs::path& out) {
  BatchJobResult result;
  result.name = job.name;
  result.out_dir = job.out_dir;
  const bool submitted = std::find(last.tasks.begin(), last.tasks.end(), index) != last.tasks.end();
  if (BatchRunner::IsDone(job.out_dir)) {
    result.status = submitted ? BatchJobResult::Status::kDone : BatchJobResult::Status::kSkipped;
    result.exit_code = 0;
    result.metrics = *ReadJsonFile(job.out_dir / "metrics.json");
    const auto marker = ReadJsonFile(job.out_dir / BatchRunner::kDoneMarker);
    if (marker && marker->is_object()) result.wall_seconds = marker->value("wall_seconds", 0.0);
    return result;
  }
  const fs::path error_file = job.out_dir / BatchRunner::kErrorFile;
  const std::string log =
      submitted ? "Slurm log " + SlurmTaskLog(out, last.job_id, index).string() : "";
  if (fs::exists(error_file)) {
    std::string where = " (see " + error_file.string();
    if (submitted) where += "; " + log;
    result.error = FirstLine(error_file) + where + ")";
  } else if (submitted) {
    result.error = "Slurm task " + last.job_id + "_" + std::to_string(index) +
                   " left no done marker and no error.txt (cancelled, out of time or memory?); " +
                   log;
  } else {
    result.error = "not run yet: no done marker and no error.txt";
  }
  return result;
}

}  // namespace

void SlurmBatch::Options::Check() const {
  slurm.Check();
  // sbatch expands %A, %a, %j, ... in --output; a '%' of the folder name would be expanded too.
  if (out.string().find('%') != std::string::npos) {
    throw ConfigError("--out",
                      "'" + out.string() + "' contains '%', which Slurm's log paths expand");
  }
}

SlurmBatch::SlurmBatch(Options options) : options_(std::move(options)) {
  options_.Check();
  options_.plan = fs::absolute(options_.plan);
  options_.out = fs::absolute(options_.out);
  std::error_code ec;  // "/proc/self/exe" -> the binary's path, which the script must name
  const fs::path resolved = fs::canonical(options_.executable, ec);
  if (!ec) options_.executable = resolved;
  if (!FindOnPath("sbatch")) {
    throw InputError("sbatch",
                     "not found on PATH: --scheduler slurm needs the Slurm client "
                     "tools (sbatch, squeue), or use --scheduler local");
  }
}

std::vector<int> SlurmBatch::PendingJobs(const std::vector<BatchJob>& jobs) const {
  std::vector<int> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!options_.resume || !BatchRunner::IsDone(jobs[i].out_dir)) {
      pending.push_back(static_cast<int>(i));
    }
  }
  return pending;
}

std::vector<std::string> SlurmBatch::SbatchCommand(const std::vector<int>& tasks) const {
  const fs::path folder = SlurmFolder(options_.out);
  std::vector<std::string> argv = {
      "sbatch", "--parsable", "--array=" + ArraySpec(tasks, options_.slurm.max_parallel),
      "--output=" + SlurmTaskLogPattern(options_.out), "--chdir=" + folder.string()};
  const std::vector<std::string> settings = options_.slurm.SbatchOptions();
  argv.insert(argv.end(), settings.begin(), settings.end());
  argv.push_back((folder / kScriptFile).string());
  return argv;
}

void SlurmBatch::RefuseWhileEarlierArrayRuns() const {
  const LastSubmission last = ReadLastSubmission(options_.out);
  if (last.job_id.empty() || !IsActive(last.job_id)) return;
  // Submitting its jobs again would run them twice, into the same folders at the same time.
  throw InputError((SlurmFolder(options_.out) / kSubmissionFile).string(),
                   "Slurm array job " + last.job_id +
                       " of an earlier submission is still queued or running; wait for it "
                       "(or scancel it) first, or add --collect for the results so far");
}

SlurmBatch::Submission SlurmBatch::Submit(const std::vector<BatchJob>& jobs) const {
  const fs::path folder = SlurmFolder(options_.out);
  fs::create_directories(folder / "logs");
  RefuseWhileEarlierArrayRuns();
  Submission submission;
  submission.tasks = PendingJobs(jobs);
  io::WriteFileAtomically(folder / kJobsFile, JobsTable(jobs, submission.tasks));
  if (submission.tasks.empty()) {
    spdlog::info("batch: every job is done, nothing to submit to Slurm");
    return submission;
  }
  const std::vector<std::string> command = SbatchCommand(submission.tasks);
  SbatchScriptInputs script;
  script.dropd = options_.executable;
  script.plan = options_.plan;
  script.out = options_.out;
  script.resume = options_.resume;
  script.sbatch_command = command;
  io::WriteFileAtomically(folder / kScriptFile, SbatchScript(script));
  const CommandOutput sbatch = RunCommand(command, folder);
  if (sbatch.exit_code != 0) {
    throw InputError("sbatch", "failed (exit status " + std::to_string(sbatch.exit_code) +
                                   "): " + Trim(sbatch.err));
  }
  submission.job_id = ParseJobId(sbatch.out);
  const nlohmann::json record = {
      {"job_id", submission.job_id},
      {"tasks", submission.tasks},
      {"array", ArraySpec(submission.tasks, options_.slurm.max_parallel)},
      {"command", command}};
  io::WriteFileAtomically(folder / kSubmissionFile, record.dump(2) + "\n");
  spdlog::info("batch: submitted Slurm array job {} ({} of {} job(s), tasks {}), logs in {}",
               submission.job_id, submission.tasks.size(), jobs.size(),
               ArrayRanges(submission.tasks), (folder / "logs").string());
  return submission;
}

bool SlurmBatch::IsActive(const std::string& job_id) const {
  const CommandOutput squeue = RunCommand(
      {"squeue", "--noheader", "--jobs=" + job_id, "--format=%i"}, SlurmFolder(options_.out));
  if (squeue.exit_code == 0) return !Trim(squeue.out).empty();
  // A job the controller has already forgotten (older than MinJobAge) is over.
  if (squeue.err.find("Invalid job id") != std::string::npos) return false;
  throw InputError("squeue", "failed (exit status " + std::to_string(squeue.exit_code) +
                                 "): " + Trim(squeue.err));
}

void SlurmBatch::Wait(const std::string& job_id) const {
  spdlog::info(
      "batch: waiting for Slurm array job {} (squeue every {} s; Ctrl-C stops waiting, "
      "not the jobs: collect later with --collect)",
      job_id, options_.slurm.poll_seconds);
  const auto interval = std::chrono::duration<double>(options_.slurm.poll_seconds);
  for (int failures = 0;;) {
    try {
      if (!IsActive(job_id)) return;
      failures = 0;
    } catch (const InputError& e) {
      if (++failures >= kMaxSqueueFailures) throw;
      spdlog::warn("batch: {} (retrying)", e.what());
    }
    std::this_thread::sleep_for(interval);
  }
}

std::vector<BatchJobResult> SlurmBatch::Collect(const std::vector<BatchJob>& jobs,
                                                const fs::path& out) {
  const LastSubmission last = ReadLastSubmission(out);
  std::vector<BatchJobResult> results;
  results.reserve(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    results.push_back(CollectOne(jobs[i], static_cast<int>(i), last, out));
    if (results.back().status == BatchJobResult::Status::kFailed) {
      spdlog::warn("batch: {} failed: {}", results.back().name, results.back().error);
    }
  }
  return results;
}

}  // namespace dropd::app
