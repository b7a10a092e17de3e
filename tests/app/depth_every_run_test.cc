// End to end through `dropd run` with frontend.depth_every (issue 13: the depth network only on
// some frames): people walking through a synthetic room, simulated network depth, rendered masks.
// With depth on every third frame the front end estimates depth for about a third of the frames
// (plus the back end's requests), every keyframe is a frame with depth, and the trajectory stays
// within a bound relative to the path that a camera frozen at its first pose misses and that sits
// close to the every-frame run's error.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;

constexpr int kFrames = 120;

struct RunResult {
  double ate = 0.0;  // se3 RMSE, m
  int depth_frames = 0;
  int tracked = 0;
  int keyframes = 0;
  int keyframes_without_depth = 0;  // frames.csv rows with keyframe = 1 and no keypoint depth
};

RunResult RunWith(const fs::path& sequence, int depth_every, const fs::path& dir) {
  const std::string name = "every" + std::to_string(depth_every);
  const fs::path out = dir / ("run_" + name);
  const fs::path config = dir / (name + ".yaml");
  dropd::testing::WriteFile(config,
                            "frontend: {depth_every: " + std::to_string(depth_every) + "}\n");
  const auto r = dropd::testing::RunDropd(
      "run --dataset " + Quote(sequence.string()) +
          " --depth simulated:dav2 --keypoints orb --masks gt --sequential --config " +
          Quote(config.string()) + " --out " + Quote(out.string()),
      dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  RunResult run;
  run.ate = metrics["ate_se3"]["rmse"].get<double>();
  run.depth_frames = metrics["depth_frames"].get<int>();
  run.tracked = metrics["tracked_frames"].get<int>();
  std::ifstream csv(out / "frames.csv");
  std::string line;
  std::getline(csv, line);  // header: keypoints is column 4, without_depth 6, keyframe 9
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, ',');) f.push_back(field);
    if (f.size() < 10 || f[9] != "1") continue;
    ++run.keyframes;
    run.keyframes_without_depth += std::stoi(f[6]) >= std::stoi(f[4]);
  }
  return run;
}

TEST(DepthEveryRunTest, DepthOnEveryThirdFrameKeepsKeyframesOnDepthAndTheRunOnPath) {
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = dir / "walking";
  const auto sim =
      dropd::testing::RunDropd("sim --scenario walking_people --size 320x240 --frames " +
                                   std::to_string(kFrames) + " --out " + Quote(sequence.string()),
                               dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path groundtruth = sequence / "groundtruth.txt";
  const double path = dropd::testing::PathLength(io::ReadTumTrajectory(groundtruth));
  const double frozen = dropd::testing::FrozenCameraAte(groundtruth);
  const RunResult every1 = RunWith(sequence, 1, dir);
  const RunResult every3 = RunWith(sequence, 3, dir);
  std::printf(
      "walking_people %d frames: path %.0f mm, frozen %.1f mm; depth every frame: %.2f mm, %d "
      "depth frames, %d keyframes; every third: %.2f mm, %d depth frames, %d keyframes (%d "
      "without depth)\n",
      kFrames, 1000 * path, 1000 * frozen, 1000 * every1.ate, every1.depth_frames, every1.keyframes,
      1000 * every3.ate, every3.depth_frames, every3.keyframes, every3.keyframes_without_depth);
  EXPECT_EQ(every1.depth_frames, kFrames);
  EXPECT_EQ(every1.tracked, kFrames);
  EXPECT_EQ(every3.tracked, kFrames);
  // A third of the frames, plus the frames the back end asked for (a keyframe due on a frame
  // without depth moves to the next one).
  EXPECT_GE(every3.depth_frames, kFrames / 3);
  EXPECT_LT(every3.depth_frames, kFrames / 2);
  EXPECT_GT(every3.keyframes, 2);
  EXPECT_EQ(every3.keyframes_without_depth, 0);
  EXPECT_EQ(every1.keyframes_without_depth, 0);
  // Bounds from measurement, see the printed line; the frozen camera is far beyond them.
  EXPECT_LT(every3.ate, 0.05 * path);
  EXPECT_LT(every3.ate, 1.5 * every1.ate + 0.001);
  EXPECT_GT(frozen, 0.05 * path);
}

}  // namespace
}  // namespace dropd
