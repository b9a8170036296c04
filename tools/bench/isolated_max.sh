#!/bin/sh
# The max-step target (max <= 50 us over 10^6 steps) under the most isolation this guest allows, to
# tell what the machine does to any short step from what the engine does: one vCPU is cleared of every
# interrupt that can be routed away (/proc/irq/*/smp_affinity), RT throttling is switched off
# (sched_rt_runtime_us = -1), and on that vCPU, under SCHED_FIFO,
#   1. tools/bench/stall_probe.sh (a plain 0.9 us loop of arithmetic, a process of its own, priority 99),
#   2. kbc bench S --realtime (mlockall, pinned, SCHED_FIFO; its machine floor in the same loop).
# Prints each one's max and count over 50 us. Everything changed is restored on exit. Needs root.
#   tools/bench/isolated_max.sh [KBC] [CPU] [STEPS]     (defaults: build/release/tools/kbc 0 1000000)
# What stays on the vCPU: its local timer, inter-processor interrupts and managed device interrupts
# (those the kernel will not move), and whatever the hypervisor does, which the guest cannot see.
set -eu
KBC=${1:-build/release/tools/kbc}
CPU=${2:-0}
STEPS=${3:-1000000}
HERE=$(cd "$(dirname "$0")" && pwd)
[ "$(id -u)" = 0 ] || { echo "isolated_max: needs root (interrupt affinity, RT throttling)" >&2; exit 77; }
[ -x "$KBC" ] || { echo "isolated_max: no kbc binary at $KBC (build the release preset first)" >&2; exit 66; }
CPUS=$(nproc --all)
[ "$CPUS" -ge 2 ] || { echo "isolated_max: needs a second CPU to take the interrupts" >&2; exit 69; }
[ "$CPU" -lt "$CPUS" ] || { echo "isolated_max: no CPU $CPU (this machine has $CPUS)" >&2; exit 64; }
OTHERS=$(awk -v n="$CPUS" -v c="$CPU" 'BEGIN { m = 0; for (i = 0; i < n; ++i) if (i != c) m += 2 ^ i; printf "%x", m }')

SAVED=$(mktemp)
OUT=$(mktemp)
RUNTIME=$(cat /proc/sys/kernel/sched_rt_runtime_us)
restore() {
  echo "$RUNTIME" > /proc/sys/kernel/sched_rt_runtime_us
  while read -r irq mask; do echo "$mask" > "/proc/irq/$irq/smp_affinity" 2>/dev/null || true; done < "$SAVED"
  rm -f "$SAVED" "$OUT"
}
trap restore EXIT
trap 'exit 130' INT TERM

moved=0 kept=""
for dir in /proc/irq/[0-9]*; do
  irq=${dir#/proc/irq/}
  [ -f "$dir/smp_affinity" ] || continue
  echo "$irq $(cat "$dir/smp_affinity")" >> "$SAVED"
  if echo "$OTHERS" > "$dir/smp_affinity" 2>/dev/null; then moved=$((moved + 1)); else kept="$kept $irq"; fi
done
# Managed interrupts refuse the write; list those whose effective affinity still includes the CPU.
left=""
for irq in $kept; do
  eff=/proc/irq/$irq/effective_affinity_list
  [ -f "$eff" ] && awk -v c="$CPU" -F, '{ for (i = 1; i <= NF; ++i) { split($i, r, "-"); hi = (r[2] == "") ? r[1] : r[2]
    if (c >= r[1] && c <= hi) found = 1 } } END { exit !found }' "$eff" && left="$left $irq"
done
echo -1 > /proc/sys/kernel/sched_rt_runtime_us
echo "isolated_max: CPU $CPU, $moved interrupts routed to the other CPUs; still on CPU $CPU:${left:- none} (and its timer and IPIs); RT throttling off"

chrt -f 99 taskset -c "$CPU" "$HERE/stall_probe.sh" 0 "$STEPS"

taskset -c "$CPU" "$KBC" bench "$HERE/../../scenarios/paper_linear_sine.yaml" --set predictor.type=oracle \
  --set trajectory.amplitude=10 --set trajectory.period=100 --steps "$STEPS" --no-runner --realtime \
  --format json > "$OUT"
python3 - "$OUT" "$STEPS" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
def line(name, u):
    return "%s max %.1f us, %d over 50 us" % (name, u["max"], u["over_50us"])
parts = [line("engine", d["us_per_step"]), line("hand-written", d["hand_written"]["us_per_step"])]
if d.get("machine_floor"):
    parts.append(line("machine floor", d["machine_floor"]["us_per_step"]))
rt = d.get("realtime") or {}
print("kbc bench --realtime, %s steps (oracle sine): %s; %s involuntary switches, %s page faults" %
      (sys.argv[2], "; ".join(parts), rt.get("involuntary_switches", "?"), rt.get("minor_faults", "?")))
PY
