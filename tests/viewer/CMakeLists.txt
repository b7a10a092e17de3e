# Tests of the live viewer: the snapshot hand-over and its JSON form, the HTTP server (page,
# three.js, event stream, a taken port) through cpp-httplib's client, and `dropd run --viewer`
# end to end with the page loaded in headless Chromium.
dropd_add_test_suite(dropd_viewer_tests
  SOURCES
    ../app/dropd_cli.cc
    child_process.cc
    snapshot_json_test.cc
    snapshot_slot_test.cc
    viewer_run_test.cc
    viewer_server_test.cc
  LIBS
    dropd::viewer
    dropd::io)
if(DROPD_HAVE_VIEWER)
  target_link_libraries(dropd_viewer_tests PRIVATE PkgConfig::HTTPLIB)
endif()
add_dependencies(dropd_viewer_tests dropd)
