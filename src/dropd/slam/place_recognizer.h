#pragma once

// Interface of the place-recognition index used by loop closing and relocalisation. The default
// implementation is the bag-of-binary-words keyframe database (keyframe_database.h); tests plant
// candidates through fakes. Implementations must skip keyframes that became bad.

#include <vector>

namespace dropd::slam {

class KeyFrame;
struct Frame;

class PlaceRecognizer {
 public:
  virtual ~PlaceRecognizer() = default;

  // Indexes a keyframe (after loop detection for it, so it never finds itself).
  virtual void Add(KeyFrame* keyframe) = 0;
  virtual void Erase(KeyFrame* keyframe) = 0;
  // Keyframes that may show the same place as `query`, best first, excluding its covisible
  // neighbours. Called with the map lock held.
  virtual std::vector<KeyFrame*> LoopCandidates(KeyFrame* query) = 0;
  // Keyframes that may show the place seen by a lost frame, best first. Map lock held.
  virtual std::vector<KeyFrame*> RelocalisationCandidates(const Frame& frame) = 0;
};

}  // namespace dropd::slam
