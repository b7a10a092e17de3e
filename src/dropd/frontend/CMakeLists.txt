# Layer 'frontend': per-frame fusion of depth, keypoints and masks into static metric features.
dropd_add_layer(frontend
  SOURCES
    background_segmentation.cc
    depth_sampler.cc
    feature_visualization.cc
    frontend.cc
    instance_labeler.cc
  DEPS
    dropd::perception)
