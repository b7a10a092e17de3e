#pragma once

// A 256-bit binary (ORB) descriptor packed in four 64-bit words, so the Hamming distance is four
// popcounts. Matching, map point descriptors and the place-recognition vocabulary all use it.

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace dropd::slam {

struct Descriptor {
  std::array<uint64_t, 4> words{};

  bool operator==(const Descriptor& other) const { return words == other.words; }
  bool Bit(int i) const { return (words[i >> 6] >> (i & 63)) & 1u; }
  void SetBit(int i) { words[i >> 6] |= (uint64_t{1} << (i & 63)); }
};

inline int HammingDistance(const Descriptor& a, const Descriptor& b) {
  return __builtin_popcountll(a.words[0] ^ b.words[0]) + __builtin_popcountll(a.words[1] ^ b.words[1]) +
         __builtin_popcountll(a.words[2] ^ b.words[2]) + __builtin_popcountll(a.words[3] ^ b.words[3]);
}

// Rows of an N x 32 CV_8UC1 matrix (OpenCV's ORB layout) to descriptors, and back.
std::vector<Descriptor> DescriptorsFromMat(const cv::Mat& mat);
cv::Mat DescriptorsToMat(const std::vector<Descriptor>& descriptors);

// The descriptor with the least median distance to all others (the "most distinctive" one used to
// represent a map point observed many times). Requires a non-empty input.
Descriptor MedoidDescriptor(const std::vector<Descriptor>& descriptors);

}  // namespace dropd::slam
