// KeyNetDetector and OrbDetector on real fr1/xyz frames: budgets, keypoint fields, coverage, and
// the shared-feature pyramid against independent network passes.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keypoint_coverage.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/keypoint_pyramid.h"
#include "keypoint_test_data.h"

namespace dropd::perception {
namespace {

// Three frames spread over the clip.
std::vector<cv::Mat> ClipFrames(const std::filesystem::path& clip) {
  const auto paths = testing::ClipRgbFrames(clip);
  std::vector<cv::Mat> frames;
  for (const std::size_t i : {std::size_t{0}, paths.size() / 2, paths.size() - 1}) {
    if (i < paths.size()) frames.push_back(testing::LoadGray(paths[i]));
  }
  return frames;
}

void ExpectWellFormed(const std::vector<cv::KeyPoint>& kps, cv::Size size, int levels,
                      double factor) {
  for (const cv::KeyPoint& kp : kps) {
    ASSERT_GE(kp.octave, 0);
    ASSERT_LT(kp.octave, levels);
    EXPECT_NEAR(kp.size, kOrbPatchSize * std::pow(factor, kp.octave), 1e-3);
    EXPECT_GE(kp.angle, 0.0f);
    EXPECT_LT(kp.angle, 360.0f);
    EXPECT_GT(kp.response, 0.0f);
    // Inside the level's border, mapped to the image.
    EXPECT_GE(kp.pt.x, 16.0f);
    EXPECT_GE(kp.pt.y, 16.0f);
    EXPECT_LT(kp.pt.x, size.width - 16.0f);
    EXPECT_LT(kp.pt.y, size.height - 16.0f);
  }
}

// Both detectors feed the same uniform selection, so coverage differs only where one of them has
// candidates and the other none. Measured on these 3 frames (and the 37-frame clip, see
// docs/benchmarks.md): at 1000 Key.Net covers more cells (0.66 vs 0.63), at 2000 slightly fewer
// (0.71 vs 0.72): Key.Net's learned noise floor leaves blank desk and screen empty where FAST's
// low fallback threshold still fires. The test pins that: better at 1000, within 0.05 at 2000.
TEST(KeypointDetectorTest, KeyNetGivesTheBudgetAndCoverageComparableToOrb) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  KeypointOptions options;
  options.model_path = weights;
  auto keynet = MakeKeypointDetector(options);
  options.detector = "orb";
  auto orb = MakeKeypointDetector(options);
  const auto frames = ClipFrames(clip);
  ASSERT_EQ(frames.size(), 3u);
  for (const int budget : {1000, 2000}) {
    double keynet_sum = 0.0;
    double orb_sum = 0.0;
    for (const cv::Mat& gray : frames) {
      const auto k = keynet->Detect(gray, budget);
      const auto o = orb->Detect(gray, budget);
      EXPECT_EQ(static_cast<int>(k.size()), budget);
      EXPECT_EQ(static_cast<int>(o.size()), budget);
      ExpectWellFormed(k, gray.size(), 5, 1.2);
      ExpectWellFormed(o, gray.size(), 8, 1.2);
      keynet_sum += KeypointCoverage(k, gray.size());
      orb_sum += KeypointCoverage(o, gray.size());
    }
    const double keynet_coverage = keynet_sum / 3;
    const double orb_coverage = orb_sum / 3;
    std::cout << "[ coverage ] fr1/xyz, budget " << budget
              << ", 32 px cells, mean of 3 frames: Key.Net " << keynet_coverage << ", ORB "
              << orb_coverage << "\n";
    if (budget == 1000) {
      EXPECT_GT(keynet_coverage, orb_coverage);
    } else {
      EXPECT_GT(keynet_coverage, orb_coverage - 0.05);
    }
    // Uniform spreading is far from the strongest-first clustering: more than half the cells.
    EXPECT_GT(keynet_coverage, 0.55);
  }
}

// Textureless surfaces score exactly the flat-image response, and every pixel of such a plateau
// ties as a local maximum; keypoints there would be image noise, regularly spaced by the grid.
TEST(KeypointDetectorTest, KeyNetNeverPicksTheFlatFloor) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  KeyNetDetector::Options options;
  options.model_path = weights;
  KeyNetDetector detector(options);
  EXPECT_NEAR(detector.model().FlatResponse(), 1.1235435, 1e-4);  // relu(last_conv bias) here
  const cv::Mat gray = ClipFrames(clip).front();
  const KeyNetDetector::Pyramid pyramid = detector.ComputePyramid(gray);
  cv::Mat floor_pixels = pyramid.scores[0] <= detector.model().FlatResponse() + 1e-3f;
  // The black monitor and blank desk: a large part of the image sits on the floor.
  EXPECT_GT(cv::countNonZero(floor_pixels), static_cast<int>(0.1 * gray.total()));
  for (const cv::KeyPoint& kp : detector.Detect(gray, 2000)) {
    ASSERT_GT(kp.response, detector.model().FlatResponse() + options.min_score_above_flat);
  }
}

