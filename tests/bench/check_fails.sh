#!/bin/sh
# `kbc bench --check` must fail (exit 1) when the rules decide differently from the hand-written
# search: here decrease takes 99% of its step. Proof that the CI count check can fail.
#   tests/bench/check_fails.sh KBC SOURCE_DIR
set -u
KBC=$1
SRC=$2
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
sed 's/n.c: n.a + (n.b - n.a) \* K$/n.c: n.a + (n.b - n.a) * K * 0.99/' "$SRC/rules/paper.yaml" > "$DIR/paper.yaml"
cmp -s "$SRC/rules/paper.yaml" "$DIR/paper.yaml" && { echo "check_fails: the edit did not apply" >&2; exit 2; }
"$KBC" bench "$SRC/scenarios/paper_linear_sine.yaml" --set "controller.rules=$DIR/paper.yaml" --steps 300 --no-runner \
  --check > "$DIR/out.txt" 2> "$DIR/err.txt"
rc=$?
cat "$DIR/err.txt"
[ "$rc" -eq 1 ] && grep -q "references differ" "$DIR/err.txt"
