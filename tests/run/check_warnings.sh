#!/bin/sh
# kbc run's warnings and --strict: a run that went wrong must not look normal.
#   check_warnings.sh KBC SOURCE_DIR OUT
# 1. A rule base capped below what the paper's search needs (controller.max_firings=5): the summary shows
#    the firing-cap count, stderr says so, exit 0 without --strict and 1 with it; kbc sweep warns for
#    that point.
# 2. Every shipped scenario but paper_linear_faults.yaml runs clean: no warning, --strict exits 0.
# 3. paper_linear_faults.yaml injects faults on purpose: the warnings name them, --strict exits 1.
kbc=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$kbc" run "$src/scenarios/paper_linear_sine.yaml" --set controller.max_firings=5 --steps 300 \
  >"$out/cap.txt" 2>"$out/cap.err" || fail "without --strict a capped run exits 0 (got $?)"
cat "$out/cap.txt" "$out/cap.err"
capped=$(sed -n 's/^firing cap or time budget hit on \([0-9]*\) samples.*/\1/p' "$out/cap.txt")
[ -n "$capped" ] && [ "$capped" -gt 0 ] || fail "the summary does not show the firing-cap count"
grep -q "faults (axis-samples): .*runaway $capped" "$out/cap.txt" || fail "the summary does not show runaway $capped"
grep -q "^kbc: warning: the rules hit the firing cap (controller.max_firings) on $capped of 300 axis-samples" \
  "$out/cap.err" || fail "no firing-cap warning on stderr"
"$kbc" run "$src/scenarios/paper_linear_sine.yaml" --set controller.max_firings=5 --steps 300 --strict \
  >/dev/null 2>&1
code=$?
[ "$code" -eq 1 ] || fail "--strict on a capped run must exit 1, got $code"

# kbc sweep warns for the point whose run hit the cap, and only for it.
"$kbc" sweep "$src/scenarios/paper_linear_sine.yaml" --grid controller.max_firings=5,100 --steps 300 --jobs 1 \
  >"$out/sweep.txt" 2>"$out/sweep.err" || fail "kbc sweep failed"
grep -q "^kbc: warning: point 0 (controller.max_firings=5): the rules hit the firing cap" "$out/sweep.err" ||
  { cat "$out/sweep.err"; fail "kbc sweep does not warn for the capped point"; }
[ "$(grep -c "warning" "$out/sweep.err")" -eq 1 ] || { cat "$out/sweep.err"; fail "kbc sweep warns for more than it"; }

for scenario in "$src"/scenarios/*.yaml; do
  name=$(basename "$scenario" .yaml)
  [ "$name" = paper_linear_faults ] && continue
  "$kbc" run "$scenario" --strict >"$out/$name.txt" 2>"$out/$name.err"
  code=$?
  if [ "$code" -eq 65 ] && grep -q "needs kbc built with MuJoCo" "$out/$name.err"; then
    echo "$name: not run here (kbc without MuJoCo)"; continue
  fi
  [ "$code" -eq 0 ] || { cat "$out/$name.err"; fail "$name: --strict exits $code"; }
  ! grep -q "warning" "$out/$name.err" || { cat "$out/$name.err"; fail "$name: a shipped scenario warns"; }
  echo "$name: clean; $(grep '^passed through' "$out/$name.txt")"
done

"$kbc" run "$src/scenarios/paper_linear_faults.yaml" >"$out/faults.txt" 2>"$out/faults.err" ||
  fail "paper_linear_faults without --strict exits 0"
cat "$out/faults.err"
grep -q "^kbc: warning: measurements refused .* on 7 of 400 axis-samples" "$out/faults.err" &&
  grep -q "^kbc: warning: the predictor failed .* on 5 of 400 axis-samples" "$out/faults.err" ||
  fail "paper_linear_faults: the warnings do not name its faults"
"$kbc" run "$src/scenarios/paper_linear_faults.yaml" --strict >/dev/null 2>&1
code=$?
[ "$code" -eq 1 ] || fail "--strict on paper_linear_faults must exit 1, got $code"
echo "ok"
