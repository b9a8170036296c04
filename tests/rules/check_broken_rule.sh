#!/usr/bin/env bash
# A rule test must be able to fail: break one rule in a copy of rules/paper.yaml (the increase step
# uses K twice) and check that `kbc test` exits 1 and names the failing expectation.
set -euo pipefail
kbc="$1"
source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/rules" "$work/tests/rules"
sed 's/n.c: n.b - (n.b - n.c) \* K$/n.c: n.b - (n.b - n.c) * K * K/' "$source_dir/rules/paper.yaml" > "$work/rules/paper.yaml"
if cmp -s "$source_dir/rules/paper.yaml" "$work/rules/paper.yaml"; then
  echo "could not break the increase rule: its text changed; update this script" >&2
  exit 2
fi
cp "$source_dir/tests/rules/search.yaml" "$work/tests/rules/"
set +e
output="$("$kbc" test "$work/tests/rules/search.yaml" 2>&1)"
code=$?
set -e
echo "$output"
if [ "$code" -ne 1 ]; then
  echo "expected exit code 1 from the broken rule's test, got $code" >&2
  exit 1
fi
grep -qF "FAIL: increase searches the upper subinterval" <<<"$output" || { echo "the increase test did not fail" >&2; exit 1; }
echo "the broken increase rule fails its test, as it must"
