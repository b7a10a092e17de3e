# TUM RGB-D freiburg3 sequences, in particular the dynamic walking_xyz / walking_rpy /
# walking_halfsphere of the paper, with FastDepth depth, Key.Net keypoints and YOLO person masks.
#   dropd run --dataset rgbd_dataset_freiburg3_walking_xyz --config configs/tum_fr3.yaml --report
# fr3 images are already undistorted by the TUM tools; the preset has no distortion.
camera:
  preset: tum_fr3
dataset:
  max_difference: 0.02
depth:
  model: fastdepth
  d_max: 10.0
keypoints:
  detector: keynet
  budget: 1000
segmentation:
  model: yolo
masking:
  dynamic_classes: [person]
  dilation_radius_px: 15
slam:
  depth_scale:
    mode: map_consistent
    smoothing: 0.0           # each frame's own estimate, as measured for this file
