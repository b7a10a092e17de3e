#pragma once

// The bag-of-words place-recognition index: an inverted file word -> keyframes containing it, so a
// query only looks at keyframes that share words with it instead of scoring the whole map. Queries
// follow ORB-SLAM's published scheme: keyframes sharing words with the query (minus those excluded,
// e.g. its covisible neighbours) are kept if they share at least min_common_words_ratio of the best
// count of shared words; their BoW score is accumulated over their covisibility group (a true
// revisit is seen by several neighbouring keyframes, a chance match by one); only the best
// keyframe of groups above group_score_ratio x the best group survive.
//
// Each keyframe's BowVector / FeatureVector is computed once (on Add or first request) and kept
// here, shared with matchers through Words().
//
// Thread safety: the database has its own mutex (local mapping adds while loop closing queries).
// Add / Erase / Words only read the keyframe's immutable features. The Detect* queries also read
// the covisibility graph, so their callers hold Map::mutex(); the database never takes the map
// lock, so the lock order is always map -> database.

#include <memory>
#include <mutex>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "dropd/slam/place_recognizer.h"
#include "dropd/slam/vocabulary.h"

namespace dropd::slam {

struct KeyFrameDatabaseOptions {
  int feature_levels_up = 3;            // FeatureVector nodes this many levels above the leaves
  double min_common_words_ratio = 0.8;  // of the best candidate's shared-word count
  int group_size = 10;                  // best covisibles that form a candidate's group
  double group_score_ratio = 0.75;      // groups kept above this share of the best group score

  void Check() const;  // ConfigError "slam.place_recognition.<key>"
};

struct KeyFrameWords {
  BowVector bow;
  FeatureVector features;
};

struct PlaceCandidate {
  KeyFrame* keyframe = nullptr;  // the best-scoring keyframe of its group
  double score = 0.0;            // BowScore(query, keyframe)
  double group_score = 0.0;      // accumulated over the group; candidates are sorted by it
  int common_words = 0;
};

class KeyFrameDatabase : public PlaceRecognizer {
 public:
  // `vocabulary` must outlive the database.
  explicit KeyFrameDatabase(const Vocabulary* vocabulary,
                            const KeyFrameDatabaseOptions& options = {});

  void Add(KeyFrame* keyframe) override;
  void Erase(KeyFrame* keyframe) override;
  void Clear();
  std::size_t size() const;
  const Vocabulary& vocabulary() const { return *vocabulary_; }

  // The keyframe's words, computed on first use.
  std::shared_ptr<const KeyFrameWords> Words(const KeyFrame* keyframe);

  // Loop candidates of an indexed or not-yet-indexed keyframe, best group first. Keyframes
  // scoring below `min_score`, the query itself and `excluded` are never returned. Map lock held.
  std::vector<PlaceCandidate> DetectLoopCandidates(KeyFrame* query, double min_score,
                                                   const std::vector<KeyFrame*>& excluded);
  // Candidates for relocalising a frame with these words, best group first. Map lock held.
  std::vector<PlaceCandidate> DetectRelocalisationCandidates(const BowVector& frame_bow);

  // PlaceRecognizer: excludes the query's covisible keyframes and, as ORB-SLAM, requires the
  // score the query reaches with its least similar covisible keyframe.
  std::vector<KeyFrame*> LoopCandidates(KeyFrame* query) override;
  std::vector<KeyFrame*> RelocalisationCandidates(const Frame& frame) override;

 private:
  struct Match {
    int common_words = 0;
    double score = -1.0;  // < 0: not scored (too few common words)
  };
  using MatchMap = std::unordered_map<KeyFrame*, Match>;

  std::shared_ptr<const KeyFrameWords> Compute(const KeyFrame* keyframe) const;
  // Requires mutex_. Keyframes sharing words with `bow`, scored when they share enough.
  MatchMap ScoreSharingKeyFrames(const BowVector& bow, const KeyFrame* query,
                                 const std::vector<KeyFrame*>& excluded) const;
  std::vector<PlaceCandidate> GroupCandidates(const MatchMap& matches, double min_score) const;

  const Vocabulary* vocabulary_;
  KeyFrameDatabaseOptions options_;
  mutable std::mutex mutex_;
  std::vector<std::vector<KeyFrame*>> inverted_;  // word -> indexed keyframes, guarded by mutex_
  std::unordered_map<const KeyFrame*, std::shared_ptr<const KeyFrameWords>> words_;
  std::unordered_set<const KeyFrame*> indexed_;  // keyframes present in inverted_
};

}  // namespace dropd::slam
