// End-to-end tests of recovery and map reuse through the `dropd` binary on rendered sequences:
// forced tracking loss (a second of blank or blurred frames) must be relocalised into the same map
// within a second of good frames; a saved map must be loadable and a localisation-only run
// against it must reproduce the first run's trajectory; corrupt map files must be refused.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/eval/ate.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd {
namespace {

using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;

constexpr int kFps = 30;               // the simulator's frame rate
constexpr int kDropoutStart = 60;      // first degraded frame
constexpr int kDropoutFrames = kFps;   // one second of degraded frames
constexpr int kRecoveryFrames = kFps;  // the bound: back within one second of good frames
// Small images keep the suite fast; the simulator scales its camera with the width.
constexpr const char* kSize = "320x240";
constexpr const char* kRunFlags = "--depth simulated:sensor --keypoints orb --masks none "
                                  "--features 800 --sequential";

struct FrameState {
  int index = 0;
  std::string state;
  std::string method;
};

std::vector<FrameState> ReadFrameStates(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header: index,timestamp,state,method,...
  std::vector<FrameState> states;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string index, timestamp, state, method;
    std::getline(fields, index, ',');
    std::getline(fields, timestamp, ',');
    std::getline(fields, state, ',');
    std::getline(fields, method, ',');
    states.push_back({std::stoi(index), state, method});
  }
  return states;
}

nlohmann::json ReadMetrics(const std::filesystem::path& run) {
  return nlohmann::json::parse(ReadAll(run / "metrics.json"));
}

class RelocalisationTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = dropd::testing::ScratchDir(); }

  std::filesystem::path Simulate(const std::string& name, int frames, const std::string& extra,
                                 const std::string& scenario = "static_room") {
    const auto out = dir_ / name;
    const auto r = RunDropd("sim --scenario " + scenario + " --size " + std::string(kSize) +
                                " --frames " + std::to_string(frames) + " --out " +
                                Quote(out.string()) + " " + extra,
                            dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }

  std::filesystem::path Run(const std::filesystem::path& sequence, const std::string& name,
                            const std::string& extra) {
    const auto out = dir_ / name;
    const auto r = RunDropd("run --dataset " + Quote(sequence.string()) + " " + kRunFlags +
                                " --out " + Quote(out.string()) + " " + extra,
                            dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }

  // Checks that the degraded second is lost, that tracking is back within a second of good frames
  // through relocalisation into the original map, and that it stays there.
  void ExpectRecovery(const std::string& scenario, const std::string& mode) {
    const int frames = kDropoutStart + kDropoutFrames + 3 * kRecoveryFrames;
    const auto sequence =
        Simulate("seq", frames,
                 "--dropout " + std::to_string(kDropoutStart) + ":" +
                     std::to_string(kDropoutFrames) + " --dropout-mode " + mode + " --blur off",
                 scenario);
    const auto run = Run(sequence, "run", "");
    const auto states = ReadFrameStates(run / "frames.csv");
    ASSERT_EQ(states.size(), static_cast<std::size_t>(frames));
    for (int i = 0; i < kDropoutStart; ++i) EXPECT_EQ(states[i].state, "ok") << "frame " << i;
    int lost_in_dropout = 0;
    for (int i = kDropoutStart; i < kDropoutStart + kDropoutFrames; ++i) {
      lost_in_dropout += states[i].state == "lost";
    }
    // A blurred frame right at the start may still be tracked on the last blobs of texture.
    EXPECT_GE(lost_in_dropout, kDropoutFrames / 2) << "the dropout did not cause a loss";
    const int good = kDropoutStart + kDropoutFrames;
    int recovered = -1;
    for (int i = good; i < frames; ++i) {
      if (states[i].state == "ok") {
        recovered = i;
        break;
      }
    }
    ASSERT_GE(recovered, 0) << "never recovered";
    EXPECT_LT(recovered - good, kRecoveryFrames) << "recovered at frame " << recovered;
    for (int i = recovered; i < frames; ++i) EXPECT_NE(states[i].state, "lost") << "frame " << i;
    const nlohmann::json m = ReadMetrics(run);
    // Lost frames went to the relocaliser (frames without features fail it at once; the first
    // good frame is often matched against the last reference keyframe before relocalisation runs).
    EXPECT_GE(m["relocalisation"]["attempts"].get<int>(), 1);
    EXPECT_EQ(m["frames_outside_main_map"].get<int>(), 0) << "recovered into a new map";
    // Relocalised into the right place: the whole trajectory stays metrically accurate, far
    // below what a camera frozen at its first pose scores (an estimate that stops at the
    // dropout and never relocalises lands in between).
    const double ate = m["ate_se3"]["rmse"].get<double>();
    const double frozen = dropd::testing::FrozenCameraAte(sequence / "groundtruth.txt");
    std::printf("relocalisation (%s): ATE se3 %.1f mm, frozen camera %.1f mm\n", mode.c_str(),
                1000 * ate, 1000 * frozen);
    EXPECT_LT(ate, 0.02);
    EXPECT_LT(ate, 0.2 * frozen);
  }

  std::filesystem::path dir_;
};

TEST_F(RelocalisationTest, RecoversWithinOneSecondAfterBlankFrames) {
  ExpectRecovery("static_room", "blank");
}

// Fast hand-held motion: the camera is far from where it was lost when the images come back.
TEST_F(RelocalisationTest, RecoversWithinOneSecondAfterBlurredFramesInFastMotion) {
  ExpectRecovery("fast_motion", "blur");
}

TEST_F(RelocalisationTest, LocalisationAgainstSavedMapReproducesTrajectory) {
  const auto sequence = Simulate("seq", 120, "");
  const auto map_file = dir_ / "room.dmap";
  const auto first = Run(sequence, "first", "--save-map " + Quote(map_file.string()));
  ASSERT_TRUE(std::filesystem::exists(map_file));
  const nlohmann::json first_metrics = ReadMetrics(first);

  const auto second =
      Run(sequence, "second", "--load-map " + Quote(map_file.string()) + " --localization");
  const nlohmann::json second_metrics = ReadMetrics(second);
  // The loaded map is only tracked against: no keyframe or point is added, none removed.
  EXPECT_EQ(second_metrics["keyframes"], first_metrics["keyframes"]);
  EXPECT_EQ(second_metrics["map_points"], first_metrics["map_points"]);

  const io::Trajectory a = io::ReadTumTrajectory(first / "CameraTrajectory.txt");
  const io::Trajectory b = io::ReadTumTrajectory(second / "CameraTrajectory.txt");
  ASSERT_EQ(a.size(), 120u);
  // The first frame of the second run has to be relocalised; allow it, and only it, to be missing.
  ASSERT_GE(b.size(), a.size() - 1);
  std::map<long long, Vec3d> first_positions;
  for (const auto& p : a) {
    first_positions[std::llround(p.timestamp * 1e6)] = p.T_world_cam.translation();
  }
  double worst = 0.0;
  for (const auto& p : b) {
    const auto it = first_positions.find(std::llround(p.timestamp * 1e6));
    ASSERT_NE(it, first_positions.end());
    worst = std::max(worst, (p.T_world_cam.translation() - it->second).norm());
  }
  EXPECT_LT(worst, 0.01) << "localisation drifted from the first run by " << worst << " m";
}

TEST_F(RelocalisationTest, CorruptMapFileIsRefusedWithExitCode2) {
  const auto sequence = Simulate("seq", 40, "");
  const auto map_file = dir_ / "room.dmap";
  Run(sequence, "first", "--save-map " + Quote(map_file.string()));
  const std::string bytes = ReadAll(map_file);
  ASSERT_GT(bytes.size(), 100u);
  const auto truncated = dropd::testing::WriteFile(dir_ / "truncated.dmap",
                                                   bytes.substr(0, bytes.size() / 2));
  std::string flipped_bytes = bytes;
  flipped_bytes[flipped_bytes.size() / 2] ^= 0x40;
  const auto flipped = dropd::testing::WriteFile(dir_ / "flipped.dmap", flipped_bytes);
  for (const auto& bad : {truncated, flipped}) {
    const auto out = dir_ / ("run_" + bad.stem().string());
    const auto r = RunDropd("run --dataset " + Quote(sequence.string()) + " " + kRunFlags +
                                " --out " + Quote(out.string()) + " --load-map " +
                                Quote(bad.string()) + " --localization",
                            dir_);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find(bad.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out / "CameraTrajectory.txt"));
  }
}

}  // namespace
}  // namespace dropd
