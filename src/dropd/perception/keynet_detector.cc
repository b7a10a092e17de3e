#include "dropd/perception/keynet_detector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <tuple>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keypoint_pyramid.h"

namespace dropd::perception {
namespace {

// How close scale_factor must be to 1.2^m to count as that power.
constexpr double kPowerTolerance = 1e-6;
// The network's 5x5 kernels and 3 internal levels need at least this many pixels per side.
constexpr int kMinNetworkSide = 8;

int ChainStep(double scale_factor) {
  const double m = std::log(scale_factor) / std::log(KeyNetModel::kInternalScaleFactor);
  const long rounded = std::lround(m);
  if (rounded < 1) return 0;
  return std::abs(std::pow(KeyNetModel::kInternalScaleFactor, static_cast<double>(rounded)) -
                  scale_factor) < kPowerTolerance
             ? static_cast<int>(rounded)
             : 0;
}

std::filesystem::path ResolveModel(const std::filesystem::path& configured) {
  if (!configured.empty()) return configured;
  const auto found = FindModel(kKeyNetModel);
  if (!found) {
    throw ModelError(kKeyNetModel,
                     "not found: set DROPD_MODELS to the folder holding keynet/ "
                     "or give keypoints.model_path");
  }
  return *found;
}

}  // namespace

void KeyNetDetector::Options::Check() const {
  const std::string k = "keypoints.keynet.";
  CheckIntRange(k + "num_levels", num_levels, 1, kMaxPyramidLevels);
  if (!(scale_factor > 1.0)) throw ConfigError(k + "scale_factor", "must be > 1");
  if (nms_size < 1 || nms_size % 2 == 0 || nms_size > kMaxNmsSize) {
    throw ConfigError(k + "nms_size", "must be odd, in [1, " + std::to_string(kMaxNmsSize) + "]");
  }
  if (border_px < 0) throw ConfigError(k + "border_px", "must be >= 0");
  if (!std::isfinite(score_threshold)) throw ConfigError(k + "score_threshold", "must be finite");
  if (!(min_score_above_flat >= 0.0f) || !std::isfinite(min_score_above_flat)) {
    throw ConfigError(k + "min_score_above_flat", "must be finite and >= 0");
  }
  if (!(level_budget_exponent >= 0.0))
    throw ConfigError(k + "level_budget_exponent", "must be >= 0");
  CheckThreadCount(k + "num_threads", num_threads, 1);
  if (!(base_scale >= 1.0)) throw ConfigError(k + "base_scale", "must be >= 1");
  if (!(score_scale >= 1.0 && score_scale <= kMaxScoreScale)) {
    throw ConfigError(k + "score_scale", "must be in [1, " +
                                             std::to_string(static_cast<int>(kMaxScoreScale)) +
                                             "], got " + std::to_string(score_scale));
  }
  refinement.Check();
  selection.Check();
}

KeyNetDetector::KeyNetDetector(const Options& options)
    : options_(options), refiner_(options.refinement) {
  options_.Check();
  KeyNetModel::Options model_options;
  model_options.num_threads = options_.num_threads;
  model_options.isa = options_.isa;
  model_options.winograd = options_.winograd;
  model_ = KeyNetModel::Load(ResolveModel(options_.model_path), model_options);
  chain_step_ = ChainStep(options_.scale_factor);
}

bool KeyNetDetector::LevelUsable(cv::Size size) const {
  const int side = std::min(size.width, size.height);
  return side >= kMinNetworkSide && side > 2 * options_.border_px;
}

void KeyNetDetector::SharedLevels(const LevelVisitor& visit) const {
  // chain_[j] = PyrDown^j(chain_[0]) with factor 1.2. A level needs the features of chain images
  // j..j+2, so a ring of three slots (by j mod 3) holds every feature map still needed.
  std::array<int, kFeatureSlots> slot_owner;
  slot_owner.fill(-1);
  const auto feature = [&](int j) -> const KeyNetTensor& {
    const std::size_t slot = static_cast<std::size_t>(j % kFeatureSlots);
    if (slot_owner[slot] != j) {
      model_->Features(chain_[static_cast<std::size_t>(j)], &feature_ring_[slot], &workspace_);
      slot_owner[slot] = j;
    }
    return feature_ring_[slot];
  };
  std::size_t depth = 1;
  for (int k = 0; k < options_.num_levels; ++k) {
    const int j = k * chain_step_;
    bool deep_enough = true;
    while (static_cast<int>(depth) <= j + 2 && deep_enough) {
      const cv::Mat last = chain_[depth - 1];  // header: emplace_back may move the vector
      deep_enough = std::min(last.rows, last.cols) >= kMinNetworkSide;
      if (!deep_enough) break;
      if (chain_.size() <= depth) chain_.emplace_back();
      KeyNetModel::PyrDown(last, &chain_[depth], &workspace_.blurred);
      ++depth;
    }
    if (!deep_enough || !LevelUsable(chain_[static_cast<std::size_t>(j)].size())) break;
    const KeyNetTensor& f0 = feature(j);
    const KeyNetTensor& f1 = feature(j + 1);
    const KeyNetTensor& f2 = feature(j + 2);
    visit(k, chain_[static_cast<std::size_t>(j)],
          model_->ScoreFromFeatures(f0, f1, f2, &workspace_),
          network_scale() * std::pow(options_.scale_factor, k));
  }
}

void KeyNetDetector::IndependentLevels(const LevelVisitor& visit) const {
  // chain_[k] is pyramid level k, each a PyrDown of the previous by scale_factor.
  for (int k = 0; k < options_.num_levels; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (k > 0) {
      if (KeyNetModel::PyrDownSize(chain_[i - 1].size(), options_.scale_factor).area() == 0) break;
      if (chain_.size() <= i) chain_.emplace_back();
      KeyNetModel::PyrDown(chain_[i - 1], &chain_[i], &workspace_.blurred, options_.scale_factor);
    }
    if (!LevelUsable(chain_[i].size())) break;
    visit(k, chain_[i], model_->ScoreMap(chain_[i], &workspace_),
          network_scale() * std::pow(options_.scale_factor, k));
  }
}

void KeyNetDetector::FloatBase(const cv::Mat& gray, double scale, cv::Mat* resized, cv::Mat* out) {
  if (scale == 1.0) {
    gray.convertTo(*out, CV_32F, 1.0 / 255.0);
    return;
  }
  cv::resize(gray, *resized, LevelSize(gray.size(), scale), 0.0, 0.0, cv::INTER_AREA);
  resized->convertTo(*out, CV_32F, 1.0 / 255.0);
}

void KeyNetDetector::ForEachLevel(const cv::Mat& gray, const LevelVisitor& visit) const {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InputError("", "Key.Net detection needs a non-empty CV_8UC1 image");
  }
  if (chain_.empty()) chain_.emplace_back();
  FloatBase(gray, network_scale(), &base_, &chain_[0]);
  if (chain_step_ > 0) {
    SharedLevels(visit);
  } else {
    IndependentLevels(visit);
  }
}

