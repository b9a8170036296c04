#!/bin/sh
# Instructions per control step, counted by callgrind (repeatable, unlike times on a shared machine):
# runs `kbc bench` under valgrind with collection switched on inside Controller::step only, and
# prints the instructions of one step (the predictor update, the whole search and the reference).
#   tools/bench/instructions_per_step.sh [KBC] [STEPS] [-- extra kbc bench arguments]
# e.g. tools/bench/instructions_per_step.sh build/perf/tools/kbc 2000 -- --set predictor.type=oracle
set -eu
KBC=${1:-build/release/tools/kbc}
STEPS=${2:-2000}
[ $# -ge 2 ] && shift 2 || shift $#
[ "${1:-}" = "--" ] && shift
SCENARIO=$(dirname "$0")/../../scenarios/paper_linear_sine.yaml
OUT=$(mktemp)
trap 'rm -f "$OUT"' EXIT
valgrind --tool=callgrind --toggle-collect='kbc::Controller::step*' --callgrind-out-file="$OUT" \
  "$KBC" bench "$SCENARIO" --set trajectory.amplitude=10 --set trajectory.period=100 --steps "$STEPS" \
  --warmup 0 --no-runner --no-hand-written "$@" >/dev/null 2>&1
TOTAL=$(callgrind_annotate "$OUT" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
echo "$TOTAL $STEPS" | awk '{printf "%.0f instructions per control step (%d steps)\n", $1 / $2, $2}'
