#pragma once

// The JSON form of a Snapshot that the page receives in each Server-Sent Event. Arrays are flat
// (x, y, z, x, y, z, ...) and rounded to millimetres so a few thousand points stay small and the
// page can put them straight into typed arrays; the frame is a JPEG data: URL with keypoints and
// mask already drawn (frame_painter.h). Layout in docs/viewer.md.

#include <string>

#include "dropd/viewer/snapshot.h"

namespace dropd::viewer {

struct SnapshotJsonOptions {
  int max_points = 60000;  // larger maps are subsampled evenly (every k-th point)
  int jpeg_quality = 80;
};

std::string SnapshotToJson(const Snapshot& snapshot, const SnapshotJsonOptions& options);

}  // namespace dropd::viewer
