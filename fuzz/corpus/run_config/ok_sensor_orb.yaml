camera:
  preset: tum_fr1
dataset:
  require_depth: false
depth:
  model: sensor
keypoints:
  detector: orb
  budget: 1000
segmentation:
  model: none
