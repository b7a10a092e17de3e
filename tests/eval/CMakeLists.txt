# Evaluator tests: synthetic trajectories with known transforms and noise, and the real fr1/xyz
# ground truth from DROPD_DATA. Add new metric tests (e.g. depth_metrics_test.cc) to the list.
dropd_add_test_suite(dropd_eval_tests
  SOURCES
    ate_test.cc
    depth_metrics_test.cc
    duplicate_groundtruth_test.cc
    real_groundtruth_test.cc
    rpe_test.cc
    svg_plot_test.cc
    umeyama_test.cc
  LIBS
    dropd::eval)
