// Key.Net with a coarse score map (keypoints.keynet.score_scale) on real fr1/xyz frames: the
// keypoints are full-resolution keypoints (sizes, octaves, border), as repeatable under a known
// warp as full-resolution Key.Net's and mostly on its score maxima, deterministic; and the
// full-resolution refiner on synthetic corners.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keynet_detector.h"
#include "dropd/perception/keypoint_pyramid.h"
#include "dropd/perception/keypoint_refiner.h"
#include "dropd/perception/keypoint_repeatability.h"
#include "keypoint_test_data.h"

namespace dropd::perception {
namespace {

constexpr int kBudget = 1000;
constexpr int kLevels = 3;            // configs/realtime.yaml
constexpr double kScoreScale = 1.44;  // the setting measured in docs/benchmarks.md, stop 15

// Frames 0, middle and last of the clip.
std::vector<cv::Mat> ClipFrames(const std::filesystem::path& clip) {
  const auto paths = testing::ClipRgbFrames(clip);
  std::vector<cv::Mat> frames;
  for (const std::size_t i : {std::size_t{0}, paths.size() / 2, paths.size() - 1}) {
    if (i < paths.size()) frames.push_back(testing::LoadGray(paths[i]));
  }
  return frames;
}

KeyNetDetector::Options DetectorOptions(const std::filesystem::path& weights, double score_scale) {
  KeyNetDetector::Options options;
  options.model_path = weights;
  options.num_levels = kLevels;
  options.score_scale = score_scale;
  return options;
}

// Repeatability within 2 px under a 10 degree rotation and 0.9 scaling about the centre.
double WarpRepeatability(KeyNetDetector& detector, const std::vector<cv::Mat>& frames) {
  std::vector<double> distances;
  for (const cv::Mat& gray : frames) {
    const cv::Point2f centre(0.5f * static_cast<float>(gray.cols - 1),
                             0.5f * static_cast<float>(gray.rows - 1));
    const cv::Mat affine = cv::getRotationMatrix2D(centre, 10.0, 0.9);
    cv::Mat warped;
    cv::warpAffine(gray, warped, affine, gray.size(), cv::INTER_LINEAR);
    const auto d = WarpedKeypointDistances(detector.Detect(gray, kBudget),
                                           detector.Detect(warped, kBudget), affine, gray.size(),
                                           /*border_px=*/16);
    distances.insert(distances.end(), d.begin(), d.end());
  }
  return FractionAtMost(distances, 2.0);
}

TEST(KeyNetCoarseScoreTest, KeypointsAreFullResolutionKeypoints) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  KeyNetDetector detector(DetectorOptions(weights, kScoreScale));
  KeyNetDetector again(DetectorOptions(weights, kScoreScale));
  const float floor = detector.model().FlatResponse() + detector.options().min_score_above_flat;
  for (const cv::Mat& gray : ClipFrames(clip)) {
    const auto kps = detector.Detect(gray, kBudget);
    std::cout << "[ coarse ] score_scale " << kScoreScale << ": " << kps.size() << " keypoints\n";
    // Measured 998 on average over the clip (full resolution: 1000): the coarse map still has
    // enough maxima for this budget.
    EXPECT_GE(kps.size(), 950u);
    for (const cv::KeyPoint& kp : kps) {
      ASSERT_GE(kp.octave, 0);
      ASSERT_LT(kp.octave, kLevels);
      // The full-resolution level's size: ORB describes it on that level.
      EXPECT_NEAR(kp.size, kOrbPatchSize * std::pow(1.2, kp.octave), 1e-3);
      EXPECT_GE(kp.angle, 0.0f);
      EXPECT_LT(kp.angle, 360.0f);
      EXPECT_GT(kp.response, floor);
      const float border = 16.0f * std::pow(1.2f, static_cast<float>(kp.octave));
      EXPECT_GE(kp.pt.x, border - 1.0f);
      EXPECT_GE(kp.pt.y, border - 1.0f);
      EXPECT_LT(kp.pt.x, gray.cols - border + 1.0f);
      EXPECT_LT(kp.pt.y, gray.rows - border + 1.0f);
    }
    ASSERT_NO_FATAL_FAILURE(dropd::testing::ExpectSameKeypoints(kps, again.Detect(gray, kBudget)));
    // Reused scratch memory must not leak state.
    ASSERT_NO_FATAL_FAILURE(dropd::testing::ExpectSameKeypoints(kps, detector.Detect(gray, kBudget)));
  }
}

TEST(KeyNetCoarseScoreTest, AsRepeatableAsFullResolutionAndOnItsMaxima) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const auto frames = ClipFrames(clip);
  KeyNetDetector full(DetectorOptions(weights, 1.0));
  KeyNetDetector coarse(DetectorOptions(weights, kScoreScale));
  const double full_repeatability = WarpRepeatability(full, frames);
  const double coarse_repeatability = WarpRepeatability(coarse, frames);
  // Over every third clip frame (keypoint_bench --localisation): 0.749 full, 0.751 coarse.
  EXPECT_GT(coarse_repeatability, full_repeatability - 0.05);
  const float floor = full.model().FlatResponse() + full.options().min_score_above_flat;
  std::vector<double> to_maxima;
  for (const cv::Mat& gray : frames) {
    const auto d = DistancesToNearestMarked(
        coarse.Detect(gray, kBudget), LocalMaximumMasks(full.ComputePyramid(gray).scores, floor),
        gray.size(), /*search_px=*/4);
    to_maxima.insert(to_maxima.end(), d.begin(), d.end());
  }
  const double within_2px = FractionAtMost(to_maxima, 2.0);
  std::cout << "[ coarse ] repeatability within 2 px: full " << full_repeatability << ", coarse "
            << coarse_repeatability << "; coarse keypoints within 2 level px of a full-resolution "
            << "maximum: " << within_2px << "\n";
  // Over the clip 0.706 (a maximum of a random pixel is this close in ~0.3 of cases).
  EXPECT_GT(within_2px, 0.6);
}

