# The fastest settings DropD has today for `dropd run` on a 2-core CPU with the shipped models
# (FastDepth, Key.Net, YOLOv8n-seg run at 320x256), each with what it costs. No camera: use it on top of a
# sequence's config, e.g.
#   dropd bench speed --dataset $DROPD_DATA/rgbd_dataset_freiburg1_xyz \
#       --base configs/tum_fr1.yaml --configs default,configs/realtime.yaml
# Measured side by side with today's defaults in docs/benchmarks.md ("dropd bench speed").
# Every key is documented in docs/configuration.md.
# Two speed-ups need no key here because they are on by default and exact up to float rounding
# (docs/benchmarks.md "2026-12-18, stop 14"): FastDepth's and YOLO's ONNX graphs are simplified in
# memory before OpenCV loads them (`*.backend.simplify_graph`, FastDepth ~30 % less CPU), and
# Key.Net's 8-channel layers use Winograd F(4, 5) on AVX-512 CPUs (`keypoints.keynet.winograd`).
depth:
  backend:
    # One OpenCV DNN thread per network: the three front-end modules already run concurrently on
    # their own workers, so more threads per network only contend for the two cores (measured
    # better in CPU and wall time, docs/benchmarks.md "Perception modules"). Process-wide setting.
    num_threads: 1
segmentation:
  backend:
    num_threads: 1           # as for depth
  # YOLO at 320x256 instead of the shipped 640x640: dropd rewrites the model's size-dependent
  # constants at load (no prepared file, docs/benchmarks.md "YOLO at 320x256 without a prepared
  # file"); ~4.5x less YOLO CPU (339 -> 48 ms per frame), person recall 0.83 of the 640 model's on
  # small distant pedestrians, the same on near people (docs/benchmarks.md "YOLO input size").
  input_width: 320
  input_height: 256
  # Decode only the person class (the only dynamic class below): the other classes' masks are
  # never used, so decoding them is wasted work. Change both lists together.
  classes: [0]
masking:
  dynamic_classes: [person]
keypoints:
  keynet:
    # Three pyramid levels instead of the paper's five: ~20 % less Key.Net CPU (110 -> 88 ms per
    # 640x480 frame) and the same coverage at a budget of 1000; loses the two coarsest octaves
    # (scale range 1.44 instead of 2.07), i.e. some robustness to fast zoom.
    num_levels: 3
    # Key.Net's score maps from the image downscaled by 1.2, each keypoint still a
    # full-resolution one: Key.Net ~58 -> ~43 ms per frame; with depth_every below 15.3-16.4 FPS
    # on fr1/xyz, walking_people and loop_room (docs/benchmarks.md "2026-12-25, stop 26"). 1.44
    # gives ~18 FPS but costs loop_room a third more sim3 ATE over three seeds (+32 %, 1.2: +12 %,
    # 1.0: -5 %, at ~13 FPS). Over six seeds 1.2 costs +10 % summed, and its threaded runs fail
    # more often: 4 of 18 end at 8.7-17.6 mm, the old settings' worst of 12 at 6.8 ("stop 27").
    # Why the coarser map costs there is not established.
    score_scale: 1.2
frontend:
  num_threads: 3             # one worker per module (the default; faster than 2 on two cores)
  # YOLO-seg on every third frame only (~225 ms of ~500 ms CPU per frame at 640x640); the two
  # frames between reuse its mask, dilated by 8 px per frame since (a person walking across the
  # view 3 m away moves ~8 px per frame at 30 Hz). Costs masked area, and people entering the view
  # are caught up to two frames late.
  segmentation_every: 3
  carried_mask_growth_px: 8
  # FastDepth on every third frame only (and on the frames the back end asks for: keyframes, new
  # maps, weak tracking); the frames between are tracked by reprojection without depth. Saves ~2/3
  # of FastDepth's ~50 ms per frame. Costs: sim3 ATE +12-17 % summed over the photo suite with
  # FastDepth (docs/benchmarks.md "Depth on every Nth frame"), and a keyframe may come a frame or
  # two later than it would with depth on every frame.
  depth_every: 3
  # (frontend.stagger_depth is on by default: the periodic depth moves one frame early, off the
  # segmenter's frames; no FPS change measurable on two cores, docs/benchmarks.md.)
  # Not on: `async_segmentation: true` (YOLO in the background, masks adopted when ready) gave
  # +1-3 % FPS here: on two cores the pipeline is CPU-bound, not held up by YOLO's wait
  # (docs/benchmarks.md "Depth on every Nth frame").
