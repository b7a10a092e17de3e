# The downstream test's config: DropD's predicted-depth mode on a synthetic sequence, with the
# simulator's network-error model standing in for a depth network (no model files needed).
depth:
  model: simulated:dav2
keypoints:
  detector: orb
  budget: 1000
segmentation:
  model: none
