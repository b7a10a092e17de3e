# Simulator tests: exact ground truth (reprojection, masks), renderer exactness, people, motions,
# the depth error model's statistics, the TUM-layout writer and SLAM-friendliness of the textures.
# Most run at 160x120; the feature tests need 640x480 (a few seconds each).
dropd_add_test_suite(dropd_sim_tests
  SOURCES
    depth_error_model_test.cc
    features_test.cc
    ground_truth_test.cc
    motion_test.cc
    mover_scenarios_test.cc
    people_test.cc
    perception_adapters_test.cc
    photo_test.cc
    rasterizer_test.cc
    sequence_io_test.cc
    sim_test_util.cc
    structured_depth_error_test.cc
  LIBS
    dropd::sim
    opencv_features2d
    opencv_imgproc
    opencv_imgcodecs)
# The learned-detector check needs the perception implementation (Key.Net) and its weights.
if(TARGET dropd_perception)
  target_sources(dropd_sim_tests PRIVATE learned_keypoints_test.cc)
endif()
