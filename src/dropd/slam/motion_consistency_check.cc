#include "dropd/slam/motion_consistency_check.h"

#include <algorithm>
#include <array>
#include <random>

#include <spdlog/spdlog.h>

#include "dropd/slam/map_point.h"
#include "dropd/slam/motion_region_growth.h"
#include "dropd/slam/opencv_pose.h"

namespace dropd::slam {
namespace {

constexpr int kSampleSize = 3;      // P3P
constexpr double kMinDepth = 1e-6;  // a hypothesis puts the point in front of the camera
constexpr int kMinRefinePoints = 6;  // iterative PnP needs a few more than the minimal sample

}  // namespace

MotionConsistencyCheck::MotionConsistencyCheck(const MotionConsistencyOptions& options,
                                               const PinholeCamera& camera,
                                               const ScalePyramid& pyramid)
    : options_(options), camera_(camera), pyramid_(pyramid) {
  options_.Check();
  cols_ = (camera_.width() + options_.cell_px - 1) / options_.cell_px;
  rows_ = (camera_.height() + options_.cell_px - 1) / options_.cell_px;
  previous_dynamic_.assign(static_cast<std::size_t>(cols_ * rows_), 0);
}

std::vector<MotionConsistencyCheck::Match> MotionConsistencyCheck::CollectMatches(
    const Frame& frame) const {
  std::vector<Match> matches;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    MapPoint* mp = frame.map_points[i];
    if (mp == nullptr || mp->IsBad()) continue;
    const double w = std::min(mp->NumObservations(), options_.weight_cap);
    matches.push_back({static_cast<int>(i), mp, std::max(1.0, w), false});
  }
  if (options_.min_verified_frames == 0) return matches;
  const auto verified_frames = [&](const Match& m) {
    const auto it = verified_.find(m.point->id());
    return it == verified_.end() ? 0 : it->second;
  };
  const auto voters = std::count_if(matches.begin(), matches.end(), [&](const Match& m) {
    return verified_frames(m) >= options_.min_verified_frames;
  });
  if (voters < options_.min_static_support) return matches;  // a young map: everyone votes
  if (options_.age_weight_cap == 0) {
    for (Match& m : matches) {
      if (verified_frames(m) < options_.min_verified_frames) m.weight = 0.0;
    }
    return matches;
  }
  // A mover that stood still for a while has verified points too, but the static scene's are
  // older: each cell counts its longest-verified point.
  for (Match& m : matches) {
    const int v = verified_frames(m);
    m.weight = v < options_.min_verified_frames ? 0.0 : std::min(v, options_.age_weight_cap);
    m.by_age = true;
  }
  return matches;
}

double MotionConsistencyCheck::Residual(const Frame& frame, const Match& match,
                                        const Rigid3d& T) const {
  const Vec3d p = T * match.point->position();
  if (p.z() <= kMinDepth) return std::numeric_limits<double>::infinity();
  const Vec2d e = camera_.ProjectUndistorted(p) - frame.features->keypoints[match.index];
  return e.norm() / pyramid_.scale[frame.features->levels[match.index]];
}

double MotionConsistencyCheck::Score(const Frame& frame, const std::vector<Match>& matches,
                                     const Rigid3d& T) const {
  // Per-cell sums, capped: a textured mover near the camera holds many keypoints in few cells, the
  // static scene spans the image.
  std::vector<double> cells(static_cast<std::size_t>(cols_ * rows_), 0.0);
  for (const Match& m : matches) {
    if (Residual(frame, m, T) > options_.ransac_threshold_px) continue;
    double& cell = cells[CellOf(frame.features->keypoints[m.index])];
    cell = m.by_age ? std::max(cell, m.weight) : cell + m.weight;
  }
  double score = 0.0;
  const bool by_age = !matches.empty() && matches.front().by_age;
  for (double c : cells) score += by_age ? c : std::min(c, options_.cell_score_cap);
  return score;
}

