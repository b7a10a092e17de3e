# Layer 'eval': trajectory metrics (ATE, RPE), their alignment and plots. Add new metric sources
# (e.g. depth_metrics.cc) to EVAL_SOURCES.
set(EVAL_SOURCES
  ate.cc
  depth_metrics.cc
  place_recognition_eval.cc
  rgbd_odometry_baseline.cc
  rpe.cc
  svg_plot.cc
  trajectory_alignment.cc
  umeyama.cc)

dropd_add_layer(eval
  SOURCES
    ${EVAL_SOURCES}
  DEPS
    dropd::core
    dropd::io
    dropd::perception
    dropd::slam
    opencv_rgbd)
