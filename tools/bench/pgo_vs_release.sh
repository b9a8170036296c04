#!/usr/bin/env bash
# The release build and the PGO build (tools/build_pgo) side by side: RUNS alternations, each running
# `kbc bench` on the issue's sine (amplitude 10, period 100; 200 000 steps) with each predictor, first
# the one build then the other, pinned to one CPU (this machine's vCPUs run at different speeds for
# minutes at a time: alternating on one of them compares like with like). Prints per run the engine's
# and the hand-written loop's median µs per step, their ratio and the scenario runner's samples/s, then
# the range of each over the runs.
#   tools/bench/pgo_vs_release.sh [RUNS] [CPU] [RELEASE_KBC] [PGO_KBC]     (defaults 3, 0, build/release, build/pgo)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
runs="${1:-3}"
cpu="${2:-0}"
release="${3:-$root/build/release/tools/kbc}"
pgo="${4:-$root/build/pgo/tools/kbc}"
for k in "$release" "$pgo"; do [ -x "$k" ] || { echo "pgo_vs_release: no $k (build it first)" >&2; exit 66; }; done
cd "$root"
rows="$(mktemp)"
trap 'rm -f "$rows"' EXIT
for ((i = 1; i <= runs; ++i)); do
  for predictor in self_tuning oracle; do
    for build in release pgo; do
      kbc="$release"; [ "$build" = pgo ] && kbc="$pgo"
      taskset -c "$cpu" "$kbc" bench scenarios/paper_linear_sine.yaml --set trajectory.amplitude=10 \
        --set trajectory.period=100 --set predictor.type="$predictor" --steps 200000 --format json |
        python3 -c '
import json, sys
d = json.load(sys.stdin)
print(sys.argv[1], sys.argv[2], d["us_per_step"]["median"], d["hand_written"]["us_per_step"]["median"],
      round(d["ratio_to_hand_written"], 2), round(d["runner"]["samples_per_second"]))' "$predictor" "$build" | tee -a "$rows"
    done
  done
done
echo "predictor build: engine us (median) | hand-written us | engine / hand-written | runner samples/s, ranges over $runs runs"
python3 - "$rows" <<'PY'
import sys
rows = [line.split() for line in open(sys.argv[1])]
for predictor in ("self_tuning", "oracle"):
    for build in ("release", "pgo"):
        cols = [[float(r[i]) for r in rows if r[0] == predictor and r[1] == build] for i in range(2, 6)]
        span = lambda c, f: (f % min(c)) + "-" + (f % max(c))
        print(f"{predictor} {build}: {span(cols[0], '%.3f')} | {span(cols[1], '%.3f')} | {span(cols[2], '%.2f')} | {span(cols[3], '%.0f')}")
PY
