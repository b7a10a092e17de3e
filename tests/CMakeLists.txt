include(GoogleTest)

# One test executable per layer keeps link times low. Tests discover at ctest time (PRE_TEST) so the
# build does not run them. Every test gets DROPD_MODELS / DROPD_DATA from the environment of ctest.
function(dropd_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} dropd_test_common GTest::gtest GTest::gtest_main
                                        GTest::gmock dropd_compile_options)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 LABELS ${name})
endfunction()

add_library(dropd_test_common STATIC common/test_env.cc common/trajectory_extent.cc)
target_include_directories(dropd_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dropd_test_common PUBLIC dropd::core GTest::gtest PRIVATE dropd_compile_options)
target_compile_definitions(dropd_test_common PUBLIC
  DROPD_BINARY_DIR="${PROJECT_BINARY_DIR}" DROPD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(layer core io perception frontend slam eval sim system viewer app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# Consumers of the installed package and of the Python module.
add_subdirectory(install)
if(DROPD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
