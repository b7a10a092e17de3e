# `cmake --install` puts the layer libraries, their headers and a CMake package into the prefix, so
# a downstream project writes find_package(DropD) and target_link_libraries(app DropD::dropd)
# (docs/api.md). The app layer (the CLI's commands) is not part of the package.
include(CMakePackageConfigHelpers)

set(DROPD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/DropD CACHE STRING
    "Where the DropD CMake package files are installed, relative to the prefix")
set(DROPD_PACKAGE_LAYERS core io perception frontend slam eval sim system)

# DropD::dropd: everything a library user needs, the facade (dropd::System) and the layers below.
add_library(dropd_package INTERFACE)
target_link_libraries(dropd_package INTERFACE dropd::system)
set_target_properties(dropd_package PROPERTIES EXPORT_NAME dropd)
add_library(DropD::dropd ALIAS dropd_package)

set(dropd_package_targets dropd_package)
foreach(layer ${DROPD_PACKAGE_LAYERS})
  list(APPEND dropd_package_targets dropd_${layer})
endforeach()
install(TARGETS ${dropd_package_targets} EXPORT DropDTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(layer ${DROPD_PACKAGE_LAYERS})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/dropd/${layer}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dropd/${layer} FILES_MATCHING PATTERN "*.h")
endforeach()
if(DROPD_HAVE_TORCH)
  # Found at run time through DROPD_TORCH_PLUGIN or <program>/../lib (inference_backend.cc).
  install(TARGETS dropd_torchscript LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

install(EXPORT DropDTargets NAMESPACE DropD:: FILE DropDTargets.cmake
        DESTINATION ${DROPD_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/DropDConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/DropDConfig.cmake
                              INSTALL_DESTINATION ${DROPD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/DropDConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/DropDConfig.cmake ${PROJECT_BINARY_DIR}/DropDConfigVersion.cmake
        DESTINATION ${DROPD_INSTALL_CMAKEDIR})
