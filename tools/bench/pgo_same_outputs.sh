#!/usr/bin/env bash
# Whether two kbc builds give every shipped scenario the same outputs, bit for bit: summary.json and
# trace.csv of `kbc run SCENARIO --out DIR` (the plots left out: they name no numbers of their own).
# CI runs it on the release build and the PGO build (tools/build_pgo).
#   tools/bench/pgo_same_outputs.sh [KBC_A] [KBC_B]     (defaults build/release and build/pgo)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
a="${1:-$root/build/release/tools/kbc}"
b="${2:-$root/build/pgo/tools/kbc}"
for k in "$a" "$b"; do [ -x "$k" ] || { echo "pgo_same_outputs: no $k (build it first)" >&2; exit 66; }; done
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
differ=0
count=0
for scenario in "$root"/scenarios/*.yaml; do
  name="$(basename "$scenario" .yaml)"
  for side in a b; do
    kbc="$a"; [ "$side" = b ] && kbc="$b"
    set +e
    "$kbc" run "$scenario" --out "$out/$side/$name" > /dev/null 2>&1
    echo "exit $?" > "$out/$side/$name.exit"
    set -e
  done
  count=$((count + 1))
  for file in summary.json trace.csv; do
    if ! cmp -s "$out/a/$name/$file" "$out/b/$name/$file"; then
      echo "pgo_same_outputs: $name/$file differs between $a and $b" >&2
      differ=1
    fi
  done
  cmp -s "$out/a/$name.exit" "$out/b/$name.exit" || { echo "pgo_same_outputs: $name: exit status differs" >&2; differ=1; }
done
[ "$differ" = 0 ] && echo "pgo_same_outputs: $count scenarios, summary.json and trace.csv the same bits from both builds"
exit "$differ"
