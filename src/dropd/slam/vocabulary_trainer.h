#pragma once

// Collects training documents for a Vocabulary: one document per image, the 256-bit ORB
// descriptors of its keypoints computed with OpenCV's ORB (the descriptor DropD pairs with every
// keypoint, so the words match what tracking produces). Images can come one by one, from a
// sequence (TUM folder, image folder, video) or as ready-made descriptors.

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <string>
#include <vector>

#include "dropd/slam/vocabulary.h"

namespace dropd::slam {

struct VocabularyTrainerOptions {
  int features_per_image = 1000;
  double scale_factor = 1.2;  // ORB pyramid, as the keypoint front end
  int pyramid_levels = 8;
  int fast_threshold = 20;

  void Check() const;  // ConfigError "vocabulary.trainer.<key>"
};

class VocabularyTrainer {
 public:
  explicit VocabularyTrainer(const VocabularyTrainerOptions& options = {});

  // Adds one document from a grey or BGR image; returns its number of descriptors (0 for an
  // empty image or one without corners, which adds nothing).
  std::size_t AddImage(const cv::Mat& image);
  void AddDescriptors(std::vector<Descriptor> document);
  // Up to `max_images` frames (0 = all), evenly spaced, of whatever io::OpenSequence opens: a TUM
  // RGB-D folder, a folder of images or a video. Returns the number of images used; frames that
  // fail to decode are skipped with a warning. Throws InputError if the source cannot be opened.
  std::size_t AddSequence(const std::string& source, std::size_t max_images);

  std::size_t NumDocuments() const { return documents_.size(); }
  std::size_t NumDescriptors() const;
  const std::vector<std::vector<Descriptor>>& documents() const { return documents_; }

  Vocabulary Train(const VocabularyOptions& options) const {
    return Vocabulary::Train(documents_, options);
  }

 private:
  VocabularyTrainerOptions options_;
  cv::Ptr<cv::ORB> orb_;
  std::vector<std::vector<Descriptor>> documents_;
};

}  // namespace dropd::slam
