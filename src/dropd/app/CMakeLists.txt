add_executable(dropd
  main.cc
  eval_command.cc)
target_link_libraries(dropd PRIVATE dropd::core CLI11::CLI11 dropd_compile_options)
set_target_properties(dropd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
