#pragma once

// The current frame as the viewer shows it: the dynamic mask tinted red (keypoints there were
// dropped before tracking), static keypoints as circles (green with depth, yellow without) and the
// ones the motion check dropped as red crosses. Runs on an HTTP thread, never on the tracking one.

#include <opencv2/core.hpp>

#include "dropd/viewer/snapshot.h"

namespace dropd::viewer {

// BGR picture of the snapshot's frame; empty when it has no image.
cv::Mat PaintFrame(const Snapshot& snapshot);

}  // namespace dropd::viewer
