#pragma once

// Key.Net keypoints over an image pyramid (the paper uses five levels), ready for ORB description.
// Each level's Key.Net score map gives candidates by non-maximum suppression (local maxima of a
// window, above a threshold, away from the border); the budget is split over levels by area (as
// Key.Net's own extractor does), each level's share is selected (a uniform grid by default, the
// strongest with KeypointSelectionOptions::mode "strongest"), and the kept keypoints get the
// intensity-centroid orientation of their level.
//
// Cost: the network's internal 3-level pyramid uses factor 1.2. When the detector's scale factor is
// 1.2^m (1.2, 1.44, ...), pyramid level k is internal level m*k of the base image, so the learnable
// block runs once per image of a single 1.2 chain and its features are shared between levels
// (identical results, about half the work of running the network per level).
// Not thread-safe: one detector serves one thread (it keeps scratch memory between frames).

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dropd/perception/keynet_model.h"
#include "dropd/perception/keypoint_detector.h"
#include "dropd/perception/keypoint_refiner.h"
#include "dropd/perception/keypoint_selection.h"

namespace dropd::perception {

class KeyNetDetector : public KeypointDetector {
 public:
  struct Options {
    std::filesystem::path model_path;  // empty: <DROPD_MODELS>/keynet/keynet_pytorch.pth
    int num_levels = 5;                // pyramid levels (the paper's five)
    // Speed trade-off: level 0 is the image downscaled by this factor (area averaging). 1 is the
    // paper's full-resolution pyramid; 2 costs about a quarter, keypoints are then localised to
    // ~2 px and the coarsest level is 2x coarser. Keypoint sizes carry the true scale, so ORB
    // descriptors are still computed at the right level; octave 0 then means scale base_scale.
    double base_scale = 1.0;
    double scale_factor = 1.2;  // between levels; 1.2^m shares network features
    // Speed trade-off that keeps full-resolution keypoints: > 1 runs the score network on the
    // pyramid downscaled by this factor (on top of base_scale), ~score_scale^-2 of its cost. Each
    // level's candidates are the maxima of that coarse map, placed between its pixels by a
    // parabola, mapped onto the level's full-resolution image and optionally moved there to a
    // corner nearby (`refinement`, off by default), so positions, sizes, octaves, orientations and
    // ORB descriptors are those of the full-resolution level. 1 = off. What it costs:
    // docs/benchmarks.md "2026-12-18, stop 15".
    double score_scale = 1.0;
    static constexpr double kMaxScoreScale = 4.0;  // beyond, too few maxima survive
    KeypointRefiner::Options refinement;           // used when score_scale > 1
    // Side of the non-maximum suppression window, odd, level px. Key.Net score maps are smooth
    // (4 stacked 5x5 layers): 3 is needed for ~2000 maxima per 640x480 frame over 5 levels.
    // Key.Net's reference extractor uses 15 (configs/paper_*.yaml): about 1000 maxima on a fr1/xyz
    // frame, so budgets above that are not filled.
    int nms_size = 3;
    static constexpr int kMaxNmsSize = 63;  // larger windows leave a few maxima per level
    int border_px = 16;            // no keypoints this close to a level's border (ORB patch)
    float score_threshold = 0.0f;  // candidates need a score above this (Key.Net: > 0)
    // ... and this much above the network's flat-image response (KeyNetModel::FlatResponse):
    // textureless regions sit exactly on that floor, where every pixel ties as a "maximum".
    float min_score_above_flat = 1.0f;
    double level_budget_exponent = 2.0;  // level share ~ scale^-exponent (2 = by area)
    int num_threads = 1;  // convolution row stripes (the front end parallelises modules)
    ConvIsa isa = ConvIsa::kAuto;
    // Winograd F(4, 5) for the 8-channel layers on AVX-512 CPUs: same scores up to float rounding,
    // ~15% less Key.Net CPU (docs/benchmarks.md, stop 14); false = the direct kernel.
    bool winograd = true;
    KeypointSelectionOptions selection;

    void Check() const;  // ConfigError "keypoints.keynet.*"
  };

  // Loads the weights; throws ModelError / ConfigError.
  explicit KeyNetDetector(const Options& options);

  std::vector<cv::KeyPoint> Detect(const cv::Mat& gray, int budget) override;
  std::string Name() const override { return "keynet"; }

  // Score map of every pyramid level (level 0 first) and the level images they belong to
  // (CV_32FC1 in [0, 1]), for inspection and tests.
  struct Pyramid {
    std::vector<cv::Mat> images;
    std::vector<cv::Mat> scores;
    std::vector<double> scales;  // nominal scale_factor^k
  };
  Pyramid ComputePyramid(const cv::Mat& gray) const;

  const Options& options() const { return options_; }
  const KeyNetModel& model() const { return *model_; }
  // Whether levels share the network's features (scale_factor is a power of 1.2).
  bool shares_features() const { return chain_step_ > 0; }

 private:
  // visit(level, level image, score map, nominal scale) for each usable level, level 0 first; the
  // score view is valid during the call, the level image until the next frame.
  using LevelVisitor = std::function<void(int, const cv::Mat&, const cv::Mat&, double)>;
  void ForEachLevel(const cv::Mat& gray, const LevelVisitor& visit) const;
  void SharedLevels(const LevelVisitor& visit) const;
  void IndependentLevels(const LevelVisitor& visit) const;
  bool LevelUsable(cv::Size size) const;
  std::vector<cv::KeyPoint> Candidates(const cv::Mat& score, int level, double scale,
                                       cv::Size full_size) const;
  // `gray` as CV_32FC1 in [0, 1], downscaled by `scale` (area averaging, through `resized`).
  static void FloatBase(const cv::Mat& gray, double scale, cv::Mat* resized, cv::Mat* out);
  // score_scale > 1: fills fine_levels_ with the first `count` full-resolution level images
  // (CV_32FC1), level 0 at base_scale.
  void FineLevels(const cv::Mat& gray, std::size_t count) const;
  // Moves each keypoint to its refined position on fine_levels_[octave] and drops keypoints that
  // land on the same level pixel as a stronger one.
  void RefineOnFineLevels(cv::Size image_size, std::vector<cv::KeyPoint>* keypoints) const;
  double network_scale() const { return options_.base_scale * options_.score_scale; }
  bool coarse() const { return options_.score_scale > 1.0; }

  static constexpr int kFeatureSlots = KeyNetWeights::kNumInternalLevels;

  Options options_;
  std::unique_ptr<KeyNetModel> model_;
  // Reused across frames (allocation dominates otherwise); a detector is used by one thread.
  mutable std::array<KeyNetTensor, kFeatureSlots> feature_ring_;
  mutable KeyNetWorkspace workspace_;
  mutable std::vector<cv::Mat> chain_;  // level (or 1.2 chain) images, CV_32FC1
  mutable ScratchImage local_max_;
  mutable cv::Mat base_;                      // the downscaled input when base_scale > 1
  mutable std::vector<cv::Mat> fine_levels_;  // score_scale > 1: full-resolution levels
  mutable cv::Mat fine_base_;                 // ... and level 0 before conversion to float
  KeypointRefiner refiner_;
  int chain_step_ = 0;  // m with scale_factor = 1.2^m, 0 if it is not a power
};

}  // namespace dropd::perception
