# The dropd Python module's pytest suite, one ctest per test file, run with the interpreter the
# module was built for and the module from build/python/.
foreach(suite system errors eval networks)
  add_test(NAME PythonTest.${suite}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(PythonTest.${suite} PROPERTIES
    TIMEOUT 600 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DROPD_BIN=$<TARGET_FILE:dropd>")
endforeach()
