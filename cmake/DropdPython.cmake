# The Python bindings (pybind11 from Debian's pybind11-dev) for Debian's /usr/bin/python3, whose
# numpy the module is used with; another `python3` earlier on PATH must not be picked up.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the dropd module")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Off by default in sanitizer and fuzzing builds: an instrumented module cannot be imported into
# Debian's uninstrumented interpreter without preloading the sanitizer runtime.
set(dropd_python_default OFF)
if(Python_FOUND AND pybind11_FOUND AND NOT DROPD_SANITIZE AND NOT DROPD_TSAN AND NOT DROPD_FUZZ)
  set(dropd_python_default ON)
endif()
option(DROPD_BUILD_PYTHON "Build the dropd Python module (needs pybind11-dev)"
       ${dropd_python_default})
if(DROPD_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "DROPD_BUILD_PYTHON needs pybind11 (Debian: pybind11-dev) and the "
                        "development files of ${Python_EXECUTABLE} (python3-dev)")
  endif()
  message(STATUS "DropD: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
endif()
