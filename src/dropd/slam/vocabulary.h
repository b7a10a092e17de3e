#pragma once

// A vocabulary tree of binary words for place recognition (loop detection, relocalisation) and for
// accelerating descriptor matching between two images. Our own implementation of the scheme of
// Galvez-Lopez & Tardos (DBoW2 paper): 256-bit ORB descriptors are clustered hierarchically with
// k-majority (k-means under the Hamming distance, with the bitwise majority as the centre),
// branching factor k over L levels; the leaves are the words, weighted by their inverse document
// frequency over the training images. An image becomes a tf-idf BowVector (and a FeatureVector,
// see bow_vector.h) by walking each descriptor down the tree to its nearest leaf: L * k Hamming
// distances per descriptor.
//
// Training is deterministic for a given seed: every node draws its k-means++ seeds from its own
// generator. Immutable after construction, so const methods are safe from any thread.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <vector>

#include "dropd/slam/bow_vector.h"
#include "dropd/slam/descriptor.h"

namespace dropd::slam {

struct VocabularyOptions {
  int branching = 10;       // k: children per node (2..255)
  int levels = 5;           // L: depth of the tree; at most k^L words
  int max_iterations = 10;  // k-majority iterations per node (stops earlier when stable)
  uint32_t seed = 1;        // of the k-means++ initialisation

  void Check() const;  // ConfigError "vocabulary.<key>"
};

class Vocabulary {
 public:
  static constexpr uint32_t kFormatVersion = 1;
  static constexpr WordId kNoWord = std::numeric_limits<WordId>::max();

  Vocabulary() = default;  // empty: no words, every transform is empty

  // One document per training image (its descriptors). Throws InputError if there is no
  // descriptor at all.
  static Vocabulary Train(const std::vector<std::vector<Descriptor>>& documents,
                          const VocabularyOptions& options);

  bool empty() const { return word_nodes_.empty(); }
  int branching() const { return branching_; }
  int levels() const { return levels_; }
  std::size_t NumWords() const { return word_nodes_.size(); }
  std::size_t NumNodes() const { return node_descriptors_.size(); }
  std::size_t NumTrainingDocuments() const { return num_documents_; }
  // Inverse document frequency log(N / n_w) of a word.
  double WordWeight(WordId word) const { return idf_[word]; }
  NodeId WordNode(WordId word) const { return word_nodes_[word]; }
  int NodeDepth(NodeId node) const { return node_depths_[node]; }

  // The leaf word of one descriptor; with `node_depth` >= 0 also the node at that depth on the
  // way (or the leaf if the path ends above it). Requires a non-empty vocabulary.
  WordId Quantize(const Descriptor& descriptor, int node_depth = -1, NodeId* node = nullptr) const;

  BowVector Transform(const std::vector<Descriptor>& descriptors) const;
  // Both vectors at once; the FeatureVector groups descriptors by their node `levels_up` levels
  // above the leaves (clamped to the root).
  void Transform(const std::vector<Descriptor>& descriptors, int levels_up, BowVector* bow,
                 FeatureVector* features) const;

  // Versioned, checksummed binary file (checksummed_file.h); Save writes atomically.
  void Save(const std::filesystem::path& path) const;
  // Throws InputError for a missing, truncated, corrupted, other-version or inconsistent file.
  static Vocabulary Load(const std::filesystem::path& path);

  bool operator==(const Vocabulary& other) const;

 private:
  friend class VocabularyBuilder;

  // Fills node_depths_ / word_nodes_ from the tree; false if the tree is malformed.
  bool Index();
  void ComputeIdf(const std::vector<std::vector<Descriptor>>& documents);

  int branching_ = 0;
  int levels_ = 0;
  std::size_t num_documents_ = 0;
  // Nodes in breadth-first order, node 0 the root; a node's children are contiguous.
  std::vector<Descriptor> node_descriptors_;
  std::vector<uint32_t> first_child_;
  std::vector<uint16_t> num_children_;  // 0 for leaves
  std::vector<WordId> node_words_;      // kNoWord for inner nodes
  std::vector<int> node_depths_;
  std::vector<NodeId> word_nodes_;
  std::vector<double> idf_;
};

}  // namespace dropd::slam
