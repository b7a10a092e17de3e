#include "dropd/perception/orb_descriptor_extractor.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <map>

#include "dropd/core/errors.h"
#include "dropd/perception/keypoint_pyramid.h"

namespace dropd::perception {
namespace {

// Scales closer to 1 than this describe on the input image itself.
constexpr double kUnitScaleTolerance = 1e-4;

double LevelScale(const cv::KeyPoint& kp) {
  return kp.size > 0.0f ? static_cast<double>(kp.size) / kOrbPatchSize : 1.0;
}

cv::Mat LevelImage(const cv::Mat& gray, double scale) {
  if (std::abs(scale - 1.0) < kUnitScaleTolerance) return gray;
  cv::Mat level;
  cv::resize(gray, level, LevelSize(gray.size(), scale), 0.0, 0.0,
             scale > 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  return level;
}

}  // namespace

void OrbDescriptorExtractor::Options::Check() const {
  if (border_px < 0) throw ConfigError("keypoints.descriptor.border_px", "must be >= 0");
}

OrbDescriptorExtractor::OrbDescriptorExtractor(const Options& options) : options_(options) {
  options_.Check();
}

cv::Mat OrbDescriptorExtractor::Compute(const cv::Mat& gray,
                                        std::vector<cv::KeyPoint>* keypoints) const {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InputError("", "ORB description needs a non-empty CV_8UC1 image");
  }
  // Keypoints of one pyramid level share their size exactly; each size is one level image.
  std::map<float, std::vector<int>> by_size;
  for (std::size_t i = 0; i < keypoints->size(); ++i)
    by_size[(*keypoints)[i].size].push_back(static_cast<int>(i));

  cv::Mat all(static_cast<int>(keypoints->size()), kDescriptorBytes, CV_8UC1, cv::Scalar(0));
  std::vector<char> described(keypoints->size(), 0);
  const cv::Ptr<cv::ORB> orb =
      cv::ORB::create(/*nfeatures=*/1, /*scaleFactor=*/2.0f, /*nlevels=*/1,
                      /*edgeThreshold=*/options_.border_px, /*firstLevel=*/0,
                      /*WTA_K=*/2, cv::ORB::HARRIS_SCORE, kOrbPatchSize);
  for (const auto& [size, indices] : by_size) {
    const cv::Mat level =
        LevelImage(gray, LevelScale((*keypoints)[static_cast<std::size_t>(indices.front())]));
    const int b = options_.border_px;
    std::vector<cv::KeyPoint> local;
    for (const int i : indices) {
      cv::KeyPoint kp = (*keypoints)[static_cast<std::size_t>(i)];
      kp.pt = ImageToLevel(kp.pt, gray.size(), level.size());
      // The rule of cv::KeyPointsFilter::runByImageBorder, which cv::ORB applies as well.
      if (!(kp.pt.x >= b && kp.pt.y >= b && kp.pt.x < level.cols - b && kp.pt.y < level.rows - b)) {
        continue;
      }
      kp.octave = 0;  // described on this level image, which is ORB's level 0 here
      kp.size = static_cast<float>(kOrbPatchSize);
      kp.class_id = i;  // survives cv::ORB's filtering and ordering
      local.push_back(kp);
    }
    if (local.empty()) continue;
    cv::Mat descriptors;
    orb->compute(level, local, descriptors);
    for (std::size_t r = 0; r < local.size(); ++r) {
      const int i = local[r].class_id;
      descriptors.row(static_cast<int>(r)).copyTo(all.row(i));
      described[static_cast<std::size_t>(i)] = 1;
    }
  }
  std::vector<cv::KeyPoint> kept;
  cv::Mat out;
  for (std::size_t i = 0; i < keypoints->size(); ++i) {
    if (!described[i]) continue;
    kept.push_back((*keypoints)[i]);
    out.push_back(all.row(static_cast<int>(i)));
  }
  *keypoints = std::move(kept);
  if (out.empty()) out.create(0, kDescriptorBytes, CV_8UC1);
  return out;
}

}  // namespace dropd::perception
