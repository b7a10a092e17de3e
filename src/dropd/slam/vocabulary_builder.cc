// Training of the vocabulary tree: hierarchical k-majority clustering, breadth first so that every
// node's children are contiguous (the layout Vocabulary walks and stores).

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <random>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/slam/nearest_descriptor.h"
#include "dropd/slam/vocabulary.h"

namespace dropd::slam {
namespace {

constexpr int kDescriptorBits = 256;
constexpr int kBitsPerWord = 64;

// Decorrelates the per-node seeds (splitmix64 finaliser) so neighbouring node ids do not draw
// similar k-means++ sequences.
uint64_t MixSeed(uint64_t seed, uint64_t node) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (node + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Through the POPCNT-enabled kernel (nearest_descriptor.h).
double Distance(const Descriptor& a, const Descriptor& b) {
  int distance = 0;
  NearestDescriptor(a, &b, 1, &distance);
  return distance;
}

// Uniform in [0, 1) from the generator's raw output: the standard distributions are
// implementation-defined, this keeps trained vocabularies identical across standard libraries.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

// Builds the tree of one Vocabulary (a friend: it fills the private arrays directly).
class VocabularyBuilder {
 public:
  VocabularyBuilder(const VocabularyOptions& options, std::vector<Descriptor> descriptors)
      : options_(options), data_(std::move(descriptors)), assignment_(data_.size()) {}

  Vocabulary Build();

 private:
  struct Range {
    NodeId node;
    std::size_t begin;
    std::size_t end;
    int depth;
  };
  struct Split {
    std::vector<Descriptor> centers;  // empty: the node is a leaf
    std::vector<std::size_t> sizes;
  };

  Split SplitRange(const Range& range);
  std::vector<Descriptor> SeedCenters(const Range& range, std::mt19937_64& rng) const;
  bool Assign(const Range& range, const std::vector<Descriptor>& centers);
  void UpdateCenters(const Range& range, std::vector<Descriptor>* centers) const;
  Split Reorder(const Range& range, const std::vector<Descriptor>& centers);

  VocabularyOptions options_;
  std::vector<Descriptor> data_;      // permuted so that every node's members are contiguous
  std::vector<uint16_t> assignment_;  // cluster of each element of the range being split
  Vocabulary vocabulary_;
};

std::vector<Descriptor> VocabularyBuilder::SeedCenters(const Range& range,
                                                       std::mt19937_64& rng) const {
  // k-means++: each next centre is drawn with probability proportional to the squared distance to
  // the nearest centre chosen so far; identical descriptors (distance 0) are never chosen twice.
  const std::size_t n = range.end - range.begin;
  std::vector<Descriptor> centers;
  std::vector<double> d2(n);
  const auto first = range.begin + std::min(n - 1, static_cast<std::size_t>(Uniform01(rng) * n));
  centers.push_back(data_[first]);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = Distance(data_[range.begin + i], centers[0]);
    d2[i] = d * d;
    total += d2[i];
  }
  while (static_cast<int>(centers.size()) < options_.branching && total > 0.0) {
    const double target = Uniform01(rng) * total;
    double cumulative = 0.0;
    std::size_t pick = n;
    for (std::size_t i = 0; i < n; ++i) {
      cumulative += d2[i];
      if (d2[i] > 0.0 && cumulative > target) {
        pick = i;
        break;
      }
    }
    if (pick == n) {  // rounding at the very end of the cumulative sum
      for (pick = n; pick-- > 0 && d2[pick] == 0.0;) {
      }
    }
    centers.push_back(data_[range.begin + pick]);
    total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = Distance(data_[range.begin + i], centers.back());
      d2[i] = std::min(d2[i], d * d);
      total += d2[i];
    }
  }
  return centers;
}

bool VocabularyBuilder::Assign(const Range& range, const std::vector<Descriptor>& centers) {
  bool changed = false;
  const int k = static_cast<int>(centers.size());
  for (std::size_t i = range.begin; i < range.end; ++i) {
    const auto best = static_cast<uint16_t>(NearestDescriptor(data_[i], centers.data(), k));
    changed |= assignment_[i] != best;
    assignment_[i] = best;
  }
  return changed;
}

void VocabularyBuilder::UpdateCenters(const Range& range, std::vector<Descriptor>* centers) const {
  // k-majority: each bit of a centre is the majority vote of its members (ties give 0); a centre
  // that lost all its members keeps its position.
  const std::size_t k = centers->size();
  std::vector<uint32_t> counts(k * kDescriptorBits, 0);
  std::vector<uint32_t> members(k, 0);
  for (std::size_t i = range.begin; i < range.end; ++i) {
    const uint16_t c = assignment_[i];
    ++members[c];
    uint32_t* row = &counts[c * kDescriptorBits];
    for (int w = 0; w < 4; ++w) {
      const uint64_t bits = data_[i].words[w];
      for (int b = 0; b < kBitsPerWord; ++b) row[w * kBitsPerWord + b] += (bits >> b) & 1u;
    }
  }
  for (std::size_t c = 0; c < k; ++c) {
    if (members[c] == 0) continue;
    Descriptor center;
    const uint32_t* row = &counts[c * kDescriptorBits];
    for (int b = 0; b < kDescriptorBits; ++b) {
      if (2 * row[b] > members[c]) center.SetBit(b);
    }
    (*centers)[c] = center;
  }
}

VocabularyBuilder::Split VocabularyBuilder::Reorder(const Range& range,
                                                    const std::vector<Descriptor>& centers) {
  // Stable counting sort of the range by cluster, dropping clusters that ended up empty.
  std::vector<std::size_t> counts(centers.size(), 0);
  for (std::size_t i = range.begin; i < range.end; ++i) ++counts[assignment_[i]];
  std::vector<std::size_t> offsets(centers.size(), 0);
  Split split;
  std::size_t offset = 0;
  for (std::size_t c = 0; c < centers.size(); ++c) {
    offsets[c] = offset;
    offset += counts[c];
    if (counts[c] == 0) continue;
    split.centers.push_back(centers[c]);
    split.sizes.push_back(counts[c]);
  }
  std::vector<Descriptor> sorted(range.end - range.begin);
  for (std::size_t i = range.begin; i < range.end; ++i)
    sorted[offsets[assignment_[i]]++] = data_[i];
  std::copy(sorted.begin(), sorted.end(), data_.begin() + static_cast<long>(range.begin));
  return split;
}

VocabularyBuilder::Split VocabularyBuilder::SplitRange(const Range& range) {
  if (range.depth >= options_.levels) return {};
  std::mt19937_64 rng(MixSeed(options_.seed, range.node));
  std::vector<Descriptor> centers = SeedCenters(range, rng);
  if (centers.size() < 2) return {};  // all members identical: nothing to split
  std::fill(assignment_.begin() + static_cast<long>(range.begin),
            assignment_.begin() + static_cast<long>(range.end), uint16_t{0});
  for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
    const bool changed = Assign(range, centers);
    if ((!changed && iteration > 0) || iteration + 1 == options_.max_iterations) break;
    UpdateCenters(range, &centers);
  }
  return Reorder(range, centers);
}

