#include "dropd/slam/vocabulary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "binary_file_test_util.h"
#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/slam/binary_writer.h"
#include "dropd/slam/checksummed_file.h"
#include "synthetic_features.h"

namespace dropd::slam {
namespace {

using ::testing::HasSubstr;

using testing::Flip;
using testing::RandomDescriptor;

// Documents made of noisy copies of a fixed set of prototype descriptors ("landmarks").
struct Corpus {
  std::vector<Descriptor> prototypes;
  std::vector<std::vector<Descriptor>> documents;
};

Corpus MakeCorpus(int prototypes, int documents, int per_document, int flips, uint32_t seed) {
  std::mt19937 rng(seed);
  Corpus corpus;
  for (int i = 0; i < prototypes; ++i) corpus.prototypes.push_back(RandomDescriptor(rng));
  for (int d = 0; d < documents; ++d) {
    std::vector<Descriptor> doc;
    for (int i = 0; i < per_document; ++i) {
      doc.push_back(Flip(corpus.prototypes[rng() % prototypes], flips, rng));
    }
    corpus.documents.push_back(doc);
  }
  return corpus;
}

VocabularyOptions SmallTree(int k, int levels) {
  VocabularyOptions o;
  o.branching = k;
  o.levels = levels;
  return o;
}

TEST(VocabularyTest, TreeHasTheRequestedShapeAndQuantisesNoisyCopiesAlike) {
  const Corpus corpus = MakeCorpus(200, 30, 100, 4, 1);
  const Vocabulary v = Vocabulary::Train(corpus.documents, SmallTree(10, 3));
  EXPECT_EQ(v.branching(), 10);
  EXPECT_EQ(v.levels(), 3);
  EXPECT_GT(v.NumWords(), 150u);  // the 200 prototypes must be told apart
  EXPECT_LE(v.NumWords(), 1000u);
  EXPECT_EQ(v.NumTrainingDocuments(), 30u);
  for (WordId w = 0; w < v.NumWords(); ++w) {
    ASSERT_LE(v.NodeDepth(v.WordNode(w)), 3);
    ASSERT_GE(v.NodeDepth(v.WordNode(w)), 1);
  }
  std::mt19937 rng(99);
  int same = 0;
  int trials = 0;
  for (const Descriptor& p : corpus.prototypes) {
    for (int t = 0; t < 5; ++t, ++trials) same += v.Quantize(Flip(p, 4, rng)) == v.Quantize(p);
  }
  EXPECT_GT(same, 0.95 * trials);
}

TEST(VocabularyTest, TrainingIsDeterministicForASeed) {
  const Corpus corpus = MakeCorpus(300, 20, 200, 6, 2);
  const Vocabulary a = Vocabulary::Train(corpus.documents, SmallTree(8, 4));
  const Vocabulary b = Vocabulary::Train(corpus.documents, SmallTree(8, 4));
  EXPECT_TRUE(a == b);
  VocabularyOptions other = SmallTree(8, 4);
  other.seed = 1234;
  EXPECT_FALSE(a == Vocabulary::Train(corpus.documents, other));
}

TEST(VocabularyTest, IdfWeightsAndTfIdfVectorsHaveKnownValues) {
  std::mt19937 rng(3);
  const Descriptor a = RandomDescriptor(rng), b = RandomDescriptor(rng), c = RandomDescriptor(rng),
                   d = RandomDescriptor(rng);
  // k = 4 with four distinct descriptors: each becomes a word. A is in every image.
  const Vocabulary v = Vocabulary::Train({{a, b}, {a, c}, {a, d}, {a, a}}, SmallTree(4, 1));
  ASSERT_EQ(v.NumWords(), 4u);
  std::set<WordId> words{v.Quantize(a), v.Quantize(b), v.Quantize(c), v.Quantize(d)};
  EXPECT_EQ(words.size(), 4u);
  EXPECT_NEAR(v.WordWeight(v.Quantize(a)), 0.0, 1e-12);
  EXPECT_NEAR(v.WordWeight(v.Quantize(b)), std::log(4.0), 1e-12);
  // A carries no information and is dropped; B twice and C once give weights 2/3 and 1/3.
  const BowVector bow = v.Transform({a, b, b, c});
  ASSERT_EQ(bow.size(), 2u);
  std::map<WordId, double> by_word(bow.begin(), bow.end());
  EXPECT_NEAR(by_word[v.Quantize(b)], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(by_word[v.Quantize(c)], 1.0 / 3.0, 1e-12);
}

TEST(VocabularyTest, ScoreIsOneMinusHalfTheL1Distance) {
  const BowVector a{{1, 0.5}, {2, 0.5}};
  const BowVector b{{2, 0.25}, {3, 0.75}};
  EXPECT_NEAR(BowScore(a, b), 0.25, 1e-12);
  EXPECT_NEAR(BowScore(b, a), 0.25, 1e-12);
  EXPECT_NEAR(BowScore(a, a), 1.0, 1e-12);
  EXPECT_EQ(BowScore(a, BowVector{{7, 1.0}}), 0.0);
  EXPECT_EQ(BowScore(a, BowVector{}), 0.0);
  EXPECT_EQ(CommonWords(a, b), 1);
}

TEST(VocabularyTest, TransformIsSortedNormalisedAndSeparatesPlaces) {
  const Corpus corpus = MakeCorpus(2000, 40, 300, 6, 4);
  const Vocabulary v = Vocabulary::Train(corpus.documents, SmallTree(10, 4));
  std::mt19937 rng(5);
  std::vector<Descriptor> place, same_place, other_place;
  for (int i = 0; i < 300; ++i) {
    const Descriptor& p = corpus.prototypes[i];
    place.push_back(Flip(p, 6, rng));
    same_place.push_back(Flip(p, 6, rng));
    other_place.push_back(Flip(corpus.prototypes[1000 + i], 6, rng));
  }
  const BowVector bow = v.Transform(place);
  double sum = 0.0;
  for (std::size_t i = 0; i < bow.size(); ++i) {
    sum += bow[i].second;
    if (i > 0) {
      ASSERT_LT(bow[i - 1].first, bow[i].first);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // Random 256-bit descriptors are the hardest case for a tree (real ORB descriptors cluster):
  // about half of the mass of two noisy views of a place still lands in the same words.
  EXPECT_GT(BowScore(bow, v.Transform(same_place)), 0.4);
  EXPECT_LT(BowScore(bow, v.Transform(other_place)), 0.05);
}

TEST(VocabularyTest, FeatureVectorGroupsDescriptorsByNodeAboveTheLeaves) {
  const Corpus corpus = MakeCorpus(500, 20, 200, 4, 6);
  const Vocabulary v = Vocabulary::Train(corpus.documents, SmallTree(6, 4));
  const std::vector<Descriptor>& image = corpus.documents[0];
  BowVector bow;
  FeatureVector features;
  v.Transform(image, 2, &bow, &features);
  std::vector<int> seen(image.size(), 0);
  for (std::size_t n = 0; n < features.size(); ++n) {
    if (n > 0) {
      ASSERT_LT(features[n - 1].first, features[n].first);
    }
    const auto& [node, indices] = features[n];
    for (int i : indices) {
      ++seen[i];
      NodeId at_depth = 0;
      const WordId word = v.Quantize(image[i], 2, &at_depth);
      EXPECT_EQ(at_depth, node);
      // Depth 4 - 2 unless the leaf is shallower.
      EXPECT_EQ(v.NodeDepth(node), std::min(2, v.NodeDepth(v.WordNode(word))));
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  v.Transform(image, 0, &bow, &features);  // levels_up 0: the nodes are the words' leaves
  for (const auto& [node, indices] : features) {
    for (int i : indices) EXPECT_EQ(node, v.WordNode(v.Quantize(image[i])));
  }
}

TEST(VocabularyTest, EmptyVocabularyGivesEmptyVectors) {
  const Vocabulary v;
  EXPECT_TRUE(v.empty());
  std::mt19937 rng(7);
  EXPECT_TRUE(v.Transform({RandomDescriptor(rng)}).empty());
  EXPECT_THROW(Vocabulary::Train({{}, {}}, VocabularyOptions{}), InputError);
  VocabularyOptions bad;
  bad.branching = 1;
  EXPECT_THROW(bad.Check(), ConfigError);
}

class VocabularyFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir();
    path_ = dir_ / "vocabulary.dvoc";
    vocabulary_ = Vocabulary::Train(MakeCorpus(400, 20, 150, 4, 8).documents, SmallTree(5, 3));
    vocabulary_.Save(path_);
    bytes_ = testing::ReadBytes(path_);
  }
  void ExpectLoadFails(const std::string& bytes, const std::string& message) {
    const auto damaged = dir_ / "damaged.dvoc";
    testing::WriteBytes(damaged, bytes);
    try {
      Vocabulary::Load(damaged);
      ADD_FAILURE() << "loaded a damaged file, expected: " << message;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
      EXPECT_THAT(e.what(), HasSubstr(damaged.string()));
    }
  }
  std::filesystem::path dir_;
  std::filesystem::path path_;
  Vocabulary vocabulary_;
  std::string bytes_;
};

TEST_F(VocabularyFileTest, RoundTripIsExact) {
  const Vocabulary loaded = Vocabulary::Load(path_);
  EXPECT_TRUE(loaded == vocabulary_);
  std::mt19937 rng(9);
  std::vector<Descriptor> image;
  for (int i = 0; i < 100; ++i) image.push_back(RandomDescriptor(rng));
  EXPECT_EQ(loaded.Transform(image), vocabulary_.Transform(image));
}

TEST_F(VocabularyFileTest, TruncatedFilesAreRejected) {
  for (std::size_t length :
       {std::size_t{0}, std::size_t{5}, std::size_t{8}, kChecksummedHeaderSize - 1,
        kChecksummedHeaderSize, bytes_.size() / 2, bytes_.size() - 1}) {
    SCOPED_TRACE(length);
    ExpectLoadFails(bytes_.substr(0, length), length < 8 ? "not a DropD vocabulary" : "truncated");
  }
  ExpectLoadFails(bytes_ + "x", "trailing bytes");
}

TEST_F(VocabularyFileTest, FlippedBytesFailTheChecksum) {
  for (std::size_t offset : {kChecksummedHeaderSize, kChecksummedHeaderSize + 40, bytes_.size() / 2,
                             bytes_.size() - 5, bytes_.size() - 1}) {
    SCOPED_TRACE(offset);
    std::string damaged = bytes_;
    damaged[offset] = static_cast<char>(damaged[offset] ^ 0x10);
    ExpectLoadFails(damaged, "checksum mismatch");
  }
}

TEST_F(VocabularyFileTest, OtherVersionsAndKindsAreRejected) {
  std::string other_version = bytes_;
  other_version[kMagicSize] = static_cast<char>(Vocabulary::kFormatVersion + 1);
  ExpectLoadFails(other_version, "format version 2, this build reads version 1");
  std::string map_file = bytes_;
  map_file.replace(0, kMagicSize, "DROPDMAP");
  ExpectLoadFails(map_file, "not a DropD vocabulary file");
  EXPECT_THROW(Vocabulary::Load(dir_ / "missing.dvoc"), InputError);
}

TEST_F(VocabularyFileTest, MalformedTreeWithValidChecksumIsRejected) {
  BinaryWriter payload;
  for (uint32_t v : {5u, 3u}) payload.Put(v);  // k, L
  payload.Put(uint64_t{1});                    // documents
  payload.Put(uint64_t{2});                    // nodes
  payload.Put(uint64_t{1});                    // words
  for (int node = 0; node < 2; ++node) {
    payload.PutDescriptor(Descriptor{});
    payload.Put(uint32_t{7});  // first child out of range
    payload.Put(uint16_t{1});
    payload.Put(Vocabulary::kNoWord);
  }
  payload.Put(0.5);
  const auto path = dir_ / "malformed.dvoc";
  WriteChecksummedFile(path, "DROPDVOC", Vocabulary::kFormatVersion, payload.data());
  try {
    Vocabulary::Load(path);
    ADD_FAILURE() << "loaded a malformed tree";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("malformed"));
  }
}

}  // namespace
}  // namespace dropd::slam
