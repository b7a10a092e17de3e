# TUM RGB-D freiburg2 sequences with
# the paper's monocular pipeline: FastDepth metric depth, Key.Net keypoints, YOLO person masks.
#   dropd run --dataset rgbd_dataset_freiburg2_desk --config configs/tum_fr1.yaml --report
# Every key is documented in docs/configuration.md.
camera:
  preset: tum_fr2            # the published fr2 calibration, with its distortion
dataset:
  max_difference: 0.02       # RGB-depth association window, s (associate.py's default)
  # The fr1 depth images are stamped about 20 ms before the colour image they go with: pairing each
  # RGB frame with the following depth frame (offset -0.02) halved our sensor-depth ATE on the
  # fr1/xyz clip (6.7 -> 3.7 mm, docs/results.md). Only used when depth.model is sensor or when
  # depth.scaling is oracle.
  offset: -0.02
depth:
  model: fastdepth
  d_max: 10.0                # FastDepth's NYU-v2 training range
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
    mode: map_consistent     # keep the predicted depth's scale consistent with the map
    smoothing: 0.0           # each frame's own estimate, as measured for this file
