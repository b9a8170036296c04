add_library(kbc_engine
  src/rules/diagnostics.cpp
  src/rules/expression_compiler.cpp
  src/rules/expression_fuse.cpp
  src/rules/expression_eval.cpp
  src/rules/builtins.cpp
  src/rules/rule_base.cpp
  src/rules/rule_loader.cpp
  src/rules/rule_loader_declarations.cpp
  src/rules/rule_loader_rules.cpp
  src/rules/rule_loader_actions.cpp
  src/rules/rule_loader_goals.cpp
  src/rules/rule_scope.cpp
  src/rules/working_memory.cpp
  src/rules/agenda.cpp
  src/rules/trace.cpp
  src/rules/engine.cpp
  src/rules/engine_state.cpp
  src/rules/engine_compiled.cpp
  src/rules/engine_compiled_rules.cpp
  src/rules/compiled_fingerprint.cpp
  src/rules/engine_plan.cpp
  src/rules/engine_plan_direct.cpp
  src/rules/engine_direct.cpp
  src/rules/engine_memory.cpp
  src/rules/engine_match.cpp
  src/rules/backward.cpp
  src/control/controller.cpp
  src/control/controller_guards.cpp
  src/control/events.cpp
  src/control/controller_state.cpp
  src/yaml/yaml_reader.cpp
  src/yaml/yaml_locations.cpp
  src/yaml/yaml_values.cpp
  src/yaml/did_you_mean.cpp
  src/yaml/structure_check.cpp
  src/yaml/structure_check_fast.cpp
  src/yaml/text_scan.cpp)
add_library(kbc::engine ALIAS kbc_engine)
target_include_directories(kbc_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# yaml-cpp is private: no public header includes it. kbc_warnings is a build-only flag set, kept out of the
# exported link interface (a static kbc_engine would otherwise name it as $<LINK_ONLY:kbc_warnings>).
target_link_libraries(kbc_engine PRIVATE yaml-cpp::yaml-cpp PkgConfig::libyaml $<BUILD_INTERFACE:kbc_warnings>)
set_target_properties(kbc_engine PROPERTIES EXPORT_NAME engine)
target_compile_features(kbc_engine PUBLIC cxx_std_17)  # the public headers need C++17; hosts get it too

# The strict YAML reader's header, for kbc_sim's sources, the CLI and the tests (never a public header, never
# installed or exported; its code is in kbc_engine).
add_library(kbc_yaml_internal INTERFACE)
target_include_directories(kbc_yaml_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kbc_yaml_internal INTERFACE yaml-cpp::yaml-cpp PkgConfig::libyaml)

# kbc::sim, the scenario runner as a library (src/sim, kbc/sim/*.hpp): scenario loading, trajectories, the
# plants and predictors a scenario names (registry.hpp: a host registers its own), the run loop, metrics,
# faults, learned knowledge, reports, sweep, explain and rule tests. The kbc program is thin commands over
# it. plants/ and predictors/ are added after this directory; their targets are linked by name.
find_package(nlohmann_json 3.10 CONFIG REQUIRED)  # header-only, private: summary.json and the sweep's JSON
find_package(Threads REQUIRED)                    # the sweep's worker threads
add_library(kbc_sim
  src/sim/scenario.cpp src/sim/scenario_predictor.cpp src/sim/scenario_trajectory.cpp src/sim/scenario_plants.cpp
  src/sim/registry.cpp src/sim/config_node.cpp
  src/sim/trajectory.cpp src/sim/trajectory_segments.cpp src/sim/runner.cpp src/sim/series_memory.cpp
  src/sim/faults.cpp src/sim/recovery.cpp src/sim/run_checks.cpp src/sim/report.cpp src/sim/learned.cpp
  src/sim/sweep.cpp src/sim/explain.cpp src/sim/rule_test.cpp src/sim/loop_check.cpp src/sim/certify.cpp
  src/sim/atomic_write.cpp src/sim/checkpoint.cpp src/sim/nominal_prior.cpp)
add_library(kbc::sim ALIAS kbc_sim)
target_include_directories(kbc_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src/sim)
target_link_libraries(kbc_sim PUBLIC kbc_engine kbc_plants kbc_predictors
  PRIVATE yaml-cpp::yaml-cpp PkgConfig::libyaml Threads::Threads $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:kbc_warnings>)
set_target_properties(kbc_sim PROPERTIES EXPORT_NAME sim)

# Plant type 'mujoco' for scenarios (mujoco_plant.hpp): only where MuJoCo is built, and only in the build
# tree (the CLI and the tests link it), so that the installed kbc::sim never needs MuJoCo.
add_library(kbc_sim_mujoco STATIC EXCLUDE_FROM_ALL src/sim/mujoco_plant.cpp)
target_include_directories(kbc_sim_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kbc_sim_mujoco PUBLIC kbc_sim PRIVATE kbc_plants_mujoco yaml-cpp::yaml-cpp kbc_warnings)