TEST(KeypointDetectorTest, SharedFeaturePyramidEqualsIndependentPasses) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = ClipFrames(clip).front();
  for (const double factor : {1.2, 1.44}) {
    KeyNetDetector::Options options;
    options.model_path = weights;
    options.scale_factor = factor;
    const KeyNetDetector detector(options);
    ASSERT_TRUE(detector.shares_features());
    const KeyNetDetector::Pyramid pyramid = detector.ComputePyramid(gray);
    ASSERT_EQ(pyramid.scores.size(), 5u);
    // Level k is the 1.2 chain image m*k; its score is one full network pass on that image.
    cv::Mat image;
    gray.convertTo(image, CV_32F, 1.0 / 255.0);
    for (std::size_t k = 0; k < pyramid.scores.size(); ++k) {
      if (k > 0) {
        for (int s = 0; s < std::lround(std::log(factor) / std::log(1.2)); ++s)
          image = KeyNetModel::PyrDown(image);
      }
      ASSERT_EQ(pyramid.images[k].size(), image.size());
      EXPECT_EQ(cv::norm(pyramid.images[k], image, cv::NORM_INF), 0.0);
      const cv::Mat independent = detector.model().ScoreMap(image);
      EXPECT_EQ(cv::norm(pyramid.scores[k], independent, cv::NORM_INF), 0.0) << "level " << k;
    }
  }
}

TEST(KeypointDetectorTest, NonPowerScaleFactorRunsOnePassPerLevel) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = ClipFrames(clip).front();
  KeyNetDetector::Options options;
  options.model_path = weights;
  options.scale_factor = 1.3;
  options.num_levels = 3;
  KeyNetDetector detector(options);
  EXPECT_FALSE(detector.shares_features());
  const auto pyramid = detector.ComputePyramid(gray);
  ASSERT_EQ(pyramid.images.size(), 3u);
  EXPECT_EQ(pyramid.images[1].size(), cv::Size(492, 369));  // 640 // 1.3, 480 // 1.3
  const auto kps = detector.Detect(gray, 500);
  EXPECT_EQ(kps.size(), 500u);
  ExpectWellFormed(kps, gray.size(), 3, 1.3);
}

TEST(KeypointDetectorTest, DetectionIsDeterministic) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = ClipFrames(clip).front();
  KeypointOptions options;
  options.model_path = weights;
  auto a = MakeKeypointDetector(options);
  auto b = MakeKeypointDetector(options);
  const auto first = a->Detect(gray, 1000);
  // Reused scratch memory must not leak state.
  ASSERT_NO_FATAL_FAILURE(dropd::testing::ExpectSameKeypoints(first, a->Detect(gray, 1000)));
  ASSERT_NO_FATAL_FAILURE(dropd::testing::ExpectSameKeypoints(first, b->Detect(gray, 1000)));
}

TEST(KeypointDetectorTest, FactoryAndOptionsRejectBadConfiguration) {
  KeypointOptions options;
  options.detector = "sift";
  EXPECT_THROW(MakeKeypointDetector(options), ConfigError);
  options.detector = "orb";
  options.budget = 0;
  EXPECT_THROW(options.Check(), ConfigError);
  options.budget = 1000;
  options.orb.min_fast_threshold = 30;  // above fast_threshold
  EXPECT_THROW(MakeKeypointDetector(options), ConfigError);
  KeyNetDetector::Options keynet;
  keynet.nms_size = 4;
  EXPECT_THROW(keynet.Check(), ConfigError);
  keynet.nms_size = 5;
  keynet.model_path = "/nonexistent/keynet.pth";
  EXPECT_THROW(KeyNetDetector detector(keynet), ModelError);
  OrbDetector orb(OrbDetector::Options{});
  EXPECT_THROW(orb.Detect(cv::Mat(), 10), InputError);
  EXPECT_THROW(orb.Detect(cv::Mat(100, 100, CV_8UC3), 10), InputError);
}

}  // namespace
}  // namespace dropd::perception
