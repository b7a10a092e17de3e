# Perception tests run the real pretrained models on real images (DROPD_MODELS / DROPD_DATA and
# OpenCV's sample images); they skip with a message when a resource is missing, and fail in CI.
dropd_add_test_suite(dropd_perception_tests
  SOURCES
    coco_classes_test.cc
    depth_range_test.cc
    dynamic_mask_filter_test.cc
    inference_backend_test.cc
    keynet_coarse_score_test.cc
    keynet_model_test.cc
    keynet_pickle_reader_test.cc
    keypoint_detector_test.cc
    keypoint_paper_settings_test.cc
    keypoint_selection_test.cc
    keypoint_test_data.cc
    network_depth_estimator_test.cc
    orb_descriptor_extractor_test.cc
    non_max_suppression_test.cc
    onnx_graph_simplifier_test.cc
    perception_factory_test.cc
    scaled_depth_estimator_test.cc
    selfie_segmenter_test.cc
    sensor_depth_estimator_test.cc
    torchscript_depth_test.cc
    yolo_input_size_test.cc
    yolo_model_family_test.cc
    yolo_segmenter_test.cc
    perception_test_util.cc
    proto_wire_test.cc
    yolo_resizer_test.cc
  LIBS
    dropd::perception
    opencv_imgcodecs
    opencv_videoio)

# The libtorch path is proven on a randomly initialised ViT-S/14 + DPT network (the architecture of
# Depth Anything V2 small) traced by scripts/export_vit_dpt_random.py. The file (~100 MB) is
# generated into the build tree once, when Debian's python3-torch is available; the tests skip with
# a message otherwise (and fail in CI).
set(DROPD_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with torch/onnx for export scripts")
set(DROPD_TEST_MODELS_DIR ${PROJECT_BINARY_DIR}/test_models)
set(DROPD_TEST_VIT_MODEL ${DROPD_TEST_MODELS_DIR}/vit_dpt_random.pt)
set(DROPD_TEST_NAN_MODEL ${DROPD_TEST_MODELS_DIR}/nan_depth.pt)
target_compile_definitions(dropd_perception_tests PRIVATE
  DROPD_TEST_VIT_MODEL="${DROPD_TEST_VIT_MODEL}" DROPD_TEST_NAN_MODEL="${DROPD_TEST_NAN_MODEL}"
  DROPD_PYTHON="${DROPD_PYTHON}")
if(DROPD_HAVE_TORCH)
  execute_process(COMMAND ${DROPD_PYTHON} -c "import torch" RESULT_VARIABLE dropd_python_torch_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(dropd_python_torch_rc EQUAL 0)
    set(export_script ${PROJECT_SOURCE_DIR}/scripts/export_vit_dpt_random.py)
    add_custom_command(
      OUTPUT ${DROPD_TEST_VIT_MODEL} ${DROPD_TEST_NAN_MODEL}
      COMMAND ${DROPD_PYTHON} ${export_script} --output ${DROPD_TEST_VIT_MODEL}
              --nan-output ${DROPD_TEST_NAN_MODEL}
      DEPENDS ${export_script}
      COMMENT "Tracing the random ViT-S/14 + DPT test model (python3-torch)"
      VERBATIM)
    add_custom_target(dropd_test_torch_models DEPENDS ${DROPD_TEST_VIT_MODEL} ${DROPD_TEST_NAN_MODEL})
    add_dependencies(dropd_perception_tests dropd_test_torch_models)
  else()
    message(STATUS "DropD: ${DROPD_PYTHON} has no torch; TorchScript depth tests will skip (fail with CI=true)")
  endif()
endif()
