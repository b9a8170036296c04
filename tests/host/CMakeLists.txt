# A host program built against an installed kbc, as an application would be: its own project, nothing
# from the kbc source tree. The test suite configures it with -DCMAKE_PREFIX_PATH=<fresh install prefix>
# (tests/host/run_host_test.cmake); by hand:
#   cmake --install build/dev --prefix /tmp/kbc && cmake -S tests/host -B /tmp/host -DCMAKE_PREFIX_PATH=/tmp/kbc
#   cmake --build /tmp/host && /tmp/host/kbc_host
cmake_minimum_required(VERSION 3.25)
project(kbc_host_example LANGUAGES CXX)

option(KBC_HOST_WITH_MUJOCO "Also link the optional kbc::mujoco component" OFF)
if(KBC_HOST_WITH_MUJOCO)
  find_package(kbc 0.1 CONFIG REQUIRED COMPONENTS mujoco)
else()
  find_package(kbc 0.1 CONFIG REQUIRED)
endif()
message(STATUS "kbc ${kbc_VERSION} from ${kbc_DIR}; rule bases in ${kbc_RULES_DIR}")

add_executable(kbc_host main.cpp)
# The paper's rules compiled to C++ at build time (kbc compile): the engine runs them for paper.yaml.
kbc_compile_rules(kbc_host ${kbc_RULES_DIR}/paper.yaml paper_rules)
target_compile_features(kbc_host PRIVATE cxx_std_17)
target_link_libraries(kbc_host PRIVATE kbc::kbc $<$<BOOL:${KBC_HOST_WITH_MUJOCO}>:kbc::mujoco>)
target_compile_definitions(kbc_host PRIVATE KBC_HOST_DEFAULT_RULES="${kbc_RULES_DIR}/paper.yaml")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kbc_host PRIVATE -Wall -Wextra -Wpedantic -Werror)  # kbc's headers stay warning-free
endif()

# A host of kbc::sim, the scenario runner: it registers a plant type of its own and runs lag.yaml with it.
add_executable(kbc_sim_host sim_host.cpp)
target_compile_features(kbc_sim_host PRIVATE cxx_std_17)
target_link_libraries(kbc_sim_host PRIVATE kbc::sim)
target_compile_definitions(kbc_sim_host PRIVATE KBC_HOST_DEFAULT_RULES="${kbc_RULES_DIR}/paper.yaml")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kbc_sim_host PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
