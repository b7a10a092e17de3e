camera:
  width: 640
  height: 480
  fx: 525.0
  fy: 525.0
  cx: 319.5
  cy: 239.5
  k1: 0.1
  k2: -0.2
depth_factor: 5000
fps: 30
