// `dropd batch --scheduler slurm` against a real Slurm: a private single-node cluster (munged,
// slurmctld, slurmd from Debian's slurm-wlm and munge) that local_slurm.sh starts for the test
// and stops afterwards. Checks that the array's job folders and summary match a local batch's,
// that a rerun submits nothing, that a lost done marker resubmits exactly that job, and that a
// failing job is reported with its Slurm log. Without the Slurm packages (or root, which slurmd
// needs) the test skips with a message; under CI=true that is a failure.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/batch_runner.h"
#include "dropd/app/external_command.h"
#include "dropd/app/slurm_batch.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using app::BatchRunner;
using app::SlurmBatch;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;

constexpr int kFrames = 12;       // a job takes about a second
constexpr int kPortBase = 20000;  // the cluster's two ports: kPortBase + 2 * (pid % kPorts)
constexpr int kPortPairs = 10000;
constexpr const char* kPlan = R"(defaults:
  flags: {sequential: true, keypoints: orb, masks: gt, depth: "simulated:dav2"}
runs:
  - {name: a, dataset: seq, repeat: 2}
  - {name: b, dataset: seq}
)";

std::string MissingPrerequisite() {
  for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo"}) {
    if (!app::FindOnPath(tool) && !fs::exists(fs::path("/usr/sbin") / tool)) {
      return std::string(tool) +
             " is not installed (apt-get install slurm-wlm munge, or "
             "scripts/install_deps.sh)";
    }
  }
  if (geteuid() != 0) return "slurmd of the test cluster needs root";
  return "";
}

std::set<std::string> FileNames(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.insert(entry.path().filename());
  return names;
}

nlohmann::json Submission(const fs::path& out) {
  return nlohmann::json::parse(ReadAll(out / "slurm" / SlurmBatch::kSubmissionFile));
}

class SlurmBatchCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string missing = MissingPrerequisite();
    if (!missing.empty()) {
      if (dropd::testing::InCi()) FAIL() << missing;
      GTEST_SKIP() << missing;
    }
    dir_ = dropd::testing::ScratchDir();
    // Unix socket paths are limited to 107 bytes: the cluster lives in a short /tmp folder.
    char cluster[] = "/tmp/dropd-slurm-XXXXXX";
    ASSERT_NE(mkdtemp(cluster), nullptr);
    cluster_ = cluster;
    const int port = kPortBase + 2 * (getpid() % kPortPairs);
    // Our pid: should a timeout kill this test, the script's watchdog stops the daemons.
    const app::CommandOutput start = app::RunCommand(
        {"bash", Script(), "start", cluster_, std::to_string(port), std::to_string(getpid())},
        dir_);
    started_ = true;
    ASSERT_EQ(start.exit_code, 0) << "the test cluster did not start:\n" << start.out << start.err;
    setenv("SLURM_CONF", (fs::path(cluster_) / "slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    if (!started_) return;
    const app::CommandOutput stop = app::RunCommand({"bash", Script(), "stop", cluster_}, dir_);
    EXPECT_EQ(stop.exit_code, 0) << stop.out << stop.err;
    std::error_code ec;
    fs::remove_all(cluster_, ec);
  }
  static std::string Script() {
    return std::string(DROPD_SOURCE_DIR) + "/tests/app/local_slurm.sh";
  }
  dropd::testing::CliResult Batch(const std::string& plan, const fs::path& out,
                                  const std::string& scheduler = "slurm") const {
    std::string args = "batch --plan " + Quote((dir_ / plan).string()) + " --out " +
                       Quote(out.string()) + " --scheduler " + scheduler;
    // One CPU per job so the two-core test node runs two at once; poll often to stay fast.
    if (scheduler == "slurm") args += " --slurm-cpus-per-task 1 --slurm-poll-s 0.5 --slurm-time 5";
    return dropd::testing::RunDropd(args, dir_);
  }
  fs::path dir_;
  std::string cluster_;
  bool started_ = false;
};

