#include "dropd/slam/nearest_descriptor.h"

namespace dropd::slam {

// target_clones dispatches through an ifunc resolver that the dynamic loader runs before any
// sanitizer runtime is initialised; ThreadSanitizer's instrumentation of it crashes at startup.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_THREAD__)
#define DROPD_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define DROPD_POPCNT_CLONES
#endif

DROPD_POPCNT_CLONES
int NearestDescriptor(const Descriptor& d, const Descriptor* candidates, int n, int* distance) {
  int best = 0;
  int best_distance = HammingDistance(d, candidates[0]);
  for (int c = 1; c < n; ++c) {
    const int dist = HammingDistance(d, candidates[c]);
    if (dist < best_distance) {
      best_distance = dist;
      best = c;
    }
  }
  if (distance != nullptr) *distance = best_distance;
  return best;
}

}  // namespace dropd::slam
