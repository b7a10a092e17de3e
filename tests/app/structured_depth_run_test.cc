// Issue "structured depth", end to end on images: a photo-textured desk scene replaying real
// hand-held motion (fr1/xyz), the real FastDepth network on the rendered frames, rendered masks.
// The doubting back end must stay within a bound that both the paper's fixed depth priors
// (`--depth-prior fixed`) and OpenCV's frame-to-frame RGB-D odometry fed the same depth miss, and
// that a camera frozen at its first pose misses by far.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/eval/ate.h"
#include "dropd/eval/rgbd_odometry_baseline.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/perception/perception_factory.h"
#include "dropd/sim/photo_decor.h"
#include "dropd/sim/photo_scenarios.h"
#include "sim/photo_test_env.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;

constexpr int kFrames = 150;

double RunSim3Ate(const fs::path& sequence, const std::string& prior, const fs::path& dir) {
  const fs::path out = dir / prior;
  const auto r = dropd::testing::RunDropd("run --dataset " + Quote(sequence.string()) +
                                              " --depth fastdepth --keypoints orb --masks gt"
                                              " --sequential --depth-prior " +
                                              prior + " --out " + Quote(out.string()),
                                          dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  return metrics["ate_sim3"]["rmse"].get<double>();
}

TEST(StructuredDepthRunTest, DoubtBeatsFixedPriorsAndOdometryWithFastDepthOnPhotoScene) {
  DROPD_REQUIRE_PHOTOS();
  DROPD_REQUIRE_DATA(trajectory, sim::kPhotoDeskTrajectory);
  DROPD_REQUIRE_MODEL(model, "fastdepth/fastdepth.onnx");
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = dir / "photo_desk";
  const auto sim =
      dropd::testing::RunDropd("sim --scenario photo_desk --size 320x240 --frames " +
                                   std::to_string(kFrames) + " --out " + Quote(sequence.string()),
                               dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const double doubt = RunSim3Ate(sequence, "doubt", dir);
  const double fixed = RunSim3Ate(sequence, "fixed", dir);

  const io::Trajectory truth = io::ReadTumTrajectory(sequence / "groundtruth.txt");
  io::TumRgbdReader reader(sequence);
  perception::DepthEstimatorOptions depth_options;
  auto fastdepth = perception::MakeDepthEstimator(depth_options);
  const auto odometry =
      eval::RunRgbdOdometryBaseline(reader, *reader.Camera(), fastdepth.get(), {});
  eval::AteOptions sim3;
  sim3.align = eval::AteOptions::kSim3;
  const double baseline = eval::ComputeAte(truth, odometry.trajectory, sim3).rmse;
  io::Trajectory frozen = odometry.trajectory;
  for (auto& pose : frozen) pose.T_world_cam = truth.front().T_world_cam;
  eval::AteOptions none;
  none.align = eval::AteOptions::kNone;
  const double frozen_ate = eval::ComputeAte(truth, frozen, none).rmse;
  const double path = dropd::testing::PathLength(truth);
  std::printf(
      "photo_desk %d frames, path %.3f m, sim3 ATE: doubt %.1f mm, fixed %.1f mm, RGB-D odometry "
      "%.1f mm, frozen %.1f mm\n",
      kFrames, path, 1000 * doubt, 1000 * fixed, 1000 * baseline, 1000 * frozen_ate);
  // Measured (sequential): doubt 7.7 mm, fixed 20.5 mm, odometry 25.7 mm, frozen 233 mm on a
  // 1.57 m path. The bound, 0.8 % of the path (12.5 mm), sits between with margin on both sides.
  const double bound = 0.008 * path;
  EXPECT_LT(doubt, bound);
  EXPECT_GT(fixed, bound);
  EXPECT_GT(baseline, bound);
  EXPECT_GT(frozen_ate, bound);
}

}  // namespace
}  // namespace dropd
