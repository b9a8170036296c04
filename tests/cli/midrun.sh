#!/bin/sh
# midrun.sh KBC SOURCE_DIR WORK_DIR [MUJOCO]: kbc explain and kbc sweep from the middle of a run.
# explain: several --step from one run are each explained as alone; --what-if explains each sample also on a
# clone of the controller and leaves the run's explanations as they are without it (also of a later sample);
# --resume from a checkpoint explains as the replay from sample 0 does. sweep: --from 0 gives the points of the
# plain sweep; a point with the scenario's value, --from K or --resume, gives kbc run's MS to the last digit.
# Refused: a checkpoint after --step (64), of another scenario or --steps (65), a missing one (66), a --what-if
# that is no parameter or out of its range (64), a mid-run grid that is no parameter, --from beyond the run,
# --from with --resume (64), a plant that cannot be saved (64).
kbc=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
# expect EXPECTED WHAT ARGS...: kbc ARGS exits EXPECTED, its stdout in $work/out, stderr in $work/err.
expect() {
  expected=$1 what=$2; shift 2
  timeout 120 "$kbc" "$@" >"$work/out" 2>"$work/err"
  status=$?
  [ "$status" -eq "$expected" ] || { cat "$work/err"; fail "$what: exit $status, expected $expected"; }
}
says() { grep -qF -- "$1" "$work/err" || { cat "$work/err"; fail "the message is not: $1"; }; }
keep() { cp "$work/out" "$work/$1"; }
sine="$source/scenarios/paper_linear_sine.yaml"
noise="$source/scenarios/paper_linear_noise.yaml"

# explain: two samples of one run, each as explained alone.
expect 0 "explain 150" explain "$sine" --step 150 && keep 150.txt
expect 0 "explain 250" explain "$sine" --step 250 && keep 250.txt
expect 0 "explain 150 and 250" explain "$sine" --step 250 --step 150 && keep both.txt
{ cat "$work/150.txt"; echo; cat "$work/250.txt"; } | cmp - "$work/both.txt" || fail "--step 150 --step 250 differs"
# --what-if: the run's explanations unchanged (the what-if blocks left out), the what-if's another search.
expect 0 "explain --what-if" explain "$sine" --step 150,250 --what-if eps=0.001 && keep what_if.txt
[ "$(grep -c '^what if eps=0.001 (a copy of the controller' "$work/what_if.txt")" -eq 2 ] || fail "two what-if blocks expected"
awk '/^what if /{skip=1} /^$/{skip=0} !skip' "$work/what_if.txt" | cmp - "$work/both.txt" ||
  fail "--what-if changed the run's explanations"
real=$(grep '^reference:' "$work/what_if.txt" | sed -n 1p) what_if=$(grep '^reference:' "$work/what_if.txt" | sed -n 2p)
[ -n "$what_if" ] && [ "$real" != "$what_if" ] || fail "the what-if's search is the run's: $real"
# The same on the arm with the oracle, whose clone reads the same true plant state as the run's controller.
arm="$source/scenarios/paper_robot_inaccurate_sine.yaml"
expect 0 "explain the arm" explain "$arm" --set predictor.type=oracle --step 100,200 && keep arm.txt
expect 0 "explain the arm --what-if" explain "$arm" --set predictor.type=oracle --step 100,200 --what-if K=0.3
awk '/^what if /{skip=1} /^$/{skip=0} !skip' "$work/out" | cmp - "$work/arm.txt" ||
  fail "--what-if changed the run's explanations of the arm with the oracle"
echo "explain --what-if: the run's explanations of samples 150 and 250 unchanged; at 150 $real, what if: $what_if"
# --resume: from a checkpoint at sample 1500, sample 1600 as replayed from 0 (and why a rule did not fire).
expect 0 "kbc run --checkpoint" run "$noise" --checkpoint "$work/noise.ckpt" --checkpoint-every 1500
for why in "" "--why-not=increase"; do
  expect 0 "explain 1600 $why" explain "$noise" --step 1600 $why && keep replayed.txt
  expect 0 "explain --resume 1600 $why" explain "$noise" --step 1600 $why --resume "$work/noise.ckpt"
  cmp "$work/out" "$work/replayed.txt" || fail "explain --resume $why differs from the replay"
