#include "dropd/slam/keyframe.h"

#include <algorithm>
#include <limits>

#include "dropd/core/statistics.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {

bool KeyFrameIdLess::operator()(const KeyFrame* a, const KeyFrame* b) const {
  return a->id() < b->id();
}

KeyFrame::KeyFrame(std::size_t id, std::size_t frame_id, Timestamp timestamp,
                   std::shared_ptr<const FeatureSet> features, std::vector<double> depths,
                   const Rigid3d& T_cam_world)
    : id_(id),
      frame_id_(frame_id),
      timestamp_(timestamp),
      features_(std::move(features)),
      depths_(std::move(depths)),
      map_points_(features_->size(), nullptr) {
  SetPose(T_cam_world);
}

void KeyFrame::SetPose(const Rigid3d& T_cam_world) {
  T_cam_world_ = T_cam_world;
  T_world_cam_ = T_cam_world.Inverse();
}

void KeyFrame::ScaleTranslations(double scale) {
  SetPose(Rigid3d(T_cam_world_.rotation(), scale * T_cam_world_.translation()));
  T_cam_parent_ = Rigid3d(T_cam_parent_.rotation(), scale * T_cam_parent_.translation());
}

Rigid3d KeyFrame::ResolvedT_cam_world() const {
  const KeyFrame* kf = this;
  Rigid3d T_cam_kf;  // this camera <- kf camera, accumulated along the parent chain
  while (kf->bad_ && kf->parent_ != nullptr) {
    T_cam_kf = T_cam_kf * kf->T_cam_parent_;
    kf = kf->parent_;
  }
  return T_cam_kf * kf->T_cam_world_;
}

int KeyFrame::ResolvedComponent() const {
  const KeyFrame* kf = this;
  while (kf->bad_ && kf->parent_ != nullptr) kf = kf->parent_;
  return kf->component_;
}

void KeyFrame::EraseMapPoint(const MapPoint* point) {
  for (auto& mp : map_points_) {
    if (mp == point) mp = nullptr;
  }
}

int KeyFrame::NumTrackedMapPoints(int min_observations) const {
  int n = 0;
  for (const MapPoint* mp : map_points_) {
    if (mp != nullptr && !mp->IsBad() && mp->ObservationScore() >= min_observations) ++n;
  }
  return n;
}

void KeyFrame::UpdateConnections(int min_shared_points) {
  std::map<KeyFrame*, int, KeyFrameIdLess> counts;
  for (MapPoint* mp : map_points_) {
    if (mp == nullptr || mp->IsBad()) continue;
    for (const auto& [other, index] : mp->observations()) {
      if (other != this) counts[other]++;
    }
  }
  if (counts.empty()) return;
  KeyFrame* best = nullptr;
  int best_count = 0;
  for (const auto& [other, count] : counts) {
    if (count > best_count) {
      best = other;
      best_count = count;
    }
    if (count >= min_shared_points) other->AddConnection(this, count);
  }
  connection_weights_.clear();
  for (const auto& [other, count] : counts) {
    if (count >= min_shared_points) connection_weights_[other] = count;
  }
  // Always keep the strongest link so the graph stays connected.
  if (connection_weights_.empty() && best != nullptr) {
    connection_weights_[best] = best_count;
    best->AddConnection(this, best_count);
  }
  SortConnections();
  // The parent is the most covisible older keyframe, which keeps the spanning tree acyclic.
  if (parent_ == nullptr && !origin_) {
    for (KeyFrame* kf : ordered_covisibles_) {
      if (kf->id() < id_) {
        ChangeParent(kf);
        break;
      }
    }
  }
}

void KeyFrame::AddConnection(KeyFrame* other, int weight) {
  connection_weights_[other] = weight;
  SortConnections();
}

void KeyFrame::EraseConnection(KeyFrame* other) {
  if (connection_weights_.erase(other) > 0) SortConnections();
}