Vocabulary VocabularyBuilder::Build() {
  Vocabulary& v = vocabulary_;
  v.branching_ = options_.branching;
  v.levels_ = options_.levels;
  v.node_descriptors_.push_back(Descriptor{});  // the root has no centre of its own
  std::vector<Range> level{{0, 0, data_.size(), 0}};
  while (!level.empty()) {
    std::vector<Range> next;
    for (const Range& range : level) {
      v.first_child_.resize(v.node_descriptors_.size(), 0);
      v.num_children_.resize(v.node_descriptors_.size(), 0);
      const Split split = SplitRange(range);
      if (split.centers.empty()) continue;
      v.first_child_[range.node] = static_cast<uint32_t>(v.node_descriptors_.size());
      v.num_children_[range.node] = static_cast<uint16_t>(split.centers.size());
      std::size_t begin = range.begin;
      for (std::size_t c = 0; c < split.centers.size(); ++c) {
        const auto child = static_cast<NodeId>(v.node_descriptors_.size());
        v.node_descriptors_.push_back(split.centers[c]);
        next.push_back({child, begin, begin + split.sizes[c], range.depth + 1});
        begin += split.sizes[c];
      }
    }
    level = std::move(next);
  }
  const std::size_t n = v.node_descriptors_.size();
  v.first_child_.resize(n, 0);
  v.num_children_.resize(n, 0);
  v.node_words_.assign(n, Vocabulary::kNoWord);
  WordId words = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (v.num_children_[i] == 0) v.node_words_[i] = words++;
  }
  const bool indexed = v.Index();
  DROPD_ASSERT(indexed, "trained vocabulary tree is malformed");
  return std::move(vocabulary_);
}

Vocabulary Vocabulary::Train(const std::vector<std::vector<Descriptor>>& documents,
                             const VocabularyOptions& options) {
  options.Check();
  std::vector<Descriptor> all;
  for (const auto& doc : documents) all.insert(all.end(), doc.begin(), doc.end());
  if (all.empty()) throw InputError("", "cannot train a vocabulary without descriptors");
  Stopwatch watch;
  Vocabulary vocabulary = VocabularyBuilder(options, std::move(all)).Build();
  vocabulary.ComputeIdf(documents);
  spdlog::info("vocabulary: {} words ({} nodes, k={}, L={}) from {} images in {:.2f} s",
               vocabulary.NumWords(), vocabulary.NumNodes(), options.branching, options.levels,
               documents.size(), watch.ElapsedSeconds());
  return vocabulary;
}

}  // namespace dropd::slam