std::optional<MotionConsistencyCheck::Hypothesis> MotionConsistencyCheck::BestHypothesis(
    const Frame& frame, const std::vector<Match>& matches,
    const std::optional<Rigid3d>& prior) const {
  std::vector<std::size_t> voters;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (matches[k].weight > 0.0) voters.push_back(k);
  }
  if (voters.size() < static_cast<std::size_t>(kSampleSize)) return std::nullopt;
  std::mt19937 rng(static_cast<std::uint32_t>(options_.seed + frame.id));
  std::uniform_int_distribution<std::size_t> pick(0, voters.size() - 1);
  std::optional<Hypothesis> best;
  std::array<Vec3d, kSampleSize> X;
  std::array<Vec2d, kSampleSize> u;
  for (int it = 0; it < options_.ransac_iterations; ++it) {
    for (int k = 0; k < kSampleSize; ++k) {
      const Match& m = matches[voters[pick(rng)]];
      X[k] = m.point->position();
      u[k] = frame.features->keypoints[m.index];
    }
    for (const Rigid3d& T : SolveP3P(camera_, X, u)) {
      const double score = Score(frame, matches, T);
      if (!best || score > best->score) best = Hypothesis{T, score};
    }
  }
  // A near mover in front of a far background can be explained by a camera motion that keeps the
  // background within the threshold (little parallax): the predicted pose keeps the benefit of
  // the doubt unless a hypothesis explains clearly more.
  if (prior) {
    const double prior_score = Score(frame, matches, *prior);
    if (!best || best->score < options_.prior_margin * prior_score) {
      best = Hypothesis{*prior, prior_score};
    }
  }
  return best;
}

Rigid3d MotionConsistencyCheck::Refine(const Frame& frame, const std::vector<Match>& matches,
                                       const Rigid3d& T) const {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const Match& m : matches) {
    if (m.weight <= 0.0 || Residual(frame, m, T) > options_.ransac_threshold_px) continue;
    const Vec3d& X = m.point->position();
    const Vec2d& u = frame.features->keypoints[m.index];
    object.emplace_back(X.x(), X.y(), X.z());
    image.emplace_back(u.x(), u.y());
  }
  if (object.size() < static_cast<std::size_t>(kMinRefinePoints)) return T;
  const std::optional<Rigid3d> refined = RefinePnP(camera_, object, image, T);
  // Keep the refinement only if it does not lose consensus.
  if (refined && Score(frame, matches, *refined) >= Score(frame, matches, T)) return *refined;
  return T;
}

bool MotionConsistencyCheck::Unambiguous(const Frame& frame, const std::vector<Match>& matches,
                                         const std::vector<bool>& bad, const Rigid3d& T) const {
  std::vector<Match> rest;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (bad[k]) rest.push_back(matches[k]);
  }
  const std::optional<Hypothesis> other = BestHypothesis(frame, rest, std::nullopt);
  if (!other) return true;
  if (spdlog::should_log(spdlog::level::debug)) {
    spdlog::debug("frame {}: motion check consensus {:.0f}, next motion {:.0f} ({} matches left)",
                  frame.id, Score(frame, matches, T), other->score, rest.size());
  }
  return Score(frame, matches, T) >= options_.min_mode_ratio * other->score;
}

int MotionConsistencyCheck::CellOf(const Vec2d& pixel) const {
  const int cx = std::clamp(static_cast<int>(pixel.x() / options_.cell_px), 0, cols_ - 1);
  const int cy = std::clamp(static_cast<int>(pixel.y() / options_.cell_px), 0, rows_ - 1);
  return cy * cols_ + cx;
}

