keypoints:
  budget: many
