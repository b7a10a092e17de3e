#include "dropd/slam/keyframe_database.h"

#include <algorithm>
#include <limits>
#include <unordered_set>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"
#include "dropd/slam/frame.h"
#include "dropd/slam/keyframe.h"

namespace dropd::slam {

void KeyFrameDatabaseOptions::Check() const {
  const std::string p = "slam.place_recognition.";
  if (feature_levels_up < 0) throw ConfigError(p + "feature_levels_up", "must be >= 0");
  if (min_common_words_ratio < 0.0 || min_common_words_ratio > 1.0) {
    throw ConfigError(p + "min_common_words_ratio", "must be in [0, 1]");
  }
  if (group_size < 0) throw ConfigError(p + "group_size", "must be >= 0");
  if (group_score_ratio < 0.0 || group_score_ratio > 1.0) {
    throw ConfigError(p + "group_score_ratio", "must be in [0, 1]");
  }
}

KeyFrameDatabase::KeyFrameDatabase(const Vocabulary* vocabulary,
                                   const KeyFrameDatabaseOptions& options)
    : vocabulary_(vocabulary),
      options_(options),
      inverted_(vocabulary ? vocabulary->NumWords() : 0) {
  DROPD_ASSERT(vocabulary != nullptr, "the keyframe database needs a vocabulary");
  options_.Check();
}

std::shared_ptr<const KeyFrameWords> KeyFrameDatabase::Compute(const KeyFrame* keyframe) const {
  auto words = std::make_shared<KeyFrameWords>();
  vocabulary_->Transform(keyframe->features().descriptors, options_.feature_levels_up, &words->bow,
                         &words->features);
  return words;
}

std::shared_ptr<const KeyFrameWords> KeyFrameDatabase::Words(const KeyFrame* keyframe) {
  {
    std::lock_guard lock(mutex_);
    const auto it = words_.find(keyframe);
    if (it != words_.end()) return it->second;
  }
  // Transform without the lock (about a millisecond); a concurrent caller may compute the same
  // words, and the first one stored wins.
  auto words = Compute(keyframe);
  std::lock_guard lock(mutex_);
  return words_.emplace(keyframe, std::move(words)).first->second;
}

void KeyFrameDatabase::Add(KeyFrame* keyframe) {
  const auto words = Words(keyframe);
  std::lock_guard lock(mutex_);
  if (!indexed_.insert(keyframe).second) return;
  for (const auto& [word, weight] : words->bow) inverted_[word].push_back(keyframe);
}

void KeyFrameDatabase::Erase(KeyFrame* keyframe) {
  std::lock_guard lock(mutex_);
  const auto it = words_.find(keyframe);
  if (it == words_.end()) return;
  if (indexed_.count(keyframe) > 0) {
    for (const auto& [word, weight] : it->second->bow) {
      auto& list = inverted_[word];
      list.erase(std::remove(list.begin(), list.end(), keyframe), list.end());
    }
  }
  indexed_.erase(keyframe);
  words_.erase(it);
}

void KeyFrameDatabase::Clear() {
  std::lock_guard lock(mutex_);
  for (auto& list : inverted_) list.clear();
  words_.clear();
  indexed_.clear();
}

std::size_t KeyFrameDatabase::size() const {
  std::lock_guard lock(mutex_);
  return indexed_.size();
}

KeyFrameDatabase::MatchMap KeyFrameDatabase::ScoreSharingKeyFrames(
    const BowVector& bow, const KeyFrame* query, const std::vector<KeyFrame*>& excluded) const {
  const std::unordered_set<const KeyFrame*> skip(excluded.begin(), excluded.end());
  MatchMap matches;
  for (const auto& [word, weight] : bow) {
    for (KeyFrame* kf : inverted_[word]) {
      if (kf == query || kf->IsBad() || skip.count(kf) > 0) continue;
      ++matches[kf].common_words;
    }
  }
  int max_common = 0;
  for (const auto& [kf, match] : matches) max_common = std::max(max_common, match.common_words);
  const double min_common = options_.min_common_words_ratio * max_common;
  for (auto& [kf, match] : matches) {
    if (match.common_words >= min_common) match.score = BowScore(bow, words_.at(kf)->bow);
  }
  return matches;
}

std::vector<PlaceCandidate> KeyFrameDatabase::GroupCandidates(const MatchMap& matches,
                                                              double min_score) const {
  std::vector<PlaceCandidate> groups;
  double best_group = 0.0;
  for (const auto& [kf, match] : matches) {
    if (match.score < 0.0 || match.score < min_score) continue;
    PlaceCandidate group{kf, match.score, match.score, match.common_words};
    for (KeyFrame* neighbour : kf->BestCovisibles(options_.group_size)) {
      const auto it = matches.find(neighbour);
      if (it == matches.end() || it->second.score < 0.0) continue;
      group.group_score += it->second.score;
      if (it->second.score > group.score) {
        group.keyframe = neighbour;
        group.score = it->second.score;
        group.common_words = it->second.common_words;
      }
    }
    best_group = std::max(best_group, group.group_score);
    groups.push_back(group);
  }
  // Best groups first; ties by keyframe id so results do not depend on hash order.
  std::sort(groups.begin(), groups.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
    if (a.group_score != b.group_score) return a.group_score > b.group_score;
    if (a.score != b.score) return a.score > b.score;
    return a.keyframe->id() < b.keyframe->id();
  });
  std::vector<PlaceCandidate> out;
  std::unordered_set<const KeyFrame*> added;
  for (const PlaceCandidate& group : groups) {
    if (group.group_score <= options_.group_score_ratio * best_group) break;
    if (added.insert(group.keyframe).second) out.push_back(group);
  }
  return out;
}

std::vector<PlaceCandidate> KeyFrameDatabase::DetectLoopCandidates(
    KeyFrame* query, double min_score, const std::vector<KeyFrame*>& excluded) {
  const auto words = Words(query);
  std::lock_guard lock(mutex_);
  return GroupCandidates(ScoreSharingKeyFrames(words->bow, query, excluded), min_score);
}

std::vector<PlaceCandidate> KeyFrameDatabase::DetectRelocalisationCandidates(
    const BowVector& frame_bow) {
  std::lock_guard lock(mutex_);
  return GroupCandidates(ScoreSharingKeyFrames(frame_bow, nullptr, {}), 0.0);
}

std::vector<KeyFrame*> KeyFrameDatabase::LoopCandidates(KeyFrame* query) {
  const std::vector<KeyFrame*>& covisibles = query->OrderedCovisibles();
  const BowVector& bow = Words(query)->bow;
  double min_score = covisibles.empty() ? 0.0 : 1.0;
  for (KeyFrame* kf : covisibles) {
    if (!kf->IsBad()) min_score = std::min(min_score, BowScore(bow, Words(kf)->bow));
  }
  std::vector<KeyFrame*> out;
  for (const PlaceCandidate& c : DetectLoopCandidates(query, min_score, covisibles)) {
    out.push_back(c.keyframe);
  }
  return out;
}

std::vector<KeyFrame*> KeyFrameDatabase::RelocalisationCandidates(const Frame& frame) {
  if (!frame.features) return {};
  const BowVector bow = vocabulary_->Transform(frame.features->descriptors);
  std::vector<KeyFrame*> out;
  for (const PlaceCandidate& c : DetectRelocalisationCandidates(bow)) out.push_back(c.keyframe);
  return out;
}

}  // namespace dropd::slam
