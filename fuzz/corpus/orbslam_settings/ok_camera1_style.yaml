%YAML:1.0
File.version: "1.0"
Camera.type: "PinHole"
Camera1.fx: 535.4
Camera1.fy: 539.2
Camera1.cx: 320.1
Camera1.cy: 247.6
Camera.width: 640
Camera.height: 480
Camera.fps: 15
RGBD.DepthMapFactor: 1000.0
IMU.T_b_c1: !!opencv-matrix
   rows: 2
   cols: 2
   dt: f
   data: [1.0, 0.0, 0.0, 1.0]
