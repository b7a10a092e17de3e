#include "dropd/system/perception_config.h"

#include <algorithm>
#include <vector>

#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"

namespace dropd {
namespace {

void ReadNormalization(const YamlReader& y, perception::ImageNormalization* n) {
  y.Read("depth.normalization.rgb", &n->rgb);
  y.Read("depth.normalization.scale", &n->scale);
  std::vector<double> values;
  for (const char* name : {"mean", "std"}) {
    const std::string key = std::string("depth.normalization.") + name;
    if (!y.Read(key, &values)) continue;
    if (values.size() != 3) throw ConfigError(key, "expected 3 numbers, one per channel");
    std::copy(values.begin(), values.end(), (name[0] == 'm' ? n->mean : n->std).begin());
  }
}

void ReadDepth(const YamlReader& y, RunConfig* c) {
  auto& d = c->depth;
  y.Read("depth.model", &d.model);
  y.Read("depth.preset", &d.preset);
  y.Read("depth.models_root", &d.models_root);
  y.Read("depth.backend.device", &d.device);
  y.Read("depth.backend.num_threads", &d.num_threads);
  y.Read("depth.backend.simplify_graph", &d.simplify_graph);
  y.Read("depth.scaling", &d.scaling.strategy);
  y.Read("depth.global_scale", &d.scaling.global_scale);
  y.Read("depth.min_oracle_pixels", &d.scaling.min_oracle_pixels);
  y.Read("depth.simulated_preset", &c->simulated_preset);
  int seed = static_cast<int>(c->simulated_seed);
  if (y.Read("depth.simulated_seed", &seed)) c->simulated_seed = static_cast<uint64_t>(seed);
  if (y.Has("depth.d_min") || y.Has("depth.d_max") || y.Has("depth.range_mode")) {
    perception::DepthRangeOptions range = d.range.value_or(perception::DepthRangeOptions{});
    y.Read("depth.d_min", &range.d_min);
    y.Read("depth.d_max", &range.d_max);
    y.Read("depth.range_mode", &range.mode);
    d.range = range;
  }
  auto& n = d.network;
  y.Read("depth.resize_mode", &n.resize_mode);
  y.Read("depth.input_width", &n.input_width);
  y.Read("depth.input_height", &n.input_height);
  y.Read("depth.short_side", &n.short_side);
  y.Read("depth.size_multiple", &n.size_multiple);
  y.Read("depth.layout", &n.layout);
  y.Read("depth.output_index", &n.output_index);
  y.Read("depth.output_units", &n.output_units);
  y.Read("depth.inverse_factor", &n.inverse_factor);
  y.Read("depth.min_valid_weight", &n.min_valid_weight);
  ReadNormalization(y, &n.normalization);
}

void ReadKeypoints(const YamlReader& y, RunConfig* c) {
  auto& k = c->keypoints;
  y.Read("keypoints.detector", &k.detector);
  y.Read("keypoints.budget", &k.budget);
  std::string model;
  if (y.Read("keypoints.model_path", &model)) k.model_path = model;
  y.Read("keypoints.keynet.num_levels", &k.keynet.num_levels);
  y.Read("keypoints.keynet.scale_factor", &k.keynet.scale_factor);
  y.Read("keypoints.keynet.nms_size", &k.keynet.nms_size);
  y.Read("keypoints.keynet.border_px", &k.keynet.border_px);
  y.Read("keypoints.keynet.score_threshold", &k.keynet.score_threshold);
  y.Read("keypoints.keynet.winograd", &k.keynet.winograd);
  y.Read("keypoints.keynet.score_scale", &k.keynet.score_scale);
  y.Read("keypoints.keynet.num_threads", &k.keynet.num_threads);
  y.Read("keypoints.keynet.refine_radius_px", &k.keynet.refinement.search_radius_px);
  y.Read("keypoints.keynet.refine_method", &k.keynet.refinement.method);
  y.Read("keypoints.keynet.refine_block_radius_px", &k.keynet.refinement.block_radius_px);
  y.Read("keypoints.orb.num_levels", &k.orb.num_levels);
  y.Read("keypoints.orb.scale_factor", &k.orb.scale_factor);
  y.Read("keypoints.orb.fast_threshold", &k.orb.fast_threshold);
  y.Read("keypoints.orb.min_fast_threshold", &k.orb.min_fast_threshold);
  y.Read("keypoints.selection.mode", &k.selection.mode);
  // Checked at load so a bad value names its key before any model loads (flags are checked again
  // when the detector is made).
  k.Check();
}

void ReadSegmentation(const YamlReader& y, RunConfig* c) {
  auto& s = c->segmentation;
  y.Read("segmentation.model", &s.model);
  y.Read("segmentation.models_root", &s.models_root);
  y.Read("segmentation.backend.device", &s.device);
  y.Read("segmentation.backend.num_threads", &s.num_threads);
  y.Read("segmentation.backend.simplify_graph", &s.simplify_graph);
  y.Read("segmentation.input_width", &s.yolo.input_width);
  y.Read("segmentation.input_height", &s.yolo.input_height);
  y.Read("segmentation.score_threshold", &s.yolo.score_threshold);
  y.Read("segmentation.iou_threshold", &s.yolo.iou_threshold);
  y.Read("segmentation.max_detections", &s.yolo.max_detections);
  y.Read("segmentation.mask_threshold", &s.yolo.mask_threshold);
  s.selfie.probability_threshold = s.yolo.mask_threshold;
  y.Read("segmentation.class_agnostic_nms", &s.yolo.class_agnostic_nms);
  y.Read("segmentation.classes", &s.yolo.classes);
  y.Read("segmentation.box_units", &s.yolo.box_units);
  y.Read("segmentation.min_area_fraction", &s.selfie.min_area_fraction);
  auto& m = c->masking;
  y.Read("masking.dynamic_classes", &m.dynamic_classes);
  y.Read("masking.dilation_radius_px", &m.dilation_radius_px);
  y.Read("masking.min_score", &m.min_score);
  // At load time, so `dropd run` rejects a bad class name before any model is loaded.
  m.Check();
}

void ReadFrontend(const YamlReader& y, RunConfig* c) {
  auto& f = c->frontend;
  // Checked here too: --sequential would otherwise hide a bad value until the file is reused.
  if (y.Read("frontend.num_threads", &f.num_threads)) {
    CheckThreadCount("frontend.num_threads", f.num_threads, 0);
  }
  y.Read("frontend.keep_gray", &f.keep_gray);
  y.Read("frontend.keep_color", &f.keep_color);
  y.Read("frontend.keep_depth_map", &f.keep_depth_map);
  std::string interpolation;
  if (y.Read("frontend.depth_lookup", &interpolation)) {
    f.depth_lookup.interpolation = frontend::ParseDepthInterpolation(interpolation);
  }
  y.Read("frontend.max_neighbour_ratio", &f.depth_lookup.max_neighbour_ratio);
  y.Read("frontend.segmentation_every", &f.segmentation_every);
  y.Read("frontend.carried_mask_growth_px", &f.carried_mask_growth_px);
  y.Read("frontend.async_segmentation", &f.async_segmentation);
  y.Read("frontend.depth_every", &f.depth_every);
  y.Read("frontend.stagger_depth", &f.stagger_depth);
}

}  // namespace

void ReadPerceptionOptions(const YamlReader& yaml, RunConfig* config) {
  ReadDepth(yaml, config);
  ReadKeypoints(yaml, config);
  ReadSegmentation(yaml, config);
  ReadFrontend(yaml, config);
}

}  // namespace dropd
