find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)

# The scenario layer (loader, trajectories, runner, reports): used by the CLI and the tests.
add_library(kbc_scenario STATIC kbc/scenario.cpp kbc/trajectory.cpp kbc/trajectory_segments.cpp kbc/runner.cpp kbc/series_memory.cpp kbc/report.cpp kbc/rule_test.cpp kbc/explain.cpp kbc/learned.cpp kbc/scenario_plants.cpp kbc/faults.cpp kbc/watch.cpp kbc/certify.cpp)
target_sources(kbc_scenario PRIVATE kbc/recovery.cpp kbc/run_checks.cpp)  # recovery after a fault; a run's warnings
target_sources(kbc_scenario PRIVATE kbc/loop_check.cpp)  # what validate tells of a known loop
target_include_directories(kbc_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kbc)
target_link_libraries(kbc_scenario PUBLIC kbc::kbc PRIVATE kbc_yaml_internal nlohmann_json::nlohmann_json kbc_warnings)

add_executable(kbc_cli kbc/main.cpp kbc/cli_common.cpp kbc/cmd_run.cpp kbc/cmd_validate.cpp kbc/cmd_test.cpp
  kbc/cmd_explain.cpp kbc/cmd_compile.cpp kbc/compile_rules.cpp)
set_target_properties(kbc_cli PROPERTIES OUTPUT_NAME kbc)
target_link_libraries(kbc_cli PRIVATE kbc_scenario kbc_yaml_internal CLI11::CLI11 spdlog::spdlog kbc_warnings)
target_link_libraries(kbc_cli PRIVATE kbc_codegen)  # kbc compile: the generator, opt-in (codegen/)

# kbc run --out's figures (gnuplot) and kbc sweep's parameter grid (threads).
find_package(Threads REQUIRED)
target_sources(kbc_scenario PRIVATE kbc/plots.cpp kbc/sweep.cpp)
target_sources(kbc_scenario PRIVATE kbc/atomic_write.cpp)  # every output file, whole or not at all
target_link_libraries(kbc_scenario PRIVATE Threads::Threads)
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
# The allocation hook (replaced operator new and malloc, alloc_counter.hpp): an object library, so that a
# program that links it always gets the replacement, whatever it references. The kbc executable and the test
# binary link it; run_bench counts with it.
add_library(kbc_alloc_counter OBJECT alloc_counter/alloc_counter.cpp)
target_include_directories(kbc_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/alloc_counter)
target_link_libraries(kbc_alloc_counter PRIVATE kbc_warnings)

# kbc bench's measurement (tools/kbc/bench*.cpp): run by the CLI and by the count tests.
add_library(kbc_bench STATIC kbc/bench.cpp kbc/bench_measure.cpp kbc/bench_stats.cpp kbc/bench_replicated.cpp
  kbc/bench_irrelevant.cpp kbc/bench_report.cpp kbc/bench_hand.cpp kbc/bench_realtime.cpp)
target_include_directories(kbc_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/alloc_counter)
target_link_libraries(kbc_bench PUBLIC kbc_scenario PRIVATE kbc_warnings)
target_sources(kbc_cli PRIVATE kbc/cmd_bench.cpp)
target_link_libraries(kbc_cli PRIVATE kbc_bench kbc_alloc_counter)