std::vector<std::uint8_t> MotionConsistencyCheck::DynamicCells(
    const std::vector<int>& consistent, const std::vector<int>& inconsistent) const {
  const std::size_t n = consistent.size();
  std::vector<std::uint8_t> seed(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    const int votes = consistent[c] + inconsistent[c];
    seed[c] = inconsistent[c] >= options_.min_cell_votes &&
              inconsistent[c] >= options_.cell_inconsistent_ratio * votes;
  }
  // Grow into neighbouring cells and last frame's dynamic cells that no consistent match vouches
  // for: the mover's keypoints that found no map point.
  // A cell stays dynamic for `region_memory_frames` frames without fresh evidence: a static cell
  // whose keypoints were flagged gets no map points, so no verified match could ever release it.
  const auto memory = static_cast<std::uint8_t>(options_.region_memory_frames + 1);
  std::vector<std::uint8_t> grown(n, 0);
  for (std::size_t c = 0; c < n; ++c) grown[c] = seed[c] ? memory : 0;
  for (int y = 0; y < rows_; ++y) {
    for (int x = 0; x < cols_; ++x) {
      const int c = y * cols_ + x;
      if (grown[c] || consistent[c] > 0) continue;
      bool near = false;
      for (int dy = -1; dy <= 1 && !near; ++dy) {
        for (int dx = -1; dx <= 1 && !near; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= cols_ || ny >= rows_) continue;
          near = seed[ny * cols_ + nx] != 0;
        }
      }
      grown[c] = near ? memory : std::max(previous_dynamic_[c], std::uint8_t{1}) - 1;
    }
  }
  return grown;
}

int MotionConsistencyCheck::UpdateStrikes(const std::vector<Match>& matches,
                                          const std::vector<bool>& bad,
                                          const std::vector<bool>& verifies, Map* map) {
  int culled = 0;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    MapPoint* mp = matches[k].point;
    if (!bad[k]) {
      if (verifies[k]) ++verified_[mp->id()];
      const auto it = strikes_.find(mp);
      if (it != strikes_.end() && --it->second <= 0) strikes_.erase(it);
      continue;
    }
    // A point that moved has to earn its vote again: a mover that stood still is verified too.
    verified_.erase(mp->id());
    if (++strikes_[mp] < options_.cull_strikes) continue;
    strikes_.erase(mp);
    map->CullMapPoint(mp);
    ++culled;
  }
  return culled;
}

void MotionConsistencyCheck::Seed(const std::vector<const MapPoint*>& verified,
                                  const Frame& frame) {
  for (const MapPoint* mp : verified) verified_[mp->id()] = options_.min_verified_frames;
  std::fill(previous_dynamic_.begin(), previous_dynamic_.end(), 0);
  for (std::size_t i = 0; i < frame.dynamic.size() && i < frame.size(); ++i) {
    if (frame.dynamic[i]) {
      previous_dynamic_[CellOf(frame.features->keypoints[i])] =
          static_cast<std::uint8_t>(options_.region_memory_frames + 1);
    }
  }
}

MotionCheckResult MotionConsistencyCheck::Apply(Frame* frame, Map* map) {
  MotionCheckResult result = Evaluate(frame, map);
  // A frame that could not be checked says nothing about where the movers are now.
  if (!result.applied) std::fill(previous_dynamic_.begin(), previous_dynamic_.end(), 0);
  return result;
}

bool MotionConsistencyCheck::Prefilter(Frame* frame) const {
  const std::vector<Match> matches = CollectMatches(*frame);
  if (static_cast<int>(matches.size()) < options_.min_static_support) return false;
  // The caller's prediction (motion model, last pose) competes as a hypothesis.
  const std::optional<Hypothesis> best = BestHypothesis(*frame, matches, frame->T_cam_world);
  if (!best) return false;
  const Rigid3d T = Refine(*frame, matches, best->T_cam_world);
  std::vector<bool> bad(matches.size(), false);
  int support = 0;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    const double r = Residual(*frame, matches[k], T);
    bad[k] = r > options_.inconsistent_px;
    support += r <= options_.ransac_threshold_px;
  }
  const bool unambiguous = Unambiguous(*frame, matches, bad, T);
  if (spdlog::should_log(spdlog::level::debug)) {
    spdlog::debug(
        "frame {}: motion prefilter {} matches, support {}, score {:.0f} (prior {:.0f}, {:.3f} m "
        "away), {}",
        frame->id, matches.size(), support, Score(*frame, matches, T),
        Score(*frame, matches, frame->T_cam_world),
        T.Inverse().DistanceTo(frame->T_cam_world.Inverse()),  // between the camera centres
        unambiguous ? "unambiguous" : "ambiguous");
  }
  if (support < options_.min_static_support || !unambiguous) return false;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (bad[k]) frame->map_points[matches[k].index] = nullptr;
  }
  frame->T_cam_world = T;
  frame->has_pose = true;
  return true;
}

