// Live mode (`dropd run --live`, run.live): frames that arrive while the pipeline is busy are
// dropped instead of queued. A library-level run with an artificially slow tracking stage (a hook
// that sleeps: the stage is slow, the sleep synchronises nothing) must drop frames, still track the
// frames it processed and count consistently; the CLI run must report the same counts in
// metrics.json and print the sustained rate.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vector>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/pipeline.h"
#include "dropd/app/run_options.h"
#include "dropd/app/run_session.h"
#include "dropd/core/errors.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using ::testing::HasSubstr;

constexpr int kFrames = 24;
// Far longer than reading a 160x120 frame, so the source always gets ahead of tracking.
constexpr auto kSlowTracking = std::chrono::milliseconds(60);

app::RunFlags SimulatedFlags(const fs::path& sequence) {
  app::RunFlags flags;
  flags.dataset = sequence.string();
  flags.depth = "simulated:dav2";
  flags.keypoints = "orb";
  flags.masks = "gt";
  flags.live = true;
  flags.live_rate = 0.0;  // as fast as the reader delivers
  return flags;
}

TEST(LiveRunTest, SlowTrackingDropsFramesAndCountsThem) {
  const fs::path root = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(root, kFrames).exit_code, 0);
  const RunConfig config = app::ResolveRunConfig(SimulatedFlags(root / "seq"));
  app::Pipeline pipeline(config);
  app::RunHooks hooks;
  hooks.tracked = [](const frontend::FeatureFrame&, const slam::TrackingResult&) {
    std::this_thread::sleep_for(kSlowTracking);
  };
  std::vector<app::FrameLog> frames;  // RunSession keeps none
  hooks.logged = [&frames](const app::FrameLog& f) { frames.push_back(f); };
  const app::RunResult run = app::RunSession(pipeline, config, hooks);
  EXPECT_EQ(run.frames.frames(), frames.size());
  ASSERT_TRUE(run.live.has_value());
  const app::LiveStats& live = *run.live;
  EXPECT_EQ(live.frames_in, static_cast<std::size_t>(kFrames));
  EXPECT_GT(live.frames_dropped, 0u);
  EXPECT_EQ(live.frames_processed, frames.size());
  EXPECT_EQ(live.frames_in, live.frames_processed + live.frames_dropped);
  EXPECT_GT(live.sustained_fps, 0.0);
  // Processed frames keep their sequence indices, increasing with gaps where frames were dropped.
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_GT(frames[i].index, frames[i - 1].index);
  }
  // The trajectory holds processed frames only, and at least one.
  std::set<Timestamp> processed;
  for (const app::FrameLog& f : frames) processed.insert(f.timestamp);
  const io::Trajectory trajectory = pipeline.slam().CameraTrajectory();
  EXPECT_FALSE(trajectory.empty());
  EXPECT_LE(trajectory.size(), frames.size());
  for (const auto& pose : trajectory)
    EXPECT_TRUE(processed.count(pose.timestamp)) << pose.timestamp;
}

TEST(LiveRunTest, CliReportsConsistentCountsAndTheSustainedRate) {
  const fs::path root = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(root, kFrames).exit_code, 0);
  const fs::path out = root / "live";
  // 100x the sequence's 30 Hz: more than this pipeline sustains on any machine.
  const auto r = dropd::testing::RunDropd(
      "run --dataset " + Quote((root / "seq").string()) +
          " --depth simulated:dav2 --keypoints orb --masks gt --live --live-rate 100 --out " +
          Quote(out.string()),
      root);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("live: sustained"));
  const nlohmann::json m = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  const nlohmann::json& live = m["live"];
  EXPECT_EQ(live["frames_in"], kFrames);
  EXPECT_EQ(live["frames_in"].get<int>(),
            live["frames_processed"].get<int>() + live["frames_dropped"].get<int>());
  EXPECT_EQ(live["frames_processed"], m["frames"]);
  EXPECT_GT(live["sustained_fps"].get<double>(), 0.0);
  const io::Trajectory trajectory = io::ReadTumTrajectory(out / "CameraTrajectory.txt");
  EXPECT_FALSE(trajectory.empty());
  EXPECT_LE(static_cast<int>(trajectory.size()), m["frames"].get<int>());
}

TEST(LiveRunTest, LiveFlagsAreChecked) {
  const fs::path root = dropd::testing::ScratchDir();
  app::RunFlags flags = SimulatedFlags(root);
  flags.sequential = true;
  EXPECT_THAT([&] { app::ResolveRunConfig(flags); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("--sequential")));
  flags = SimulatedFlags(root);
  flags.live = false;
  EXPECT_THAT([&] { app::ResolveRunConfig(flags); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("--live")));
  flags = SimulatedFlags(root);
  flags.live_rate = -1.0;
  EXPECT_THAT([&] { app::ResolveRunConfig(flags); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("--live-rate")));
}

}  // namespace
}  // namespace dropd
