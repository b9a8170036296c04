#!/bin/sh
# new_user.sh KBC SOURCE_DIR WORK_DIR CMAKE PART: what a new user stumbled on (each PART one CTest test).
#   paths        a file given with --set is relative to the current directory, one in the scenario to the scenario
#   did_you_mean every name looked up on the command line or in a rule test file gets a suggestion
#   plots        a 20,000-sample run's plot data and script stay small; the error and augment panels exist
#   version      kbc --version gives the version, the commit (or a fallback without git) and the build type
#   explain_axis explain --axis with a wrong axis lists the valid ones
#   exit_codes   kbc --help lists every exit code; every subcommand's help gives its own
kbc=$1 source=$2 work=$3 cmake=$4 part=$5
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
sine="$source/scenarios/paper_linear_sine.yaml"
arm="$source/scenarios/paper_robot_accurate_sine.yaml"
# expect CODE TEXT ARGS...: kbc ARGS exits CODE and its stderr contains TEXT.
expect() {
  code=$1 text=$2; shift 2
  "$kbc" "$@" >"$work/out" 2>"$work/err"
  status=$?
  [ "$status" -eq "$code" ] || { cat "$work/err"; fail "kbc $*: exit $status, expected $code"; }
  [ -z "$text" ] || grep -qF -- "$text" "$work/err" || { cat "$work/err"; fail "kbc $*: no '$text' on stderr"; }
  echo "ok: kbc $* -> $code"
}

case $part in
paths)
  # The user's own copy of the rules and a CSV trajectory in the current directory, which is not the scenario's.
  mkdir "$work/here" && cp "$source/rules/paper.yaml" "$work/here/mine.yaml" || exit 1
  { echo k,y; k=0; while [ $k -lt 30 ]; do echo "$k,1"; k=$((k + 1)); done; } >"$work/here/steps.csv"
  cd "$work/here" || exit 1
  expect 0 "" run "$sine" --steps 20 --set controller.rules=mine.yaml
  expect 0 "" run "$sine" --steps 20 --set "trajectory={type: csv, path: steps.csv}"
  expect 0 "" explain "$sine" --step 3 --set controller.rules=./mine.yaml
  # plant.model, where kbc has MuJoCo: the user's copy of the model.
  mujoco="$source/scenarios/paper_robot_mujoco_sine.yaml"
  if "$kbc" validate "$mujoco" >/dev/null 2>&1; then
    cp "$source/plants/models/two_link_arm.xml" arm.xml || exit 1
    expect 0 "" run "$mujoco" --steps 5 --set plant.model=arm.xml
  fi
  # Missing: reported as the user wrote it, at the option (66).
  expect 66 "--set controller.rules=nope.yaml: error: cannot open rules file 'nope.yaml': no such file" \
    run "$sine" --steps 20 --set controller.rules=nope.yaml
  # The path written in the scenario (../rules/paper.yaml) is still the scenario's, whatever the current directory.
  expect 0 "" run "$sine" --steps 20
  cd / && expect 0 "" run "$sine" --steps 20
  "$kbc" --help >/dev/null && "$kbc" run --help | grep -q "relative to the current directory" || fail "run --help says nothing of it"
  ;;
did_you_mean)
  expect 64 "no parameter 'epsilon' (did you mean 'eps'?)" run "$sine" --steps 20 --set controller.parameters.epsilon=0.1
  expect 64 "the rule base has no parameter 'Kx' (did you mean 'K'?)" sweep "$sine" --steps 20 --grid Kx=0.5,0.6
  expect 64 "no rule 'increse' (did you mean 'increase'?)" explain "$sine" --step 5 --why-not increse
  expect 64 "unknown key 'parameter' (did you mean 'parameters'?)" run "$sine" --steps 20 --set controller.parameter.K=0.5
  # A rule test file (kbc test): rules, templates, slots, parameters and functions by name.
  cat >"$work/rules_test.yaml" <<EOF
