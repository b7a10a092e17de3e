#include "dropd/slam/map_correction.h"

namespace dropd::slam {

void MapCorrection::Apply(Map& map, const std::unordered_map<KeyFrame*, PoseUpdate>& updates,
                          const std::unordered_map<MapPoint*, Vec3d>& already_updated) {
  // correction[kf] maps world points before the update to world points after it:
  // X_after = T_after^-1 * T_before * X_before.
  std::unordered_map<KeyFrame*, Rigid3d> correction;
  for (const auto& [kf, update] : updates) correction[kf] = update.after.Inverse() * update.before;
  const auto correction_of = [&](KeyFrame* kf) -> const Rigid3d* {
    for (KeyFrame* k = kf; k != nullptr; k = k->parent()) {
      const auto it = correction.find(k);
      if (it != correction.end()) return &it->second;
    }
    return nullptr;
  };
  // Keyframes are visited in id order, so a new keyframe's ancestors are handled first.
  for (KeyFrame* kf : map.KeyFrames()) {
    const auto it = updates.find(kf);
    if (it != updates.end()) {
      kf->SetPose(it->second.after);
      continue;
    }
    if (const Rigid3d* c = correction_of(kf)) {
      const Rigid3d c_copy = *c;
      kf->SetPose(kf->T_cam_world() * c_copy.Inverse());
      correction[kf] = c_copy;
    }
  }
  for (MapPoint* mp : map.MapPoints()) {
    const auto done = already_updated.find(mp);
    if (done != already_updated.end()) {
      mp->SetPosition(done->second);
      continue;
    }
    KeyFrame* ref = mp->reference_keyframe();
    if (ref == nullptr) continue;
    if (const Rigid3d* c = correction_of(ref)) mp->SetPosition(*c * mp->position());
  }
}

}  // namespace dropd::slam
