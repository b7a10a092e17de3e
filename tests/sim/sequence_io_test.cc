// Written sequences: TUM layout, formats and counts, read back by the TUM reader exactly as real
// data; byte-identical for equal seeds; tum_replay follows a real groundtruth file.

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <iterator>
#include <string>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/io/calibration_yaml.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/sim/sequence_generator.h"
#include "sim/sim_test_util.h"

namespace dropd::sim::testing {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Mean absolute horizontal gradient of a grey image: ~0 for a flat image.
double MeanGradient(const cv::Mat& gray) {
  cv::Mat gx;
  cv::Sobel(gray, gx, CV_32F, 1, 0);
  return cv::mean(cv::abs(gx))[0];
}

int CountEntries(const fs::path& list) {
  std::ifstream in(list);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#';
  return n;
}

// Forced tracking loss: the dropped-out frames have a flat (blank) or strongly blurred colour
// image; depth, masks and groundtruth stay exact, and frames outside the range are untouched.
TEST(SequenceIoTest, DropoutDegradesOnlyTheChosenColourImages) {
  for (const FrameDropout mode : {FrameDropout::kBlank, FrameDropout::kBlur}) {
    const bool blank = mode == FrameDropout::kBlank;
    const fs::path dir = dropd::testing::ScratchDir() / (blank ? "blank" : "blur");
    Scenario s = SmallScenario("static_room", 160, 120, 6);
    s.dropout_start = 2;
    s.dropout_frames = 3;
    s.dropout_mode = mode;
    GenerateSequence(&s, dir, false);
    Scenario reference = SmallScenario("static_room", 160, 120, 6);
    for (int i = 0; i < 6; ++i) {
      const std::string name = std::to_string(s.TimestampOf(i)).substr(0, 17) + ".png";
      const cv::Mat image = cv::imread((dir / "rgb" / name).string(), cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(image.empty()) << name;
      const double gradient = MeanGradient(image);
      cv::Mat plain_gray;
      cv::cvtColor(RenderFrame(&reference, i).image, plain_gray, cv::COLOR_BGR2GRAY);
      const double plain = MeanGradient(plain_gray);
      if (s.DroppedOut(i)) {
        EXPECT_LT(gradient, blank ? 1e-9 : 0.2 * plain) << "frame " << i;
      } else {
        EXPECT_GT(gradient, 0.5 * plain) << "frame " << i;
      }
    }
    EXPECT_EQ(CountEntries(dir / "depth.txt"), 6);
  }
  ScenarioOptions bad;
  bad.dropout_frames = -1;
  EXPECT_THROW(bad.Check(), ConfigError);
}

TEST(SequenceIoTest, WritesTheTumLayoutAndReadsBack) {
  const fs::path dir = dropd::testing::ScratchDir() / "walking";
  Scenario s = SmallScenario("walking_people", 160, 120, 6);
  const GenerationStats stats = GenerateSequence(&s, dir, false);
  EXPECT_EQ(stats.frames, 6);
  for (const char* list : {"rgb.txt", "depth.txt", "mask.txt", "groundtruth.txt"}) {
    EXPECT_EQ(CountEntries(dir / list), 6) << list;
  }
  int rgb = 0;
  for (const auto& entry : fs::directory_iterator(dir / "rgb")) {
    const cv::Mat image = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(image.type(), CV_8UC3);
    EXPECT_EQ(image.size(), cv::Size(160, 120));
    ++rgb;
  }
  EXPECT_EQ(rgb, 6);
  const std::string first = "1000000000.000000.png";
  EXPECT_EQ(cv::imread((dir / "depth" / first).string(), cv::IMREAD_UNCHANGED).type(), CV_16UC1);
  EXPECT_EQ(cv::imread((dir / "mask" / first).string(), cv::IMREAD_UNCHANGED).type(), CV_16UC1);
  EXPECT_TRUE(fs::exists(dir / "rgb" / "1000000000.033333.png"));  // 30 Hz, microseconds

  double depth_factor = 0.0, fps = 0.0;
  const PinholeCamera camera =
      io::ReadCalibrationYaml(dir / "calibration.yaml", &depth_factor, &fps);
  EXPECT_DOUBLE_EQ(camera.fx(), 525.0 / 4.0);
  EXPECT_DOUBLE_EQ(camera.cx(), 79.5);
  EXPECT_DOUBLE_EQ(depth_factor, 5000.0);
  EXPECT_DOUBLE_EQ(fps, 30.0);

  const io::Trajectory gt = io::ReadTumTrajectory(dir / "groundtruth.txt");
  io::TumRgbdReader reader(dir);
  ASSERT_EQ(reader.NumFrames(), 6u);
  EXPECT_TRUE(reader.HasDepth());
  EXPECT_TRUE(reader.HasInstanceMasks());
  for (int i = 0; i < 6; ++i) {
    const std::optional<io::InputFrame> frame = reader.Next();
    ASSERT_TRUE(frame && frame->ok());
    EXPECT_DOUBLE_EQ(frame->timestamp, gt[i].timestamp);
    EXPECT_LT(gt[i].T_world_cam.DistanceTo(s.motion->PoseAt(s.FrameTime(i))), 1e-9);
    // Depth survives the 16-bit encoding to its 0.2 mm quantisation.
    const RenderedFrame truth = RenderFrame(&s, i);
    EXPECT_LE(cv::norm(frame->depth, truth.depth, cv::NORM_INF), 0.5 / 5000.0 + 1e-6);
    EXPECT_EQ(cv::norm(frame->instance_mask, truth.instance, cv::NORM_INF), 0.0);
    EXPECT_EQ(frame->instance_classes.at(1), 0);  // people are COCO class 0
  }
  // Not silently over an earlier sequence.
  Scenario again = SmallScenario("walking_people", 160, 120, 2);
  EXPECT_THROW(GenerateSequence(&again, dir, false), InputError);
  GenerateSequence(&again, dir, true);
  EXPECT_EQ(CountEntries(dir / "rgb.txt"), 2);
  int remaining = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "rgb")) ++remaining;
  EXPECT_EQ(remaining, 2);
}

