# Layer 'perception': inference backends and the three pretrained vision modules (metric depth,
# keypoints, instance segmentation). Keep SOURCES a plain list: several helpers add files here.
# Only torchscript_backend.cc includes libtorch headers (they compile slowly); it is built into the
# plugin below, and everything else talks to it through the InferenceBackend interface.
set(DROPD_PERCEPTION_SOURCES
  backend_options.cc
  coco_classes.cc
  depth_presets.cc
  depth_range.cc
  dynamic_mask_filter.cc
  inference_backend.cc
  keynet_conv.cc
  keynet_detector.cc
  keynet_model.cc
  keynet_weights.cc
  keynet_winograd.cc
  keypoint_coverage.cc
  keypoint_factory.cc
  keypoint_pyramid.cc
  keypoint_refiner.cc
  keypoint_repeatability.cc
  keypoint_selection.cc
  letterbox.cc
  network_depth_estimator.cc
  non_max_suppression.cc
  onnx_graph_node.cc
  onnx_graph_simplifier.cc
  onnx_model_editor.cc
  onnx_model_info.cc
  onnx_tensor.cc
  opencv_dnn_backend.cc
  orb_descriptor_extractor.cc
  orb_detector.cc
  perception_factory.cc
  proto_wire_reader.cc
  proto_wire_writer.cc
  scaled_depth_estimator.cc
  selfie_segmenter.cc
  sensor_depth_estimator.cc
  tensor_utils.cc
  torch_pickle_reader.cc
  torch_pickle_reader_machine.cc
  yolo_decoder.cc
  yolo_model_family.cc
  yolo_resizer.cc
  yolo_segmenter.cc
)

dropd_add_layer(perception
  SOURCES
    ${DROPD_PERCEPTION_SOURCES}
  DEPS
    dropd::io
    opencv_dnn
    opencv_features2d
    opencv_imgproc)

# libtorch lives in a plugin that MakeInferenceBackend() dlopen()s on the first TorchScript model:
# loading libtorch costs about a second per process, which every test and command would pay if
# dropd_perception linked it.
if(DROPD_HAVE_TORCH)
  add_library(dropd_torchscript MODULE torchscript_backend.cc torchscript_plugin.cc tensor_utils.cc
                                     backend_options.cc)
  target_include_directories(dropd_torchscript PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(dropd_torchscript PRIVATE ${TORCH_LIBRARIES} opencv_core opencv_imgproc
                                                  spdlog::spdlog dropd_compile_options)
  set_target_properties(dropd_torchscript PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
    PREFIX "lib" OUTPUT_NAME dropd_torchscript)
  add_dependencies(dropd_perception dropd_torchscript)
  target_compile_definitions(dropd_perception PUBLIC DROPD_HAVE_TORCH=1
    PRIVATE DROPD_TORCH_PLUGIN_PATH="$<TARGET_FILE:dropd_torchscript>")
  target_link_libraries(dropd_perception PUBLIC ${CMAKE_DL_LIBS})
endif()
