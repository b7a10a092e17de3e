#include "dropd/slam/map_point.h"

#include <algorithm>
#include <cmath>

#include "dropd/slam/keyframe.h"

namespace dropd::slam {

MapPoint::MapPoint(std::size_t id, const Vec3d& position_world, KeyFrame* reference,
                   cv::Vec3b color)
    : id_(id),
      position_(position_world),
      color_(color),
      reference_(reference),
      first_keyframe_id_(reference ? reference->id() : 0) {}

void MapPoint::AddObservation(KeyFrame* keyframe, int index) { observations_[keyframe] = index; }

void MapPoint::EraseObservation(KeyFrame* keyframe) {
  if (observations_.erase(keyframe) == 0) return;
  if (reference_ == keyframe && !observations_.empty()) reference_ = observations_.begin()->first;
  if (ObservationScore() < 2) SetBad();
}

int MapPoint::ObservationScore() const {
  int score = 0;
  for (const auto& [keyframe, index] : observations_) score += keyframe->depths()[index] > 0.0 ? 2 : 1;
  return score;
}

double MapPoint::MaxParallaxSine() const {
  if (reference_ == nullptr || reference_->IsBad()) return 0.0;
  const Vec3d ray = position_ - reference_->camera_center();
  if (!(ray.norm() > 0.0)) return 0.0;
  const Vec3d dir = ray.normalized();
  double max_sin = 0.0;
  for (const auto& [keyframe, index] : observations_) {
    if (keyframe == reference_ || keyframe->IsBad()) continue;
    const Vec3d other = position_ - keyframe->camera_center();
    if (!(other.norm() > 0.0)) continue;
    max_sin = std::max(max_sin, dir.cross(other.normalized()).norm());
  }
  return max_sin;
}

bool MapPoint::IsObservedBy(const KeyFrame* keyframe) const {
  return observations_.count(const_cast<KeyFrame*>(keyframe)) > 0;
}

int MapPoint::IndexIn(const KeyFrame* keyframe) const {
  const auto it = observations_.find(const_cast<KeyFrame*>(keyframe));
  return it == observations_.end() ? -1 : it->second;
}

void MapPoint::SetBad() {
  if (bad_) return;
  bad_ = true;
  const auto observations = std::move(observations_);
  observations_.clear();
  for (const auto& [keyframe, index] : observations) keyframe->EraseMapPoint(index);
}

void MapPoint::ReplaceWith(MapPoint* other) {
  if (other == this || bad_) return;
  const auto observations = std::move(observations_);
  observations_.clear();
  bad_ = true;
  replaced_by_ = other;
  for (const auto& [keyframe, index] : observations) {
    if (!other->IsObservedBy(keyframe)) {
      keyframe->ReplaceMapPoint(index, other);
      other->AddObservation(keyframe, index);
    } else {
      keyframe->EraseMapPoint(index);
    }
  }
  other->IncreaseFound(found_);
  other->IncreaseVisible(visible_);
  other->ComputeDistinctiveDescriptor();
}

void MapPoint::ComputeDistinctiveDescriptor() {
  if (observations_.empty()) return;
  std::vector<Descriptor> descriptors;
  descriptors.reserve(observations_.size());
  for (const auto& [keyframe, index] : observations_) {
    if (!keyframe->IsBad()) descriptors.push_back(keyframe->features().descriptors[index]);
  }
  if (!descriptors.empty()) descriptor_ = MedoidDescriptor(descriptors);
}

void MapPoint::UpdateNormalAndDepth(const ScalePyramid& pyramid) {
  if (observations_.empty() || reference_ == nullptr) return;
  Vec3d normal = Vec3d::Zero();
  int n = 0;
  for (const auto& [keyframe, index] : observations_) {
    const Vec3d ray = position_ - keyframe->camera_center();
    const double norm = ray.norm();
    if (norm > 0.0) {
      normal += ray / norm;
      ++n;
    }
  }
  if (n > 0) normal_ = normal / n;
  const int ref_index = IndexIn(reference_);
  if (ref_index < 0) return;
  const double distance = (position_ - reference_->camera_center()).norm();
  const int level = reference_->features().levels[ref_index];
  // A point seen at level l from distance d is detectable from d*s^l/s^(L-1) (finest) up to d*s^l.
  max_distance_ = distance * pyramid.scale[level];
  min_distance_ = max_distance_ / pyramid.scale[pyramid.num_levels - 1];
}

int MapPoint::PredictLevel(double distance, const ScalePyramid& pyramid) const {
  if (max_distance_ <= 0.0 || distance <= 0.0) return 0;
  const double ratio = max_distance_ / distance;
  const int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(pyramid.scale_factor)));
  return pyramid.ClampLevel(level);
}

}  // namespace dropd::slam
