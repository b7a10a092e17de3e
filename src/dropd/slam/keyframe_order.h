#pragma once

// Orders keyframes by id. Containers keyed by KeyFrame* use it so that iteration order, and with
// it every floating-point sum and tie-break, is the same from run to run (pointer order is not).

namespace dropd::slam {

class KeyFrame;

struct KeyFrameIdLess {
  bool operator()(const KeyFrame* a, const KeyFrame* b) const;
};

}  // namespace dropd::slam
