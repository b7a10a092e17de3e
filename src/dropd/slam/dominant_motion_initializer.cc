#include "dropd/slam/dominant_motion_initializer.h"

#include <algorithm>
#include <array>
#include <limits>
#include <random>

#include <spdlog/spdlog.h>

#include "dropd/core/errors.h"
#include "dropd/slam/opencv_pose.h"

namespace dropd::slam {
namespace {

constexpr int kSampleSize = 3;       // P3P
constexpr double kMinDepth = 1e-6;   // a hypothesis puts the point in front of the camera
constexpr int kMinRefinePoints = 6;  // iterative PnP needs a few more than the minimal sample
constexpr int kRefinePasses = 2;     // the second pass drops what the first one moved out
// Among hypotheses that explain as many cells, prefer the one with more inliers.
constexpr double kInlierTieBreak = 1e-3;
// A cell becomes dynamic with at least this many inconsistent anchor keypoints making at least
// this share of its matched ones (the per-frame check's defaults).
constexpr int kMinCellVotes = 2;
constexpr double kCellInconsistentShare = 0.5;
constexpr int kUnknown = 0;
constexpr int kConsistent = 1;
constexpr int kInconsistent = 2;

}  // namespace

void MotionInitOptions::Check() const {
  if (frames < 0) throw ConfigError("slam.motion_check.init.frames", "must be >= 0");
  if (min_matches < kMinRefinePoints) {
    throw ConfigError("slam.motion_check.init.min_matches", "must be >= 6");
  }
  if (!(cell_score_cap > 0.0)) {
    throw ConfigError("slam.motion_check.init.cell_score_cap", "must be positive");
  }
  if (min_static_support < kMinRefinePoints) {
    throw ConfigError("slam.motion_check.init.min_static_support", "must be >= 6");
  }
  if (!(rival_ratio > 0.0 && rival_ratio <= 1.0)) {
    throw ConfigError("slam.motion_check.init.rival_ratio", "must be in (0, 1]");
  }
}

DominantMotionInitializer::DominantMotionInitializer(const MotionInitOptions& options,
                                                     const MotionInitThresholds& thresholds,
                                                     const PinholeCamera& camera,
                                                     const MatcherOptions& matcher)
    : options_(options), thresholds_(thresholds), camera_(camera), matcher_(matcher) {
  options_.Check();
  cols_ = (camera_.width() + thresholds_.cell_px - 1) / thresholds_.cell_px;
  rows_ = (camera_.height() + thresholds_.cell_px - 1) / thresholds_.cell_px;
}

void DominantMotionInitializer::Reset() {
  frames_.clear();
  matches_.clear();
}

int DominantMotionInitializer::CellOf(const Vec2d& pixel) const {
  const int cx = std::clamp(static_cast<int>(pixel.x() / thresholds_.cell_px), 0, cols_ - 1);
  const int cy = std::clamp(static_cast<int>(pixel.y() / thresholds_.cell_px), 0, rows_ - 1);
  return cy * cols_ + cx;
}

AnchorMatches DominantMotionInitializer::MatchToAnchor(const Frame& frame) const {
  // Brute force with the unguided matcher's distance bound and ratio test: no pose is trusted yet.
  const Frame& anchor = frames_.front();
  const auto& a = anchor.features->descriptors;
  const auto& b = frame.features->descriptors;
  std::vector<int> best_anchor(b.size(), -1), best_distance(b.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (anchor.depths[i] <= 0.0) continue;
    int d1 = std::numeric_limits<int>::max(), d2 = d1, j1 = -1;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const int d = HammingDistance(a[i], b[j]);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        j1 = static_cast<int>(j);
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (j1 < 0 || d1 > matcher_.max_distance_strict) continue;
    if (d2 != std::numeric_limits<int>::max() && d1 >= matcher_.ratio_unguided * d2) continue;
    // One anchor keypoint per frame keypoint: the closer one.
    if (best_anchor[j1] < 0 || d1 < best_distance[j1]) {
      best_anchor[j1] = static_cast<int>(i);
      best_distance[j1] = d1;
    }
  }
  AnchorMatches matches;
  for (std::size_t j = 0; j < b.size(); ++j) {
    if (best_anchor[j] >= 0) matches.emplace_back(best_anchor[j], static_cast<int>(j));
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

std::vector<DominantMotionInitializer::Correspondence> DominantMotionInitializer::Correspondences(
    const Frame& frame, const AnchorMatches& matches) const {
  const Frame& anchor = frames_.front();
  std::vector<Correspondence> c;
  c.reserve(matches.size());
  for (const auto& [i, j] : matches) {
    const Vec2d& u = frame.features->keypoints[j];
    c.push_back({anchor.PointInCamera(i, camera_), u, CellOf(u)});
  }
  return c;
}

double DominantMotionInitializer::Residual(const Correspondence& c, const Rigid3d& T) const {
  const Vec3d p = T * c.X;
  if (p.z() <= kMinDepth) return std::numeric_limits<double>::infinity();
  return (camera_.ProjectUndistorted(p) - c.u).norm();
}

double DominantMotionInitializer::Score(const std::vector<Correspondence>& c,
                                        const Rigid3d& T) const {
  std::vector<double> cells(static_cast<std::size_t>(cols_ * rows_), 0.0);
  int inliers = 0;
  for (const Correspondence& k : c) {
    if (Residual(k, T) > thresholds_.ransac_threshold_px) continue;
    cells[k.cell] += 1.0;
    ++inliers;
  }
  double score = kInlierTieBreak * inliers;
  for (double w : cells) score += std::min(w, options_.cell_score_cap);
  return score;
}

std::optional<Rigid3d> DominantMotionInitializer::DominantMotion(
    const std::vector<Correspondence>& c, std::size_t frame_id) const {
  if (c.size() < static_cast<std::size_t>(kSampleSize)) return std::nullopt;
  std::mt19937 rng(static_cast<std::uint32_t>(thresholds_.seed + frame_id));
  std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
  std::optional<Rigid3d> best;
  double best_score = -1.0;
  std::array<Vec3d, kSampleSize> X;
  std::array<Vec2d, kSampleSize> u;
  for (int it = 0; it < thresholds_.ransac_iterations; ++it) {
    for (int k = 0; k < kSampleSize; ++k) {
      const Correspondence& s = c[pick(rng)];
      X[k] = s.X;
      u[k] = s.u;
    }
    for (const Rigid3d& T : SolveP3P(camera_, X, u)) {
      const double score = Score(c, T);
      if (score > best_score) {
        best = T;
        best_score = score;
      }
    }
  }
  return best;
}

std::optional<Rigid3d> DominantMotionInitializer::Refine(const std::vector<Correspondence>& c,
                                                         const Rigid3d& guess,
                                                         double max_px) const {
  Rigid3d T = guess;
  for (int pass = 0; pass < kRefinePasses; ++pass) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (const Correspondence& k : c) {
      if (Residual(k, T) > max_px) continue;
      object.emplace_back(k.X.x(), k.X.y(), k.X.z());
      image.emplace_back(k.u.x(), k.u.y());
    }
    if (object.size() < static_cast<std::size_t>(kMinRefinePoints)) return std::nullopt;
    const std::optional<Rigid3d> refined = RefinePnP(camera_, object, image, T);
    if (!refined) return std::nullopt;
    T = *refined;
  }
  return T;
}

std::optional<Rigid3d> DominantMotionInitializer::RefinedMotion(
    const std::vector<Correspondence>& c, std::size_t frame_id) const {
  const std::optional<Rigid3d> T = DominantMotion(c, frame_id);
  return T ? Refine(c, *T, thresholds_.ransac_threshold_px) : std::nullopt;
}

double DominantMotionInitializer::MedianInlierDepth(const std::vector<Correspondence>& c,
                                                    const Rigid3d& T) const {
  std::vector<double> z;
  for (const Correspondence& k : c) {
    if (Residual(k, T) <= thresholds_.ransac_threshold_px) z.push_back(k.X.z());
  }
  if (z.empty()) return 0.0;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

std::optional<Rigid3d> DominantMotionInitializer::StaticMotion(const std::vector<Correspondence>& c,
                                                               std::size_t frame_id,
                                                               bool* two_motions) const {
  *two_motions = false;
  const std::optional<Rigid3d> first = RefinedMotion(c, frame_id);
  if (!first) return std::nullopt;
  std::vector<Correspondence> rest;
  for (const Correspondence& k : c) {
    if (Residual(k, *first) > thresholds_.inconsistent_px) rest.push_back(k);
  }
  if (static_cast<int>(rest.size()) < options_.min_static_support) return first;
  const std::optional<Rigid3d> rival = RefinedMotion(rest, frame_id + 1);
  if (!rival) return first;
  const double first_score = Score(c, *first), rival_score = Score(c, *rival);
  const double first_depth = MedianInlierDepth(c, *first);
  const double rival_depth = MedianInlierDepth(c, *rival);
  spdlog::debug("frame {}: dominant motion score {:.1f} (median depth {:.2f} m), rival {:.1f} "
                "({:.2f} m)",
                frame_id, first_score, first_depth, rival_score, rival_depth);
  // Two motions of similar support: a mover occludes the static scene, so it is the nearer one.
  *two_motions = rival_score >= options_.rival_ratio * first_score;
  if (*two_motions && rival_depth > first_depth) return rival;
  return first;
}

std::optional<MotionInitResult> DominantMotionInitializer::Add(const Frame& frame) {
  if (frames_.empty()) {
    frames_.push_back(frame);
    matches_.emplace_back();
    return std::nullopt;
  }
  matches_.push_back(MatchToAnchor(frame));
  frames_.push_back(frame);
  if (static_cast<int>(frames_.size()) - 1 < options_.frames) return std::nullopt;
  std::optional<Rigid3d> T;
  const std::vector<Correspondence> c = Correspondences(frame, matches_.back());
  bool two_motions = false;
  if (static_cast<int>(c.size()) >= options_.min_matches) T = StaticMotion(c, frame.id, &two_motions);
  if (!T) {
    spdlog::debug("frame {}: {} matches to anchor frame {}, starting over from this frame",
                  frame.id, c.size(), frames_.front().id);
    Reset();
    frames_.push_back(frame);
    matches_.emplace_back();
    return std::nullopt;
  }
  MotionInitResult result = Decide(*T, two_motions);
  Reset();
  return result;
}

MotionInitResult DominantMotionInitializer::Decide(const Rigid3d& T_last, bool two_motions) {
  const Frame& anchor = frames_.front();
  const std::size_t n = frames_.size();
  std::vector<int> state(anchor.size(), kUnknown);
  int support = 0;
  for (const auto& [i, j] : matches_.back()) {
    const Correspondence k{anchor.PointInCamera(i, camera_),
                           frames_.back().features->keypoints[j], 0};
    const double r = Residual(k, T_last);
    if (r <= thresholds_.ransac_threshold_px) {
      state[i] = kConsistent;
      ++support;
    } else if (r > thresholds_.inconsistent_px) {
      state[i] = kInconsistent;
    }
  }
  MotionInitResult result;
  result.frames = frames_;
  result.T_cam_anchor.assign(n, std::nullopt);
  result.static_matches.assign(n, {});
  result.T_cam_anchor[0] = Rigid3d();
  Rigid3d guess;
  for (std::size_t f = 1; f < n; ++f) {
    AnchorMatches consistent;
    for (const auto& m : matches_[f]) {
      if (state[m.first] == kConsistent) consistent.push_back(m);
    }
    const std::vector<Correspondence> c = Correspondences(frames_[f], matches_[f]);
    // The deciding frame has its pose; the others are solved on the consistent matches alone.
    const std::optional<Rigid3d> T =
        f + 1 == n ? std::optional<Rigid3d>(T_last)
                   : Refine(Correspondences(frames_[f], consistent), guess,
                            thresholds_.inconsistent_px);
    if (!T) continue;
    guess = *T;
    result.T_cam_anchor[f] = T;
    const Vec3d centre = T->Inverse().translation();
    spdlog::debug("frame {}: centre ({:.4f}, {:.4f}, {:.4f}) m from the anchor, {} consistent",
                  frames_[f].id, centre.x(), centre.y(), centre.z(), consistent.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
      const int i = matches_[f][k].first;
      const bool far = Residual(c[k], *T) > thresholds_.inconsistent_px;
      // A keypoint that left the dominant motion in any buffered frame is a mover's.
      if (far && state[i] == kUnknown) state[i] = kInconsistent;
      if (!far && state[i] == kConsistent) result.static_matches[f].push_back(matches_[f][k]);
    }
  }
  // Without a second rigid motion the inconsistent keypoints are depth errors or mismatches, not
  // a mover: the per-frame check deals with them once they are map points.
  if (two_motions && support >= options_.min_static_support) {
    const std::vector<bool> left = MovingRegion(anchor, state);
    result.frames[0].dynamic = left;
    result.left_out = static_cast<int>(std::count(left.begin(), left.end(), true));
    result.frames.back().dynamic = DecidingFrameRegion(left, state);
  }
  spdlog::debug("frame {}: dominant motion over {} frames from anchor {}: {} of {} matches "
                "consistent, {} anchor keypoints left out",
                frames_.back().id, n - 1, anchor.id, support, matches_.back().size(),
                result.left_out);
  return result;
}

std::vector<bool> DominantMotionInitializer::DecidingFrameRegion(
    const std::vector<bool>& left_out, const std::vector<int>& anchor_state) const {
  // The deciding frame's keypoints take the state of the anchor keypoints they matched: the mover
  // has moved since the anchor, so its region there is found from where its keypoints are now.
  const Frame& last = frames_.back();
  std::vector<int> state(last.size(), kUnknown);
  for (const auto& [i, j] : matches_.back()) {
    if (left_out[i]) {
      state[j] = kInconsistent;
    } else if (anchor_state[i] == kConsistent) {
      state[j] = kConsistent;
    }
  }
  return MovingRegion(last, state);
}

std::vector<bool> DominantMotionInitializer::MovingRegion(const Frame& frame,
                                                          const std::vector<int>& state) const {
  const std::size_t cells = static_cast<std::size_t>(cols_ * rows_);
  std::vector<int> consistent(cells, 0), inconsistent(cells, 0);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const int cell = CellOf(frame.features->keypoints[i]);
    consistent[cell] += state[i] == kConsistent;
    inconsistent[cell] += state[i] == kInconsistent;
  }
  std::vector<std::uint8_t> seed(cells, 0);
  for (std::size_t c = 0; c < cells; ++c) {
    const int votes = consistent[c] + inconsistent[c];
    seed[c] = inconsistent[c] >= kMinCellVotes && inconsistent[c] >= kCellInconsistentShare * votes;
  }
  // The mover's unmatched keypoints: in its cells or next to them where nothing was consistent.
  std::vector<std::uint8_t> dynamic = seed;
  for (int y = 0; y < rows_; ++y) {
    for (int x = 0; x < cols_; ++x) {
      const int c = y * cols_ + x;
      if (dynamic[c] || consistent[c] > 0) continue;
      for (int dy = -1; dy <= 1 && !dynamic[c]; ++dy) {
        for (int dx = -1; dx <= 1 && !dynamic[c]; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < cols_ && ny < rows_) dynamic[c] = seed[ny * cols_ + nx];
        }
      }
    }
  }
  std::vector<bool> left(frame.size(), false);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const bool in_dynamic_cell = dynamic[CellOf(frame.features->keypoints[i])] != 0;
    left[i] = state[i] == kInconsistent || (state[i] == kUnknown && in_dynamic_cell);
  }
  return left;
}

}  // namespace dropd::slam
