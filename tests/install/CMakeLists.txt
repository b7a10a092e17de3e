# Builds a tiny downstream project against a `cmake --install` of this build tree and runs it on a
# synthetic sequence: proves find_package(DropD) + DropD::dropd work from the installed files alone.
# Needs everything the package contains to be built (the default target) before ctest runs.
set(dropd_install_test_python)
if(DROPD_BUILD_PYTHON)
  set(dropd_install_test_python -DPYTHON=${Python_EXECUTABLE})  # also checks a virtualenv
endif()
# The downstream program is built with this build's compiler and, in sanitizer and fuzzing builds,
# links the same sanitizer runtimes the instrumented libraries need.
set(dropd_install_test_sanitize "")
if(DROPD_SANITIZE OR DROPD_FUZZ)
  set(dropd_install_test_sanitize "-fsanitize=address,undefined")
elseif(DROPD_TSAN)
  set(dropd_install_test_sanitize "-fsanitize=thread")
endif()
add_test(NAME InstallTest.DownstreamProjectTracksSyntheticFrames
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test
                 -DDROPD_BIN=$<TARGET_FILE:dropd>
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DSANITIZE_FLAGS=${dropd_install_test_sanitize}"
                 ${dropd_install_test_python}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(InstallTest.DownstreamProjectTracksSyntheticFrames PROPERTIES
                     TIMEOUT 900 LABELS install)
