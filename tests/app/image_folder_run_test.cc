// The README's "your own images" path end to end: a plain folder of colour images (no depth, no
// ground truth, no calibration file), the intrinsics from a config like configs/own_camera.yaml,
// FastDepth for depth. The images come from a rendered sequence so the result can be checked.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd {
namespace {

using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;

constexpr int kFrames = 30;

TEST(ImageFolderRunTest, RunsOnAFolderOfOwnImagesWithAConfigCamera) {
  DROPD_REQUIRE_MODEL(fastdepth, "fastdepth/fastdepth.onnx");
  const auto dir = dropd::testing::ScratchDir();
  const auto sequence = dir / "rendered";
  ASSERT_EQ(RunDropd("sim --scenario static_room --size 320x240 --frames " +
                         std::to_string(kFrames) + " --out " + Quote(sequence.string()),
                     dir)
                .exit_code,
            0);
  // Only the colour images, named by their timestamps as many capture tools do.
  const auto images = dir / "my_images";
  std::filesystem::create_directories(images);
  for (const auto& entry : std::filesystem::directory_iterator(sequence / "rgb")) {
    std::filesystem::copy_file(entry.path(), images / entry.path().filename());
  }
  // The simulator's camera at 320x240 (SimCamera: fx = fy = 525 / 2, centre of the image).
  const auto config = dropd::testing::WriteFile(dir / "my_camera.yaml", R"(
camera: {width: 320, height: 240, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5}
depth: {model: fastdepth}
keypoints: {detector: orb, budget: 600}
segmentation: {model: none}
slam:
  depth_scale: {mode: map_consistent}
)");
  const auto out = dir / "run";
  const auto r = RunDropd("run --dataset " + Quote(images.string()) + " --config " +
                              Quote(config.string()) + " --sequential --out " + Quote(out.string()),
                          dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(ReadAll(out / "metrics.json"));
  EXPECT_EQ(metrics["frames"].get<int>(), kFrames);
  EXPECT_EQ(metrics["tracked_frames"].get<int>(), kFrames);
  EXPECT_FALSE(metrics.contains("ate_se3"));  // a plain folder has no ground truth
  const io::Trajectory estimate = io::ReadTumTrajectory(out / "CameraTrajectory.txt");
  ASSERT_EQ(estimate.size(), static_cast<std::size_t>(kFrames));
  // Timestamps come from the file names; the trajectory can be evaluated against the truth.
  const io::Trajectory truth = io::ReadTumTrajectory(sequence / "groundtruth.txt");
  EXPECT_NEAR(estimate.front().timestamp, truth.front().timestamp, 1e-6);
  const auto eval =
      RunDropd("eval --gt " + Quote((sequence / "groundtruth.txt").string()) + " --est " +
                   Quote((out / "CameraTrajectory.txt").string()) + " --align sim3 --json",
               dir);
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto ate = nlohmann::json::parse(eval.out);
  EXPECT_EQ(ate["pairs"].get<int>(), kFrames);
  // Monocular FastDepth on 1 s of slow motion: a few centimetres at most after sim3 alignment,
  // a quarter of what a camera frozen at its first pose would score.
  const double frozen = dropd::testing::FrozenCameraAte(sequence / "groundtruth.txt");
  std::printf("image folder run: ATE sim3 %.1f mm, frozen camera %.1f mm\n",
              1000 * ate["ate_rmse"].get<double>(), 1000 * frozen);
  EXPECT_LT(ate["ate_rmse"].get<double>(), 0.25 * frozen);  // measured 3.5 vs 22.9 mm
}

}  // namespace
}  // namespace dropd
