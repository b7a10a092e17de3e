%YAML:1.0
Camera.type: "PinHole"
Camera.fx: 517.3
Camera.fy: 516.5
Camera.cx: 318.6
Camera.cy: 255.3
Camera.k1: 1e6
Camera.k2: -0.95
Camera.p1: -0.005
Camera.p2: 0.003
Camera.k3: 1.16
Camera.fps: 30.0
DepthMapFactor: 5000.0
ORBextractor.nFeatures: 1000
