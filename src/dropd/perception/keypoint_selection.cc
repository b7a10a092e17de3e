#include "dropd/perception/keypoint_selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dropd/core/errors.h"

namespace dropd::perception {
namespace {

// What the ordering needs of a candidate, packed so sorting touches no KeyPoint.
struct Ranked {
  float response;
  float y;
  float x;
  int index;
};

// Strongest first; ties by row, column and index so the order never depends on the sort.
std::vector<int> StrengthOrder(const std::vector<cv::KeyPoint>& kps) {
  std::vector<Ranked> ranked(kps.size());
  for (std::size_t i = 0; i < kps.size(); ++i) {
    ranked[i] = {kps[i].response, kps[i].pt.y, kps[i].pt.x, static_cast<int>(i)};
  }
  std::sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.y != b.y) return a.y < b.y;
    if (a.x != b.x) return a.x < b.x;
    return a.index < b.index;
  });
  std::vector<int> order(kps.size());
  for (std::size_t i = 0; i < ranked.size(); ++i) order[i] = ranked[i].index;
  return order;
}

int CellIndex(const cv::Point2f& pt, double side, int grid_cols, int grid_rows) {
  const int cx = std::clamp(static_cast<int>(std::floor(pt.x / side)), 0, grid_cols - 1);
  const int cy = std::clamp(static_cast<int>(std::floor(pt.y / side)), 0, grid_rows - 1);
  return cy * grid_cols + cx;
}

}  // namespace

void KeypointSelectionOptions::Check() const {
  if (mode != kSelectionUniformGrid && mode != kSelectionStrongest) {
    throw ConfigError(
        "keypoints.selection.mode",
        "'" + mode + "' is not one of " + kSelectionUniformGrid + ", " + kSelectionStrongest);
  }
  if (!(cells_per_keypoint > 0.0)) {
    throw ConfigError("keypoints.selection.cells_per_keypoint", "must be > 0");
  }
  if (!(min_cell_px >= 1.0)) throw ConfigError("keypoints.selection.min_cell_px", "must be >= 1");
}

std::vector<int> SelectUniform(const std::vector<cv::KeyPoint>& candidates, cv::Size image_size,
                               int budget, const KeypointSelectionOptions& options) {
  if (budget <= 0 || candidates.empty()) return {};
  const std::vector<int> order = StrengthOrder(candidates);
  if (static_cast<int>(candidates.size()) <= budget) return order;

  const double area = std::max(1.0, static_cast<double>(image_size.area()));
  const double cells = std::max(1.0, budget * options.cells_per_keypoint);
  const double side = std::max(options.min_cell_px, std::sqrt(area / cells));
  const int grid_cols = std::max(1, static_cast<int>(std::ceil(image_size.width / side)));
  const int grid_rows = std::max(1, static_cast<int>(std::ceil(image_size.height / side)));
  // Each cell's list inherits the global strength order.
  std::vector<std::vector<int>> cell_lists(static_cast<std::size_t>(grid_cols) * grid_rows);
  std::vector<int> rank(candidates.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    const int i = order[r];
    rank[static_cast<std::size_t>(i)] = static_cast<int>(r);
    cell_lists[static_cast<std::size_t>(CellIndex(candidates[static_cast<std::size_t>(i)].pt, side,
                                                  grid_cols, grid_rows))]
        .push_back(i);
  }
  std::vector<int> selected;
  selected.reserve(static_cast<std::size_t>(budget));
  for (std::size_t round = 0; static_cast<int>(selected.size()) < budget; ++round) {
    std::vector<int> picks;
    for (const std::vector<int>& cell : cell_lists) {
      if (cell.size() > round) picks.push_back(cell[round]);
    }
    std::sort(picks.begin(), picks.end(), [&](int a, int b) {
      return rank[static_cast<std::size_t>(a)] < rank[static_cast<std::size_t>(b)];
    });
    const std::size_t room = static_cast<std::size_t>(budget) - selected.size();
    selected.insert(selected.end(), picks.begin(),
                    picks.begin() + static_cast<std::ptrdiff_t>(std::min(room, picks.size())));
  }
  return selected;
}

std::vector<int> SelectKeypoints(const std::vector<cv::KeyPoint>& candidates, cv::Size image_size,
                                 int budget, const KeypointSelectionOptions& options) {
  if (options.mode == kSelectionUniformGrid) {
    return SelectUniform(candidates, image_size, budget, options);
  }
  if (budget <= 0) return {};
  std::vector<int> order = StrengthOrder(candidates);
  if (static_cast<int>(order.size()) > budget) order.resize(static_cast<std::size_t>(budget));
  return order;
}

std::vector<int> LevelQuotas(int budget, int num_levels, double scale_factor, double exponent) {
  std::vector<int> quotas(static_cast<std::size_t>(std::max(0, num_levels)), 0);
  if (num_levels <= 0 || budget <= 0) return quotas;
  std::vector<double> cumulative(quotas.size());
  double total = 0.0;
  for (int l = 0; l < num_levels; ++l) {
    total += std::pow(scale_factor, -exponent * l);
    cumulative[static_cast<std::size_t>(l)] = total;
  }
  int assigned = 0;
  for (int l = 0; l < num_levels; ++l) {
    const int upto = l + 1 == num_levels
                         ? budget
                         : static_cast<int>(std::lround(
                               budget * cumulative[static_cast<std::size_t>(l)] / total));
    quotas[static_cast<std::size_t>(l)] = upto - assigned;
    assigned = upto;
  }
  return quotas;
}

std::vector<cv::KeyPoint> SelectAcrossLevels(
    const std::vector<std::vector<cv::KeyPoint>>& candidates, const std::vector<int>& quotas,
    cv::Size image_size, const KeypointSelectionOptions& options) {
  std::vector<std::vector<char>> taken(candidates.size());
  int carry = 0;
  for (std::size_t l = 0; l < candidates.size(); ++l) {
    taken[l].assign(candidates[l].size(), 0);
    const int want = (l < quotas.size() ? quotas[l] : 0) + carry;
    const std::vector<int> picked = SelectKeypoints(candidates[l], image_size, want, options);
    for (const int i : picked) taken[l][static_cast<std::size_t>(i)] = 1;
    carry = want - static_cast<int>(picked.size());
  }
  for (std::size_t l = candidates.size(); l < quotas.size(); ++l) carry += quotas[l];
  if (carry > 0) {  // levels short of candidates: fill from what the others left over
    std::vector<cv::KeyPoint> pool;
    std::vector<std::pair<std::size_t, std::size_t>> origin;
    for (std::size_t l = 0; l < candidates.size(); ++l) {
      for (std::size_t i = 0; i < candidates[l].size(); ++i) {
        if (taken[l][i]) continue;
        pool.push_back(candidates[l][i]);
        origin.emplace_back(l, i);
      }
    }
    for (const int p : SelectKeypoints(pool, image_size, carry, options)) {
      const auto [l, i] = origin[static_cast<std::size_t>(p)];
      taken[l][i] = 1;
    }
  }
  std::vector<cv::KeyPoint> out;
  for (std::size_t l = 0; l < candidates.size(); ++l) {
    for (std::size_t i = 0; i < candidates[l].size(); ++i) {
      if (taken[l][i]) out.push_back(candidates[l][i]);
    }
  }
  return out;
}

}  // namespace dropd::perception
