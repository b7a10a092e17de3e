# Fuzz targets: one <name>_fuzzer.cc per parser of untrusted input, each defining
# LLVMFuzzerTestOneInput, with its seed corpus in corpus/<name>/ (docs/fuzzing.md).
#  * DROPD_BUILD_FUZZ_REPLAY (normal build): <name>_fuzz_replay links the target with a replay
#    main() and ctest runs it over the seeds, a cheap regression test.
#  * DROPD_FUZZ (clang, scripts/fuzz.sh): <name>_fuzzer links libFuzzer for real fuzzing.
add_library(dropd_fuzz_support STATIC support/fuzz_harness.cc support/fuzz_input_file.cc)
target_include_directories(dropd_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dropd_fuzz_support PUBLIC dropd::core PRIVATE dropd_compile_options)

set(DROPD_FUZZ_TARGETS "")
function(dropd_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cc)
  if(DROPD_FUZZ)
    add_executable(${name}_fuzzer ${source})
    target_link_libraries(${name}_fuzzer PRIVATE ${ARG_LIBS} dropd_fuzz_support
                                                 dropd_compile_options)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name}_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                    ${PROJECT_BINARY_DIR}/fuzz)
    set(DROPD_FUZZ_TARGETS ${DROPD_FUZZ_TARGETS} ${name}_fuzzer PARENT_SCOPE)
  endif()
  if(DROPD_BUILD_FUZZ_REPLAY)
    add_executable(${name}_fuzz_replay ${source} support/replay_main.cc)
    target_link_libraries(${name}_fuzz_replay PRIVATE ${ARG_LIBS} dropd_fuzz_support
                                                      dropd_compile_options)
    set_target_properties(${name}_fuzz_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                         ${PROJECT_BINARY_DIR}/fuzz)
    if(DROPD_BUILD_TESTS)
      add_test(NAME fuzz_replay.${name}
               COMMAND ${name}_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
      set_tests_properties(fuzz_replay.${name} PROPERTIES TIMEOUT 120 LABELS fuzz_replay)
    endif()
  endif()
endfunction()

dropd_add_fuzz_target(tum_trajectory LIBS dropd::io)
dropd_add_fuzz_target(kitti_trajectory LIBS dropd::io)
dropd_add_fuzz_target(timestamped_list LIBS dropd::io)
dropd_add_fuzz_target(calibration_yaml LIBS dropd::io)
dropd_add_fuzz_target(orbslam_settings LIBS dropd::io)
dropd_add_fuzz_target(depth_png LIBS dropd::io)
dropd_add_fuzz_target(torch_pickle LIBS dropd::perception)
dropd_add_fuzz_target(onnx_model_info LIBS dropd::perception)
dropd_add_fuzz_target(map_file LIBS dropd::slam)
dropd_add_fuzz_target(vocabulary LIBS dropd::slam)
dropd_add_fuzz_target(run_config LIBS dropd::app)

# `cmake --build <dir> --target dropd_fuzzers` builds every libFuzzer binary and only what they need.
if(DROPD_FUZZ)
  add_custom_target(dropd_fuzzers DEPENDS ${DROPD_FUZZ_TARGETS})
endif()
