# The Python tests (pytest), one ctest test per file, run with the module of this build.
# The C++ loop test_controller.py is compared with: the same host loop in C++.
add_executable(kbc_python_reference_loop reference_loop.cpp)
target_link_libraries(kbc_python_reference_loop PRIVATE kbc::kbc kbc_warnings)

execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(NOT pytest_missing EQUAL 0)
  message(STATUS "kbc: pytest not found for ${Python_EXECUTABLE}: the Python tests are left out (tools/setup)")
  return()
endif()
set(python_test_environment "PYTHONPATH=${KBC_PYTHON_PACKAGE_DIR}/..;KBC_CLI=$<TARGET_FILE:kbc_cli>"
    "KBC_SOURCE_DIR=${PROJECT_SOURCE_DIR};KBC_PYTHON_LOOP=$<TARGET_FILE:kbc_python_reference_loop>;MPLBACKEND=Agg"
    "PYTHONDONTWRITEBYTECODE=1")
foreach(name run controller state sweep example)
  add_test(NAME "python: ${name}"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -s -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties("python: ${name}" PROPERTIES ENVIRONMENT "${python_test_environment}" TIMEOUT 300)
endforeach()
