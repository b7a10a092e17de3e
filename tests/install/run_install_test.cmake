# ctest driver of the install test (tests/install/CMakeLists.txt): install this build into a prefix
# under the build tree, build the downstream project against that prefix alone, render a short
# synthetic sequence and track it with the downstream program. Any failing step fails the test.
# Inputs (-D): BUILD_DIR, SOURCE_DIR, WORK_DIR, DROPD_BIN; optional CXX_COMPILER, SANITIZE_FLAGS
# (compile and link flags of the downstream program) and PYTHON (when the module is built).
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR DROPD_BIN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_install_test.cmake needs -D${var}=...")
  endif()
endforeach()

function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: step '${name}' failed (${rc})")
  endif()
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
run_step(install ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(expected include/dropd/system/system.h lib/libdropd_system.a
                 lib/cmake/DropD/DropDConfig.cmake lib/cmake/DropD/DropDConfigVersion.cmake)
  if(NOT EXISTS ${prefix}/${expected})
    message(FATAL_ERROR "install test: ${prefix}/${expected} was not installed")
  endif()
endforeach()
# Only the prefix is on the search path: the build tree's own package registry must not help.
set(toolchain)
if(CXX_COMPILER)
  list(APPEND toolchain -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(SANITIZE_FLAGS)
  list(APPEND toolchain -DCMAKE_CXX_FLAGS=${SANITIZE_FLAGS}
                        -DCMAKE_EXE_LINKER_FLAGS=${SANITIZE_FLAGS})
endif()
run_step(configure ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/downstream -B ${WORK_DIR}/build
         -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
         -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${toolchain})
run_step(build ${CMAKE_COMMAND} --build ${WORK_DIR}/build --parallel 2)
run_step(simulate ${DROPD_BIN} sim --scenario static_room --frames 45 --size 320x240
         --out ${WORK_DIR}/sequence)
run_step(track ${WORK_DIR}/build/track_synthetic ${WORK_DIR}/sequence
         ${SOURCE_DIR}/tests/install/simulated_orb.yaml ${WORK_DIR}/map.dmap)

# With the Python module built: a virtualenv whose prefix the package is installed into imports it.
if(DEFINED PYTHON)
  set(venv ${WORK_DIR}/venv)
  run_step(venv ${PYTHON} -m venv --without-pip --system-site-packages ${venv})
  run_step(install-venv ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${venv})
  execute_process(COMMAND ${venv}/bin/python -c "import dropd; print(dropd.__file__)"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE module OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT module MATCHES "^${venv}/")
    message(FATAL_ERROR
            "install test: the virtualenv did not import the installed module ('${module}')")
  endif()
  message(STATUS "virtualenv imports ${module}")
endif()
