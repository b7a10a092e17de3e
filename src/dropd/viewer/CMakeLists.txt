# The live viewer (docs/viewer.md): snapshots of the tracking state handed from the tracking thread
# to HTTP threads, their JSON form, and a small HTTP server (cpp-httplib) with a three.js page.
# cpp-httplib is optional: without it the snapshot code still builds and `--viewer` says why it
# cannot start (viewer_unavailable.cc).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET GLOBAL cpp-httplib)
endif()
set(DROPD_HAVE_VIEWER ${HTTPLIB_FOUND} CACHE INTERNAL "cpp-httplib found: the live viewer is built")
if(DROPD_HAVE_VIEWER)
  message(STATUS "DropD: live viewer enabled (cpp-httplib ${HTTPLIB_VERSION})")
  set(server_source viewer_server.cc)
else()
  message(WARNING "DropD: cpp-httplib not found (apt-get install libcpp-httplib-dev): "
                  "`dropd run --viewer` will be unavailable")
  set(server_source viewer_unavailable.cc)
endif()

# The page is compiled into the binary, so an installed or copied dropd needs no data files.
set(assets_cc ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc)
set(asset_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js)
add_custom_command(
  OUTPUT ${assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${assets_cc} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer page"
  VERBATIM)

dropd_add_layer(viewer
  SOURCES
    bind_probe.cc
    frame_painter.cc
    live_viewer.cc
    rate_limiter.cc
    snapshot_builder.cc
    snapshot_json.cc
    snapshot_slot.cc
    viewer_options.cc
    ${server_source}
    ${assets_cc}
  DEPS
    dropd::slam
    dropd::frontend
    dropd::core
    nlohmann_json::nlohmann_json
    opencv_imgcodecs
    opencv_imgproc
    opencv_core)
if(DROPD_HAVE_VIEWER)
  target_link_libraries(dropd_viewer PRIVATE PkgConfig::HTTPLIB)
  target_compile_definitions(dropd_viewer PUBLIC DROPD_HAVE_VIEWER)
endif()
