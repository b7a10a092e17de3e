#pragma once

// Recall and precision of bag-of-words loop candidates (slam::KeyFrameDatabase::LoopCandidates) on
// a sequence with ground truth, through the real vocabulary and database, no hand-fed candidate.
// Every `every`-th frame becomes a keyframe (ORB descriptors); keyframes within `window` of each
// other are covisible and so excluded from each other's queries, as a map links them before any
// loop is closed. A query is a revisit when an earlier non-covisible keyframe was within
// `max_distance` metres and `max_angle_deg` degrees of it; the top candidate is correct when it
// is such a keyframe. Used by bench/place_recognition_bench and the photo-scene test.

#include <vector>

#include "dropd/io/sequence_reader.h"
#include "dropd/io/trajectory.h"
#include "dropd/slam/vocabulary.h"

namespace dropd::eval {

struct PlaceRecognitionEvalOptions {
  int every = 10;               // frames between keyframes
  int window = 5;               // covisible keyframes on each side
  double max_distance = 0.5;    // m: same place within this ...
  double max_angle_deg = 30.0;  // ... and this
  // Top-1 candidates beyond this many times both bounds count as "another place" (nearer ones
  // still overlap largely and would often be covisible in a real map).
  double near_factor = 3.0;
  bool verbose = false;  // log every query's top candidate
};

struct PlaceRecognitionCounts {
  std::size_t keyframes = 0;
  int revisits = 0;
  int found = 0;        // revisits whose top candidate is the same place
  int answered = 0;     // queries with any candidate
  int correct = 0;      // answered queries whose top candidate is the same place
  int other_place = 0;  // answered queries whose top candidate is far from the same place
  std::vector<double> query_ms;
};

// `reader` must be able to seek; frames without a ground-truth pose within 50 ms are skipped.
PlaceRecognitionCounts EvaluatePlaceRecognition(io::SequenceReader& reader,
                                                const io::Trajectory& gt,
                                                const slam::Vocabulary& vocabulary,
                                                const PlaceRecognitionEvalOptions& options);

}  // namespace dropd::eval