done
expect 0 "explain --resume at its sample" explain "$noise" --step 1500 --resume "$work/noise.ckpt"
grep -q "^sample k = 1500" "$work/out" || fail "sample 1500 not explained"
expect 64 "a checkpoint after --step" explain "$noise" --step 1499 --step 1600 --resume "$work/noise.ckpt"
says "the checkpoint goes on from sample 1500, after --step 1499"
expect 65 "a checkpoint of another scenario" explain "$sine" --step 200 --resume "$work/noise.ckpt"
says "noise.ckpt:3:10: error: the checkpoint is of another scenario"
expect 65 "a checkpoint of other --steps" explain "$noise" --steps 1800 --step 1600 --resume "$work/noise.ckpt"
expect 66 "a missing checkpoint" explain "$noise" --step 1600 --resume "$work/none.ckpt"
expect 64 "--what-if no parameter" explain "$sine" --step 150 --what-if Kx=0.5
says "the rule base has no parameter 'Kx' (did you mean 'K'?)"
expect 64 "--what-if out of range" explain "$sine" --step 150 --what-if K=7
says "--what-if K=7: error: parameter K = 7 is outside its range"
expect 64 "--what-if no value" explain "$sine" --step 150 --what-if K
expect 64 "--step beyond the run" explain "$sine" --step 150,300
echo "explain: --resume as the replay; refusals ok"

# sweep: --from 0 is the plain sweep (the same JSON but its from_sample).
expect 0 "sweep" sweep "$noise" --grid K=0.3,0.6,0.8 --grid eps=0.002,0.01 --format json && keep plain.json
expect 0 "sweep --from 0" sweep "$noise" --grid K=0.3,0.6,0.8 --grid eps=0.002,0.01 --from 0 --format json
grep -q '^  "from_sample": 0,$' "$work/out" || fail "no from_sample in the JSON"
grep -v '^  "from_sample"' "$work/out" | cmp - "$work/plain.json" || fail "--from 0 differs from the plain sweep"
# A point with the scenario's K = 0.6 from sample 1000, or from the checkpoint at 1500: kbc run's MS.
expect 0 "kbc run" run "$noise" --format json
ms_run=$(grep '^      "ms_kbc"' "$work/out")
[ -n "$ms_run" ] || fail "no MS in kbc run's JSON"
expect 0 "sweep --from 1000" sweep "$noise" --grid K=0.3,0.6 --from 1000 --format json && keep from.json
expect 0 "sweep --resume" sweep "$noise" --grid K=0.3,0.6 --resume "$work/noise.ckpt" --format json && keep resume.json
for file in from.json resume.json; do
  ms_point=$(grep '^      "ms_kbc"' "$work/$file" | sed -n 2p) other=$(grep '^      "ms_kbc"' "$work/$file" | sed -n 1p)
  [ "$ms_point" = "$ms_run" ] || fail "$file: the point K=0.6 has $ms_point, kbc run $ms_run"
  [ "$other" != "$ms_run" ] || fail "$file: the point K=0.3 has kbc run's MS"
done
grep -q '^  "from_sample": 1500,$' "$work/resume.json" || fail "--resume: from_sample is not 1500"
echo "sweep: --from 0 the plain sweep; K=0.6 from 1000 and from the checkpoint: kbc run's MS, $(echo $ms_run | tr -d ',')"
expect 64 "a mid-run grid of no parameter" sweep "$noise" --grid K=0.5 --grid predictor.type=oracle --from 100
says "--grid predictor.type: with --from a grid may only set controller parameters"
expect 64 "a resumed grid of no parameter" sweep "$noise" --grid steps=1900 --resume "$work/noise.ckpt"
expect 64 "--from beyond the run" sweep "$noise" --grid K=0.5 --from 2000
says "--from 2000: the run's samples are 0 to 1999"
expect 64 "--from and --resume" sweep "$noise" --grid K=0.5 --from 100 --resume "$work/noise.ckpt"
expect 65 "sweep --resume of another scenario" sweep "$sine" --grid K=0.5 --resume "$work/noise.ckpt"
says "noise.ckpt:3:10: error: the checkpoint is of another scenario"
expect 65 "sweep --resume of other --steps" sweep "$noise" --grid K=0.5 --steps 1800 --resume "$work/noise.ckpt"
expect 66 "sweep --resume of a missing checkpoint" sweep "$noise" --grid K=0.5 --resume "$work/none.ckpt"
if [ "$4" = "ON" ]; then  # MuJoCo's state has no save(): a sweep cannot continue it mid-run
  expect 64 "a plant that cannot be saved" sweep "$source/scenarios/paper_robot_mujoco_sine.yaml" --steps 20 \
    --grid K=0.5,0.6 --from 10
  says "this run cannot be continued mid-run: the plant cannot save its state"
fi
echo "sweep: refusals ok"
