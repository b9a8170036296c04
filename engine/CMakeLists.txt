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

# The strict YAML reader, shared with the scenario loader under tools/ (never a public header, never
# installed or exported: only kbc_scenario and the CLI link it).
add_library(kbc_yaml_internal INTERFACE)
target_include_directories(kbc_yaml_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kbc_yaml_internal INTERFACE yaml-cpp::yaml-cpp PkgConfig::libyaml)