TEST(KeyNetCoarseScoreTest, RefinementMovesKeypointsWithinItsRadius) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = ClipFrames(clip).front();
  KeyNetDetector plain(DetectorOptions(weights, kScoreScale));
  KeyNetDetector::Options options = DetectorOptions(weights, kScoreScale);
  options.refinement.search_radius_px = 2;
  for (const std::string method : {"gradient_lines", "shi_tomasi"}) {
    SCOPED_TRACE(method);
    options.refinement.method = method;
    KeyNetDetector refined(options);
    const auto start = plain.Detect(gray, kBudget);
    const auto moved = refined.Detect(gray, kBudget);
    // Two keypoints refined onto one level pixel keep one: measured a few per cent at most.
    EXPECT_GE(moved.size(), start.size() * 9 / 10);
    int changed = 0;
    for (const cv::KeyPoint& kp : moved) {
      double nearest = 1e9;
      for (const cv::KeyPoint& s : start) {
        if (s.octave == kp.octave) nearest = std::min(nearest, cv::norm(s.pt - kp.pt));
      }
      const double level_scale = kp.size / kOrbPatchSize;
      // Per axis at most the search radius plus one (the start rounded to its pixel, the peak's
      // sub-pixel offset), in level px, from an unrefined keypoint.
      EXPECT_LE(nearest / level_scale, (2.0 + 1.0) * std::sqrt(2.0) + 1e-3);
      if (nearest > 1e-3) ++changed;
    }
    EXPECT_GT(changed, static_cast<int>(moved.size()) / 10);
  }
}

// A blurred bright square on a dark background: its top-left corner is at (19.5, 19.5), the
// border between pixel columns / rows 19 and 20.
cv::Mat SquareImage() {
  cv::Mat image(64, 64, CV_32FC1, cv::Scalar(0.1f));
  image(cv::Rect(20, 20, 24, 24)).setTo(0.9f);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.0);
  return image;
}

TEST(KeypointRefinerTest, FindsTheCornerOfASquare) {
  const cv::Mat image = SquareImage();
  const cv::Point2f corner(19.5f, 19.5f);
  KeypointRefiner::Options options;
  options.search_radius_px = 2;
  for (const cv::Point2f& start : {cv::Point2f(21.0f, 20.5f), cv::Point2f(18.2f, 19.0f)}) {
    options.method = "gradient_lines";
    // The lines along the two edges meet at the corner; the window, cut off asymmetrically
    // around the start, also holds some of the blurred apex (measured 0.27 px off).
    EXPECT_LT(cv::norm(KeypointRefiner(options).Refine(image, start) - corner), 0.5);
    options.method = "shi_tomasi";
    // The Shi-Tomasi peak lies inside the corner, where the block sees both edges (measured 1.1
    // and 1.8 px from the apex).
    EXPECT_LT(cv::norm(KeypointRefiner(options).Refine(image, start) - corner), 2.0);
  }
}

TEST(KeypointRefinerTest, KeepsTheStartWhereThereIsNothingToRefine) {
  KeypointRefiner::Options options;
  const cv::Point2f start(30.3f, 31.7f);
  const cv::Mat flat(64, 64, CV_32FC1, cv::Scalar(0.5f));
  EXPECT_EQ(KeypointRefiner(options).Refine(SquareImage(), start), start);  // radius 0: off
  options.search_radius_px = 2;
  for (const std::string method : {"gradient_lines", "shi_tomasi"}) {
    options.method = method;
    const KeypointRefiner refiner(options);
    EXPECT_EQ(refiner.Refine(flat, start), start) << method;
    // The window would leave the image.
    EXPECT_EQ(refiner.Refine(SquareImage(), cv::Point2f(2.0f, 40.0f)), cv::Point2f(2.0f, 40.0f));
  }
  // A straight edge has no corner along it: gradient lines are parallel.
  cv::Mat edge(64, 64, CV_32FC1, cv::Scalar(0.1f));
  edge.colRange(32, 64).setTo(0.9f);
  options.method = "gradient_lines";
  EXPECT_EQ(KeypointRefiner(options).Refine(edge, cv::Point2f(31.0f, 30.0f)),
            cv::Point2f(31.0f, 30.0f));
}

TEST(KeyNetCoarseScoreTest, BadOptionsNameTheirKey) {
  const auto expect_key = [](const KeyNetDetector::Options& options, const std::string& key) {
    try {
      options.Check();
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  KeyNetDetector::Options options;
  options.score_scale = 0.5;
  expect_key(options, "keypoints.keynet.score_scale");
  options.score_scale = KeyNetDetector::Options::kMaxScoreScale + 1.0;
  expect_key(options, "keypoints.keynet.score_scale");
  options.score_scale = 2.0;
  options.refinement.search_radius_px = KeypointRefiner::Options::kMaxSearchRadius + 1;
  expect_key(options, "keypoints.keynet.refine_radius_px");
  options.refinement.search_radius_px = 1;
  options.refinement.method = "harris";
  expect_key(options, "keypoints.keynet.refine_method");
}

}  // namespace
}  // namespace dropd::perception
