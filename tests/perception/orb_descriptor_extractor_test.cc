// OrbDescriptorExtractor: alignment with keypoints, border handling, agreement with cv::ORB on its
// own keypoints, and rotation awareness on a real frame.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/core/statistics.h"
#include "dropd/perception/keynet_detector.h"
#include "dropd/perception/keypoint_pyramid.h"
#include "dropd/perception/orb_descriptor_extractor.h"
#include "keypoint_test_data.h"

namespace dropd::perception {
namespace {

cv::Mat FirstFrame() {
  const auto clip = FindData(kTumFr1XyzClip);
  if (!clip) return {};
  const auto frames = testing::ClipRgbFrames(*clip);
  return frames.empty() ? cv::Mat() : testing::LoadGray(frames.front());
}

int Hamming(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<int>(cv::norm(a, b, cv::NORM_HAMMING));
}

TEST(OrbDescriptorExtractorTest, DescriptorsAre32BytesAlignedAndBorderPointsDropped) {
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = FirstFrame();
  std::vector<cv::KeyPoint> kps = {
      cv::KeyPoint(100.0f, 100.0f, 31.0f, 10.0f, 1.0f, 0),
      cv::KeyPoint(5.0f, 200.0f, 31.0f, 0.0f, 1.0f, 0),  // too close to the left border
      cv::KeyPoint(300.0f, 200.0f, 31.0f * 1.44f, 45.0f, 1.0f, 2),
      cv::KeyPoint(630.0f, 240.0f, 31.0f * 1.44f, 0.0f, 1.0f,
                   2),  // 14 px from the right at level 2
      cv::KeyPoint(400.0f, 300.0f, 31.0f, 200.0f, 1.0f, 0)};
  const OrbDescriptorExtractor extractor;
  const cv::Mat desc = extractor.Compute(gray, &kps);
  ASSERT_EQ(kps.size(), 3u);
  EXPECT_EQ(desc.rows, 3);
  EXPECT_EQ(desc.cols, OrbDescriptorExtractor::kDescriptorBytes);
  EXPECT_EQ(desc.type(), CV_8UC1);
  EXPECT_EQ(kps[0].pt, cv::Point2f(100.0f, 100.0f));  // order of the survivors is kept
  EXPECT_EQ(kps[1].pt, cv::Point2f(300.0f, 200.0f));
  EXPECT_EQ(kps[2].pt, cv::Point2f(400.0f, 300.0f));
  // Row i belongs to keypoint i: describing one keypoint alone gives the same row.
  for (std::size_t i = 0; i < kps.size(); ++i) {
    std::vector<cv::KeyPoint> one = {kps[i]};
    EXPECT_EQ(Hamming(extractor.Compute(gray, &one), desc.row(static_cast<int>(i))), 0) << i;
  }
  std::vector<cv::KeyPoint> none;
  EXPECT_EQ(extractor.Compute(gray, &none).rows, 0);
  EXPECT_THROW(extractor.Compute(cv::Mat(), &none), InputError);
}

TEST(OrbDescriptorExtractorTest, MatchesCvOrbOnLevelZeroKeypoints) {
  // On octave-0 keypoints our per-level path must be exactly cv::ORB's descriptor.
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = FirstFrame();
  cv::Ptr<cv::ORB> orb = cv::ORB::create(500, 1.2f, 1);
  std::vector<cv::KeyPoint> reference;
  cv::Mat expected;
  orb->detectAndCompute(gray, cv::noArray(), reference, expected);
  ASSERT_GT(reference.size(), 100u);
  std::vector<cv::KeyPoint> ours = reference;
  const cv::Mat desc = OrbDescriptorExtractor().Compute(gray, &ours);
  ASSERT_EQ(ours.size(), reference.size());
  for (std::size_t i = 0; i < ours.size(); ++i) {
    ASSERT_EQ(Hamming(desc.row(static_cast<int>(i)), expected.row(static_cast<int>(i))), 0) << i;
  }
}

// Rotates the frame by 90 degrees (exactly, no interpolation), maps Key.Net keypoints into it,
// recomputes their orientation there and compares descriptors at corresponding points.
TEST(OrbDescriptorExtractorTest, RotationAwareDescriptorsMatchOnARotatedImage) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = FirstFrame();
  KeyNetDetector::Options options;
  options.model_path = weights;
  KeyNetDetector detector(options);
  std::vector<cv::KeyPoint> kps = detector.Detect(gray, 500);
  // Level 0 only: other levels of a rotated image are resampled on a transposed grid.
  kps.erase(
      std::remove_if(kps.begin(), kps.end(), [](const cv::KeyPoint& k) { return k.octave != 0; }),
      kps.end());
  ASSERT_GT(kps.size(), 100u);
  cv::Mat rotated;
  cv::rotate(gray, rotated, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H - 1 - y, x)
  std::vector<cv::KeyPoint> mapped;
  std::vector<cv::KeyPoint> unoriented;
  std::vector<cv::KeyPoint> unoriented_rot;
  for (const cv::KeyPoint& kp : kps) {
    cv::KeyPoint r = kp;
    r.pt = cv::Point2f(static_cast<float>(gray.rows - 1) - kp.pt.y, kp.pt.x);
    r.angle = IntensityCentroidAngle(rotated, r.pt);
    // The orientation turns with the image: +90 degrees in image coordinates (y down).
    const float expected = std::fmod(kp.angle + 90.0f, 360.0f);
    const float diff = std::abs(std::remainder(r.angle - expected, 360.0f));
    EXPECT_LT(diff, 1e-3f) << kp.angle << " -> " << r.angle;
    mapped.push_back(r);
    cv::KeyPoint u = kp;
    u.angle = 0.0f;
    unoriented.push_back(u);
    cv::KeyPoint ur = r;
    ur.angle = 0.0f;
    unoriented_rot.push_back(ur);
  }
  const OrbDescriptorExtractor extractor;
  std::vector<cv::KeyPoint> a = kps;
  const cv::Mat da = extractor.Compute(gray, &a);
  std::vector<cv::KeyPoint> b = mapped;
  const cv::Mat db = extractor.Compute(rotated, &b);
  const cv::Mat ua = extractor.Compute(gray, &unoriented);
  const cv::Mat ub = extractor.Compute(rotated, &unoriented_rot);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(unoriented.size(), unoriented_rot.size());
  std::vector<double> oriented_d;
  std::vector<double> plain_d;
  for (int i = 0; i < da.rows; ++i) oriented_d.push_back(Hamming(da.row(i), db.row(i)));
  for (int i = 0; i < ua.rows; ++i) plain_d.push_back(Hamming(ua.row(i), ub.row(i)));
  const double oriented = stats::Median(oriented_d);
  const double plain = stats::Median(plain_d);
  std::cout
      << "[ rotation ] median Hamming distance at corresponding keypoints (256 bits), 90 deg: "
      << "oriented " << oriented << ", angle ignored " << plain << "\n";
  // rBRIEF samples a rotated pattern with integer rounding, so oriented matches are close but
  // rarely exact; ignoring the angle gives unrelated bit strings (~128 bits apart).
  EXPECT_LT(oriented, 40.0);
  EXPECT_GT(plain, 80.0);
}

// A 30-degree rotation resamples the image, so neither positions nor orientations are exact any
// more; oriented descriptors must still be far closer than descriptors that ignore the angle.
TEST(OrbDescriptorExtractorTest, RotationAwareDescriptorsSurviveAnInterpolatedRotation) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  const cv::Mat gray = FirstFrame();
  KeyNetDetector::Options options;
  options.model_path = weights;
  KeyNetDetector detector(options);
  std::vector<cv::KeyPoint> kps = detector.Detect(gray, 500);
  kps.erase(
      std::remove_if(kps.begin(), kps.end(), [](const cv::KeyPoint& k) { return k.octave != 0; }),
      kps.end());
  const cv::Point2f centre(gray.cols / 2.0f, gray.rows / 2.0f);
  const cv::Mat rotation = cv::getRotationMatrix2D(centre, 30.0, 1.0);
  cv::Mat rotated;
  cv::warpAffine(gray, rotated, rotation, gray.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  std::vector<cv::KeyPoint> source;
  std::vector<cv::KeyPoint> target;
  for (const cv::KeyPoint& kp : kps) {
    const cv::Matx23d m(rotation);
    const cv::Point2f p(static_cast<float>(m(0, 0) * kp.pt.x + m(0, 1) * kp.pt.y + m(0, 2)),
                        static_cast<float>(m(1, 0) * kp.pt.x + m(1, 1) * kp.pt.y + m(1, 2)));
    if (p.x < 40 || p.y < 40 || p.x > gray.cols - 40 || p.y > gray.rows - 40) continue;
    cv::KeyPoint r = kp;
    r.pt = p;
    r.angle = IntensityCentroidAngle(rotated, p);
    source.push_back(kp);
    target.push_back(r);
  }
  ASSERT_GT(source.size(), 50u);
  const OrbDescriptorExtractor extractor;
  const auto distances = [&](std::vector<cv::KeyPoint> a, std::vector<cv::KeyPoint> b) {
    const cv::Mat da = extractor.Compute(gray, &a);
    const cv::Mat db = extractor.Compute(rotated, &b);
    std::vector<double> d;
    for (int i = 0; i < std::min(da.rows, db.rows); ++i) d.push_back(Hamming(da.row(i), db.row(i)));
    return stats::Median(d);
  };
  std::vector<cv::KeyPoint> source_plain = source;
  std::vector<cv::KeyPoint> target_plain = target;
  for (auto& k : source_plain) k.angle = 0.0f;
  for (auto& k : target_plain) k.angle = 0.0f;
  const double oriented = distances(source, target);
  const double plain = distances(source_plain, target_plain);
  std::cout << "[ rotation ] median Hamming distance, 30 deg interpolated: oriented " << oriented
            << ", angle ignored " << plain << " (" << source.size() << " keypoints)\n";
  EXPECT_LT(oriented, 64.0);
  EXPECT_LT(oriented, 0.6 * plain);
}

}  // namespace
}  // namespace dropd::perception
