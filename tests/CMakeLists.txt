find_package(Catch2 2.13 CONFIG REQUIRED)
include(Catch)

# Catch2 tests, one binary per layer: tests/LAYER/*.cpp becomes kbc_LAYER_tests, each TEST_CASE a CTest
# test "LAYER: NAME". A layer's binary links only that layer and the ones below it, so the engine's tests
# build without the predictors, plants, scenario runner or CLI (-DKBC_BUILD_CLI=OFF builds them alone).
# tests/support holds the fixtures and Catch2's main that the layers share.
add_library(kbc_test_main OBJECT support/test_main.cpp)
target_link_libraries(kbc_test_main PUBLIC Catch2::Catch2)
# The allocation hook (replaced operator new and malloc): an object library, so that a program that links it
# always gets the replacement. The CLI defines it when it is built; the tests need it without the CLI too.
if(NOT TARGET kbc_alloc_counter)
  add_library(kbc_alloc_counter OBJECT ${PROJECT_SOURCE_DIR}/tools/bench/alloc_counter/alloc_counter.cpp)
  target_include_directories(kbc_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR}/tools/bench/alloc_counter
                             PRIVATE ${PROJECT_SOURCE_DIR}/engine/src/sim)  # address_sanitizer.hpp
endif()
function(kbc_layer_tests layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  add_executable(kbc_${layer}_tests ${sources})
  target_link_libraries(kbc_${layer}_tests PRIVATE kbc_test_main kbc_alloc_counter Catch2::Catch2 kbc_warnings ${ARGN})
  target_include_directories(kbc_${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(kbc_${layer}_tests PRIVATE KBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(kbc_${layer}_tests TEST_PREFIX "${layer}: " PROPERTIES TIMEOUT 120)
endfunction()
kbc_layer_tests(engine kbc_engine kbc_yaml_internal)
kbc_layer_tests(plants kbc_plants)
if(TARGET kbc_plants_mujoco)
  target_link_libraries(kbc_plants_tests PRIVATE kbc_plants_mujoco)
endif()
kbc_layer_tests(predictors kbc_predictors kbc_plants)
if(NOT TARGET kbc_cli_support)  # the layers above are tested as the kbc program runs them, with the CLI
  return()
endif()
# sim, cli and bench run scenarios as the kbc program does (tests/support/shipped_in_use.cpp, in each of their
# binaries: the shipped compiled rules, plant type 'mujoco' where built).
kbc_layer_tests(sim kbc_sim kbc_cli_support kbc_yaml_internal)
# Compiled code for sim/test_compiled.cpp: random expressions and random rule bases generated as C++ at build
# time (tests/compiled/), which the test draws again from the same seeds and holds to the interpreter.
add_executable(kbc_make_compiled_tests compiled/make_compiled_tests.cpp)
target_include_directories(kbc_make_compiled_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${CMAKE_CURRENT_SOURCE_DIR}/compiled)
target_link_libraries(kbc_make_compiled_tests PRIVATE kbc_codegen kbc_warnings)
set(test_compiled_dir ${CMAKE_CURRENT_BINARY_DIR}/compiled)
file(MAKE_DIRECTORY ${test_compiled_dir})
add_custom_command(OUTPUT ${test_compiled_dir}/expressions.cpp ${test_compiled_dir}/random_rules.cpp
                   COMMAND kbc_make_compiled_tests ${test_compiled_dir} DEPENDS kbc_make_compiled_tests
                   COMMENT "Compiling the random expressions and rule bases of test_compiled.cpp" VERBATIM)
add_library(kbc_test_compiled STATIC ${test_compiled_dir}/expressions.cpp ${test_compiled_dir}/random_rules.cpp)
target_link_libraries(kbc_test_compiled PUBLIC kbc_engine)
target_compile_options(kbc_test_compiled PRIVATE -ffp-contract=off)
target_link_libraries(kbc_sim_tests PRIVATE kbc_test_compiled kbc_codegen)
# rules/paper.yaml compiled as a host compiles it (engine/codegen/CMakeLists.txt): test_compiled.cpp's `test_paper_rules`.
kbc_compile_rules(kbc_test_compiled ${PROJECT_SOURCE_DIR}/rules/paper.yaml test_paper_rules)
target_include_directories(kbc_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/compiled)
kbc_layer_tests(cli kbc_sim kbc_cli_support kbc_yaml_internal)
# Counts, not times, of kbc bench (tests/bench/test_counts.cpp): see the ctests at the end.
kbc_layer_tests(bench kbc_bench kbc_cli_support)
foreach(layer sim cli bench)
  target_sources(kbc_${layer}_tests PRIVATE support/shipped_in_use.cpp)
endforeach()
file(GLOB unsorted_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
if(unsorted_tests)  # a branch that still adds tests under tests/unit: built until they move to their layer
  kbc_layer_tests(unit kbc_sim kbc_cli_support kbc_bench kbc_yaml_internal kbc_test_compiled)
  target_include_directories(kbc_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/compiled)
endif()

# Every scenario runs end to end through the CLI; and gives the same trace and summary with the direct
# groups (engine_direct.cpp) as with every group through the agenda: same_run KBC SCENARIO OUT OVERRIDE WHAT runs it as it
# is and with --set OVERRIDE, and compares.
set(same_run [=[
kbc=$1 scenario=$2 out=$3 override=$4 what=$5
rm -rf "$out"
PATH=/nonexistent "$kbc" run "$scenario" --out "$out/default" >/dev/null 2>&1 || { echo "kbc run failed"; exit 1; }
PATH=/nonexistent "$kbc" run "$scenario" --out "$out/override" --set "$override" >/dev/null 2>&1 ||
  { echo "kbc run --set $override failed"; exit 1; }
cmp "$out/default/trace.csv" "$out/override/trace.csv" && cmp "$out/default/summary.json" "$out/override/summary.json" ||
  { echo "$what change the run"; exit 1; }
echo "same trace.csv ($(wc -l <"$out/default/trace.csv") lines) and summary.json"
]=])
file(GLOB scenario_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(scenario ${scenario_files})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME "scenario: ${name}" COMMAND kbc_cli run ${scenario} --format json)
  add_test(NAME "validate: ${name}" COMMAND kbc_cli validate ${scenario})
  add_test(NAME "direct groups: ${name}"
           COMMAND sh -c "${same_run}" same_run $<TARGET_FILE:kbc_cli> ${scenario}
                   ${CMAKE_CURRENT_BINARY_DIR}/direct-groups/${name} controller.direct_groups=false "direct groups")
endforeach()
add_test(NAME "kbc compile: paper.yaml as kbc_compile_rules() compiles it, and bad input"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compiled/check_kbc_compile.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/kbc_compiled_rules/test_paper_rules.cpp ${CMAKE_CURRENT_BINARY_DIR}/kbc-compile)
add_test(NAME "validate: rules/paper.yaml" COMMAND kbc_cli validate ${PROJECT_SOURCE_DIR}/rules/paper.yaml)

# The held-out suite (scenarios/heldout/, cases kbc was not tuned on; not in the per-scenario tests above):
# every case must load, and kbc is never worse than the servo alone over a whole run on any case and axis it
# moved (tools/heldout_table --check; label heldout; asan_slow: 78 cases, each run twice). An axis kbc never
# moved can only change through the plant's coupling to the others; the table flags it "coupled".
file(GLOB heldout_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/heldout/*.yaml)
add_test(NAME "validate: held-out suite" COMMAND kbc_cli validate ${heldout_files})
option(KBC_HELDOUT_GATE "Run the held-out gate: kbc no worse than the servo alone on every held-out case" ON)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "heldout: kbc never worse than the servo alone (improvement >= 1 on every axis it moved)"
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/heldout_table --kbc $<TARGET_FILE:kbc_cli> --check)
  set_tests_properties("heldout: kbc never worse than the servo alone (improvement >= 1 on every axis it moved)"
                       PROPERTIES LABELS "heldout;asan_slow" TIMEOUT 900)
  if(NOT KBC_HELDOUT_GATE)
    set_tests_properties("heldout: kbc never worse than the servo alone (improvement >= 1 on every axis it moved)" PROPERTIES DISABLED TRUE)
  endif()
  add_test(NAME "heldout: the gate fails on an axis kbc moved and made worse, not on one it never moved"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/heldout_gate.py ${PROJECT_SOURCE_DIR}/tools/heldout_table)
  # The cases that were worse than the servo alone and no longer are (a stuck reading learned from; a
  # delay the model does not know), gated by default: 4 runs, a few seconds.
  add_test(NAME "heldout: the mended cases stay no worse than the servo alone"
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/heldout_table --kbc $<TARGET_FILE:kbc_cli> --check
                   ${PROJECT_SOURCE_DIR}/scenarios/heldout/fault_stuck_long.yaml ${PROJECT_SOURCE_DIR}/scenarios/heldout/delay2_untold.yaml)
  # After a plant change kbc tracks again (tools/recovery: |e| back within 2 x its pre-change largest for
  # the rest of the run) within 30 samples: the first reading after the change's outlier still errs, and the model relearns.
  add_test(NAME "heldout: after a plant change kbc tracks again within 30 samples (tools/recovery)"
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/recovery --kbc $<TARGET_FILE:kbc_cli> --check 30
                   ${PROJECT_SOURCE_DIR}/scenarios/heldout/gain_rise.yaml ${PROJECT_SOURCE_DIR}/scenarios/heldout/gain_drop.yaml
                   ${PROJECT_SOURCE_DIR}/scenarios/heldout/pole_shift.yaml)
  set_tests_properties("heldout: after a plant change kbc tracks again within 30 samples (tools/recovery)" PROPERTIES LABELS "heldout")
  set_tests_properties("heldout: the mended cases stay no worse than the servo alone" PROPERTIES LABELS "heldout")
endif()

# YAML rule tests (kbc test), and proof that they can fail.
file(GLOB rule_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rules/*.yaml)
add_test(NAME "rule tests: tests/rules" COMMAND kbc_cli test ${rule_tests})
add_test(NAME "rule tests: a broken rule fails its test"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rules/check_broken_rule.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR})

# The installed package, consumed as a host application would: a fresh `cmake --install` into a scratch prefix,
# then tests/host (its own CMake project) configured with -DCMAKE_PREFIX_PATH=<prefix>, built and run.
# (Not in a fuzzing build: its libraries carry libFuzzer instrumentation that a host does not link.)
if(KBC_INSTALL AND NOT KBC_BUILD_FUZZERS)
  add_test(NAME "host: install and build against the package"
           COMMAND ${CMAKE_COMMAND} -DKBC_BUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/host
                   -DHOST_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/host -DGENERATOR=${CMAKE_GENERATOR}
                   -DBUILD_TYPE=$<CONFIG> "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                   "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}" "-DPYTHON_EXECUTABLE=${Python_EXECUTABLE}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/host/run_host_test.cmake)
  set_tests_properties("host: install and build against the package" PROPERTIES TIMEOUT 300)
endif()
# BUILD_SHARED_LIBS: a second, Debug build of the libraries alone as shared libraries, installed, and
# tests/host and the pkg-config host linked against it once (host/run_shared_test.cmake). Its own build
# directory; with a compiler launcher (ccache) a rerun costs little.
if(KBC_INSTALL AND NOT KBC_BUILD_FUZZERS AND NOT BUILD_SHARED_LIBS AND TARGET kbc_cli)
  add_test(NAME "host: shared libraries (BUILD_SHARED_LIBS)"
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/host-shared
                   -DGENERATOR=${CMAKE_GENERATOR} -DKBC_PROGRAM=$<TARGET_FILE:kbc_cli>
                   "-DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}" -P ${CMAKE_CURRENT_SOURCE_DIR}/host/run_shared_test.cmake)
  set_tests_properties("host: shared libraries (BUILD_SHARED_LIBS)" PROPERTIES TIMEOUT 1800)
endif()

# kbc run --out's figures: rendered with gnuplot when it is on PATH; without it, a warning, the data and the
# script, and still exit 0.
set(plot_check [=[
kbc=$1 scenario=$2 out=$3 want=$4
rm -rf "$out" "$out.err"
if [ "$want" = none ]; then PATH=/nonexistent "$kbc" run "$scenario" --out "$out" >/dev/null 2>"$out.err"
else "$kbc" run "$scenario" --out "$out" >/dev/null 2>"$out.err"; fi || { cat "$out.err"; echo "kbc run failed"; exit 1; }
test -s "$out/trace.csv" && test -s "$out/plot.gp" || { echo "no trace.csv or plot.gp"; exit 1; }
if [ "$want" = none ]; then
  grep -q "gnuplot not found: wrote $out/plot.gp; run \`gnuplot $out/plot.gp\` to render" "$out.err" || { cat "$out.err"; exit 1; }
  ! test -e "$out/y.png" || { echo "rendered without gnuplot?"; exit 1; }
else
  test -s "$out/y.svg" && test -s "$out/y.png" || { cat "$out.err"; echo "no y.svg or y.png"; exit 1; }
  head -c 8 "$out/y.png" | od -An -c | grep -q "P   N   G" || { echo "y.png is not a PNG"; exit 1; }
fi
echo "ok: $(ls "$out")"
]=])
add_test(NAME "plots: without gnuplot, kbc run --out warns and writes the script"
         COMMAND sh -c "${plot_check}" plot_check $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}/scenarios/paper_linear_sine.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/plots-without-gnuplot none)
find_program(KBC_GNUPLOT gnuplot)
if(KBC_GNUPLOT)
  add_test(NAME "plots: kbc run --out renders SVG and PNG with gnuplot"
           COMMAND sh -c "${plot_check}" plot_check $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}/scenarios/paper_linear_sine.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/plots-with-gnuplot svg+png)
endif()
# No text that reaches a gnuplot script (the scenario's name, MuJoCo joint names, the --out path) runs a
# command: each of a set of payloads would leave a marker file if gnuplot executed it.
if(KBC_GNUPLOT)
  add_test(NAME "plots: no name or path in the script runs a command in gnuplot"
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_injection.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/plot-injection ${KBC_HAVE_MUJOCO})
  set_tests_properties("plots: no name or path in the script runs a command in gnuplot" PROPERTIES TIMEOUT 300)
endif()
# Outputs that cannot be written: 73 or 74 with PATH: error:, never exit 0, a half file, a followed link or a hang.
add_test(NAME "outputs: a write that fails exits 73 or 74, never 0, a half file or a hang"
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/failed_writes.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/failed-writes)
set_tests_properties("outputs: a write that fails exits 73 or 74, never 0, a half file or a hang" PROPERTIES TIMEOUT 300)

# kbc run --checkpoint-every / --resume: the same outputs as the run never stopped; foreign, broken or missing
# checkpoints refused with their exit codes.
add_test(NAME "run: a run resumed from a checkpoint gives the same trace.csv and summary.json, bad checkpoints refused"
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/checkpoint_resume.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/checkpoint-resume ${KBC_HAVE_MUJOCO})
set_tests_properties("run: a run resumed from a checkpoint gives the same trace.csv and summary.json, bad checkpoints refused"
                     PROPERTIES TIMEOUT 300)

# kbc explain and kbc sweep from the middle of a run (--step lists, --what-if on a clone, --resume, --from): the
# explanations and MS as without them, the refusals with their exit codes.
add_test(NAME "midrun: explain several samples, --what-if on a clone, --resume; sweep --from and --resume"
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/midrun.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/midrun ${KBC_HAVE_MUJOCO})
set_tests_properties("midrun: explain several samples, --what-if on a clone, --resume; sweep --from and --resume"
                     PROPERTIES TIMEOUT 300)
add_test(NAME "midrun: explaining sample 5 of a run of 10^8 samples keeps only the samples up to it"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/explain_memory.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties("midrun: explaining sample 5 of a run of 10^8 samples keeps only the samples up to it"
                     PROPERTIES LABELS "asan_slow")

# Fuzz targets; in normal builds they replay their committed corpus (tests/fuzz/README.md).
add_subdirectory(fuzz)

# kbc sweep: the same table whatever --jobs; a bad grid is caught before anything runs.
set(sweep_check [=[
kbc=$1 scenario=$2 out=$3
rm -rf "$out"
for jobs in 1 2; do
  "$kbc" sweep "$scenario" --grid K=0.3:0.9:0.3 --grid eps=0.001,0.01 --steps 120 --jobs $jobs --out "$out/j$jobs" \
    >"$out.j$jobs.txt" 2>/dev/null || { echo "kbc sweep --jobs $jobs failed"; exit 1; }
done
cmp "$out/j1/sweep.csv" "$out/j2/sweep.csv" && cmp "$out/j1/sweep.json" "$out/j2/sweep.json" &&
  cmp "$out.j1.txt" "$out.j2.txt" || { echo "the tables differ between --jobs 1 and --jobs 2"; exit 1; }
test "$(wc -l <"$out/j1/sweep.csv")" -eq 7 || { echo "expected 6 points"; exit 1; }
grep -q "^best by MS: K=" "$out.j1.txt" && grep -q "^best by iterations: K=" "$out.j1.txt" || exit 1
"$kbc" sweep "$scenario" --grid K=0.3:0.9 >/dev/null 2>&1; test $? -eq 64 || { echo "a malformed --grid must exit 64"; exit 1; }
"$kbc" sweep "$scenario" --grid K=0.5:1.1:0.3 >/dev/null 2>&1; test $? -eq 64 || { echo "K=1.1 must exit 64"; exit 1; }
cat "$out.j1.txt"
]=])
add_test(NAME "sweep: the same table with 1 and 2 jobs, bad grids refused"
         COMMAND sh -c "${sweep_check}" sweep_check $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}/scenarios/paper_linear_sine.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep-jobs)
# kbc run's warnings and --strict: a capped rule base warns and fails --strict; the shipped scenarios run clean,
# except paper_linear_faults.yaml, whose injected faults warn.
add_test(NAME "run: warnings and --strict on a capped rule base, the shipped scenarios and the injected faults"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run/check_warnings.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/run-warnings)
set_tests_properties("run: warnings and --strict on a capped rule base, the shipped scenarios and the injected faults"
                     PROPERTIES TIMEOUT 300)
# Values on the command line (--set, --grid, --steps, --pace) are checked and reported at their option.
add_test(NAME "cli: option values are checked and reported at the option"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_option_values.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR})
add_test(NAME "cli: kbc --version" COMMAND kbc_cli --version)
set_tests_properties("cli: kbc --version" PROPERTIES PASS_REGULAR_EXPRESSION "^kbc ${PROJECT_VERSION}\ncommit [^\n]+\nbuild type [^\n]+\n$")
# What a new user stumbled on (tests/cli/new_user.sh, one part each): --set paths, did-you-mean, the plots of a
# long run, --version, explain --axis, the exit codes in --help.
foreach(part paths did_you_mean plots version explain_axis exit_codes)
  add_test(NAME "cli: new user: ${part}"
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/new_user.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/new-user/${part} ${CMAKE_COMMAND} ${part})
endforeach()
set(help_check [=[
kbc=$1
for cmd in "" $("$kbc" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF { print $1 }'); do
  help=$("$kbc" $cmd --help) || { echo "kbc $cmd --help failed"; exit 1; }
  examples=$(printf '%s\n' "$help" | grep -n '^Examples:' | head -1 | cut -d: -f1)
  usage=$(printf '%s\n' "$help" | grep -n '^Usage:' | head -1 | cut -d: -f1)
  [ -n "$examples" ] && [ -n "$usage" ] && [ "$examples" -lt "$usage" ] || { echo "kbc $cmd --help: no examples before the usage"; exit 1; }
  echo "kbc $cmd --help: examples at line $examples, usage at line $usage"
done
]=])
add_test(NAME "cli: kbc --help and every subcommand's help lead with examples"
         COMMAND sh -c "${help_check}" help_check $<TARGET_FILE:kbc_cli>)

# The bad-input corpus: every file is refused with the documented exit code and FILE:LINE:COL lines.
add_subdirectory(bad)

# Counts, not times (tools/bench/src/bench*.cpp): after warm-up the control step allocates nothing, its
# firings and iterations stay within their bounds and equal a hand-written search's, on the paper's
# scenarios, with several axes and with rules that never match; and the check can fail.
foreach(name paper_linear_sine paper_linear_step paper_linear_ramp paper_linear_parabola paper_linear_noise
        paper_linear_slow_K paper_robot_accurate_sine paper_robot_inaccurate_step)
  set(steps 2000)
  if(name MATCHES "robot")
    set(steps 300)  # the arm's oracle integrates the arm for every prediction: slow in a Debug build
  endif()
  foreach(predictor self_tuning oracle)
    add_test(NAME "counts: ${name} ${predictor}"
             COMMAND kbc_cli bench ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml --set predictor.type=${predictor}
                     --steps ${steps} --no-runner --check)
  endforeach()
endforeach()
add_test(NAME "counts: the issue's oracle sine, 8 axes, 100x irrelevant rules"
         COMMAND kbc_cli bench ${PROJECT_SOURCE_DIR}/scenarios/paper_linear_sine.yaml --set predictor.type=oracle
                 --set trajectory.amplitude=10 --set trajectory.period=100 --axes 8 --irrelevant 100 --steps 1000
                 --no-runner --check)
add_test(NAME "counts: the check fails when the rules decide differently"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/check_fails.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR})

# The repository explains itself: every relative Markdown link resolves (file and heading), no file points
# outside the repository, README.md stays at most 400 lines, and a listing in a Markdown file is its file
# (tools/check_docs); the "Your first rule" walk-through of rules/README.md runs as written.
if(Python3_Interpreter_FOUND)
  add_test(NAME "docs: links resolve, nothing outside the repository, README.md at most 400 lines"
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_docs ${PROJECT_SOURCE_DIR})
endif()
add_test(NAME "docs: the walk-through of rules/README.md, your first rule"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/walkthrough.sh $<TARGET_FILE:kbc_cli> ${PROJECT_SOURCE_DIR})

# Habits: the C++ sources are formatted with the repository's .clang-format (tools/format --check lists any that
# is not; tools/format rewrites them). Needs clang-format (tools/setup installs it) and a git checkout.
find_program(KBC_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(KBC_CLANG_FORMAT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME "style: every C++ source is formatted with .clang-format (tools/format --check)"
           COMMAND ${CMAKE_COMMAND} -E env CLANG_FORMAT=${KBC_CLANG_FORMAT} ${PROJECT_SOURCE_DIR}/tools/format --check)
endif()