rules: $source/rules/paper.yaml
functions: {predcit: x0 + x1}
tests:
  - name: misspelt
    parameters: {epsilon: 0.1}
    facts: [{nod: {axis: 0}}, {node: {axs: 0}}]
    expect: {fired: [increse], slots: [{fact: 0, don: 1}]}
EOF
  expect 65 "" test "$work/rules_test.yaml"
  for hint in "'predcit' (did you mean 'predict'?)" "'epsilon' (did you mean 'eps'?)" "'nod' (did you mean 'node'?)" \
              "'axs' (did you mean 'axis'?)" "'increse' (did you mean 'increase'?)" "'don' (did you mean 'done'?)"; do
    grep -qF -- "$hint" "$work/err" || { cat "$work/err"; fail "kbc test: no $hint"; }
  done
  echo "ok: kbc test suggests each misspelt name"
  ;;
plots)
  # 20,000 samples: plot.csv has at most 2000 rows (plus its header line), plot.gp stays under 16 KB, and with
  # gnuplot each figure under 1 MB (SVG) and 600 KB (PNG).
  PATH=/nonexistent "$kbc" run "$sine" --steps 20000 --out "$work/long" >/dev/null 2>"$work/err" || { cat "$work/err"; fail "run"; }
  rows=$(grep -vc '^#' "$work/long/plot.csv")
  [ "$rows" -le 2000 ] && [ "$rows" -ge 1000 ] || fail "plot.csv has $rows rows (expected 1000 to 2000)"
  [ "$(wc -c <"$work/long/plot.gp")" -lt 16384 ] || fail "plot.gp is $(wc -c <"$work/long/plot.gp") bytes"
  grep -q "minimum and maximum per 20 samples" "$work/long/plot.gp" || fail "the title does not say the data are reduced"
  for panel in "set title 'tracking error |X - X_d| (log scale)'" "set logscale y" "title 'servo alone'" \
               "set title 'augment c = X_r - X_d'" "set multiplot layout 3,2"; do
    grep -qF -- "$panel" "$work/long/plot.gp" || fail "plot.gp has no \"$panel\""
  done
  # The envelope is kept: the largest |X - Xd| of the trace is in plot.csv (column 8 of trace.csv's error ...).
  trace_max=$(awk -F, 'NR > 1 && $4 != "" { e = $5 - $3; if (e < 0) e = -e; if (e > m) m = e } END { printf "%.6g", m }' "$work/long/trace.csv")
  plot_max=$(awk -F, '!/^#/ && NF { if ($8 > m) m = $8 } END { printf "%.6g", m }' "$work/long/plot.csv")
  [ "$trace_max" = "$plot_max" ] || fail "largest tracking error: trace $trace_max, plot.csv $plot_max"
  echo "ok: 20000 samples -> plot.csv $rows rows, plot.gp $(wc -c <"$work/long/plot.gp") bytes, max |X - Xd| $plot_max kept"
  # --window: only those samples, every one of them.
  PATH=/nonexistent "$kbc" run "$sine" --steps 2000 --out "$work/window" --window 100:399 >/dev/null 2>&1 || fail "--window"
  [ "$(grep -vc '^#' "$work/window/plot.csv")" -eq 300 ] || fail "--window 100:399 is not 300 rows"
  grep -q "^set xrange \[100:399\]" "$work/window/plot.gp" || fail "--window: no xrange [100:399]"
  expect 64 "must be K0:K1" run "$sine" --steps 20 --out "$work/bad" --window 9:3
  expect 64 "the run's samples are 0 to 19" run "$sine" --steps 20 --out "$work/bad" --window 5:20
  if command -v gnuplot >/dev/null; then
    "$kbc" run "$sine" --steps 20000 --out "$work/drawn" >/dev/null 2>"$work/err" || { cat "$work/err"; fail "run with gnuplot"; }
    grep -q "warning" "$work/err" && { cat "$work/err"; fail "gnuplot warned"; }
    svg=$(wc -c <"$work/drawn/y.svg") png=$(wc -c <"$work/drawn/y.png")
    [ "$svg" -lt 1000000 ] && [ "$png" -lt 600000 ] || fail "figures of 20000 samples: y.svg $svg bytes, y.png $png bytes"
    echo "ok: figures of 20000 samples: y.svg $svg bytes, y.png $png bytes"
  fi
  ;;
