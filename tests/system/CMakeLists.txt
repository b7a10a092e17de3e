# System-layer tests: the library facade dropd::System (tracking, errors, maps, shutdown) and
# LoadCamera, on a short synthetic sequence rendered in-process (no models needed).
dropd_add_test_suite(dropd_system_tests
  SOURCES
    system_test.cc
    tracking_pipeline_test.cc
  LIBS
    dropd::system
    dropd::sim
    dropd::perception)
