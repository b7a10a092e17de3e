#pragma once

// Relocalisation of a lost frame: the place-recognition index proposes keyframes, each is verified
// geometrically against the frame (PnP RANSAC, optimisation, guided matching), and the first one
// that yields enough inliers gives the frame its pose and map matches. Called by the tracker with
// the map lock held.

#include "dropd/slam/place_recognizer.h"
#include "dropd/slam/place_verifier.h"

namespace dropd::slam {

struct RelocalizerOptions {
  int max_candidates = 10;
  int neighbourhood_keyframes = 10;  // covisibles whose points are used for guided matching
  PlaceVerifierOptions verify;  // min_final_inliers should be high (50): a wrong relocalisation
                                // corrupts the map, a missed one only delays recovery

  RelocalizerOptions() { verify.min_final_inliers = 50; }
  void Check() const;
};

class Relocalizer {
 public:
  Relocalizer(const RelocalizerOptions& options, PlaceRecognizer* recognizer,
              const PinholeCamera& camera, const ImageBounds& bounds, const ScalePyramid& pyramid,
              const MatcherOptions& matcher_options, const PoseOptimizerOptions& pose_options,
              const DepthNoiseModel& depth_noise, bool depth_is_sensor);

  bool Relocalize(Frame& frame);
  int attempts() const { return attempts_; }
  int successes() const { return successes_; }

 private:
  RelocalizerOptions options_;
  PlaceRecognizer* recognizer_;
  PlaceVerifier verifier_;
  int attempts_ = 0;
  int successes_ = 0;
};

}  // namespace dropd::slam
