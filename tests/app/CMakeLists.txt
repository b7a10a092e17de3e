# CLI tests run the built `dropd` binary (DROPD_BINARY_DIR/bin/dropd) and check exit codes and
# output; the io/eval libraries are linked only to write their input files.
dropd_add_test_suite(dropd_app_tests
  SOURCES
    ablation_plan_test.cc
    batch_runner_test.cc
    bench_command_test.cc
    configs_test.cc
    dropd_cli.cc
    dynamic_masks_run_test.cc
    eval_command_test.cc
    hostile_input_test.cc
    image_folder_run_test.cc
    paper_configs_test.cc
    photo_place_recognition_test.cc
    relocalisation_test.cc
    report_test.cc
    run_signal_test.cc
    structured_depth_run_test.cc
    suite_benchmark_test.cc
  LIBS
    dropd::app
    dropd::eval
    nlohmann_json::nlohmann_json)
add_dependencies(dropd_app_tests dropd)