TEST_F(SlurmBatchCommandTest, RunsThePlanAsAnArrayResumesAndResubmitsOnlyMissingJobs) {
  ASSERT_EQ(dropd::testing::RenderTinySequence(dir_ / "data", kFrames).exit_code, 0);
  fs::rename(dir_ / "data" / "seq", dir_ / "seq");
  WriteFile(dir_ / "plan.yaml", kPlan);
  const fs::path out = dir_ / "slurm out";  // a space: every path must survive sbatch and sh
  const auto first = Batch("plan.yaml", out);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_THAT(first.out, HasSubstr("| a | 2/2 |"));
  EXPECT_THAT(first.out, HasSubstr("| b | 1/1 |"));
  EXPECT_EQ(Submission(out)["tasks"], nlohmann::json({0, 1, 2}));
  const std::string job_id = Submission(out)["job_id"];
  EXPECT_TRUE(fs::exists(out / "slurm" / "logs" / (job_id + "_2.log")));

  // The same jobs locally: the same files in each job folder and the same summary structure.
  const fs::path local = dir_ / "local out";
  ASSERT_EQ(Batch("plan.yaml", local, "local").exit_code, 0);
  for (const char* job : {"a/run1", "a/run2", "b"}) {
    ASSERT_TRUE(BatchRunner::IsDone(out / job)) << job;
    EXPECT_EQ(FileNames(out / job), FileNames(local / job)) << job;
  }
  const auto slurm_summary = nlohmann::json::parse(ReadAll(out / "summary.json"));
  const auto local_summary = nlohmann::json::parse(ReadAll(local / "summary.json"));
  ASSERT_EQ(slurm_summary["runs"].size(), local_summary["runs"].size());
  for (std::size_t i = 0; i < slurm_summary["runs"].size(); ++i) {
    EXPECT_EQ(slurm_summary["runs"][i]["name"], local_summary["runs"][i]["name"]);
    EXPECT_EQ(slurm_summary["runs"][i]["ok"], local_summary["runs"][i]["ok"]);
    // Sequential runs on the same frames: the same trajectory either way.
    EXPECT_EQ(slurm_summary["runs"][i]["median_ate_se3"],
              local_summary["runs"][i]["median_ate_se3"]);
  }

  // A rerun finds every done marker and submits nothing.
  const auto stamp = fs::last_write_time(out / "a" / "run1" / "metrics.json");
  const auto second = Batch("plan.yaml", out);
  EXPECT_EQ(second.exit_code, 0) << second.err;
  EXPECT_THAT(second.err, HasSubstr("nothing to submit"));
  EXPECT_EQ(Submission(out)["job_id"], job_id);
  EXPECT_EQ(fs::last_write_time(out / "a" / "run1" / "metrics.json"), stamp);
  EXPECT_THAT(second.out, HasSubstr("| a | 2/2 |"));

  // A lost done marker: exactly that job goes to Slurm again.
  fs::remove(out / "a" / "run2" / BatchRunner::kDoneMarker);
  const auto third = Batch("plan.yaml", out);
  EXPECT_EQ(third.exit_code, 0) << third.err;
  EXPECT_EQ(Submission(out)["tasks"], nlohmann::json({1}));
  EXPECT_NE(Submission(out)["job_id"], job_id);
  EXPECT_TRUE(BatchRunner::IsDone(out / "a" / "run2"));
  EXPECT_EQ(fs::last_write_time(out / "a" / "run1" / "metrics.json"), stamp);
}

TEST_F(SlurmBatchCommandTest, FailedJobIsReportedWithItsSlurmLog) {
  WriteFile(dir_ / "broken.yaml", "runs:\n  - {name: broken, dataset: no_such_sequence}\n");
  const fs::path out = dir_ / "out";
  const auto result = Batch("broken.yaml", out);
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_THAT(result.out, HasSubstr("| broken | 0/1 | X |"));
  const std::string log =
      (out / "slurm" / "logs" / (Submission(out)["job_id"].get<std::string>() + "_0.log")).string();
  EXPECT_THAT(result.out, HasSubstr(log));
  EXPECT_THAT(ReadAll(log), HasSubstr("broken failed"));
  EXPECT_THAT(ReadAll(out / "broken" / BatchRunner::kErrorFile), HasSubstr("no_such_sequence"));
}

}  // namespace
}  // namespace dropd
