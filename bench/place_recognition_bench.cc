// place_recognition_bench: recall and precision of bag-of-words loop candidates
// (KeyFrameDatabase::DetectLoopCandidates) on a real or rendered sequence with ground truth, e.g.
// `dropd sim loop_room`. Every --every-th frame becomes a keyframe (1000 ORB descriptors);
// keyframes within --window of each other are covisible (and excluded from each other's queries,
// as a map links them before any loop is closed). A query is a revisit when an earlier,
// non-covisible keyframe was within --max-distance metres and --max-angle degrees of it; the
// top candidate is correct when it is such a keyframe. Results go to stdout as Markdown.
//
//   place_recognition_bench --sequence DIR [--vocabulary FILE] [--every 10] [--window 5]
//                           [--max-distance 0.5] [--max-angle 30]

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>

#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/slam/keyframe_database.h"
#include "dropd/slam/map.h"
#include "dropd/slam/vocabulary_cache.h"

namespace {

namespace slam = dropd::slam;
using dropd::Rigid3d;

constexpr double kNearFactor = 3.0;
constexpr int kCovisibilityWeight = 100;  // any weight: only the neighbourhood matters here

struct Args {
  std::string sequence;
  std::string vocabulary;
  int every = 10;
  int window = 5;
  double max_distance = 0.5;
  double max_angle_deg = 30.0;
  bool verbose = false;
};

std::shared_ptr<const slam::FeatureSet> FeaturesOf(const std::vector<slam::Descriptor>& d) {
  auto set = std::make_shared<slam::FeatureSet>();
  set->keypoints.assign(d.size(), dropd::Vec2d(0, 0));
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
const Rigid3d* PoseAt(const dropd::io::Trajectory& gt, double t) {
  const dropd::io::StampedPose* best = nullptr;
  for (const auto& p : gt) {
    if (!best || std::abs(p.timestamp - t) < std::abs(best->timestamp - t)) best = &p;
  }
  return best && std::abs(best->timestamp - t) < 0.05 ? &best->T_world_cam : nullptr;
}

bool SamePlace(const Rigid3d& a, const Rigid3d& b, const Args& args) {
  return a.DistanceTo(b) <= args.max_distance && a.AngleTo(b) * 180.0 / M_PI <= args.max_angle_deg;
}

struct Counts {
  std::size_t keyframes = 0;
  int revisits = 0;
  int found = 0;  // revisits whose top candidate is the same place
  int answered = 0;
  int correct = 0;
  int other_place = 0;
  std::vector<double> query_ms;
};

// Feeds every --every-th frame through the database as a keyframe, querying before adding it.
Counts RunQueries(dropd::io::SequenceReader& reader, const dropd::io::Trajectory& gt,
                  const slam::Vocabulary& vocabulary, const Args& args) {
  slam::VocabularyTrainer orb;  // only used for its ORB extraction
  slam::Map map;
  slam::KeyFrameDatabase database(&vocabulary);
  std::vector<slam::KeyFrame*> keyframes;
  std::vector<Rigid3d> poses;
  Counts c;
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
    dropd::Stopwatch watch;
    const auto candidates = database.LoopCandidates(kf);
    c.query_ms.push_back(watch.ElapsedMs());
    if (!candidates.empty()) {
      ++c.answered;
      const Rigid3d& top = poses[candidates[0]->id()];
      const bool ok = SamePlace(*pose, top, args);
      c.correct += ok;
      c.found += revisit && ok;
      // Beyond the strict test but within kNearFactor of it the views still overlap largely (in a
      // real map that keyframe would often be covisible); beyond, it is another place.
      c.other_place +=
          !ok && (pose->DistanceTo(top) > kNearFactor * args.max_distance ||
                  pose->AngleTo(top) * 180.0 / M_PI > kNearFactor * args.max_angle_deg);
      if (args.verbose) {
        std::fprintf(stderr, "keyframe %zu -> %zu: %.2f m, %.1f deg%s\n", k, candidates[0]->id(),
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Loop-candidate recall and precision on a sequence with ground truth"};
  Args args;
  app.add_option("--sequence", args.sequence, "TUM-layout folder with groundtruth.txt")->required();
  app.add_option("--vocabulary", args.vocabulary, "Vocabulary file (default: the cached default)");
  app.add_option("--every", args.every, "Frames between keyframes");
  app.add_option("--window", args.window, "Covisible keyframes on each side");
  app.add_option("--max-distance", args.max_distance, "Same place: within this many metres");
  app.add_option("--max-angle", args.max_angle_deg, "... and this many degrees");
  app.add_flag("--verbose", args.verbose, "Print every query's top candidate to stderr");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  slam::VocabularyCacheOptions cache;
  cache.explicit_path = args.vocabulary;
  const slam::Vocabulary vocabulary = slam::LoadOrBuildDefaultVocabulary(cache);
  dropd::io::SequenceOptions sequence_options;
  sequence_options.tum.load_depth = false;
  const auto reader = dropd::io::OpenSequence(args.sequence, sequence_options);
  if (!reader->GroundTruthPath()) {
    std::fprintf(stderr, "%s has no groundtruth.txt\n", args.sequence.c_str());
    return 2;
  }
  const dropd::io::Trajectory gt = dropd::io::ReadTumTrajectory(*reader->GroundTruthPath());
  const Counts c = RunQueries(*reader, gt, vocabulary, args);
  std::printf(
      "| sequence | keyframes | revisits | recall (top-1) | precision (top-1) | top-1 of another "
      "place (> %gx) | query ms |\n|---|---|---|---|---|---|---|\n",
      kNearFactor);
  std::printf("| %s | %zu | %d | %d/%d | %d/%d | %d/%d | %.2f |\n", reader->Name().c_str(),
              c.keyframes, c.revisits, c.found, c.revisits, c.correct, c.answered, c.other_place,
              c.answered, c.query_ms.empty() ? 0.0 : dropd::stats::Median(c.query_ms));
  return 0;
}
