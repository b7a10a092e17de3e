#pragma once

// A DepthEstimator that emulates a depth network (or sensor) from the exact depth of a synthetic
// sequence: it applies a DepthErrorModel to InputFrame::depth. The error of frame i depends only on
// (seed, i), so runs are reproducible and frames may be estimated in any order. The colour image goes
// to the model too (its texture-depth term); for a synthetic sequence with photo masks
// (<seq>/photo/<t>.png next to <seq>/rgb/<t>.png, SequenceWriter) that term is limited to photos.

#include <cstdint>
#include <memory>
#include <string>

#include "dropd/core/yaml_reader.h"
#include "dropd/perception/depth_estimator.h"
#include "dropd/sim/depth_error_model.h"

namespace dropd::sim {

class SimulatedDepthEstimator : public perception::DepthEstimator {
 public:
  // `name` appears in logs and reports (e.g. "simulated:dav2").
  SimulatedDepthEstimator(std::string name, const DepthErrorModel::Options& options,
                          std::uint64_t seed);

  // InputError if the frame has no ground-truth depth or its size differs from the image's, or if
  // the sequence has a photo/ folder without this frame's mask.
  cv::Mat Estimate(const io::InputFrame& frame) override;
  std::string Name() const override { return name_; }
  bool IsSensor() const override { return model_.options().sensor; }
  std::optional<double> RelativeSigma() const override {
    return DeclaredSigma(model_.options().relative_sigma);
  }

  const DepthErrorModel& model() const { return model_; }

 private:
  std::string name_;
  DepthErrorModel model_;
};

// `preset` is a DepthErrorModel preset name ("dav2", ...; empty = "dav2"). ConfigError if unknown.
// `overrides` (optional) holds depth_error.* keys applied on top of the preset.
std::unique_ptr<perception::DepthEstimator> MakeSimulatedDepthEstimator(
    const std::string& preset, std::uint64_t seed, const YamlReader* overrides = nullptr);

}  // namespace dropd::sim
