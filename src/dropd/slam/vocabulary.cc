#include "dropd/slam/vocabulary.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/slam/binary_reader.h"
#include "dropd/slam/binary_writer.h"
#include "dropd/slam/checksummed_file.h"
#include "dropd/slam/nearest_descriptor.h"

namespace dropd::slam {
namespace {

constexpr std::string_view kMagic = "DROPDVOC";
constexpr int kMaxBranching = 255;
constexpr int kMaxLevels = 10;
// Bytes of one node in the file: descriptor, first child, number of children, word.
constexpr std::size_t kNodeBytes = 32 + sizeof(uint32_t) + sizeof(uint16_t) + sizeof(WordId);

// Calls on_shared(weight in a, weight in b) for each word both sorted vectors hold: one linear
// merge of the two arrays.
template <typename OnShared>
void ForEachSharedWord(const BowVector& a, const BowVector& b, OnShared on_shared) {
  auto ia = a.begin();
  auto ib = b.begin();
  while (ia != a.end() && ib != b.end()) {
    if (ia->first < ib->first) {
      ++ia;
    } else if (ib->first < ia->first) {
      ++ib;
    } else {
      on_shared(ia->second, ib->second);
      ++ia;
      ++ib;
    }
  }
}

}  // namespace

void VocabularyOptions::Check() const {
  if (branching < 2 || branching > kMaxBranching) {
    throw ConfigError("vocabulary.branching",
                      "must be in [2, 255], got " + std::to_string(branching));
  }
  if (levels < 1 || levels > kMaxLevels) {
    throw ConfigError("vocabulary.levels", "must be in [1, 10], got " + std::to_string(levels));
  }
  if (max_iterations < 1) throw ConfigError("vocabulary.max_iterations", "must be >= 1");
}

double BowScore(const BowVector& a, const BowVector& b) {
  double score = 0.0;
  ForEachSharedWord(a, b, [&](double wa, double wb) { score += std::min(wa, wb); });
  return std::clamp(score, 0.0, 1.0);
}

int CommonWords(const BowVector& a, const BowVector& b) {
  int common = 0;
  ForEachSharedWord(a, b, [&](double, double) { ++common; });
  return common;
}

bool Vocabulary::Index() {
  // The layout must be breadth first: node i's children start where the previous inner node's
  // end, which makes the structure a tree with every non-root node reached exactly once.
  const std::size_t n = node_descriptors_.size();
  if (n == 0 || first_child_.size() != n || num_children_.size() != n || node_words_.size() != n) {
    return false;
  }
  node_depths_.assign(n, 0);
  std::size_t next_child = 1;
  std::size_t num_leaves = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t count = num_children_[i];
    if (count == 0) {
      ++num_leaves;
      continue;
    }
    if (count > static_cast<std::size_t>(branching_) || first_child_[i] != next_child ||
        next_child + count > n || node_words_[i] != kNoWord || node_depths_[i] >= levels_) {
      return false;
    }
    for (std::size_t c = next_child; c < next_child + count; ++c)
      node_depths_[c] = node_depths_[i] + 1;
    next_child += count;
  }
  if (next_child != n) return false;
  word_nodes_.assign(num_leaves, kNoWord);
  for (std::size_t i = 0; i < n; ++i) {
    if (num_children_[i] != 0) continue;
    const WordId w = node_words_[i];
    if (w >= num_leaves || word_nodes_[w] != kNoWord) return false;
    word_nodes_[w] = static_cast<NodeId>(i);
  }
  return true;
}

void Vocabulary::ComputeIdf(const std::vector<std::vector<Descriptor>>& documents) {
  num_documents_ = documents.size();
  std::vector<uint32_t> document_frequency(NumWords(), 0);
  std::vector<std::size_t> last_document(NumWords(), documents.size());
  for (std::size_t d = 0; d < documents.size(); ++d) {
    for (const Descriptor& descriptor : documents[d]) {
      const WordId w = Quantize(descriptor);
      if (last_document[w] == d) continue;
      last_document[w] = d;
      ++document_frequency[w];
    }
  }
  idf_.resize(NumWords());
  const auto total = static_cast<double>(documents.size());
  for (std::size_t w = 0; w < idf_.size(); ++w) {
    // Every leaf holds training descriptors, so n_w >= 1; the guard only protects log().
    idf_[w] = std::log(total / std::max<uint32_t>(document_frequency[w], 1));
  }
}

WordId Vocabulary::Quantize(const Descriptor& descriptor, int node_depth, NodeId* node) const {
  DROPD_ASSERT(!empty(), "quantising with an empty vocabulary");
  NodeId current = 0;
  int depth = 0;
  NodeId at_depth = 0;
  while (num_children_[current] != 0) {
    const uint32_t first = first_child_[current];
    current = first + static_cast<uint32_t>(NearestDescriptor(descriptor, &node_descriptors_[first],
                                                              num_children_[current]));
    if (++depth <= node_depth) at_depth = current;
  }
  if (node != nullptr) *node = at_depth;
  return node_words_[current];
}

