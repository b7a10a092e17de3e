dropd_add_test_suite(dropd_frontend_tests
  SOURCES
    depth_sampler_test.cc
    frontend_test.cc
    instance_labeler_test.cc
  LIBS
    dropd::frontend)
