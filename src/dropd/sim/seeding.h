#pragma once

// Deterministic random streams. Every random choice in the simulator draws from a std::mt19937
// created here from (seed, stream), so a sequence depends only on its seed, and independent parts
// (textures, furniture, per-frame noise) never share a stream: changing one of them does not shift
// the random numbers of the others.

#include <cstdint>
#include <random>

namespace dropd::sim {

// SplitMix64 finaliser of a ^ golden-ratio multiple of b: a well-mixed 64-bit combination.
std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b);

// Generator for one named stream of a seed.
std::mt19937 MakeRng(std::uint64_t seed, std::uint64_t stream);

// Stream identifiers, one per independent consumer of randomness.
enum class Stream : std::uint64_t {
  kLayout = 1,
  kTextures = 2,
  kMotion = 3,
  kPeople = 4,
  kImageNoise = 5,
  kDepthScale = 6,
  kDepthFrame = 7,
  kDepthField = 8,
  kDepthHoles = 9,
  kDepthNoiseTable = 10,
  kDepthBend = 11,
};

inline std::mt19937 MakeRng(std::uint64_t seed, Stream stream) {
  return MakeRng(seed, static_cast<std::uint64_t>(stream));
}

}  // namespace dropd::sim