KeyNetDetector::Pyramid KeyNetDetector::ComputePyramid(const cv::Mat& gray) const {
  Pyramid pyramid;
  ForEachLevel(gray, [&](int, const cv::Mat& image, const cv::Mat& score, double scale) {
    pyramid.images.push_back(image.clone());
    pyramid.scores.push_back(score.clone());
    pyramid.scales.push_back(scale);
  });
  return pyramid;
}

std::vector<cv::KeyPoint> KeyNetDetector::Candidates(const cv::Mat& score, int level, double scale,
                                                     cv::Size full_size) const {
  cv::Mat local_max = local_max_.Get(score.size());
  cv::dilate(
      score, local_max,
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(options_.nms_size, options_.nms_size)));
  std::vector<cv::KeyPoint> out;
  // On a coarse map the border must keep the full-resolution ORB patch inside the full-resolution
  // level (the refinement keeps it there too).
  const int b = coarse() ? static_cast<int>(std::ceil(options_.border_px / options_.score_scale))
                         : options_.border_px;
  const float threshold =
      std::max(options_.score_threshold, model_->FlatResponse() + options_.min_score_above_flat);
  const int edge = coarse() ? std::max(b, 1) : b;  // the parabola reads both neighbours
  for (int y = edge; y < score.rows - edge; ++y) {
    const float* s = score.ptr<float>(y);
    const float* m = local_max.ptr<float>(y);
    for (int x = edge; x < score.cols - edge; ++x) {
      if (s[x] > threshold && s[x] >= m[x]) {
        cv::Point2f at(static_cast<float>(x), static_cast<float>(y));
        if (coarse()) {  // a coarse pixel spans several fine ones: place the peak between pixels
          at.x += KeypointRefiner::ParabolaVertex(s[x - 1], s[x], s[x + 1]);
          at.y += KeypointRefiner::ParabolaVertex(score.ptr<float>(y - 1)[x], s[x],
                                                  score.ptr<float>(y + 1)[x]);
        }
        out.emplace_back(LevelToImage(at, score.size(), full_size),
                         static_cast<float>(kOrbPatchSize * scale), -1.0f, s[x], level);
      }
    }
  }
  return out;
}