TEST(SequenceIoTest, SameSeedSameBytesOtherSeedOtherImages) {
  const fs::path root = dropd::testing::ScratchDir();
  for (const char* name : {"a", "b"}) {
    Scenario s = SmallScenario("walking_people", 96, 72, 3, /*noise=*/true, 5);
    GenerateSequence(&s, root / name, false);
  }
  Scenario other = SmallScenario("walking_people", 96, 72, 3, true, 6);
  GenerateSequence(&other, root / "c", false);
  for (const auto& entry : fs::recursive_directory_iterator(root / "a")) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), root / "a");
    EXPECT_EQ(ReadBytes(entry.path()), ReadBytes(root / "b" / rel)) << rel;
  }
  const std::string image = "rgb/1000000000.000000.png";
  EXPECT_NE(ReadBytes(root / "a" / image), ReadBytes(root / "c" / image));
  EXPECT_NE(ReadBytes(root / "a" / "groundtruth.txt"), ReadBytes(root / "c" / "groundtruth.txt"));
}

TEST(SequenceIoTest, TumReplayFollowsTheRecordedTrajectory) {
  DROPD_REQUIRE_DATA(clip, "rgbd_dataset_freiburg1_xyz/groundtruth.txt");
  ScenarioOptions o;
  o.name = "tum_replay";
  o.groundtruth = clip;
  o.width = 64;
  o.height = 48;
  o.frames = 40;
  Scenario s = MakeScenario(o);
  EXPECT_EQ(s.num_frames, 40);
  const io::Trajectory recorded = io::ReadTumTrajectory(clip);
  // The recorded relative motion from the first pose is reproduced from the room's start pose.
  const Rigid3d start = s.motion->PoseAt(0.0);
  for (std::size_t k : {std::size_t{10}, std::size_t{100}, std::size_t{300}}) {
    const double t = recorded[k].timestamp - recorded[0].timestamp;
    const Rigid3d expected = recorded[0].T_world_cam.Inverse() * recorded[k].T_world_cam;
    const Rigid3d replayed = start.Inverse() * s.motion->PoseAt(t);
    EXPECT_LT(replayed.DistanceTo(expected), 1e-9);
    EXPECT_LT(replayed.AngleTo(expected), 1e-9);
  }
  o.groundtruth.clear();
  EXPECT_THROW(MakeScenario(o), ConfigError);
}

TEST(SequenceIoTest, ScenarioOptionsAreChecked) {
  ScenarioOptions o;
  o.name = "moon_walk";
  EXPECT_THROW(MakeScenario(o), ConfigError);
  o.name = "static_room";
  o.width = 4;
  EXPECT_THROW(MakeScenario(o), ConfigError);
  // 7 procedural, 6 photo_* (photo_scenarios.h), 4 with movers or still people (mover_scenarios.h).
  EXPECT_EQ(ScenarioNames().size(), 17u);
}

}  // namespace
}  // namespace dropd::sim::testing
