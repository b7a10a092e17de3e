#pragma once

// Everything the SLAM back end can be configured with; parsed from the `slam:` block of the YAML
// config by app/config_loader and documented key by key in docs/configuration.md.

#include "dropd/slam/depth_noise_model.h"
#include "dropd/slam/keyframe_database.h"
#include "dropd/slam/local_mapper_options.h"
#include "dropd/slam/loop_closer_options.h"
#include "dropd/slam/map_scale_anchor.h"
#include "dropd/slam/matcher_options.h"
#include "dropd/slam/relocalizer.h"
#include "dropd/slam/static_instance_gate.h"
#include "dropd/slam/tracker_options.h"
#include "dropd/slam/vocabulary_cache.h"

namespace dropd::slam {

struct SystemOptions {
  // false: tracking and local mapping alternate on the caller's thread (deterministic; tests).
  bool threaded = false;
  std::size_t keyframe_queue_capacity = 4;  // back-pressure on tracking when mapping lags
  // Threaded mode: niceness of the local-mapping, loop-closing and global-BA threads (0 = as
  // the caller's, up to 19), so that on a small CPU the kernel serves the front end and tracking
  // first and the back end takes the CPU they leave (core/thread_priority.h).
  int background_niceness = 0;
  double pyramid_scale_factor = 1.2;         // must match the keypoint detector's pyramid
  int pyramid_levels = 8;
  double grid_cell_px = 16.0;                // bucket size of the keypoint search grid

  TrackerOptions tracking;
  LocalMapperOptions mapping;
  MatcherOptions matcher;
  DepthNoiseOptions depth_noise;
  // Detected instances measured static keep their features (static_instance_gate.h); the front
  // end holds the masked keypoints back when this is enabled.
  StaticInstanceOptions static_instances;
  // When the run finishes, rescale a predicted-depth map to the network's median scale.
  ScaleAnchorOptions scale_anchor;

  // Place recognition: loop closing and relocalisation share the vocabulary and the keyframe
  // database. Both off means no vocabulary is loaded or built.
  bool relocalisation = true;
  RelocalizerOptions relocaliser;
  LoopCloserOptions loop;  // loop.enabled switches loop closing
  KeyFrameDatabaseOptions place_recognition;
  VocabularyCacheOptions vocabulary;

  // Start from a saved map instead of an empty one (slam/map_serializer.h); with
  // localization_only the map is only tracked against, never changed (no keyframes, no points,
  // no mapping, no loop closing).
  std::string load_map;
  bool localization_only = false;

  bool NeedsVocabulary() const { return relocalisation || loop.enabled; }

  void Check() const;
};

}  // namespace dropd::slam
