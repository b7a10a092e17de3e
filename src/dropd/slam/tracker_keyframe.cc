// Tracker: when a tracked frame becomes a keyframe and how, kept apart from tracker.cc's matching.
// The policy is ORB-SLAM's RGB-D one (tracked share of the reference keyframe's points, close
// points, a timeout), plus, with predicted depth, the baseline to the last keyframe: parallax is
// what lets the views correct the network.

#include "dropd/slam/close_points.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"
#include "dropd/slam/tracker.h"

namespace dropd::slam {

bool Tracker::NeedNewKeyFrame(const Frame& frame, int inliers, bool mapper_idle) const {
  const std::size_t since_last = frame.id - last_keyframe_frame_;
  const int min_obs = map_->NumKeyFrames() <= 2 ? 2 : 3;
  const int ref_tracked =
      reference_keyframe_ ? reference_keyframe_->NumTrackedMapPoints(min_obs) : 0;
  std::optional<double> network_factor;
  if (options_.close_depth_on_raw && !depth_is_sensor_)
    network_factor = options_.depth_scale.ReferenceFactor();
  const ClosePointCounts close = CountClosePoints(frame, options_.close_depth, network_factor);
  const bool need_close =
      close.tracked < options_.close_tracked_min && close.untracked > options_.close_untracked_min;
  const bool timeout =
      since_last >= static_cast<std::size_t>(options_.max_frames_between_keyframes);
  const bool idle_ok =
      since_last >= static_cast<std::size_t>(options_.min_frames_between_keyframes) && mapper_idle;
  const bool weak = inliers < 0.25 * ref_tracked || need_close;
  const double tracked_ratio = depth_is_sensor_ ? options_.keyframe_tracked_ratio
                                                : options_.keyframe_tracked_ratio_predicted;
  const bool informative =
      (inliers < tracked_ratio * ref_tracked || need_close || WideBaseline(frame)) &&
      inliers > options_.keyframe_min_inliers;
  return (timeout || idle_ok || weak) && informative;
}

bool Tracker::WideBaseline(const Frame& frame) const {
  const double ratio = options_.keyframe_baseline_ratio_predicted;
  if (depth_is_sensor_ || ratio <= 0.0 || last_keyframe_ == nullptr || last_keyframe_->IsBad())
    return false;
  const double median_depth = last_keyframe_->SceneMedianDepth();
  if (!(median_depth > 0.0)) return false;
  return (frame.camera_center() - last_keyframe_->camera_center()).norm() > ratio * median_depth;
}

std::shared_ptr<const FeatureSet> Tracker::KeyFrameFeatures(const Frame& frame,
                                                            std::vector<int>* index) const {
  index->assign(frame.size(), -1);
  std::vector<int> keep;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.dynamic.empty() || !frame.dynamic[i]) {
      (*index)[i] = static_cast<int>(keep.size());
      keep.push_back(static_cast<int>(i));
    }
  }
  if (keep.size() == frame.size()) return frame.features;
  return frame.features->Subset(keep, camera_.width(), camera_.height());
}

KeyFrame* Tracker::CreateKeyFrame(Frame& frame) {
  const int component = reference_keyframe_ ? reference_keyframe_->component() : component_;
  // Flagged keypoints never enter the map: the keyframe does not hold them at all, so neither
  // triangulation nor fusion can make points of them later.
  std::vector<int> kf_index;
  std::shared_ptr<const FeatureSet> features = KeyFrameFeatures(frame, &kf_index);
  std::vector<double> depths, sigmas;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (kf_index[i] < 0) continue;
    depths.push_back(frame.depths[i]);
    if (!frame.depth_sigmas.empty()) sigmas.push_back(frame.depth_sigmas[i]);
  }
  KeyFrame* kf = map_->CreateKeyFrame(frame.id, frame.timestamp, features, depths,
                                      frame.T_cam_world, component);
  kf->SetDepthSigmas(sigmas);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.map_points[i] != nullptr && kf_index[i] >= 0) {
      kf->AddMapPoint(kf_index[i], frame.map_points[i]);
    }
  }
  // New points from depth: all close ones, and at least the N nearest.
  std::vector<std::pair<double, int>> by_depth;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.depths[i] > 0.0 && kf_index[i] >= 0) {
      by_depth.emplace_back(frame.depths[i], static_cast<int>(i));
    }
  }
  std::sort(by_depth.begin(), by_depth.end());
  const Rigid3d T_world_cam = frame.T_cam_world.Inverse();
  int considered = 0;
  for (const auto& [depth, i] : by_depth) {
    if (depth > options_.close_depth && considered >= options_.new_points_min) break;
    if (options_.new_points_max_depth > 0.0 && depth > options_.new_points_max_depth) break;
    ++considered;
    if (frame.map_points[i] == nullptr) AddPointFromDepth(frame, kf, i, kf_index[i], T_world_cam);
  }
  AdoptKeyFrame(frame, kf);
  return kf;
}

void Tracker::AddPointFromDepth(Frame& frame, KeyFrame* kf, int i, int kf_index,
                                const Rigid3d& T_world_cam) {
  MapPoint* mp = map_->CreateMapPoint(T_world_cam * frame.PointInCamera(i, camera_), kf,
                                      frame.features->colors[i]);
  mp->AddObservation(kf, kf_index);
  kf->AddMapPoint(kf_index, mp);
  mp->ComputeDistinctiveDescriptor();
  mp->UpdateNormalAndDepth(pyramid_);
  frame.map_points[i] = mp;
}

void Tracker::AdoptKeyFrame(Frame& frame, KeyFrame* kf) {
  reference_keyframe_ = kf;
  last_keyframe_ = kf;
  last_keyframe_frame_ = frame.id;
  frame.reference_keyframe = kf;
}

}  // namespace dropd::slam
