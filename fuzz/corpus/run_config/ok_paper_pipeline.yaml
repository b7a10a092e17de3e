camera: {preset: tum_fr1}
dataset: {max_difference: 0.02, offset: -0.02}
depth: {model: fastdepth, d_max: 10.0}
keypoints: {detector: keynet, budget: 1000}
segmentation: {model: yolo}
masking: {dynamic_classes: [person], dilation_radius_px: 15}
slam:
  depth_scale:
    mode: map_consistent
