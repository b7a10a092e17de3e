#include "dropd/slam/vocabulary_trainer.h"

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include "dropd/core/errors.h"
#include "dropd/io/sequence_factory.h"

namespace dropd::slam {

void VocabularyTrainerOptions::Check() const {
  const std::string p = "vocabulary.trainer.";
  if (features_per_image < 1) throw ConfigError(p + "features_per_image", "must be >= 1");
  if (scale_factor <= 1.0) throw ConfigError(p + "scale_factor", "must be > 1");
  if (pyramid_levels < 1) throw ConfigError(p + "pyramid_levels", "must be >= 1");
  if (fast_threshold < 1) throw ConfigError(p + "fast_threshold", "must be >= 1");
}

VocabularyTrainer::VocabularyTrainer(const VocabularyTrainerOptions& options) : options_(options) {
  options_.Check();
  orb_ = cv::ORB::create(options_.features_per_image, static_cast<float>(options_.scale_factor),
                         options_.pyramid_levels);
  orb_->setFastThreshold(options_.fast_threshold);
}

std::size_t VocabularyTrainer::AddImage(const cv::Mat& image) {
  if (image.empty()) return 0;
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  if (gray.type() != CV_8UC1) throw InputError("", "vocabulary training images must be 8-bit");
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb_->detectAndCompute(gray, cv::noArray(), keypoints, descriptors);
  if (descriptors.empty()) return 0;
  documents_.push_back(DescriptorsFromMat(descriptors));
  return documents_.back().size();
}

void VocabularyTrainer::AddDescriptors(std::vector<Descriptor> document) {
  if (!document.empty()) documents_.push_back(std::move(document));
}

std::size_t VocabularyTrainer::AddSequence(const std::string& source, std::size_t max_images) {
  io::SequenceOptions sequence_options;
  sequence_options.tum.load_depth = false;
  sequence_options.tum.load_masks = false;
  const auto reader = io::OpenSequence(source, sequence_options);
  const std::size_t total = reader->NumFrames().value_or(0);
  const std::size_t wanted = max_images == 0 || total == 0 ? total : std::min(max_images, total);
  std::size_t used = 0;
  for (std::size_t i = 0; total == 0 || i < wanted; ++i) {
    // Evenly spaced frames cover the whole sequence rather than its first seconds.
    if (total > 0 && !reader->Seek(i * total / wanted)) break;
    const auto frame = reader->Next();
    if (!frame) break;
    if (!frame->ok()) {
      spdlog::warn("vocabulary: skipping frame {} of {}: {}", frame->index, source, frame->error);
      continue;
    }
    if (AddImage(frame->image) > 0) ++used;
    if (total == 0 && max_images > 0 && used >= max_images) break;
  }
  spdlog::info("vocabulary: {} images from {}", used, source);
  return used;
}

std::size_t VocabularyTrainer::NumDescriptors() const {
  std::size_t n = 0;
  for (const auto& doc : documents_) n += doc.size();
  return n;
}

}  // namespace dropd::slam
