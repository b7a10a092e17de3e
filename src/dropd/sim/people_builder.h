#pragma once

// Dresses and adds walking people to a Scene: clothing, skin and hair textures sized to each
// limb's circumference (so patterns wrap without seams), an instance id with COCO class person.

#include <cstdint>
#include <random>

#include "dropd/sim/scene.h"
#include "dropd/sim/walking_person.h"

namespace dropd::sim {

inline constexpr int kCocoPerson = 0;

// Throws ConfigError if `instance_id` is 0 or already used.
void AddDressedPerson(Scene* scene, std::uint16_t instance_id, const WalkPath& path,
                      const WalkingPerson::Options& options, std::mt19937* rng);

}  // namespace dropd::sim
