#pragma once

// Trajectory measures the accuracy tests bound their errors by: how far the camera travelled, and
// how far off a camera frozen at its first pose would be.

#include "dropd/io/trajectory.h"

namespace dropd::testing {

// Sum of the distances between consecutive poses' camera centres.
double PathLength(const io::Trajectory& trajectory);

// Position RMSE, unaligned, of a camera that never leaves the trajectory's first pose: what an
// accuracy bound must exceed by far, or the test cannot tell tracking from standing still.
double FirstPoseFrozenAte(const io::Trajectory& trajectory);

}  // namespace dropd::testing
