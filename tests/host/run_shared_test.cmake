# The test "host: shared libraries (BUILD_SHARED_LIBS)" (cmake -P): configures and builds kbc's libraries
# as shared libraries (a Debug build of the libraries alone: the cheapest that links), then runs
# run_host_test.cmake on it: install, tests/host and the pkg-config host built against that prefix, and
# checks that the host loads libkbc_engine.so. The installed package's `kbc compile` (for
# kbc_compile_rules) is the main build's program, KBC_PROGRAM: what it generates does not depend on how
# the libraries are linked.
#   -DSOURCE_DIR= kbc's sources   -DWORK_DIR= scratch (emptied first)   -DGENERATOR=   -DKBC_PROGRAM=
cmake_minimum_required(VERSION 3.25)
foreach(var SOURCE_DIR WORK_DIR GENERATOR KBC_PROGRAM)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_shared_test.cmake needs -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
set(build ${WORK_DIR}/kbc)
set(args -S ${SOURCE_DIR} -B ${build} -G ${GENERATOR} -DBUILD_SHARED_LIBS=ON -DCMAKE_BUILD_TYPE=Debug
    -DKBC_BUILD_TESTS=OFF -DKBC_BUILD_CLI=OFF -DKBC_BUILD_PYTHON=OFF -DKBC_WITH_MUJOCO=OFF -DKBC_INSTALL=ON)
if(COMPILER_LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()
foreach(step "configure;${CMAKE_COMMAND};${args}" "build;${CMAKE_COMMAND};--build;${build}")
  list(POP_FRONT step what)
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("== ${what} kbc with BUILD_SHARED_LIBS=ON\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc})")
  endif()
endforeach()
foreach(library kbc_engine kbc_plants kbc_predictors)
  file(GLOB shared ${build}/*/lib${library}.so ${build}/lib${library}.so)
  if(NOT shared)
    message(FATAL_ERROR "the shared build made no lib${library}.so")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -DKBC_BUILD_DIR=${build} -DWORK_DIR=${WORK_DIR}/host
                        -DHOST_SOURCE_DIR=${SOURCE_DIR}/tests/host -DGENERATOR=${GENERATOR} -DBUILD_TYPE=Debug
                        -DKBC_PROGRAM=${KBC_PROGRAM} -DEXPECT_SHARED=ON -P ${SOURCE_DIR}/tests/host/run_host_test.cmake
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the host test against the shared build failed (${rc})")
endif()
