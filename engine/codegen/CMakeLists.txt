# kbc::codegen: the opt-in rules-to-C++ generator (kbc/codegen/codegen.hpp), outside kbc::engine. The engine
# only runs what it generates (kbc/rules/compiled.hpp); the kbc CLI interprets every rule base it loads.
add_library(kbc_codegen STATIC src/compiled_codegen.cpp src/compiled_decision.cpp)
add_library(kbc::codegen ALIAS kbc_codegen)
target_include_directories(kbc_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kbc_codegen PUBLIC kbc_engine PRIVATE kbc_warnings)

# kbc_compile_rules RULES OUT SYMBOL, run by the function below at build time.
add_executable(kbc_compile_rules src/compile_main.cpp)
target_link_libraries(kbc_compile_rules PRIVATE kbc_codegen kbc_warnings)

# kbc_compile_rules(TARGET RULES_FILE SYMBOL): generates RULES_FILE as C++ at build time (regenerated when
# the file changes) and adds it to TARGET, which then defines `extern const kbc::CompiledRuleBase SYMBOL;`
# to pass in EngineOptions::compiled. The file is built with -ffp-contract=off: the interpreter's
# arithmetic, bit for bit.
function(kbc_compile_rules target rules_file symbol)
  get_filename_component(rules_path ${rules_file} ABSOLUTE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/kbc_compiled_rules/${symbol}.cpp)
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/kbc_compiled_rules
                     COMMAND kbc_compile_rules ${rules_path} ${out} ${symbol}
                     DEPENDS kbc_compile_rules ${rules_path} COMMENT "Compiling ${rules_file} to C++ (${symbol})" VERBATIM)
  target_sources(${target} PRIVATE ${out})
  set_source_files_properties(${out} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
  target_link_libraries(${target} PRIVATE kbc_engine)
endfunction()
