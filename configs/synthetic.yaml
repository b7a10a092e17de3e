# Sequences from `dropd sim`: simulated network depth (the DAv2-like error model) and the rendered
# instance masks as an oracle segmenter; no model files needed.
#   dropd sim --scenario walking_people --out sim/walk
#   dropd run --dataset sim/walk --config configs/synthetic.yaml --report
depth:
  model: simulated:dav2
keypoints:
  detector: orb
  budget: 1000
segmentation:
  model: gt
