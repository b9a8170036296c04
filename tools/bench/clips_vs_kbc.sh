#!/bin/sh
# CLIPS 6.30 and kbc side by side on the same samples: the linear example tracking a sine
# (amplitude 10, period 100) with the oracle predictor, decided by rules/paper.yaml in kbc and by
# its encoding tools/bench/clips/paper_search.clp in CLIPS (Debian package clips).
#   tools/bench/clips_vs_kbc.sh [KBC] [STEPS]        (defaults: build/release/tools/kbc 20000)
# kbc runs the closed loop and dumps every sample (plant state, Xd(k), Xd(k+1), its reference);
# CLIPS replays the samples and decides each one. Prints the time per sample of both, the ratio,
# and whether every chosen reference and iteration count agrees; exits 1 when one does not. kbc's
# hand-written search runs in the same kbc process on the same samples, so the ratio CLIPS / hand-
# written, printed too, is the most any engine doing that search with that predictor could reach.
# Times: kbc's are wall clock per control step (predictor included); CLIPS's (time) is the process's
# CPU time (it does not advance while the process is descheduled), summed around assert + run (the
# prediction, a CLIPS function, included). So the ratio uses kbc's median, which excludes the
# preemptions a mean of wall-clock times would count; the ratio of means is printed too.
set -eu
KBC=${1:-build/release/tools/kbc}
STEPS=${2:-20000}
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$HERE/../..
command -v clips >/dev/null || { echo "clips_vs_kbc: CLIPS is not installed (apt-get install clips)" >&2; exit 66; }
[ -x "$KBC" ] || { echo "clips_vs_kbc: no kbc binary at $KBC (build the release preset first)" >&2; exit 66; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

"$KBC" bench "$ROOT/scenarios/paper_linear_sine.yaml" --set predictor.type=oracle --set trajectory.amplitude=10 \
  --set trajectory.period=100 --steps "$STEPS" --warmup 0 --no-runner \
  --dump "$OUT/dump.txt" --format json > "$OUT/kbc.json"

# The dump's header: plant coefficients, then the rule base's parameter names and values.
awk -v out="$OUT" '
  function flt(v) { return (v ~ /[.eE]/) ? v : v ".0" }
  NR == 2 { printf "(bind ?*pa1* %s)\n(bind ?*pa2* %s)\n(bind ?*pb1* %s)\n(bind ?*pb2* %s)\n(bind ?*kp* %s)\n",
            flt($1), flt($2), flt($3), flt($4), flt($5) > out "/params.clp" }
  NR == 3 { for (i = 3; i <= NF; ++i) name[i - 2] = $i }
  NR == 4 { for (i = 1; i <= NF; ++i) value[name[i]] = $i
            if (value["bound_action"] != 3 || value["learn_start"] != 0 || (("max_dc" in value) && value["max_dc"] != 0)) {
              print "clips_vs_kbc: the CLIPS encoding needs bound_action 3, learn_start 0, max_dc 0" > "/dev/stderr"; exit 65 }
            printf "(bind ?*K* %s)\n(bind ?*eps* %s)\n(bind ?*a0* %s)\n(bind ?*b0* %s)\n(bind ?*N* %s)\n", flt(value["K"]),
              flt(value["eps"]), flt(value["a0"]), flt(value["b0"]), value["N"] >> out "/params.clp"
            printf "(bind ?*delta* %s)\n(bind ?*K-low* %s)\n(bind ?*K-high* %s)\n(bind ?*learn-rate* %s)\n",
              flt(value["delta"]), flt(value["K_low"]), flt(value["K_high"]), flt(value["learn_rate"]) >> out "/params.clp" }
  NR > 5 { print > out "/samples.txt" }' "$OUT/dump.txt"

cp "$HERE/clips/paper_search.clp" "$OUT/"
{
  echo '(load "paper_search.clp")'
  echo '(reset)'
  cat "$OUT/params.clp"
  echo '(bind ?*sample* (nth$ 1 (find-fact ((?s sample)) TRUE)))'
  echo '(replay "samples.txt" "clips_out.txt")'
  echo '(exit)'
} > "$OUT/run.bat"
(cd "$OUT" && clips -f2 run.bat < /dev/null > clips.log 2>&1) || { cat "$OUT/clips.log" >&2; exit 70; }
grep -q "^clips:" "$OUT/clips.log" || { cat "$OUT/clips.log" >&2; exit 70; }

KBC_MEAN=$(sed -n 's/.*"us_per_step": {[^}]*"mean": \([^,}]*\).*/\1/p' "$OUT/kbc.json" | head -1)
KBC_MEDIAN=$(sed -n 's/.*"us_per_step": {"median": \([^,]*\),.*/\1/p' "$OUT/kbc.json" | head -1)
KBC_FIRINGS=$(sed -n 's/.*"firings_per_step": \([^,]*\),.*/\1/p' "$OUT/kbc.json" | head -1)
# The hand-written loop's median: the first "median" after "hand_written" (its us_per_step).
HAND_MEDIAN=$(awk '/"hand_written": \{/ { on = 1 } on && /"median"/ { sub(/.*"median": /, ""); sub(/,.*/, ""); print; exit }' "$OUT/kbc.json")
CLIPS_LINE=$(grep "^clips:" "$OUT/clips.log")
CLIPS_US=$(echo "$CLIPS_LINE" | sed 's/.* s in assert+run, \([^ ]*\) us\/sample.*/\1/')
CLIPS_FIRED=$(echo "$CLIPS_LINE" | sed 's/clips: \([0-9]*\) samples, \([0-9]*\) firings.*/\2/')
CLIPS_SAMPLES=$(echo "$CLIPS_LINE" | sed 's/clips: \([0-9]*\) samples.*/\1/')

# Agreement, sample by sample: kbc's reference (column 8 of the dump) and iterations (9).
AGREE=$(awk 'NR == FNR { ref[$1] = $8; it[$1] = $9; next }
  { d = $2 - ref[$1]; if (d < 0) d = -d; a = ref[$1] < 0 ? -ref[$1] : ref[$1]
    if (d > max) max = d
    if (d > 1e-9 * (1 + a)) bad++
    if ($3 != it[$1]) badit++
    n++ }
  END { printf "%d %d %d %.3g", n, bad + 0, badit + 0, max + 0 }' "$OUT/samples.txt" "$OUT/clips_out.txt")
set -- $AGREE
echo "samples:                    $1 (linear example, sine amplitude 10 period 100, oracle predictor)"
echo "kbc:                        $KBC_MEAN us per step (mean), $KBC_MEDIAN (median), $KBC_FIRINGS firings per step"
echo "clips 6.30:                 $CLIPS_US us per sample (mean), $(awk -v f="$CLIPS_FIRED" -v n="$CLIPS_SAMPLES" 'BEGIN {printf "%.2f", f / n}') firings per sample"
echo "ratio clips / kbc:          $(awk -v c="$CLIPS_US" -v k="$KBC_MEDIAN" 'BEGIN {printf "%.1f", c / k}') (CLIPS mean CPU time / kbc median), $(awk -v c="$CLIPS_US" -v k="$KBC_MEAN" 'BEGIN {printf "%.1f", c / k}') (means)"
[ -n "$HAND_MEDIAN" ] && echo "ratio clips / hand-written:  $(awk -v c="$CLIPS_US" -v h="$HAND_MEDIAN" 'BEGIN {printf "%.1f", c / h}') (the hand-written search in the same kbc run, median $HAND_MEDIAN us: the ceiling for any engine)"
echo "references that disagree:   $2 of $1 (largest difference $4); iteration counts that disagree: $3"
[ "$2" -eq 0 ] && [ "$3" -eq 0 ] && [ "$1" -eq "$STEPS" ]
