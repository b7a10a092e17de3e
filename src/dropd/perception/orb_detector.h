#pragma once

// ORB-style keypoints (FAST corners on a scale pyramid, as ORB-SLAM detects them) for the paper's
// ablation that replaces Key.Net with ORB. Each level runs FAST with a normal threshold and, in
// cells where that finds nothing, with a lower one, so weak texture still yields some corners;
// the budget is split over levels and spread uniformly exactly as KeyNetDetector does, and the kept
// keypoints get their intensity-centroid orientation. Only OpenCV's FAST detector is used; the
// pyramid, cell fallback and selection are DropD's.

#include <string>
#include <vector>

#include "dropd/perception/keypoint_detector.h"
#include "dropd/perception/keypoint_selection.h"

namespace dropd::perception {

class OrbDetector : public KeypointDetector {
 public:
  struct Options {
    int num_levels = 8;                  // ORB / ORB-SLAM default
    double scale_factor = 1.2;           // ORB / ORB-SLAM default
    int fast_threshold = 20;             // FAST intensity threshold
    int min_fast_threshold = 7;          // used in cells where fast_threshold finds nothing
    int cell_px = 32;                    // cell side of the threshold fallback, level px
    int border_px = 16;                  // no keypoints this close to a level's border (ORB patch)
    double level_budget_exponent = 1.0;  // level share ~ scale^-exponent (1 = ORB-SLAM's split)
    KeypointSelectionOptions selection;

    void Check() const;  // ConfigError "keypoints.orb.*"
  };

  explicit OrbDetector(const Options& options);

  std::vector<cv::KeyPoint> Detect(const cv::Mat& gray, int budget) override;
  std::string Name() const override { return "orb"; }
  const Options& options() const { return options_; }

 private:
  std::vector<cv::KeyPoint> LevelCandidates(const cv::Mat& level, int octave, double scale,
                                            cv::Size full_size) const;

  Options options_;
};

}  // namespace dropd::perception
