#!/usr/bin/env bash
# Values given on the command line: a --set, --grid or --steps value the scenario refuses is reported
# at the option with its text (`--set controller.parameters.K=abc: error: ...`, exit 64, usage), not at
# a line of the scenario file, whose own problems keep their places; --steps and --pace are bounded and
# say so; a grid too large to run is refused at once, before any scenario is read.
#   tests/cli/check_option_values.sh KBC SOURCE_DIR
set -u
kbc=$1
source_dir=$2
scenario=$source_dir/scenarios/paper_linear_sine.yaml
failed=0

# expect CODE TEXT ARGS...: `kbc ARGS` must end within 10 s with exit CODE and TEXT in its stderr.
expect() {
  local code=$1 text=$2 err status
  shift 2
  err=$(timeout 10 "$kbc" "$@" 2>&1 >/dev/null)
  status=$?
  if [[ $status -ne $code ]] || ! grep -qF -- "$text" <<<"$err"; then
    echo "FAIL kbc $*: exit $status (expected $code), expected '$text' in:"
    printf '%s\n' "$err" | head -5
    failed=1
  else
    echo "ok   kbc $*: exit $status, $text"
  fi
}

# --set, --grid and --steps values are reported at the option, never at the scenario's first line.
expect 64 "--set controller.parameters.K=abc: error: parameter K must be a number, got 'abc'" \
  run "$scenario" --set controller.parameters.K=abc
expect 64 "--set controller.parameters.K=1.5: error: parameter K = 1.5 is outside its range (0, 1)" \
  run "$scenario" --set controller.parameters.K=1.5
expect 64 "--set controller.parameters.K=!!str 0.5: error: parameter K must be a number, got '0.5' tagged '!!str'" \
  run "$scenario" --set 'controller.parameters.K=!!str 0.5'
expect 64 "--set controller.parameters.Kx=0.5: error: controller.parameters: the rule base has no parameter 'Kx'" \
  run "$scenario" --set controller.parameters.Kx=0.5
expect 64 "--set steps=0: error: steps must be between 1 and 100000000" run "$scenario" --set steps=0
expect 64 "--grid K=abc: error: parameter K must be a number, got 'abc'" sweep "$scenario" --grid K=abc --steps 20
expect 64 "--grid K=1.1: error: parameter K = 1.1 is outside its range (0, 1)" \
  sweep "$scenario" --grid K=0.5:1.1:0.3 --steps 20
if "$kbc" run "$scenario" --set controller.parameters.K=abc 2>&1 | grep -q "paper_linear_sine.yaml:1:1"; then
  echo "FAIL a --set value reported at the scenario's first line"
  failed=1
fi
# A problem in the file keeps its place when a --set is given too (and the exit code stays 65).
bad=$source_dir/tests/bad/scenario_eps_negative.yaml
where=$(head -n 1 "$bad" | sed -n 's/^# expect: 65 \(:[0-9]*:[0-9]*\): error: .*/\1/p')
[[ -n $where ]] || { echo "FAIL no expectation in $bad"; failed=1; }
expect 65 "$bad$where: error:" validate "$bad"
expect 65 "$bad$where: error:" run "$bad" --set controller.parameters.K=0.5
expect 65 "$bad$where: error:" run "$bad" --set controller.parameters.K=abc
expect 65 "--set controller.parameters.K=abc: error: parameter K must be a number" \
  run "$bad" --set controller.parameters.K=abc

# --steps: a whole number from 1 to 100000000, and a larger one is called too large.
expect 64 "--steps: '99999999999999999999' is too large: at most 100000000 steps" \
  run "$scenario" --steps 99999999999999999999
expect 64 "--steps: '200000000' is too large: at most 100000000 steps" run "$scenario" --steps 200000000
expect 64 "--steps: '99999999999999999999' is too large" sweep "$scenario" --grid K=0.5 --steps 99999999999999999999
expect 64 "--steps: must be at least 1, got '0'" run "$scenario" --steps 0
expect 64 "--steps: must be a whole number from 1 to 100000000, got '1.5'" run "$scenario" --steps 1.5
expect 0 "" run "$scenario" --steps 3

# --pace: a finite number of seconds from 0 to 3600 (1e300 was undefined behaviour converting it, nan accepted).
for pace in 1e300 nan inf -1 3600.5 1e-400x; do
  expect 64 "--pace: must be a number of seconds from 0 to 3600 s, got '$pace'" run "$scenario" --pace "$pace" --steps 3
done
expect 0 "" run "$scenario" --pace 0.001 --steps 3

# A grid of 79 million points is refused from its values' counts, at once (timeout 10 in expect).
expect 64 "kbc sweep: --grid: the grid has 79000000 (100 x 100 x 100 x 79) points; at most 100000" \
  sweep "$scenario" --grid N=1:100:1 --grid a0=-100:-1:1 --grid b0=1:100:1 --grid eps=1:79:1

# A sample number (explain --step, sweep --from) is a whole number from 0; empty is not 0.
expect 64 "--step: must be a whole number from 0 to 100000000, got ''" explain "$scenario" --step ''
expect 64 "--step: must be at least 0, got '-1' in '3,-1'" explain "$scenario" --step 3,-1
# An empty item of a list is refused too (CLI11's delimiter dropped it: "5,,6" explained 5 and 6).
for list in 5,,6 5, ,5; do
  expect 64 "--step: must be a whole number from 0 to 100000000, got '' in '$list'" explain "$scenario" --step "$list"
done
expect 0 "" explain "$scenario" --step 1,2 --step 3
expect 64 "--from: must be a whole number from 0 to 100000000, got ''" sweep "$scenario" --grid K=0.3:0.5:0.1 --from ''

[[ $failed -eq 0 ]] && echo "every option value is checked and reported at its option"
exit $failed
