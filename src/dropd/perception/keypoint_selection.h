#pragma once

// Selection of keypoints to a budget. Detectors produce many more candidates than the SLAM back end
// wants, and the strongest responses cluster on textured objects; tracking is better conditioned
// with constraints spread over the image. DropD's default ("uniform_grid") divides the image into a
// grid of about `budget` cells and visits cells round-robin: first the strongest candidate of every
// cell, then the second strongest, and so on; within the last, partial round the strongest picks
// win. "strongest" keeps the strongest candidates with no grid, as Key.Net's reference extractor
// does after its non-maximum suppression: the paper credits Key.Net's own spread over the image,
// and this mode lets that claim be measured without DropD's grid doing the spreading.
// Ties are broken by position and index, so the result is deterministic.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace dropd::perception {

inline constexpr const char* kSelectionUniformGrid = "uniform_grid";
inline constexpr const char* kSelectionStrongest = "strongest";

struct KeypointSelectionOptions {
  // "uniform_grid" (round-robin over a grid of cells, DropD's default) or "strongest" (the
  // strongest candidates of each level, no grid: Key.Net's reference extractor).
  std::string mode = kSelectionUniformGrid;
  // Grid cells per budgeted keypoint: 1 gives about one cell per keypoint; smaller values make
  // larger cells (more freedom to follow strong responses, less uniformity).
  double cells_per_keypoint = 1.0;
  // Lower bound of the cell side in pixels (avoids degenerate grids for huge budgets).
  double min_cell_px = 4.0;

  void Check() const;  // ConfigError "keypoints.selection.*"
};

// Indices into `candidates` (pt in the image_size pixel grid) of min(budget, candidates.size())
// keypoints, in selection order.
std::vector<int> SelectUniform(const std::vector<cv::KeyPoint>& candidates, cv::Size image_size,
                               int budget, const KeypointSelectionOptions& options = {});

// Indices of min(budget, candidates.size()) candidates in selection order, by options.mode: the
// uniform grid above, or the strongest first (ties by position and index).
std::vector<int> SelectKeypoints(const std::vector<cv::KeyPoint>& candidates, cv::Size image_size,
                                 int budget, const KeypointSelectionOptions& options = {});

// Per-level quotas of a budget over a scale pyramid: level l gets a share proportional to
// scale_factor^(-exponent * l) (exponent 2: proportional to the level's area, as Key.Net's
// extractor splits it; 1: ORB-SLAM's split). Quotas sum to the budget exactly.
std::vector<int> LevelQuotas(int budget, int num_levels, double scale_factor, double exponent);

// Selects `budget` keypoints from per-level candidate lists: each level in turn is selected
// (SelectKeypoints) to its quota plus whatever earlier levels could not fill; a last pass fills any
// remainder from the unselected candidates of all levels. Returns the kept keypoints, by level.
std::vector<cv::KeyPoint> SelectAcrossLevels(
    const std::vector<std::vector<cv::KeyPoint>>& candidates, const std::vector<int>& quotas,
    cv::Size image_size, const KeypointSelectionOptions& options = {});

}  // namespace dropd::perception