version)
  "$kbc" --version >"$work/version" || fail "kbc --version failed"
  cat "$work/version"
  sed -n 1p "$work/version" | grep -Eq '^kbc [0-9]+\.[0-9]+\.[0-9]+$' || fail "line 1 is not 'kbc VERSION'"
  sed -n 2p "$work/version" | grep -Eq '^commit [0-9A-Za-z._+/-]+( \(.*\))?$' || fail "line 2 is not 'commit ...'"
  sed -n 3p "$work/version" | grep -Eq '^build type (Debug|Release|RelWithDebInfo|MinSizeRel|none)$' || fail "line 3 is not 'build type ...'"
  if [ -d "$source/.git" ] || [ -f "$source/.git" ]; then
    commit=$(git -C "$source" rev-parse --short=7 HEAD 2>/dev/null)
    [ -z "$commit" ] || sed -n 2p "$work/version" | grep -q "$(printf %.7s "$commit")" || fail "the commit is not HEAD's ($commit)"
  fi
  # Without a git checkout (a tarball): the fallback, and a packager's -DKBC_GIT_COMMIT.
  mkdir "$work/tarball" && "$cmake" -DSOURCE_DIR="$work/tarball" -DOUT="$work/commit.cpp" -DCOMMIT_FALLBACK= \
    -P "$source/tools/kbc/version.cmake" && grep -q '"unknown (not built from a git checkout)"' "$work/commit.cpp" ||
    fail "no fallback without git"
  "$cmake" -DSOURCE_DIR="$work/tarball" -DOUT="$work/commit.cpp" -DCOMMIT_FALLBACK='v1.2 "x"' \
    -P "$source/tools/kbc/version.cmake" && grep -q '= "v1.2 _x_";' "$work/commit.cpp" || fail "KBC_GIT_COMMIT not used or not escaped"
  echo "ok: fallback and KBC_GIT_COMMIT"
  ;;
explain_axis)
  expect 64 "no axis 'yy' (did you mean 'y'?); its axes: y (0)" explain "$sine" --step 5 --axis yy
  expect 64 "no axis 'q3' (did you mean 'q1'?); its axes: q1 (0), q2 (1)" explain "$arm" --step 5 --axis q3
  expect 64 "its axes: q1 (0), q2 (1)" explain "$arm" --step 5 --axis 2
  expect 0 "" explain "$arm" --step 5 --axis q2
  ;;
exit_codes)
  "$kbc" --help >"$work/help" || fail "kbc --help"
  for line in "0  ok" "1  a check or a rule test failed" "64  usage" "65  an invalid rule, scenario, trajectory, learned" \
              "66  an input file is missing or unreadable" "70  internal error" "73  an output" "74  an I/O error writing"; do
    grep -Eq "^ +$line" "$work/help" || { cat "$work/help"; fail "kbc --help has no line '$line'"; }
  done
  for cmd in $(sed -n '/^Subcommands:/,$p' "$work/help" | awk 'NR > 1 && NF { print $1 }'); do
    "$kbc" "$cmd" --help >"$work/sub" || fail "kbc $cmd --help"
    grep -q "Exit codes: 0 " "$work/sub" || fail "kbc $cmd --help gives no exit codes"
    for code in 64 70; do grep -Eq "(^|[ ,;])$code( |$)" "$work/sub" || fail "kbc $cmd --help does not give exit code $code"; done
    echo "ok: kbc $cmd --help gives its exit codes"
  done
  ;;
*) fail "unknown part '$part'" ;;
esac
echo "ok: $part"