std::vector<cv::KeyPoint> KeyNetDetector::Detect(const cv::Mat& gray, int budget) {
  std::vector<std::vector<cv::KeyPoint>> candidates;
  std::vector<cv::Mat> level_images;  // headers of chain_ entries, valid until the next frame
  ForEachLevel(gray, [&](int k, const cv::Mat& image, const cv::Mat& score, double scale) {
    // Keypoints carry their full-resolution level's scale; the coarse map only finds them.
    const double keypoint_scale = scale / options_.score_scale;
    candidates.push_back(Candidates(score, k, keypoint_scale, gray.size()));
    level_images.push_back(image);
  });
  if (budget <= 0 || candidates.empty()) return {};
  const std::vector<int> quotas =
      LevelQuotas(budget, static_cast<int>(candidates.size()), options_.scale_factor,
                  options_.level_budget_exponent);
  std::vector<cv::KeyPoint> keypoints =
      SelectAcrossLevels(candidates, quotas, gray.size(), options_.selection);
  if (coarse()) {
    FineLevels(gray, candidates.size());
    RefineOnFineLevels(gray.size(), &keypoints);
    OrientOnLevels(fine_levels_, gray.size(), &keypoints);
  } else {
    OrientOnLevels(level_images, gray.size(), &keypoints);
  }
  return keypoints;
}

void KeyNetDetector::FineLevels(const cv::Mat& gray, std::size_t count) const {
  fine_levels_.resize(count);
  FloatBase(gray, options_.base_scale, &fine_base_, &fine_levels_[0]);
  for (std::size_t k = 1; k < count; ++k) {
    KeyNetModel::PyrDown(fine_levels_[k - 1], &fine_levels_[k], &workspace_.blurred,
                         options_.scale_factor);
  }
}

void KeyNetDetector::RefineOnFineLevels(cv::Size image_size,
                                        std::vector<cv::KeyPoint>* keypoints) const {
  // Strongest first, so that of two keypoints refined onto the same level pixel the stronger stays.
  std::stable_sort(
      keypoints->begin(), keypoints->end(),
      [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  const float border = static_cast<float>(options_.border_px);
  const auto inside = [&](const cv::Point2f& p, cv::Size size) {
    return p.x >= border && p.y >= border && p.x <= static_cast<float>(size.width - 1) - border &&
           p.y <= static_cast<float>(size.height - 1) - border;
  };
  std::set<std::tuple<int, int, int>> taken;  // (octave, level x, level y)
  std::vector<cv::KeyPoint> kept;
  kept.reserve(keypoints->size());
  for (cv::KeyPoint kp : *keypoints) {
    const cv::Mat& level = fine_levels_[static_cast<std::size_t>(kp.octave)];
    const cv::Point2f start = ImageToLevel(kp.pt, image_size, level.size());
    cv::Point2f refined = refiner_.Refine(level, start);
    if (!inside(refined, level.size())) refined = start;
    if (!taken
             .emplace(kp.octave, static_cast<int>(std::lround(refined.x)),
                      static_cast<int>(std::lround(refined.y)))
             .second) {
      continue;
    }
    kp.pt = LevelToImage(refined, level.size(), image_size);
    kept.push_back(kp);
  }
  *keypoints = std::move(kept);
}

}  // namespace dropd::perception
