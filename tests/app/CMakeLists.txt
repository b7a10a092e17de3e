# CLI tests run the built `dropd` binary (DROPD_BINARY_DIR/bin/dropd) and check exit codes and
# output; the io/eval libraries are linked only to write their input files.
dropd_add_test_suite(dropd_app_tests
  SOURCES
    ablation_plan_test.cc
    batch_runner_test.cc
    bench_command_test.cc
    configs_test.cc
    depth_every_run_test.cc
    dropd_cli.cc
    dynamic_masks_run_test.cc
    eval_command_test.cc
    frames_csv_writer_test.cc
    hostile_input_test.cc
    image_folder_run_test.cc
    live_run_test.cc
    model_command_test.cc
    motion_check_run_test.cc
    paper_configs_test.cc
    photo_place_recognition_test.cc
    relocalisation_test.cc
    report_test.cc
    run_outputs_test.cc
    run_signal_test.cc
    slurm_batch_test.cc
    speed_benchmark_test.cc
    static_instances_run_test.cc
    structured_depth_run_test.cc
    suite_benchmark_test.cc
    timing_series_test.cc
  LIBS
    dropd::app
    dropd::eval
    nlohmann_json::nlohmann_json)
add_dependencies(dropd_app_tests dropd)

# `dropd batch --scheduler slurm` against a real single-node Slurm that the test starts and stops
# (local_slurm.sh): its own executable for a tighter timeout than the suites' 600 s; the test
# takes about 30 s.
add_executable(dropd_slurm_tests slurm_cluster_test.cc dropd_cli.cc)
target_link_libraries(dropd_slurm_tests PRIVATE dropd::app dropd::eval nlohmann_json::nlohmann_json
                      dropd_test_common GTest::gtest GTest::gtest_main GTest::gmock
                      dropd_compile_options)
set_target_properties(dropd_slurm_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${PROJECT_BINARY_DIR}/tests)
gtest_discover_tests(dropd_slurm_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 180 LABELS dropd_slurm_tests)
add_dependencies(dropd_slurm_tests dropd)
