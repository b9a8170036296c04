#!/bin/sh
# checkpoint_resume.sh KBC SOURCE_DIR WORK_DIR: kbc run --resume from a checkpoint written mid-run gives the same
# trace.csv and summary.json, bit for bit, as the run that was never stopped (the linear example with process
# noise, and the arm, also with coupling: outputs); a checkpoint of another scenario, other --set or another rule base is refused with 65, a
# missing one with 66, a checkpoint that cannot be written with 73, and a plant that cannot be saved with 64.
kbc=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
# expect EXPECTED WHAT ARGS...: kbc ARGS exits EXPECTED (stderr kept in $work/err).
expect() {
  expected=$1 what=$2; shift 2
  timeout 120 "$kbc" "$@" >/dev/null 2>"$work/err"
  status=$?
  [ "$status" -eq "$expected" ] || { cat "$work/err"; fail "$what: exit $status, expected $expected"; }
}
says() { grep -qF -- "$1" "$work/err" || { cat "$work/err"; fail "the message is not: $1"; }; }
same() {  # same A B: the same outputs
  cmp "$1/trace.csv" "$2/trace.csv" && cmp "$1/summary.json" "$2/summary.json" || fail "$1 and $2 differ"
}

# name scenario every [--set ...]: the whole run; the same with checkpoints (the file holds the last); resumed.
resume_case() {
  name=$1 scenario=$2 every=$3; shift 3
  expect 0 "$name: the whole run" run "$scenario" "$@" --out "$work/$name/whole"
  expect 0 "$name: with checkpoints" run "$scenario" "$@" --out "$work/$name/checkpointed" \
    --checkpoint "$work/$name.ckpt" --checkpoint-every "$every"
  same "$work/$name/whole" "$work/$name/checkpointed"
  # The file holds the state and nothing else: a second process (other addresses) writes the same bytes, so no
  # padding of a struct written whole carries what its memory held before.
  expect 0 "$name: with checkpoints, again" run "$scenario" "$@" --out "$work/$name/again" \
    --checkpoint "$work/$name.again.ckpt" --checkpoint-every "$every"
  cmp "$work/$name.ckpt" "$work/$name.again.ckpt" >/dev/null ||
    fail "$name: two runs wrote checkpoints that differ in $(cmp -l "$work/$name.ckpt" "$work/$name.again.ckpt" | wc -l) bytes"
  sample=$(sed -n 's/^sample //p' "$work/$name.ckpt")
  [ "$sample" = "$every" ] || fail "$name: the checkpoint is at sample '$sample', expected $every"
  expect 0 "$name: resumed" run "$scenario" "$@" --resume "$work/$name.ckpt" --out "$work/$name/resumed"
  same "$work/$name/whole" "$work/$name/resumed"
  if [ $# -eq 0 ]; then  # validate reads the scenario as it is, without --set
    expect 0 "$name: validate --checkpoint" validate "$scenario" --checkpoint "$work/$name.ckpt"
  fi
  echo "$name: resumed at sample $sample: same trace.csv ($(wc -l <"$work/$name/whole/trace.csv") lines) and summary.json"
}

noise="$source/scenarios/paper_linear_noise.yaml"
arm="$source/scenarios/paper_robot_inaccurate_sine.yaml"
resume_case noise "$noise" 1500
resume_case arm "$arm" 200
resume_case arm_oracle "$arm" 200 --set predictor.type=oracle
resume_case arm_coupled "$arm" 200 --set predictor.coupling=outputs --set predictor.offset=true \
  --set predictor.prior=nominal  # the other joint's readings and targets are saved too

# Refused: another rule base, another scenario, other --set, other --steps (65, at the header's line); a
# missing file (66).
sed 's/salience: 20/salience: 21/' "$source/rules/paper.yaml" >"$work/edited.yaml"
expect 65 "another rule base" run "$noise" --set controller.rules="$work/edited.yaml" --resume "$work/noise.ckpt"
says "noise.ckpt:2:7: error: the checkpoint is of another rule base"
expect 65 "another scenario" run "$arm" --resume "$work/noise.ckpt"
says "noise.ckpt:3:10: error: the checkpoint is of another scenario"
expect 65 "another scenario" run "$source/scenarios/paper_linear_sine.yaml" --resume "$work/noise.ckpt"
says "noise.ckpt:3:10: error: the checkpoint is of another scenario"
expect 65 "other --set" run "$noise" --set controller.parameters.K=0.5 --resume "$work/noise.ckpt"
says "noise.ckpt:3:10: error: the checkpoint is of another scenario, or other --set or --steps"
expect 65 "other --steps" run "$noise" --steps 1800 --resume "$work/noise.ckpt"
says "error: the checkpoint is of another scenario"
# Parameters declared otherwise (defaults and ranges are not in the rule base's fingerprint): a checkpoint written
# before the rule file's K was declared otherwise is refused after it.
mkdir -p "$work/declared"
cp "$source/rules/paper.yaml" "$work/declared/paper.yaml"
sed 's|rules: ../rules/paper.yaml|rules: paper.yaml|' "$noise" >"$work/declared/noise.yaml"
expect 0 "a checkpoint before the edit" run "$work/declared/noise.yaml" --steps 300 \
  --checkpoint "$work/declared/noise.ckpt" --checkpoint-every 150
sed -i 's/K: {default: 0.6, range: "(0, 1)"/K: {default: 0.3, range: "(0, 0.9)"/' "$work/declared/paper.yaml"
cmp -s "$source/rules/paper.yaml" "$work/declared/paper.yaml" && fail "the sed edit of K's declaration did nothing"
expect 65 "parameters declared otherwise" run "$work/declared/noise.yaml" --steps 300 \
  --resume "$work/declared/noise.ckpt"
says "parameters are declared otherwise"
# Not a regular file: a directory, a device that never ends (/dev/zero); an empty name is a usage error.
expect 66 "a directory" run "$noise" --resume "$work"
says "not a regular file"
expect 66 "an endless device" run "$noise" --resume /dev/zero
expect 64 "an empty file name" run "$noise" --resume ""
expect 66 "a missing checkpoint" run "$noise" --resume "$work/none.ckpt"
says "none.ckpt: error: cannot read the checkpoint"
# Truncated and corrupt copies of a good one: 65.
head -c 2000 "$work/noise.ckpt" >"$work/truncated.ckpt"
expect 65 "a truncated checkpoint" run "$noise" --resume "$work/truncated.ckpt"
says "truncated.ckpt:5:9: error: the checkpoint is truncated"
cp "$work/noise.ckpt" "$work/corrupt.ckpt" && printf 'X' | dd of="$work/corrupt.ckpt" bs=1 seek=3000 conv=notrunc 2>/dev/null
expect 65 "a corrupt checkpoint" run "$noise" --resume "$work/corrupt.ckpt"
says "error: the checkpoint is corrupt"
# Usage: --checkpoint without --checkpoint-every, with --watch; a checkpoint that cannot be written: 73.
expect 64 "--checkpoint alone" run "$noise" --checkpoint "$work/x.ckpt"
expect 64 "--watch with --resume" run "$noise" --watch --resume "$work/noise.ckpt"
expect 73 "an unwritable checkpoint" run "$noise" --checkpoint "$work/no/such/dir/x.ckpt" --checkpoint-every 100
if [ "$4" = "ON" ]; then  # MuJoCo's state has no save(): the run says it cannot be checkpointed
  expect 64 "a plant that cannot be saved" run "$source/scenarios/paper_robot_mujoco_sine.yaml" --steps 20 \
    --checkpoint "$work/mujoco.ckpt" --checkpoint-every 10
  says "this run cannot be checkpointed: the plant cannot save its state"
fi
echo "refusals: ok"
