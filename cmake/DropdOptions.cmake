# Compiler flags shared by every DropD target. They are attached to an interface target, not set
# globally, so third-party headers (included as SYSTEM through imported targets) never break -Werror.
add_library(dropd_compile_options INTERFACE)
target_compile_options(dropd_compile_options INTERFACE -Wall -Wextra -Wpedantic)
if(DROPD_WERROR)
  target_compile_options(dropd_compile_options INTERFACE -Werror)
endif()

if(DROPD_SANITIZE AND DROPD_TSAN)
  message(FATAL_ERROR "DROPD_SANITIZE and DROPD_TSAN cannot be combined")
endif()
if(DROPD_SANITIZE)
  message(STATUS "DropD: building with ASan + UBSan")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DROPD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DROPD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(DROPD_SANITIZE OR DROPD_TSAN)
    message(FATAL_ERROR "DROPD_FUZZ already adds ASan + UBSan; do not combine it with DROPD_SANITIZE/TSAN")
  endif()
  message(STATUS "DropD: building for libFuzzer with ASan + UBSan")
  # Coverage instrumentation everywhere (fuzzer-no-link), so the fuzzer sees inside the libraries;
  # only the fuzz targets link libFuzzer's main (fuzz/CMakeLists.txt). UB aborts instead of
  # printing and going on, so the fuzzer records it as a crash. The same objects run the test
  # suite (scripts/sanitize.sh), so four UBSan checks that instrument every Eigen element access
  # are off: alignment, null, object-size and pointer-overflow made Eigen/Ceres code 9x slower
  # (a 0.3 s autodiff loop: 31.5 s with them, 3.5 s without, ASan alone 5.1 s; measured
  # 2026-12-17), while ASan reports the null dereferences and out-of-bounds accesses they find.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined
                      -fno-sanitize=alignment,null,object-size,pointer-overflow)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DROPD_TSAN)
  message(STATUS "DropD: building with ThreadSanitizer")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

include(GNUInstallDirs)

# Helper: one static library per layer, with the shared options and the src/ include root.
function(dropd_add_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(dropd_${name} STATIC ${ARG_SOURCES})
  add_library(dropd::${name} ALIAS dropd_${name})
  # Build-tree paths and the warning flags stay out of the installed package (DropdInstall.cmake).
  target_include_directories(dropd_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(dropd_${name} PUBLIC ${ARG_DEPS}
                                      PRIVATE $<BUILD_INTERFACE:dropd_compile_options>)
  set_target_properties(dropd_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
endfunction()