void KeyFrame::SortConnections() {
  std::vector<std::pair<int, KeyFrame*>> pairs;
  pairs.reserve(connection_weights_.size());
  for (const auto& [kf, w] : connection_weights_) pairs.emplace_back(w, kf);
  // Heaviest first; ties broken by id for determinism.
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second->id() < b.second->id();
  });
  ordered_covisibles_.clear();
  ordered_weights_.clear();
  for (const auto& [w, kf] : pairs) {
    ordered_covisibles_.push_back(kf);
    ordered_weights_.push_back(w);
  }
}

std::vector<KeyFrame*> KeyFrame::BestCovisibles(int n) const {
  const auto count = std::min<std::size_t>(static_cast<std::size_t>(std::max(n, 0)),
                                           ordered_covisibles_.size());
  return {ordered_covisibles_.begin(), ordered_covisibles_.begin() + static_cast<long>(count)};
}

std::vector<KeyFrame*> KeyFrame::CovisiblesWithWeightAtLeast(int weight) const {
  std::vector<KeyFrame*> out;
  for (std::size_t i = 0; i < ordered_covisibles_.size() && ordered_weights_[i] >= weight; ++i) {
    out.push_back(ordered_covisibles_[i]);
  }
  return out;
}

int KeyFrame::Weight(KeyFrame* other) const {
  const auto it = connection_weights_.find(other);
  return it == connection_weights_.end() ? 0 : it->second;
}

void KeyFrame::ChangeParent(KeyFrame* parent) {
  if (parent == this) return;
  if (parent_ != nullptr) parent_->children_.erase(this);
  parent_ = parent;
  if (parent_ != nullptr) parent_->children_.insert(this);
}

void KeyFrame::AddLoopEdge(KeyFrame* other) {
  not_erase_ = true;
  loop_edges_.insert(other);
}

void KeyFrame::SetBad() {
  if (origin_ || bad_ || not_erase_) return;
  for (const auto& [other, w] : connection_weights_) other->EraseConnection(this);
  for (std::size_t i = 0; i < map_points_.size(); ++i) {
    if (map_points_[i] != nullptr) map_points_[i]->EraseObservation(this);
  }
  connection_weights_.clear();
  ordered_covisibles_.clear();
  ordered_weights_.clear();

  // Re-attach every child to the candidate parent it shares most points with; candidates start
  // with this keyframe's parent and grow with each re-attached child.
  std::set<KeyFrame*, KeyFrameIdLess> candidates;
  if (parent_ != nullptr) candidates.insert(parent_);
  std::set<KeyFrame*, KeyFrameIdLess> orphans = children_;
  while (!orphans.empty()) {
    KeyFrame* best_child = nullptr;
    KeyFrame* best_parent = nullptr;
    int best_weight = -1;
    for (KeyFrame* child : orphans) {
      if (child->IsBad()) continue;
      for (KeyFrame* candidate : child->OrderedCovisibles()) {
        if (candidates.count(candidate) == 0) continue;
        const int w = child->Weight(candidate);
        if (w > best_weight) {
          best_weight = w;
          best_child = child;
          best_parent = candidate;
        }
      }
    }
    if (best_child == nullptr) break;
    best_child->ChangeParent(best_parent);
    candidates.insert(best_child);
    orphans.erase(best_child);
  }
  for (KeyFrame* child : orphans) child->ChangeParent(parent_);
  if (parent_ != nullptr) {
    parent_->children_.erase(this);
    T_cam_parent_ = T_cam_world_ * parent_->T_world_cam();
  }
  bad_ = true;
}

std::vector<int> KeyFrame::FeaturesInArea(double x, double y, double radius, int min_level,
                                          int max_level) const {
  return features_->FeaturesInArea(x, y, radius, min_level, max_level);
}

double KeyFrame::SceneMedianDepth() const {
  std::vector<double> depths;
  for (const MapPoint* mp : map_points_) {
    if (mp == nullptr || mp->IsBad()) continue;
    depths.push_back((T_cam_world_ * mp->position()).z());
  }
  if (depths.empty()) return std::numeric_limits<double>::quiet_NaN();
  return stats::Median(std::move(depths));
}

}  // namespace dropd::slam
