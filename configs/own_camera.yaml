# A folder of your own images or a video: give the intrinsics of your camera (calibrate it with
# OpenCV's calibration tool, or bring an ORB-SLAM3 settings file through camera.settings).
#   dropd run --dataset my_images/ --config configs/own_camera.yaml --report
camera:
  width: 640
  height: 480
  fx: 525.0
  fy: 525.0
  cx: 319.5
  cy: 239.5
dataset:
  fps: 30                    # image folders without numeric names: timestamp = index / fps
depth:
  model: fastdepth
keypoints:
  detector: keynet
segmentation:
  model: yolo
slam:
  depth_scale:
    mode: map_consistent
    smoothing: 0.0           # each frame's own estimate, as measured for this file
