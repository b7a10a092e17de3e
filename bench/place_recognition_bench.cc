// place_recognition_bench: recall and precision of bag-of-words loop candidates on a real or
// rendered sequence with ground truth (eval/place_recognition_eval.h), e.g. `dropd sim loop_room`.
// Results go to stdout as Markdown.
//
//   place_recognition_bench --sequence DIR [--vocabulary FILE] [--every 10] [--window 5]
//                           [--max-distance 0.5] [--max-angle 30]

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>

#include "dropd/core/statistics.h"
#include "dropd/eval/place_recognition_eval.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/slam/vocabulary_cache.h"

namespace slam = dropd::slam;

int main(int argc, char** argv) {
  CLI::App app{"Loop-candidate recall and precision on a sequence with ground truth"};
  dropd::eval::PlaceRecognitionEvalOptions args;
  std::string sequence, vocabulary_path;
  app.add_option("--sequence", sequence, "TUM-layout folder with groundtruth.txt")->required();
  app.add_option("--vocabulary", vocabulary_path, "Vocabulary file (default: the cached default)");
  app.add_option("--every", args.every, "Frames between keyframes");
  app.add_option("--window", args.window, "Covisible keyframes on each side");
  app.add_option("--max-distance", args.max_distance, "Same place: within this many metres");
  app.add_option("--max-angle", args.max_angle_deg, "... and this many degrees");
  app.add_flag("--verbose", args.verbose, "Print every query's top candidate to stderr");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(args.verbose ? spdlog::level::info : spdlog::level::warn);

  slam::VocabularyCacheOptions cache;
  cache.explicit_path = vocabulary_path;
  const slam::Vocabulary vocabulary = slam::LoadOrBuildDefaultVocabulary(cache);
  dropd::io::SequenceOptions sequence_options;
  sequence_options.tum.load_depth = false;
  const auto reader = dropd::io::OpenSequence(sequence, sequence_options);
  if (!reader->GroundTruthPath()) {
    std::fprintf(stderr, "%s has no groundtruth.txt\n", sequence.c_str());
    return 2;
  }
  const dropd::io::Trajectory gt = dropd::io::ReadTumTrajectory(*reader->GroundTruthPath());
  const auto c = dropd::eval::EvaluatePlaceRecognition(*reader, gt, vocabulary, args);
  std::printf(
      "| sequence | keyframes | revisits | recall (top-1) | precision (top-1) | top-1 of another "
      "place (> %gx) | query ms |\n|---|---|---|---|---|---|---|\n",
      args.near_factor);
  std::printf("| %s | %zu | %d | %d/%d | %d/%d | %d/%d | %.2f |\n", reader->Name().c_str(),
              c.keyframes, c.revisits, c.found, c.revisits, c.correct, c.answered, c.other_place,
              c.answered, c.query_ms.empty() ? 0.0 : dropd::stats::Median(c.query_ms));
  return 0;
}
