#include "dropd/system/system.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/eval/ate.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/sequence_generator.h"
#include "dropd/system/camera_source.h"

namespace dropd {
namespace {

constexpr int kFrames = 30;

// One synthetic static_room sequence per test process, read back through the TUM reader so the
// frames are exactly what `dropd run` would track.
class SystemTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::path(DROPD_BINARY_DIR) / "test_scratch" /
                                     ("SystemTest." + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    sim::ScenarioOptions options;
    options.name = "static_room";
    options.frames = kFrames;
    options.width = 320;
    options.height = 240;
    sim::Scenario scenario = sim::MakeScenario(options);
    sim::GenerateSequence(&scenario, *dir_ / "sequence", false);
    frames_ = new std::vector<io::InputFrame>();
    auto reader = io::OpenSequence((*dir_ / "sequence").string(), io::SequenceOptions{});
    while (auto frame = reader->Next()) frames_->push_back(std::move(*frame));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete frames_;
    delete dir_;
  }

  static std::filesystem::path SequenceDir() { return *dir_ / "sequence"; }
  static const io::InputFrame& Frame(int i) { return frames_->at(static_cast<std::size_t>(i)); }

  // Simulated network depth from the exact depth, ORB keypoints, no masks: no model files.
  static System::Options SimulatedOptions() {
    const std::filesystem::path config = *dir_ / "simulated.yaml";
    std::ofstream(config) << "depth:\n  model: simulated:dav2\nkeypoints:\n  detector: orb\n"
                             "segmentation:\n  model: none\n";
    System::Options options;
    options.config_file = config.string();
    options.camera = LoadCamera((SequenceDir() / "calibration.yaml").string());
    options.sequential = true;
    return options;
  }

  static TrackResult TrackFrame(System& system, int i) {
    return system.TrackRGBD(Frame(i).image, Frame(i).depth, Frame(i).timestamp);
  }

