# The application layer: configuration loading, pipeline assembly, run sessions and reports, and
# one <name>_command.cc per `dropd` subcommand. Everything but main.cc is a library so tests can
# drive the same code the CLI runs.
dropd_add_layer(app
  SOURCES
    ablate_command.cc
    ablation_plan.cc
    batch_command.cc
    batch_plan.cc
    batch_report.cc
    batch_runner.cc
    batch_summary.cc
    bench_command.cc
    demo_command.cc
    depth_eval_command.cc
    eval_command.cc
    external_command.cc
    frame_summary.cc
    frames_csv_writer.cc
    inspect_command.cc
    interrupt_handler.cc
    model_command.cc
    output_folder.cc
    paper_results.cc
    pipeline.cc
    progress_bar.cc
    report_command.cc
    report_frames.cc
    report_inputs.cc
    report_svg.cc
    report_writer.cc
    run_command.cc
    run_job.cc
    run_options.cc
    run_outputs.cc
    run_session.cc
    shipped_config.cc
    sim_command.cc
    slurm_batch.cc
    slurm_options.cc
    slurm_script.cc
    speed_benchmark.cc
    speed_command.cc
    suite_benchmark.cc
    suite_command.cc
    timing_series.cc
    tum_benchmark.cc
    viewer_flags.cc
    vocab_command.cc
  DEPS
    dropd::viewer
    dropd::system
    dropd::eval
    dropd::sim
    dropd::slam
    dropd::frontend
    dropd::perception
    dropd::io
    dropd::core
    nlohmann_json::nlohmann_json
    CLI11::CLI11)

# Where FindShippedConfig finds configs/ when the current folder is not the repository root.
set_source_files_properties(shipped_config.cc PROPERTIES
  COMPILE_DEFINITIONS DROPD_SOURCE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

add_executable(dropd main.cc)
target_link_libraries(dropd PRIVATE dropd::app dropd_compile_options)
set_target_properties(dropd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
