# RGB-D mode: the sequence's own depth sensor instead of a network (the upper bound the paper
# compares against). Combine with a camera block or a dataset calibration.
#   dropd run --dataset rgbd_dataset_freiburg1_xyz --config configs/rgbd_sensor.yaml
dataset:
  require_depth: false       # frames without an associated depth map keep keypoints without depth
depth:
  model: sensor
keypoints:
  detector: orb
  budget: 1000
segmentation:
  model: none
