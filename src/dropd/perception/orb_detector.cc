#include "dropd/perception/orb_detector.h"

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/perception/keypoint_pyramid.h"

namespace dropd::perception {

void OrbDetector::Options::Check() const {
  const std::string k = "keypoints.orb.";
  CheckIntRange(k + "num_levels", num_levels, 1, kMaxPyramidLevels);
  if (!(scale_factor > 1.0)) throw ConfigError(k + "scale_factor", "must be > 1");
  if (fast_threshold < 1) throw ConfigError(k + "fast_threshold", "must be >= 1");
  if (min_fast_threshold < 1 || min_fast_threshold > fast_threshold) {
    throw ConfigError(k + "min_fast_threshold", "must be in [1, fast_threshold]");
  }
  if (cell_px < 4) throw ConfigError(k + "cell_px", "must be >= 4");
  if (border_px < 3) throw ConfigError(k + "border_px", "must be >= 3 (FAST's circle radius)");
  if (!(level_budget_exponent >= 0.0))
    throw ConfigError(k + "level_budget_exponent", "must be >= 0");
  selection.Check();
}

OrbDetector::OrbDetector(const Options& options) : options_(options) { options_.Check(); }

std::vector<cv::KeyPoint> OrbDetector::LevelCandidates(const cv::Mat& level, int octave,
                                                       double scale, cv::Size full_size) const {
  std::vector<cv::KeyPoint> strong;
  std::vector<cv::KeyPoint> weak;
  cv::FAST(level, strong, options_.fast_threshold, /*nonmaxSuppression=*/true);
  cv::FAST(level, weak, options_.min_fast_threshold, /*nonmaxSuppression=*/true);
  const int b = options_.border_px;
  const int cell = options_.cell_px;
  const int cols = (level.cols + cell - 1) / cell;
  const int rows = (level.rows + cell - 1) / cell;
  std::vector<char> has_strong(static_cast<std::size_t>(cols) * rows, 0);
  const auto inside = [&](const cv::KeyPoint& kp) {
    return kp.pt.x >= b && kp.pt.y >= b && kp.pt.x < level.cols - b && kp.pt.y < level.rows - b;
  };
  const auto cell_of = [&](const cv::KeyPoint& kp) {
    return static_cast<std::size_t>(static_cast<int>(kp.pt.y) / cell) * cols +
           static_cast<std::size_t>(static_cast<int>(kp.pt.x) / cell);
  };
  std::vector<cv::KeyPoint> chosen;
  for (const cv::KeyPoint& kp : strong) {
    if (!inside(kp)) continue;
    has_strong[cell_of(kp)] = 1;
    chosen.push_back(kp);
  }
  for (const cv::KeyPoint& kp : weak) {
    if (inside(kp) && !has_strong[cell_of(kp)]) chosen.push_back(kp);
  }
  for (cv::KeyPoint& kp : chosen) {
    kp.pt = LevelToImage(kp.pt, level.size(), full_size);
    kp.size = static_cast<float>(kOrbPatchSize * scale);
    kp.octave = octave;
    kp.angle = -1.0f;
  }
  return chosen;
}

std::vector<cv::KeyPoint> OrbDetector::Detect(const cv::Mat& gray, int budget) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InputError("", "ORB detection needs a non-empty CV_8UC1 image");
  }
  if (budget <= 0) return {};
  std::vector<cv::Mat> levels = {gray};
  std::vector<std::vector<cv::KeyPoint>> candidates;
  for (int k = 0; k < options_.num_levels; ++k) {
    const double scale = std::pow(options_.scale_factor, k);
    if (k > 0) {
      const cv::Size size = LevelSize(gray.size(), scale);
      cv::Mat next;
      cv::resize(levels.back(), next, size, 0.0, 0.0, cv::INTER_LINEAR);  // as ORB builds levels
      levels.push_back(next);
    }
    if (std::min(levels.back().rows, levels.back().cols) <= 2 * options_.border_px) {
      levels.pop_back();
      break;
    }
    candidates.push_back(LevelCandidates(levels.back(), k, scale, gray.size()));
  }
  const std::vector<int> quotas =
      LevelQuotas(budget, static_cast<int>(candidates.size()), options_.scale_factor,
                  options_.level_budget_exponent);
  std::vector<cv::KeyPoint> keypoints =
      SelectAcrossLevels(candidates, quotas, gray.size(), options_.selection);
  OrientOnLevels(levels, gray.size(), &keypoints);
  return keypoints;
}

}  // namespace dropd::perception