BowVector Vocabulary::Transform(const std::vector<Descriptor>& descriptors) const {
  BowVector bow;
  Transform(descriptors, 0, &bow, nullptr);
  return bow;
}

void Vocabulary::Transform(const std::vector<Descriptor>& descriptors, int levels_up,
                           BowVector* bow, FeatureVector* features) const {
  DROPD_ASSERT(bow != nullptr, "Transform needs a BowVector");
  bow->clear();
  if (features != nullptr) features->clear();
  if (empty() || descriptors.empty()) return;
  const int node_depth = features != nullptr ? std::max(0, levels_ - std::max(levels_up, 0)) : -1;
  std::vector<WordId> words(descriptors.size());
  std::vector<std::pair<NodeId, int>> nodes;
  if (features != nullptr) nodes.resize(descriptors.size());
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    NodeId node = 0;
    words[i] = Quantize(descriptors[i], node_depth, &node);
    if (features != nullptr) nodes[i] = {node, static_cast<int>(i)};
  }
  // tf-idf: count * idf; the 1/n of the term frequency cancels in the L1 normalisation.
  std::sort(words.begin(), words.end());
  double total = 0.0;
  for (std::size_t i = 0; i < words.size();) {
    std::size_t j = i;
    while (j < words.size() && words[j] == words[i]) ++j;
    const double weight = static_cast<double>(j - i) * idf_[words[i]];
    if (weight > 0.0) {  // a word found in every training image carries no information
      bow->emplace_back(words[i], weight);
      total += weight;
    }
    i = j;
  }
  for (auto& [word, weight] : *bow) weight /= total;
  if (features == nullptr) return;
  std::sort(nodes.begin(), nodes.end());
  for (const auto& [node, index] : nodes) {
    if (features->empty() || features->back().first != node)
      features->emplace_back(node, std::vector<int>{});
    features->back().second.push_back(index);
  }
}

void Vocabulary::Save(const std::filesystem::path& path) const {
  BinaryWriter out;
  out.Put(static_cast<uint32_t>(branching_));
  out.Put(static_cast<uint32_t>(levels_));
  out.Put(static_cast<uint64_t>(num_documents_));
  out.Put(static_cast<uint64_t>(NumNodes()));
  out.Put(static_cast<uint64_t>(NumWords()));
  for (std::size_t i = 0; i < NumNodes(); ++i) {
    out.PutDescriptor(node_descriptors_[i]);
    out.Put(first_child_[i]);
    out.Put(num_children_[i]);
    out.Put(node_words_[i]);
  }
  for (double idf : idf_) out.Put(idf);
  WriteChecksummedFile(path, kMagic, kFormatVersion, out.data());
}

Vocabulary Vocabulary::Load(const std::filesystem::path& path) {
  const std::string payload = ReadChecksummedFile(path, kMagic, kFormatVersion, "vocabulary");
  BinaryReader in(payload, path.string());
  Vocabulary v;
  v.branching_ = static_cast<int>(in.Get<uint32_t>());
  v.levels_ = static_cast<int>(in.Get<uint32_t>());
  if (v.branching_ < 2 || v.branching_ > kMaxBranching || v.levels_ < 1 || v.levels_ > kMaxLevels) {
    in.Fail("invalid tree shape k=" + std::to_string(v.branching_) +
            ", L=" + std::to_string(v.levels_));
  }
  v.num_documents_ = in.Get<uint64_t>();
  const std::size_t num_nodes = in.GetCount(kNodeBytes, "node");
  const auto num_words = in.Get<uint64_t>();
  v.node_descriptors_.resize(num_nodes);
  v.first_child_.resize(num_nodes);
  v.num_children_.resize(num_nodes);
  v.node_words_.resize(num_nodes);
  for (std::size_t i = 0; i < num_nodes; ++i) {
    v.node_descriptors_[i] = in.GetDescriptor();
    v.first_child_[i] = in.Get<uint32_t>();
    v.num_children_[i] = in.Get<uint16_t>();
    v.node_words_[i] = in.Get<WordId>();
  }
  if (!v.Index() || v.NumWords() != num_words) in.Fail("the vocabulary tree is malformed");
  if (in.remaining() != num_words * sizeof(double)) in.Fail("word weights do not match the words");
  v.idf_.resize(num_words);
  for (double& idf : v.idf_) {
    idf = in.Get<double>();
    if (!std::isfinite(idf) || idf < 0.0) in.Fail("invalid word weight");
  }
  return v;
}

bool Vocabulary::operator==(const Vocabulary& other) const {
  return branching_ == other.branching_ && levels_ == other.levels_ &&
         num_documents_ == other.num_documents_ && node_descriptors_ == other.node_descriptors_ &&
         first_child_ == other.first_child_ && num_children_ == other.num_children_ &&
         node_words_ == other.node_words_ && idf_ == other.idf_;
}

}  // namespace dropd::slam