std::vector<bool> MotionConsistencyCheck::FlagKeypoints(const Frame& frame,
                                                       const std::vector<std::uint8_t>& cells,
                                                       const std::vector<int>& vouched) const {
  std::vector<bool> flag(frame.size(), false);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    flag[i] = cells[CellOf(frame.features->keypoints[i])] != 0;
  }
  RegionGrowthParams growth;
  growth.depth_ratio = options_.region_depth_ratio;
  growth.radius_px = options_.cell_px;
  growth.cell_px = options_.cell_px;
  growth.cols = cols_;
  growth.vouched = &vouched;
  GrowRegionByDepth(frame, growth, &flag);
  return flag;
}

MotionCheckResult MotionConsistencyCheck::Evaluate(Frame* frame, Map* map) {
  MotionCheckResult result;
  if (frame->dynamic.size() != frame->size()) frame->dynamic.assign(frame->size(), false);
  const std::vector<Match> matches = CollectMatches(*frame);
  result.evaluated = static_cast<int>(matches.size());
  if (result.evaluated < options_.min_static_support) return result;
  const std::optional<Hypothesis> best = BestHypothesis(
      *frame, matches, frame->has_pose ? std::optional<Rigid3d>(frame->T_cam_world) : std::nullopt);
  if (!best) return result;
  result.T_cam_world = Refine(*frame, matches, best->T_cam_world);
  std::vector<int> consistent(previous_dynamic_.size(), 0), inconsistent(consistent.size(), 0);
  std::vector<bool> bad(matches.size(), false);
  int support = 0;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    const double r = Residual(*frame, matches[k], *result.T_cam_world);
    const int cell = CellOf(frame->features->keypoints[matches[k].index]);
    if (r > options_.inconsistent_px) {
      bad[k] = true;
      ++inconsistent[cell];
      ++result.inconsistent;
    } else {
      // Only a voter vouches for its cell: a point a keyframe just made of a mover's keypoints
      // is within the threshold of where it was made one frame ago.
      consistent[cell] += matches[k].weight > 0.0;
      support += r <= options_.ransac_threshold_px;
    }
  }
  if (support < options_.min_static_support) return result;
  if (!Unambiguous(*frame, matches, bad, *result.T_cam_world)) return result;
  const std::vector<std::uint8_t> cells = DynamicCells(consistent, inconsistent);
  const std::vector<bool> flag = FlagKeypoints(*frame, cells, consistent);
  int flagged_matches = 0;
  for (std::size_t i = 0; i < frame->size(); ++i) {
    flagged_matches += flag[i] && frame->map_points[i] != nullptr;
  }
  if (flagged_matches > options_.max_flagged_fraction * result.evaluated) return result;
  result.applied = true;
  // Isolated inconsistent matches (mismatches, a mover's stray point) leave the frame too.
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (bad[k]) frame->map_points[matches[k].index] = nullptr;
  }
  previous_dynamic_ = cells;
  for (std::size_t i = 0; i < frame->size(); ++i) {
    if (!flag[i]) continue;
    frame->dynamic[i] = true;
    frame->map_points[i] = nullptr;
    ++result.flagged;
  }
  std::vector<bool> verifies(matches.size(), false);
  for (std::size_t k = 0; k < matches.size(); ++k) {
    verifies[k] = Residual(*frame, matches[k], *result.T_cam_world) <= options_.ransac_threshold_px;
  }
  result.culled_points = UpdateStrikes(matches, bad, verifies, map);
  return result;
}

}  // namespace dropd::slam
