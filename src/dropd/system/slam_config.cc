#include "dropd/system/slam_config.h"

#include "dropd/slam/depth_prior_preset.h"

#include <string>

namespace dropd {
namespace {

void ReadTracking(const YamlReader& y, slam::TrackerOptions* t) {
  const std::string p = "slam.tracking.";
  y.Read(p + "min_init_points", &t->min_init_points);
  y.Read(p + "pose_depth_residuals", &t->pose_depth_residuals);
  y.Read(p + "motion_radius_factor", &t->motion_radius_factor);
  y.Read(p + "min_motion_matches", &t->min_motion_matches);
  y.Read(p + "min_motion_inliers", &t->min_motion_inliers);
  y.Read(p + "min_reference_matches", &t->min_reference_matches);
  y.Read(p + "min_reference_inliers", &t->min_reference_inliers);
  y.Read(p + "local_map_radius_factor", &t->local_map_radius_factor);
  y.Read(p + "max_local_keyframes", &t->max_local_keyframes);
  y.Read(p + "local_keyframe_neighbors", &t->local_keyframe_neighbors);
  y.Read(p + "local_map_min_view_cos", &t->local_map_min_view_cos);
  y.Read(p + "min_inliers_ok", &t->min_inliers_ok);
  y.Read(p + "min_inliers_weak", &t->min_inliers_weak);
  y.Read(p + "max_frames_between_keyframes", &t->max_frames_between_keyframes);
  y.Read(p + "min_frames_between_keyframes", &t->min_frames_between_keyframes);
  y.Read(p + "keyframe_tracked_ratio", &t->keyframe_tracked_ratio);
  y.Read(p + "keyframe_tracked_ratio_predicted", &t->keyframe_tracked_ratio_predicted);
  y.Read(p + "keyframe_baseline_ratio_predicted", &t->keyframe_baseline_ratio_predicted);
  y.Read(p + "close_depth", &t->close_depth);
  y.Read(p + "close_depth_on_raw", &t->close_depth_on_raw);
  y.Read(p + "close_tracked_min", &t->close_tracked_min);
  y.Read(p + "close_untracked_min", &t->close_untracked_min);
  y.Read(p + "keyframe_min_inliers", &t->keyframe_min_inliers);
  y.Read(p + "new_points_min", &t->new_points_min);
  y.Read(p + "new_points_max_depth", &t->new_points_max_depth);
  const std::string q = "slam.pose_optimizer.";
  y.Read(q + "rounds", &t->pose.rounds);
  y.Read(q + "iterations_per_round", &t->pose.iterations_per_round);
  y.Read(q + "chi2_2d", &t->pose.chi2_2d);
  y.Read(q + "chi2_3d", &t->pose.chi2_3d);
  y.Read(q + "depth_scale_log_sigma", &t->pose.depth_scale_log_sigma);
  const std::string d = "slam.depth_scale.";
  std::string mode;
  if (y.Read(d + "mode", &mode)) t->depth_scale.mode = slam::ParseDepthScaleMode(mode);
  y.Read(d + "global_factor", &t->depth_scale.global_factor);
  y.Read(d + "min_samples", &t->depth_scale.min_samples);
  y.Read(d + "mad_threshold", &t->depth_scale.mad_threshold);
  y.Read(d + "max_change", &t->depth_scale.max_change);
  y.Read(d + "smoothing", &t->depth_scale.smoothing);
  y.Read(d + "follow_after_travel", &t->depth_scale.follow_after_travel);
  y.Read(d + "follow_from_start_relative_sigma", &t->depth_scale.follow_from_start_relative_sigma);
}

void ReadMapping(const YamlReader& y, slam::LocalMapperOptions* m) {
  const std::string p = "slam.mapping.";
  y.Read(p + "covisibility_min_shared", &m->covisibility_min_shared);
  y.Read(p + "triangulation", &m->triangulation);
  y.Read(p + "triangulation_neighbors", &m->triangulation_neighbors);
  y.Read(p + "min_baseline_ratio", &m->min_baseline_ratio);
  y.Read(p + "min_parallax_cos", &m->min_parallax_cos);
  y.Read(p + "chi2_2d", &m->chi2_2d);
  y.Read(p + "scale_consistency", &m->scale_consistency);
  y.Read(p + "fuse_neighbors", &m->fuse_neighbors);
  y.Read(p + "fuse_second_neighbors", &m->fuse_second_neighbors);
  y.Read(p + "fuse_radius_px", &m->fuse_radius_px);
  y.Read(p + "cull_min_found_ratio", &m->cull_min_found_ratio);
  y.Read(p + "cull_min_observation_score", &m->cull_min_observation_score);
  y.Read(p + "cull_keyframe_span", &m->cull_keyframe_span);
  y.Read(p + "keyframe_culling", &m->keyframe_culling);
  y.Read(p + "redundant_ratio", &m->redundant_ratio);
  y.Read(p + "redundant_min_observers", &m->redundant_min_observers);
  y.Read(p + "redundant_min_observers_predicted", &m->redundant_min_observers_predicted);
  y.Read(p + "redundant_max_depth", &m->redundant_max_depth);
  y.Read(p + "local_ba", &m->local_ba);
  const std::string b = "slam.local_ba.";
  y.Read(b + "max_local_keyframes", &m->ba.max_local_keyframes);
  y.Read(b + "iterations_first", &m->ba.iterations_first);
  y.Read(b + "iterations_second", &m->ba.iterations_second);
  y.Read(b + "chi2_2d", &m->ba.chi2_2d);
  y.Read(b + "chi2_3d", &m->ba.chi2_3d);
  y.Read(b + "use_depth_priors", &m->ba.use_depth_priors);
  y.Read(b + "num_threads", &m->ba.num_threads);
}

void ReadMatcher(const YamlReader& y, slam::MatcherOptions* m) {
  const std::string p = "slam.matcher.";
  y.Read(p + "max_distance", &m->max_distance);
  y.Read(p + "max_distance_strict", &m->max_distance_strict);
  y.Read(p + "ratio_unguided", &m->ratio_unguided);
  y.Read(p + "ratio_projection", &m->ratio_projection);
  y.Read(p + "check_orientation", &m->check_orientation);
  y.Read(p + "orientation_bins", &m->orientation_bins);
  y.Read(p + "projection_radius_px", &m->projection_radius_px);
  y.Read(p + "local_map_radius_px", &m->local_map_radius_px);
  y.Read(p + "local_map_radius_oblique_px", &m->local_map_radius_oblique_px);
  y.Read(p + "oblique_view_cos", &m->oblique_view_cos);
  y.Read(p + "epipolar_chi2", &m->epipolar_chi2);
}

void ReadDepthNoise(const YamlReader& y, slam::DepthNoiseOptions* n,
                    slam::DepthReliabilityOptions* r, const std::optional<std::string>& preset) {
  std::string name;
  if (y.Read("slam.depth_prior", &name) && !preset) slam::ApplyDepthPriorPreset(name, n, r);
  if (preset) slam::ApplyDepthPriorPreset(*preset, n, r);
  const std::string p = "slam.depth_noise.";
  y.Read(p + "sensor_quadratic", &n->sensor_quadratic);
  y.Read(p + "sensor_min_sigma", &n->sensor_min_sigma);
  // An explicit width replaces the one the depth model declares.
  if (y.Read(p + "predicted_relative", &n->predicted_relative)) {
    n->predicted_relative_from_model = false;
  }
  y.Read(p + "predicted_relative_from_model", &n->predicted_relative_from_model);
  y.Read(p + "predicted_min_sigma", &n->predicted_min_sigma);
  if (y.Read(p + "weighting", &name)) n->weighting = slam::ParseDepthWeighting(name);
  y.Read(p + "orbslam_bf", &n->orbslam_bf);
  y.Read(p + "orbslam_th_depth", &n->orbslam_th_depth);
  if (y.Read(p + "loss", &name)) n->loss = slam::ParseDepthPriorLoss(name);
  y.Read(p + "cauchy_scale", &n->cauchy_scale);
  y.Read(p + "chi2_1d", &n->chi2_1d);
  y.Read(p + "predicted_correlation", &n->predicted_correlation);
  y.Read(p + "sensor_correlation", &n->sensor_correlation);
  y.Read(p + "predicted_evidence_gain", &n->predicted_evidence_gain);
  y.Read(p + "sensor_evidence_gain", &n->sensor_evidence_gain);
  y.Read(p + "point_uncertainty_in_tracking", &n->point_uncertainty_in_tracking);
  const std::string q = "slam.depth_reliability.";
  y.Read(q + "enabled", &r->enabled);
  y.Read(q + "grid_cols", &r->grid_cols);
  y.Read(q + "grid_rows", &r->grid_rows);
  y.Read(q + "min_point_observations", &r->min_point_observations);
  y.Read(q + "min_samples", &r->min_samples);
  y.Read(q + "region_prior_samples", &r->region_prior_samples);
  y.Read(q + "temporal_smoothing", &r->temporal_smoothing);
  y.Read(q + "min_factor", &r->min_factor);
  y.Read(q + "max_factor", &r->max_factor);
}

void ReadMotionCheck(const YamlReader& y, slam::MotionConsistencyOptions* m) {
  const std::string p = "slam.motion_check.";
  y.Read(p + "enabled", &m->enabled);
  y.Read(p + "ransac_iterations", &m->ransac_iterations);
  y.Read(p + "ransac_threshold_px", &m->ransac_threshold_px);
  y.Read(p + "inconsistent_px", &m->inconsistent_px);
  y.Read(p + "weight_cap", &m->weight_cap);
  y.Read(p + "cell_px", &m->cell_px);
  y.Read(p + "min_cell_votes", &m->min_cell_votes);
  y.Read(p + "cell_inconsistent_ratio", &m->cell_inconsistent_ratio);
  y.Read(p + "min_static_support", &m->min_static_support);
  y.Read(p + "max_flagged_fraction", &m->max_flagged_fraction);
  y.Read(p + "cull_strikes", &m->cull_strikes);
  y.Read(p + "region_depth_ratio", &m->region_depth_ratio);
  y.Read(p + "region_memory_frames", &m->region_memory_frames);
  y.Read(p + "min_verified_frames", &m->min_verified_frames);
  y.Read(p + "age_weight_cap", &m->age_weight_cap);
  y.Read(p + "min_mode_ratio", &m->min_mode_ratio);
  y.Read(p + "cell_score_cap", &m->cell_score_cap);
  y.Read(p + "prior_margin", &m->prior_margin);
  y.Read(p + "init.frames", &m->init.frames);
  y.Read(p + "init.min_matches", &m->init.min_matches);
  y.Read(p + "init.cell_score_cap", &m->init.cell_score_cap);
  y.Read(p + "init.min_static_support", &m->init.min_static_support);
  y.Read(p + "init.rival_ratio", &m->init.rival_ratio);
}

void ReadStaticInstances(const YamlReader& y, slam::StaticInstanceOptions* s) {
  const std::string p = "slam.static_instances.";
  y.Read(p + "enabled", &s->enabled);
  y.Read(p + "match_radius_px", &s->match_radius_px);
  y.Read(p + "max_hamming", &s->max_hamming);
  y.Read(p + "window_frames", &s->window_frames);
  y.Read(p + "min_track_frames", &s->min_track_frames);
  y.Read(p + "consistent_px", &s->consistent_px);
  y.Read(p + "depth_ratio", &s->depth_ratio);
  y.Read(p + "min_votes", &s->min_votes);
  y.Read(p + "min_static_share", &s->min_static_share);
  y.Read(p + "min_static_frames", &s->min_static_frames);
  y.Read(p + "release_margin", &s->release_margin);
}

void ReadFrameRefinement(const YamlReader& y, slam::FrameRefinementOptions* f) {
  const std::string p = "slam.frame_refinement.";
  y.Read(p + "enabled", &f->enabled);
  y.Read(p + "delay_keyframes", &f->delay_keyframes);
  y.Read(p + "max_pending_frames", &f->max_pending_frames);
  y.Read(p + "use_depth", &f->use_depth);
  y.Read(p + "min_inlier_ratio", &f->min_inlier_ratio);
  y.Read(p + "max_shift_m", &f->max_shift_m);
  y.Read(p + "min_point_observations", &f->min_point_observations);
  y.Read(p + "min_mature_matches", &f->min_mature_matches);
  y.Read(p + "final_pass_frames", &f->final_pass_frames);
}

void ReadScaleAnchor(const YamlReader& y, slam::ScaleAnchorOptions* a) {
  const std::string p = "slam.scale_anchor.";
  y.Read(p + "enabled", &a->enabled);
  y.Read(p + "min_samples_per_keyframe", &a->min_samples_per_keyframe);
  y.Read(p + "min_keyframes", &a->min_keyframes);
  y.Read(p + "min_correction", &a->min_correction);
  y.Read(p + "max_correction", &a->max_correction);
}

void ReadPlaceRecognition(const YamlReader& y, slam::SystemOptions* s) {
  y.Read("slam.relocalisation", &s->relocalisation);
  y.Read("slam.relocaliser.max_candidates", &s->relocaliser.max_candidates);
  y.Read("slam.relocaliser.neighbourhood_keyframes", &s->relocaliser.neighbourhood_keyframes);
  y.Read("slam.relocaliser.min_final_inliers", &s->relocaliser.verify.min_final_inliers);
  auto& l = s->loop;
  y.Read("slam.loop.enabled", &l.enabled);
  y.Read("slam.loop.min_keyframes_in_map", &l.min_keyframes_in_map);
  y.Read("slam.loop.min_keyframes_since_last_loop", &l.min_keyframes_since_last_loop);
  y.Read("slam.loop.consistency_required", &l.consistency_required);
  y.Read("slam.loop.max_candidates_verified", &l.max_candidates_verified);
  y.Read("slam.loop.fuse_radius_px", &l.fuse_radius_px);
  y.Read("slam.loop.global_ba", &l.global_ba);
  y.Read("slam.loop.global_ba_iterations", &l.global_bundle_adjustment.iterations);
  y.Read("slam.loop.verify.min_matches", &l.verify.min_matches);
  y.Read("slam.loop.verify.ransac_iterations", &l.verify.ransac_iterations);
  y.Read("slam.loop.verify.ransac_reprojection_px", &l.verify.ransac_reprojection_px);
  y.Read("slam.loop.verify.min_ransac_inliers", &l.verify.min_ransac_inliers);
  y.Read("slam.loop.verify.min_final_inliers", &l.verify.min_final_inliers);
  y.Read("slam.loop.essential_graph.min_covisibility_weight", &l.essential_graph.min_covisibility_weight);
  y.Read("slam.loop.essential_graph.max_iterations", &l.essential_graph.max_iterations);
  auto& p = s->place_recognition;
  y.Read("slam.place_recognition.min_common_words_ratio", &p.min_common_words_ratio);
  y.Read("slam.place_recognition.group_size", &p.group_size);
  y.Read("slam.place_recognition.group_score_ratio", &p.group_score_ratio);
  auto& v = s->vocabulary;
  std::string path;
  if (y.Read("slam.vocabulary.path", &path)) v.explicit_path = path;
  if (y.Read("slam.vocabulary.cache_dir", &path)) v.cache_dir = path;
  y.Read("slam.vocabulary.branching", &v.vocabulary.branching);
  y.Read("slam.vocabulary.levels", &v.vocabulary.levels);
  y.Read("slam.vocabulary.synthetic_images", &v.synthetic_images);
  y.Read("slam.load_map", &s->load_map);
  y.Read("slam.localization_only", &s->localization_only);
}

}  // namespace

void ReadSlamOptions(const YamlReader& yaml, slam::SystemOptions* options,
                     const std::optional<std::string>& depth_prior_preset) {
  yaml.Read("slam.threaded", &options->threaded);
  int capacity = static_cast<int>(options->keyframe_queue_capacity);
  if (yaml.Read("slam.keyframe_queue_capacity", &capacity)) {
    if (capacity < 1) throw ConfigError("slam.keyframe_queue_capacity", "must be >= 1");
    options->keyframe_queue_capacity = static_cast<std::size_t>(capacity);
  }
  yaml.Read("slam.background_niceness", &options->background_niceness);
  yaml.Read("slam.pyramid_scale_factor", &options->pyramid_scale_factor);
  yaml.Read("slam.pyramid_levels", &options->pyramid_levels);
  yaml.Read("slam.grid_cell_px", &options->grid_cell_px);
  ReadTracking(yaml, &options->tracking);
  ReadMapping(yaml, &options->mapping);
  ReadMatcher(yaml, &options->matcher);
  ReadDepthNoise(yaml, &options->depth_noise, &options->tracking.depth_reliability,
                 depth_prior_preset);
  ReadPlaceRecognition(yaml, options);
  ReadMotionCheck(yaml, &options->tracking.motion_check);
  ReadStaticInstances(yaml, &options->static_instances);
  ReadFrameRefinement(yaml, &options->tracking.frame_refinement);
  ReadScaleAnchor(yaml, &options->scale_anchor);
  yaml.Read("slam.tracking.new_map_after_lost_frames", &options->tracking.new_map_after_lost_frames);
  options->Check();
}

}  // namespace dropd
