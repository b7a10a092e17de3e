#include "dropd/slam/relocalizer.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "dropd/core/errors.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {

void RelocalizerOptions::Check() const {
  if (max_candidates < 1) throw ConfigError("slam.relocalisation.max_candidates", "must be >= 1");
  verify.Check();
}

Relocalizer::Relocalizer(const RelocalizerOptions& options, PlaceRecognizer* recognizer,
                         const PinholeCamera& camera, const ImageBounds& bounds,
                         const ScalePyramid& pyramid, const MatcherOptions& matcher_options,
                         const PoseOptimizerOptions& pose_options,
                         const DepthNoiseModel& depth_noise, bool depth_is_sensor)
    : options_(options),
      recognizer_(recognizer),
      verifier_(options.verify, camera, bounds, pyramid, matcher_options, pose_options, depth_noise,
                depth_is_sensor) {}

bool Relocalizer::Relocalize(Frame& frame) {
  ++attempts_;
  const std::vector<KeyFrame*> candidates = recognizer_->RelocalisationCandidates(frame);
  std::optional<PlaceMatch> best;
  KeyFrame* best_keyframe = nullptr;
  int tried = 0;
  for (KeyFrame* candidate : candidates) {
    if (candidate->IsBad()) continue;
    if (tried++ >= options_.max_candidates) break;
    std::vector<MapPoint*> neighbourhood;
    std::unordered_set<MapPoint*> seen;
    std::vector<KeyFrame*> group{candidate};
    for (KeyFrame* kf : candidate->BestCovisibles(options_.neighbourhood_keyframes)) group.push_back(kf);
    for (KeyFrame* kf : group) {
      for (MapPoint* mp : kf->map_points()) {
        if (mp != nullptr && !mp->IsBad() && seen.insert(mp).second) neighbourhood.push_back(mp);
      }
    }
    auto match = verifier_.Verify(frame, candidate, neighbourhood);
    if (match && (!best || match->inliers > best->inliers)) {
      best = std::move(match);
      best_keyframe = candidate;
    }
  }
  frame.ClearMatches();
  if (!best) return false;
  frame.T_cam_world = best->T_cam_world;
  frame.has_pose = true;
  frame.map_points = best->matches;
  frame.reference_keyframe = best_keyframe;
  ++successes_;
  spdlog::info("frame {} relocalised against keyframe {} ({} inliers)", frame.id, best_keyframe->id(),
               best->inliers);
  return true;
}

}  // namespace dropd::slam
