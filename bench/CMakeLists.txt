# Benchmark programs: speed and memory are measured here, never asserted in tests.
# Results and the commands that reproduce them are recorded in docs/benchmarks.md.

# Keypoints: Key.Net vs ORB detection + ORB description latency and coverage on fr1/xyz.
add_executable(keypoint_bench keypoint_bench.cc)
target_link_libraries(keypoint_bench PRIVATE dropd::perception CLI11::CLI11 opencv_imgcodecs
                                             dropd_compile_options)
set_target_properties(keypoint_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Perception modules (depth, segmentation): median / p90 latency and peak RSS on fr1/xyz.
foreach(bench perception_bench yolo_size_bench)
  add_executable(${bench} ${bench}.cc)
  target_link_libraries(${bench} PRIVATE dropd::perception CLI11::CLI11 opencv_imgcodecs
                                         opencv_videoio opencv_features2d dropd_compile_options)
  set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()

# Simulator: render cost per frame and the statistics of the simulated depth presets.
foreach(bench sim_render_bench sim_depth_error_bench)
  add_executable(${bench} ${bench}.cc)
  target_link_libraries(${bench} PRIVATE dropd::sim dropd::perception CLI11::CLI11 dropd_compile_options)
  set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()

# Place recognition: vocabulary training time, transform and scoring latency; loop-candidate
# recall / precision on a sequence with ground truth.
foreach(bench vocabulary_bench place_recognition_bench)
  add_executable(${bench} ${bench}.cc)
  target_link_libraries(${bench} PRIVATE dropd::eval dropd::slam CLI11::CLI11 dropd_compile_options)
  set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()

# Whole front end (depth, keypoints, segmentation in parallel): latency per frame on fr1/xyz.
add_executable(frontend_bench frontend_bench.cc)
target_link_libraries(frontend_bench PRIVATE dropd::frontend dropd::io CLI11::CLI11 dropd_compile_options)
set_target_properties(frontend_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# SLAM back end alone (front end precomputed): tracking / mapping cost, queue, memory, growth.
add_executable(backend_bench backend_bench.cc)
target_link_libraries(backend_bench PRIVATE dropd::app CLI11::CLI11 dropd_compile_options)
set_target_properties(backend_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Baseline of docs/results.md: OpenCV contrib's frame-to-frame RGB-D odometry on the same depth.
add_executable(rgbd_odometry_baseline rgbd_odometry_baseline.cc)
target_link_libraries(rgbd_odometry_baseline PRIVATE dropd::eval dropd::perception dropd::io CLI11::CLI11
                                                     dropd_compile_options)
set_target_properties(rgbd_odometry_baseline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(backend_variants_bench backend_variants_bench.cc)
target_link_libraries(backend_variants_bench PRIVATE dropd::app CLI11::CLI11 yaml-cpp dropd_compile_options)
set_target_properties(backend_variants_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Person recall of the front end's dynamic masks (segmentation_every, carried masks, async
# segmentation) against a synthetic sequence's rendered instance masks.
add_executable(mask_recall_bench mask_recall_bench.cc)
target_link_libraries(mask_recall_bench PRIVATE dropd::system CLI11::CLI11 dropd_compile_options)
set_target_properties(mask_recall_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
