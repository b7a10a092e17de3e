# The paper's setup for the dynamic TUM fr3 walking sequences (walking_xyz / rpy / halfsphere, its
# Table "TUM Dynamic", tab:tum_dynamic_m, and its ablations on fr3/walking_xyz), as closely as the
# shipped models allow. Every difference from the paper is named below.
#   dropd run --dataset rgbd_dataset_freiburg3_walking_xyz --config configs/paper_fr3_walking.yaml
# Every key is documented in docs/configuration.md.
camera:
  preset: tum_fr3            # fr3 images are already undistorted by the TUM tools
dataset:
  max_difference: 0.02       # associate.py's window
depth:
  # DIFFERENCE: the paper's monocular rows use UniDepthV2 (2.27 cm mean) or Depth Anything V2
  # (2.4 cm); neither ships here, FastDepth stands in (`model: /path/unidepth_v2.pt`,
  # `preset: unidepth_v2` for an exported ViT, docs/models.md).
  model: fastdepth
  # DIFFERENCE: the paper's best clip on walking_xyz is 3 m for UniDepthV2 and 7.5 m for DAv2
  # (tab:depth_ablation_full). FastDepth predicts about 2x too far (docs/benchmarks.md), so a 3 m
  # clip would reject most of the scene; its own 10 m range is kept.
  d_max: 10.0
keypoints:
  detector: keynet
  # The paper states no budget for the dynamic table; 2000 is what its static table used.
  budget: 2000
  keynet:
    num_levels: 5
    scale_factor: 1.2
    nms_size: 15             # Key.Net's reference extractor; DropD's default is 3
    border_px: 16            # DIFFERENCE: the reference uses 15; 16 keeps the ORB patch inside
  selection:
    mode: strongest          # no uniform grid (Key.Net's own spread); DropD's default uniform_grid
segmentation:
  # DIFFERENCE: the paper uses YOLOv11-seg; the shipped model is YOLOv8n-seg (same head layout; a
  # YOLO11-seg ONNX export goes here as `model: /path/yolo11n-seg.onnx`).
  model: yolo
masking:
  dynamic_classes: [person, car, bus]   # the classes the paper names; its full list is not given
  dilation_radius_px: 15     # DIFFERENCE: the paper's dilation radius is not stated
slam:
  depth_prior: fixed         # the paper's fixed-variance depth prior; DropD's default is `doubt`
  depth_scale:
    mode: raw                # the paper's "Original" column: metric output as is
  loop:
    enabled: true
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
