#pragma once

// The two representations of an image in the bag of binary words (see vocabulary.h):
//  * BowVector: word id -> tf-idf weight, sorted by word id, each word once, weights summing to 1
//    (L1-normalised). Sorted vectors rather than maps: scoring is a linear merge of two arrays.
//  * FeatureVector: vocabulary node id (at a fixed level above the leaves) -> indices of the
//    image's descriptors that fall under it, sorted by node id, indices ascending. Two images are
//    matched node by node, so each descriptor is only compared with the few that quantise alike.

#include <cstdint>
#include <utility>
#include <vector>

namespace dropd::slam {

using WordId = uint32_t;
using NodeId = uint32_t;

using BowVector = std::vector<std::pair<WordId, double>>;
using FeatureVector = std::vector<std::pair<NodeId, std::vector<int>>>;

// Similarity of two L1-normalised BowVectors: 1 - |a - b|_1 / 2, which for non-negative weights is
// the sum over shared words of min(a_w, b_w). In [0, 1]; 1 for identical vectors, 0 when no word is
// shared (Galvez-Lopez & Tardos, "Bags of binary words for fast place recognition", 2012).
double BowScore(const BowVector& a, const BowVector& b);

// Number of words the two vectors share.
int CommonWords(const BowVector& a, const BowVector& b);

}  // namespace dropd::slam
