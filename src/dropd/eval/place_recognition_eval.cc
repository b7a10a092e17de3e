#include "dropd/eval/place_recognition_eval.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "dropd/core/stopwatch.h"
#include "dropd/slam/keyframe_database.h"
#include "dropd/slam/map.h"
#include "dropd/slam/vocabulary_trainer.h"

namespace dropd::eval {
namespace {

constexpr int kCovisibilityWeight = 100;  // any weight: only the neighbourhood matters here

std::shared_ptr<const slam::FeatureSet> FeaturesOf(const std::vector<slam::Descriptor>& d) {
  auto set = std::make_shared<slam::FeatureSet>();
  set->keypoints.assign(d.size(), Vec2d(0, 0));
  set->raw_keypoints = set->keypoints;
  set->levels.assign(d.size(), 0);
  set->angles.assign(d.size(), 0.0f);
  set->descriptors = d;
  set->depths.assign(d.size(), 0.0);
  set->colors.assign(d.size(), cv::Vec3b(0, 0, 0));
  set->grid = slam::FeatureGrid(set->keypoints, 1, 1, 16.0);
  return set;
}

// Ground-truth pose nearest in time (the sequences are sampled far finer than keyframes).
const Rigid3d* PoseAt(const io::Trajectory& gt, double t) {
  const io::StampedPose* best = nullptr;
  for (const auto& p : gt) {
    if (!best || std::abs(p.timestamp - t) < std::abs(best->timestamp - t)) best = &p;
  }
  return best && std::abs(best->timestamp - t) < 0.05 ? &best->T_world_cam : nullptr;
}

bool SamePlace(const Rigid3d& a, const Rigid3d& b, const PlaceRecognitionEvalOptions& args) {
  return a.DistanceTo(b) <= args.max_distance && a.AngleTo(b) * 180.0 / M_PI <= args.max_angle_deg;
}

// Feeds every --every-th frame through the database as a keyframe, querying before adding it.
}  // namespace

PlaceRecognitionCounts EvaluatePlaceRecognition(io::SequenceReader& reader,
                                                const io::Trajectory& gt,
                                                const slam::Vocabulary& vocabulary,
                                                const PlaceRecognitionEvalOptions& args) {
  slam::VocabularyTrainer orb;  // only used for its ORB extraction
  slam::Map map;
  slam::KeyFrameDatabase database(&vocabulary);
  std::vector<slam::KeyFrame*> keyframes;
  std::vector<Rigid3d> poses;
  PlaceRecognitionCounts c;
  std::lock_guard lock(map.mutex());
  for (std::size_t index = 0;; index += args.every) {
    if (!reader.Seek(index)) break;
    const auto frame = reader.Next();
    if (!frame) break;
    const Rigid3d* pose = PoseAt(gt, frame->timestamp);
    if (!frame->ok() || !pose || orb.AddImage(frame->image) == 0) continue;
    const auto features = FeaturesOf(orb.documents().back());
    slam::KeyFrame* kf = map.CreateKeyFrame(index, frame->timestamp, features, {}, Rigid3d());
    const std::size_t k = keyframes.size();
    const std::size_t first_covisible =
        k > static_cast<std::size_t>(args.window) ? k - args.window : 0;
    for (std::size_t j = first_covisible; j < k; ++j) {
      kf->AddConnection(keyframes[j], kCovisibilityWeight);
      keyframes[j]->AddConnection(kf, kCovisibilityWeight);
    }
    bool revisit = false;
    for (std::size_t j = 0; j < first_covisible; ++j) revisit |= SamePlace(*pose, poses[j], args);
    Stopwatch watch;
    const auto candidates = database.LoopCandidates(kf);
    c.query_ms.push_back(watch.ElapsedMs());
    if (!candidates.empty()) {
      ++c.answered;
      const Rigid3d& top = poses[candidates[0]->id()];
      const bool ok = SamePlace(*pose, top, args);
      c.correct += ok;
      c.found += revisit && ok;
      // Beyond the strict test but within args.near_factor of it the views still overlap largely
      // (in a real map that keyframe would often be covisible); beyond, it is another place.
      c.other_place +=
          !ok && (pose->DistanceTo(top) > args.near_factor * args.max_distance ||
                  pose->AngleTo(top) * 180.0 / M_PI > args.near_factor * args.max_angle_deg);
      if (args.verbose) {
        spdlog::info("keyframe {} -> {}: {:.2f} m, {:.1f} deg{}", k, candidates[0]->id(),
                     pose->DistanceTo(top), pose->AngleTo(top) * 180.0 / M_PI,
                     ok ? "" : " (wrong)");
      }
    }
    c.revisits += revisit;
    database.Add(kf);
    keyframes.push_back(kf);
    poses.push_back(*pose);
  }
  c.keyframes = keyframes.size();
  return c;
}

}  // namespace dropd::eval
