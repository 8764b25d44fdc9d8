# The pytest tests of the Python package, one ctest per file, run with the
# interpreter the module is built for (Python3_EXECUTABLE: Debian's
# /usr/bin/python3, which has python3-pytest) on the build tree's package.
# The CLI is passed in so that the tests compare with its CSV.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
  RESULT_VARIABLE pytest_status OUTPUT_QUIET ERROR_QUIET)
if(NOT pytest_status EQUAL 0)
  message(STATUS "cornering: ${Python3_EXECUTABLE} has no pytest (python3-pytest): the Python tests are skipped")
  return()
endif()

set(python_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "CORNERING_CLI=$<TARGET_FILE:cornering_cli>"
  "CORNERING_DATA_DIR=${PROJECT_SOURCE_DIR}/data"
  "PYTHONDONTWRITEBYTECODE=1")
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file IN LISTS python_tests)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -s -p no:cacheprovider ${file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${python_env}")
endforeach()
# The speed-up of two threads is measured on an otherwise idle machine.
set_tests_properties(python.test_threads PROPERTIES RUN_SERIAL TRUE)

# The example draws its picture into the build tree and prints the folds of the README's diagrams.
add_test(NAME python.example_handling
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/handling.py
          ${CMAKE_CURRENT_BINARY_DIR}/handling.png)
set_tests_properties(python.example_handling PROPERTIES ENVIRONMENT "${python_env}"
  PASS_REGULAR_EXPRESSION "locked: 3 curves, [0-9]+ points, folds at ay = 9.02, 9.00, 8.86 m/s.2\nopen: 3 curves, [0-9]+ points, folds at ay = 8.82, 8.72, 8.55 m/s.2")
