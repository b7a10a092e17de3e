#pragma once

// The inner loop of vocabulary training and quantisation: the nearest of a few candidate
// descriptors under the Hamming distance. Built for the x86-64 baseline, __builtin_popcountll is a
// library call; this kernel is compiled twice (with and without the POPCNT instruction) and the
// loader picks the version the CPU supports, which makes it several times faster on any x86-64
// CPU since 2008 without raising the project's baseline.

#include "dropd/slam/descriptor.h"

namespace dropd::slam {

// Index in [0, n) of the candidate nearest to `d` (the first one on ties); n >= 1. Its distance
// goes to `distance` when not null.
int NearestDescriptor(const Descriptor& d, const Descriptor* candidates, int n,
                      int* distance = nullptr);

}  // namespace dropd::slam
