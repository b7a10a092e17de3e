# The paper's setup for the static TUM fr1 sequences (its Table "TUM Static", tab:tum_static_full),
# as closely as the shipped models allow. Every difference from the paper is named below.
#   dropd run --dataset rgbd_dataset_freiburg1_desk --config configs/paper_fr1_static.yaml --report
# Every key is documented in docs/configuration.md; the measured effect of the keypoint settings is
# in docs/results.md ("The paper's keypoint settings").
camera:
  preset: tum_fr1            # the published fr1 calibration, with its distortion
dataset:
  max_difference: 0.02       # associate.py's window, as the TUM tools the paper evaluates with
  # offset stays 0 (associate.py's default). configs/tum_fr1.yaml uses -0.02, which only matters
  # for sensor or oracle-scaled depth; the paper names no offset.
depth:
  # DIFFERENCE: the paper runs UniDepthV2 (its 7.4 cm row) or Depth Anything V2 (8.3 cm); neither
  # ships here. FastDepth (NYU-v2, CPU) stands in; with an exported ViT model use
  # `model: /path/unidepth_v2.pt` and `preset: unidepth_v2` (docs/models.md).
  model: fastdepth
  d_max: 10.0                # FastDepth's training range; the paper names no clip for fr1
keypoints:
  detector: keynet           # Key.Net on a five-level pyramid, ORB descriptors (paper Sec. III-A)
  # The paper's main static table used 2000 features: its UniDepthV2 row equals the 2000-feature
  # column of its feature-budget table (tab:feature_budget).
  budget: 2000
  keynet:
    num_levels: 5
    scale_factor: 1.2        # the paper gives no level factor; Key.Net's internal pyramid is 1.2
    nms_size: 15             # Key.Net's reference extractor (--nms-size 15); DropD's default is 3
    # DIFFERENCE: the reference removes 15 px at the border; 16 keeps the 31-px ORB patch inside.
    border_px: 16
  selection:
    # No uniform grid: the strongest maxima of each level, as Key.Net's own extractor keeps them.
    # The paper credits Key.Net's spread over the image, not a grid; DropD's default is
    # uniform_grid.
    mode: strongest
segmentation:
  # DIFFERENCE: the paper uses YOLOv11-seg; the shipped model is a YOLOv8n-seg conversion. Both
  # have the same head; a YOLO11-seg ONNX export goes here as `model: /path/yolo11n-seg.onnx`.
  model: yolo
masking:
  # The classes the paper names ("e.g. person, car, bus"); its full list is not given. fr1 has no
  # moving objects, so on these sequences the masks only remove a person standing in view.
  dynamic_classes: [person, car, bus]
  # DIFFERENCE: the paper dilates with a circular element of unstated size; 15 px is DropD's
  # default (half the ORB patch).
  dilation_radius_px: 15
slam:
  # The paper: depth as a fixed prior of fixed variance in an unmodified ORB-SLAM3 back end
  # (`fixed`; `orbslam3` is ORB-SLAM3's own RGB-D weighting). DropD's default is `doubt`.
  depth_prior: fixed
  depth_scale:
    mode: raw                # the network's metric output as is (the paper's "Original")
  loop:
    enabled: true            # ORB-SLAM3's loop closing
  # DropD's back-end additions off, as in ORB-SLAM3's RGB-D mode: keyframes when tracking < 75 % of
  # the reference's points (not for baseline alone), frames keep their tracked poses, keyframes are
  # culled once three others see their points, and the final map is not rescaled to the network.
  tracking:
    keyframe_tracked_ratio_predicted: 0.75
    keyframe_baseline_ratio_predicted: 0.0
  frame_refinement:
    enabled: false
  mapping:
    redundant_min_observers_predicted: 3
  scale_anchor:
    enabled: false
