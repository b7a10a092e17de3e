#pragma once

// 256-bit oriented ORB descriptors (rBRIEF, Rublee et al. 2011; OpenCV's learned test pattern) for
// keypoints from any DropD detector, computed at the keypoint's own pyramid level. The level scale
// is read from KeyPoint::size (= 31 x scale, keypoint_pyramid.h), each level image is the input
// resized with area averaging, and cv::ORB describes each level separately with the keypoint's
// angle. Describing per level and mapping coordinates by pixel centres keeps the patch exactly at
// the detected point, whatever pyramid factor the detector used (cv::ORB's own pyramid would
// impose its scale factor and round level sizes its way). Keypoints whose patch centre is closer
// to their level's border than `border_px` are dropped, so descriptor rows always match keypoints.

#include <opencv2/core.hpp>

#include <vector>

namespace dropd::perception {

class OrbDescriptorExtractor {
 public:
  static constexpr int kDescriptorBytes = 32;

  struct Options {
    // Minimum distance of the (rounded) level position to the level border. cv::ORB pads its
    // levels by reflection, so 15 (half the 31-pixel patch) keeps the unrotated patch inside.
    int border_px = 15;
    void Check() const;  // ConfigError "keypoints.descriptor.*"
  };

  explicit OrbDescriptorExtractor(const Options& options);
  OrbDescriptorExtractor() : OrbDescriptorExtractor(Options{}) {}

  // gray: CV_8UC1 full-resolution image the keypoints were detected on. Removes keypoints that
  // cannot be described (order of the others is kept) and returns N x 32 CV_8UC1, row i for
  // (*keypoints)[i]. Throws InputError for an unusable image.
  cv::Mat Compute(const cv::Mat& gray, std::vector<cv::KeyPoint>* keypoints) const;

 private:
  Options options_;
};

}  // namespace dropd::perception
