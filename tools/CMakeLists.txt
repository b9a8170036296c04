find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)

# What the kbc program adds to kbc::sim: kbc run --out's figures (gnuplot) and the watching of rule and learned
# files for reload (kbc run --watch); the tests link it too. The product (scenarios, the run loop, reports,
# sweep, explain, rule tests) is kbc::sim (engine/src/sim).
add_library(kbc_cli_support STATIC kbc/plots.cpp kbc/watch.cpp)
target_include_directories(kbc_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kbc)
target_link_libraries(kbc_cli_support PUBLIC kbc_sim kbc::kbc PRIVATE kbc_warnings)
if(TARGET kbc_plants_mujoco)
  target_link_libraries(kbc_cli_support PUBLIC kbc_sim_mujoco)  # plant type 'mujoco' (use_mujoco_arm)
endif()

add_executable(kbc_cli kbc/main.cpp kbc/cli_common.cpp kbc/cmd_run.cpp kbc/cmd_validate.cpp kbc/cmd_test.cpp
  kbc/cmd_explain.cpp kbc/cmd_compile.cpp kbc/compile_rules.cpp)
set_target_properties(kbc_cli PROPERTIES OUTPUT_NAME kbc)
target_link_libraries(kbc_cli PRIVATE kbc_cli_support kbc_yaml_internal CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json kbc_warnings)
target_link_libraries(kbc_cli PRIVATE kbc_codegen)  # kbc compile: the generator, opt-in (engine/codegen)
target_sources(kbc_cli PRIVATE kbc/cmd_sweep.cpp)
target_compile_definitions(kbc_cli PRIVATE KBC_VERSION="${PROJECT_VERSION}")  # kbc --version
# kbc --version also gives the commit (tools/kbc/version.cmake, rerun at every build) and the build type.
set(KBC_GIT_COMMIT "" CACHE STRING "The commit kbc --version reports when the source is not a git checkout (a tarball)")
add_custom_target(kbc_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/kbc_git_commit.cpp
          "-DCOMMIT_FALLBACK=${KBC_GIT_COMMIT}" -P ${CMAKE_CURRENT_SOURCE_DIR}/kbc/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/kbc_git_commit.cpp VERBATIM)
target_sources(kbc_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/kbc_git_commit.cpp)
add_dependencies(kbc_cli kbc_git_commit)
target_compile_definitions(kbc_cli PRIVATE "KBC_BUILD_TYPE=\"$<CONFIG>\"")
# The benchmarks beside the product (tools/bench: the measurement, the allocation counter, experiments);
# `kbc bench` is the command over them.
add_subdirectory(bench)
target_sources(kbc_cli PRIVATE kbc/cmd_bench.cpp)
target_link_libraries(kbc_cli PRIVATE kbc_bench kbc_alloc_counter)