  static std::filesystem::path* dir_;
  static std::vector<io::InputFrame>* frames_;
};

std::filesystem::path* SystemTest::dir_ = nullptr;
std::vector<io::InputFrame>* SystemTest::frames_ = nullptr;

TEST_F(SystemTest, TracksTheSequenceAccurately) {
  System system(SimulatedOptions());
  EXPECT_EQ(system.state(), TrackingState::kNotInitialized);
  EXPECT_TRUE(system.needs_depth_input());
  int ok = 0;
  for (int i = 0; i < kFrames; ++i) {
    const TrackResult r = TrackFrame(system, i);
    ok += r.state == TrackingState::kOk;
    EXPECT_EQ(r.tracked(), r.T_world_cam.has_value());
  }
  EXPECT_EQ(ok, kFrames);
  EXPECT_EQ(system.state(), TrackingState::kOk);
  const io::Trajectory trajectory = system.Trajectory();
  ASSERT_EQ(trajectory.size(), static_cast<std::size_t>(kFrames));
  const io::Trajectory gt = io::ReadTumTrajectory(SequenceDir() / "groundtruth.txt");
  const eval::AteResult ate = eval::ComputeAte(gt, trajectory);
  EXPECT_EQ(ate.pairs, kFrames);
  EXPECT_LT(ate.rmse, 0.01);  // simulated DAv2 depth on a static room: millimetres
  EXPECT_GT(system.MapPoints().size(), 100u);
  EXPECT_GE(system.NumKeyFrames(), 1u);
}

TEST_F(SystemTest, SequentialRunsAreIdentical) {
  std::vector<Mat4d> poses[2];
  for (auto& run : poses) {
    System system(SimulatedOptions());
    for (int i = 0; i < 10; ++i) {
      if (auto pose = TrackFrame(system, i).T_world_cam) run.push_back(pose->Matrix());
    }
  }
  ASSERT_EQ(poses[0].size(), 10u);
  ASSERT_EQ(poses[1].size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(poses[0][i], poses[1][i]) << "frame " << i;
}

TEST_F(SystemTest, RejectsBadFramesWithPreciseMessages) {
  System system(SimulatedOptions());
  const io::InputFrame& f = Frame(0);
  const auto expect_error = [&](const cv::Mat& image, const cv::Mat& depth, double t,
                                const std::string& message) {
    try {
      system.TrackRGBD(image, depth, t);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  expect_error(cv::Mat(), f.depth, 1.0, "image: is empty");
  expect_error(cv::Mat(24, 32, CV_8UC3), f.depth, 1.0, "image: is 32x24 but the camera is 320x240");
  expect_error(f.image, cv::Mat(24, 32, CV_32FC1), 1.0, "depth: is 32x24 but the image is 320x240");
  cv::Mat depth16;
  f.depth.convertTo(depth16, CV_16U);
  EXPECT_THROW(system.TrackRGBD(f.image, depth16, 1.0), InputError);
  system.TrackRGBD(f.image, f.depth, 2.0);
  expect_error(f.image, f.depth, 2.0,
               "timestamp: must increase from frame to frame: 2.000000 after 2.000000");
  // The config's depth reads depth images: TrackMonocular is a usage error naming the key.
  try {
    system.TrackMonocular(f.image, 3.0);
    ADD_FAILURE() << "TrackMonocular accepted a sensor-style config";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "depth.model");
  }
}

TEST_F(SystemTest, NeedsACamera) {
  System::Options options = SimulatedOptions();
  options.camera.reset();
  try {
    System system(options);
    ADD_FAILURE() << "constructed without a camera";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera");
    EXPECT_NE(std::string(e.what()).find("no camera"), std::string::npos) << e.what();
  }
}

TEST_F(SystemTest, SavedMapsReloadAndBadMapsKeepTheCurrentOne) {
  const std::filesystem::path map = ::dropd::testing::ScratchDir() / "room.dmap";
  {
    System system(SimulatedOptions());
    for (int i = 0; i < 20; ++i) TrackFrame(system, i);
    system.SaveMap(map);
    system.Shutdown();
    EXPECT_TRUE(system.is_shut_down());
    EXPECT_THROW(TrackFrame(system, 20), std::logic_error);
    // A corrupt file is refused and changes nothing.
    const std::filesystem::path bad = map.parent_path() / "bad.dmap";
    std::ofstream(bad) << "not a map";
    EXPECT_THROW(system.LoadMap(bad), InputError);
    EXPECT_TRUE(system.is_shut_down());
  }
  System system(SimulatedOptions());
  system.LoadMap(map, /*localization_only=*/true);
  const std::size_t keyframes = system.NumKeyFrames();
  EXPECT_GE(keyframes, 1u);
  int tracked = 0;
  for (int i = 20; i < kFrames; ++i) tracked += TrackFrame(system, i).tracked();
  EXPECT_GE(tracked, 8);                        // relocalised in the loaded map
  EXPECT_EQ(system.NumKeyFrames(), keyframes);  // localization only: the map is not changed
}

TEST(LoadCameraTest, AcceptsPresetsDropdBlocksAndOrbSlamSettings) {
  EXPECT_EQ(LoadCamera("tum_fr1").width(), 640);
  const auto dir = ::dropd::testing::ScratchDir();
  const auto dropd_yaml =
      ::dropd::testing::WriteFile(dir / "calibration.yaml",
                                  "camera:\n  width: 320\n  height: 240\n  fx: 250\n  fy: 251\n  "
                                  "cx: 160\n  cy: 120\nfps: 30\n");
  const PinholeCamera a = LoadCamera(dropd_yaml.string());
  EXPECT_EQ(a.width(), 320);
  EXPECT_DOUBLE_EQ(a.fy(), 251.0);
  const auto orbslam = ::dropd::testing::WriteFile(
      dir / "TUM1.yaml",
      "%YAML:1.0\nCamera.type: \"PinHole\"\nCamera.fx: 517.3\nCamera.fy: 516.5\nCamera.cx: 318.6\n"
      "Camera.cy: 255.3\nCamera.k1: 0.26\nCamera.k2: -0.95\nCamera.p1: -0.005\nCamera.p2: 0.002\n"
      "Camera.k3: 1.16\nCamera.width: 640\nCamera.height: 480\n");
  const PinholeCamera b = LoadCamera(orbslam.string());
  EXPECT_DOUBLE_EQ(b.fx(), 517.3);
  EXPECT_DOUBLE_EQ(b.distortion().k3, 1.16);
  EXPECT_THROW(LoadCamera("tum_fr9"), ConfigError);
  EXPECT_THROW(LoadCamera((dir / "missing.yaml").string()), InputError);
  const auto no_camera = ::dropd::testing::WriteFile(dir / "other.yaml", "depth:\n  model: x\n");
  EXPECT_THROW(LoadCamera(no_camera.string()), InputError);
}

}  // namespace
}  // namespace dropd
