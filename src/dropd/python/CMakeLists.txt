# The `dropd` Python extension module (docs/python.md), on top of the system layer. Built into
# build/python/ (PYTHONPATH for the tests) and installed into DROPD_PYTHON_INSTALL_DIR.
set(DROPD_PYTHON_SOURCES
  error_mapping.cc
  eval_bindings.cc
  module.cc
  numpy_arrays.cc
  perception_bindings.cc
  system_bindings.cc)

# NO_EXTRAS: no LTO or stripping, which would make every link of the module take minutes.
pybind11_add_module(dropd_python MODULE NO_EXTRAS ${DROPD_PYTHON_SOURCES})
target_link_libraries(dropd_python PRIVATE dropd::system dropd_compile_options)
set_target_properties(dropd_python PROPERTIES
  OUTPUT_NAME dropd
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

# A prefix-relative default is the site-packages of a virtualenv created at the prefix; any other
# site-packages (sysconfig.get_path("platlib")) can be given as an absolute path.
set(DROPD_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the dropd Python module (relative to the prefix)")
install(TARGETS dropd_python LIBRARY DESTINATION ${DROPD_PYTHON_INSTALL_DIR})
