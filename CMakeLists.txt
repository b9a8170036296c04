# kbc — hierarchical knowledge-based control: a production-rule engine that modifies only the
# reference input of an untouched servo loop (Shin & Cui). See README.md and ../shared/DESIGN.md.
cmake_minimum_required(VERSION 3.25)
project(kbc VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)

option(KBC_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(KBC_BUILD_CLI "Build the kbc command-line program" ${PROJECT_IS_TOP_LEVEL})
option(KBC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 CONFIG REQUIRED)
find_package(spdlog 1.10 CONFIG REQUIRED)
if(NOT TARGET yaml-cpp::yaml-cpp)  # yaml-cpp 0.7 exports an un-namespaced target
  add_library(yaml-cpp::yaml-cpp INTERFACE IMPORTED)
  target_link_libraries(yaml-cpp::yaml-cpp INTERFACE yaml-cpp)
endif()

add_library(kbc_warnings INTERFACE)
target_compile_options(kbc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<BOOL:${KBC_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(engine)
add_subdirectory(plants)
add_subdirectory(predictors)

# The umbrella target a host program links: kbc::kbc.
add_library(kbc INTERFACE)
add_library(kbc::kbc ALIAS kbc)
target_link_libraries(kbc INTERFACE kbc_engine kbc_plants kbc_predictors)

if(KBC_BUILD_CLI)
  add_subdirectory(tools)
endif()

if(KBC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
