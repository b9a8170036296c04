# Fuzz targets for the rule-file loader, the expression compiler, the scenario loader and the loaders of
# learned files and CSV trajectories (README.md).
# With KBC_BUILD_FUZZERS (clang, the `fuzz` preset) they are libFuzzer programs; otherwise (gcc, every
# normal build) each gets replay_main.cpp. Either way `ctest` runs each one once on its committed
# corpus, so every seed and every past finding stays a regression test.
if(NOT TARGET kbc_cli_support)  # the shipped compiled rules are built with the CLI
  return()
endif()

# rules/paper.yaml compiled (engine/codegen/CMakeLists.txt): fuzz_common.hpp runs its mutants compiled and interpreted.
add_library(kbc_fuzz_paper STATIC)
kbc_compile_rules(kbc_fuzz_paper ${PROJECT_SOURCE_DIR}/rules/paper.yaml fuzz_paper_rules)
foreach(name rules expression scenario learned_csv)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE kbc::kbc kbc_fuzz_paper kbc_warnings)
  if(KBC_BUILD_FUZZERS)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
  endif()
  file(GLOB seeds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}/*)
  list(SORT seeds)
  add_test(NAME "fuzz corpus: ${name}" COMMAND fuzz_${name} ${seeds})
  set_tests_properties("fuzz corpus: ${name}" PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
foreach(name scenario learned_csv)
  target_link_libraries(fuzz_${name} PRIVATE kbc_cli_support kbc_yaml_internal)
  target_compile_definitions(fuzz_${name} PRIVATE KBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
