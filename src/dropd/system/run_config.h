#pragma once

// Everything a `dropd run` (and the demo, benchmark and ablation runners built on it) is
// configured with, loaded from one YAML file in one place. Defaults are the paper's pipeline;
// every key is documented in docs/configuration.md, unknown keys are errors, and the loaded values
// are logged so a run's output always says what produced it.

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/eval/ate.h"
#include "dropd/frontend/frontend.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/perception/dynamic_mask_filter.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/perception_factory.h"
#include "dropd/slam/system_options.h"

namespace dropd {

struct RunConfig {
  std::string dataset;                     // a TUM folder, image folder, video or camera index
  io::SequenceOptions sequence;            // dataset.*
  std::optional<PinholeCamera> camera;     // camera.*; else the dataset's own calibration
  std::size_t start_frame = 0;             // run.start_frame
  std::size_t max_frames = 0;              // run.max_frames, 0 = all
  bool pipelined = true;                   // run.pipelined: front end of frame t+1 overlaps tracking of t
  int flush_every_frames = 100;            // run.flush_every_frames: rewrite trajectories periodically
  // run.live: frames arrive at their own pace and the pipeline drops frames instead of queueing
  // when it falls behind (a camera's situation); false processes every frame (offline).
  bool live = false;
  // run.live_rate: live replay speed of a recorded sequence as a multiple of its timestamps' rate
  // (1 = real time, 2 = twice as fast); 0 = as fast as the source delivers (a camera's own rate).
  double live_rate = 1.0;

  // depth.model may also be "simulated" or "simulated:<preset>" (the simulator's error model).
  perception::DepthEstimatorOptions depth;
  std::string simulated_preset = "dav2";
  uint64_t simulated_seed = 1;             // depth.simulated_seed
  // depth_error.* keys of the file: overrides of the simulated preset's error model, applied on top
  // of whichever preset the run ends up with (the --depth flag may change it after loading).
  std::shared_ptr<const YamlReader> depth_error_overrides;
  perception::KeypointOptions keypoints;
  // segmentation.model may also be "gt" (the sequence's rendered instance masks).
  perception::SegmenterOptions segmentation;
  perception::DynamicMaskFilterOptions masking;
  frontend::Frontend::Options frontend;
  slam::SystemOptions slam;
  eval::AteOptions eval;

  std::string source_file;  // the YAML file it came from, "" for defaults

  // `dropd run` is real time by default: mapping on its own thread (tests use --sequential).
  RunConfig() { slam.threaded = true; }
};

// Defaults, then the YAML file (if `path` is non-empty). ConfigError / InputError for bad input,
// including keys that no component reads. `depth_prior_preset` (--depth-prior) stands in for the
// file's slam.depth_prior: the preset first, the file's slam.depth_noise keys over it.
RunConfig LoadRunConfig(const std::string& path,
                        const std::optional<std::string>& depth_prior_preset = std::nullopt);

// The effective values as JSON (stored in metrics.json and the report) and as log lines.
nlohmann::json RunConfigToJson(const RunConfig& config);
void LogRunConfig(const RunConfig& config);

}  // namespace dropd
