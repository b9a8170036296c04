# kbc — hierarchical knowledge-based control: a production-rule engine that modifies only the
# reference input of an untouched servo loop (Shin & Cui). See README.md.
cmake_minimum_required(VERSION 3.25)
project(kbc VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(KBC_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(KBC_BUILD_CLI "Build the kbc command-line program" ${PROJECT_IS_TOP_LEVEL})
option(KBC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(KBC_INSTALL "Generate install rules and the kbc CMake package" ${PROJECT_IS_TOP_LEVEL})
option(KBC_BUILD_FUZZERS "Build tests/fuzz as libFuzzer programs (clang; the fuzz preset)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 CONFIG REQUIRED)
# libyaml (Debian libyaml-dev): the fast structural pass of the YAML reader (structure_check_fast.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(libyaml REQUIRED IMPORTED_TARGET yaml-0.1)
find_package(spdlog 1.10 CONFIG REQUIRED)
if(NOT TARGET yaml-cpp::yaml-cpp)  # yaml-cpp 0.7 exports an un-namespaced target
  add_library(yaml-cpp::yaml-cpp INTERFACE IMPORTED)
  target_link_libraries(yaml-cpp::yaml-cpp INTERFACE yaml-cpp)
endif()

add_library(kbc_warnings INTERFACE)
target_compile_options(kbc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<BOOL:${KBC_WARNINGS_AS_ERRORS}>:-Werror>)

# Profile-guided optimisation (GCC), for tools/build_pgo: "generate" instruments every target, writing
# profiles into KBC_PGO_DIR when a program runs; "use" compiles with them. The two builds must share one
# build directory: a profile is named after its object file.
set(KBC_PGO "" CACHE STRING "Profile-guided optimisation phase: empty (off), generate or use (see tools/build_pgo)")
set_property(CACHE KBC_PGO PROPERTY STRINGS "" generate use)
set(KBC_PGO_DIR "${CMAKE_BINARY_DIR}/pgo-profile" CACHE PATH "Where the PGO profiles are written and read")
if(NOT KBC_PGO STREQUAL "" AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(FATAL_ERROR "KBC_PGO uses GCC's profile flags (-fprofile-dir, .gcda files); the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
if(KBC_PGO STREQUAL "generate")
  add_compile_options(-fprofile-generate -fprofile-update=prefer-atomic "-fprofile-dir=${KBC_PGO_DIR}")
  add_link_options(-fprofile-generate)
elseif(KBC_PGO STREQUAL "use")
  # Code the training never ran has no profile (-Wmissing-profile); it is compiled as without one.
  add_compile_options(-fprofile-use -fprofile-correction -Wno-missing-profile "-fprofile-dir=${KBC_PGO_DIR}")
elseif(NOT KBC_PGO STREQUAL "")
  message(FATAL_ERROR "KBC_PGO must be empty, generate or use, not '${KBC_PGO}'")
endif()

# libFuzzer's coverage instrumentation for all of kbc; tests/fuzz links its targets with -fsanitize=fuzzer.
if(KBC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KBC_BUILD_FUZZERS needs clang (libFuzzer), e.g. cmake --preset fuzz")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The Python module kbc (python/, pybind11): on by default when pybind11 is found. Its interpreter is the
# first of /usr/bin/python3 and the python3 on PATH that imports numpy (the Debian packages tools/setup
# installs), unless Python_EXECUTABLE is given. The libraries linked into the module are made
# position-independent (python/CMakeLists.txt).
if(NOT DEFINED Python_EXECUTABLE)
  foreach(candidate /usr/bin/python3 python3)
    find_program(kbc_python_candidate NAMES ${candidate} NO_CACHE)
    if(kbc_python_candidate)
      execute_process(COMMAND ${kbc_python_candidate} -c "import numpy" RESULT_VARIABLE numpy_missing
                      OUTPUT_QUIET ERROR_QUIET)
      if(numpy_missing EQUAL 0)
        set(Python_EXECUTABLE ${kbc_python_candidate} CACHE FILEPATH "The Python interpreter of the kbc module")
        break()
      endif()
    endif()
    unset(kbc_python_candidate)
  endforeach()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
option(KBC_BUILD_PYTHON "Build the Python module kbc (python/; needs pybind11, Python and numpy)" ${pybind11_FOUND})
if(KBC_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "KBC_BUILD_PYTHON needs pybind11 (Debian pybind11-dev, python3-dev, python3-numpy: tools/setup)")
  endif()
endif()

# Installed shared libraries find each other beside themselves (libkbc_sim.so needs libkbc_plants.so, ...):
# a host's RUNPATH does not serve a library's own dependencies.
if(BUILD_SHARED_LIBS AND NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN")
endif()

add_subdirectory(engine)
add_subdirectory(engine/codegen)  # kbc::codegen, the opt-in rules-to-C++ generator
add_subdirectory(plants)
add_subdirectory(predictors)

# The umbrella target a host program links: kbc::kbc (engine + plants + predictors). An INTERFACE library has
# no output file, so it cannot clash with the CLI, whose target is kbc_cli (OUTPUT_NAME kbc). In the build tree
# it also brings the optional MuJoCo arm; installed, that is the separate, optional kbc::mujoco.
add_library(kbc INTERFACE)
add_library(kbc::kbc ALIAS kbc)
target_link_libraries(kbc INTERFACE kbc_engine kbc_plants kbc_predictors)
if(TARGET kbc_plants_mujoco)
  target_link_libraries(kbc INTERFACE $<BUILD_INTERFACE:kbc_plants_mujoco>)
endif()
set_target_properties(kbc PROPERTIES EXPORT_NAME kbc)

if(KBC_BUILD_CLI)
  add_subdirectory(tools)
endif()

if(KBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(KBC_BUILD_PYTHON AND KBC_BUILD_CLI)  # the module binds the scenario layer, built with the CLI
  add_subdirectory(python)
endif()

# Install: the libraries, their public headers, the CLI, the paper's rule base, and a CMake package so that a
# host writes find_package(kbc CONFIG REQUIRED) + target_link_libraries(app PRIVATE kbc::kbc) (or kbc::sim, the
# scenario runner).
# tests/host is such a host, built against a fresh install by the test suite.
if(KBC_INSTALL)
  set(KBC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kbc)
  set(KBC_INSTALL_RULESDIR ${CMAKE_INSTALL_DATADIR}/kbc/rules)
  set(KBC_INSTALL_BINDIR ${CMAKE_INSTALL_BINDIR})
  install(TARGETS kbc_engine kbc_plants kbc_predictors kbc_sim kbc EXPORT kbcTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY engine/include/ predictors/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(TARGET kbc_plants_mujoco)
    install(DIRECTORY plants/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  else()
    install(DIRECTORY plants/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN mujoco_arm.hpp EXCLUDE)
  endif()
  install(EXPORT kbcTargets NAMESPACE kbc:: DESTINATION ${KBC_INSTALL_CMAKEDIR})
  if(TARGET kbc_plants_mujoco)  # its own export set: the package finds MuJoCo only for this component
    install(TARGETS kbc_plants_mujoco EXPORT kbcMujocoTargets
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(EXPORT kbcMujocoTargets NAMESPACE kbc:: DESTINATION ${KBC_INSTALL_CMAKEDIR})
    install(DIRECTORY plants/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kbc/models)
  endif()
  if(TARGET kbc_cli)
    install(TARGETS kbc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(FILES rules/paper.yaml DESTINATION ${KBC_INSTALL_RULESDIR})
  # Only an installed package: the generated files sit in package/ and are usable once installed.
  configure_package_config_file(cmake/kbcConfig.cmake.in ${PROJECT_BINARY_DIR}/package/kbcConfig.cmake
                                INSTALL_DESTINATION ${KBC_INSTALL_CMAKEDIR} PATH_VARS KBC_INSTALL_RULESDIR KBC_INSTALL_BINDIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/kbcConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)  # 0.x: a minor release may break the API
  install(FILES ${PROJECT_BINARY_DIR}/package/kbcConfig.cmake ${PROJECT_BINARY_DIR}/package/kbcConfigVersion.cmake
          DESTINATION ${KBC_INSTALL_CMAKEDIR})
  # kbc.pc beside the CMake package, for hosts built without CMake. The static libraries need the private
  # dependencies linked too, so they are plain Requires then; with BUILD_SHARED_LIBS, Requires.private.
  file(RELATIVE_PATH pc_to_prefix /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)  # relocatable: from the .pc
  set(KBC_PC_PREFIX "\${pcfiledir}/${pc_to_prefix}")
  set(KBC_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(KBC_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  set(KBC_PC_RULESDIR "\${prefix}/${KBC_INSTALL_RULESDIR}")
  if(BUILD_SHARED_LIBS)
    set(KBC_PC_REQUIRES "")
    set(KBC_PC_REQUIRES_PRIVATE "yaml-cpp yaml-0.1")
  else()
    set(KBC_PC_REQUIRES "yaml-cpp yaml-0.1")
    set(KBC_PC_REQUIRES_PRIVATE "")
  endif()
  configure_file(cmake/kbc.pc.in ${PROJECT_BINARY_DIR}/package/kbc.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/package/kbc.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
