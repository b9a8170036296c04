#!/bin/sh
# generate.sh KBC: writes this directory's bad checkpoints from real checkpoints of scenario.yaml (kbc run
# --checkpoint), each with its expectation and scenario on its first two lines (comments of the format).
# Run it again when the rule base's fingerprint or the checkpoint format changes; the outputs are committed.
set -eu
kbc=$1
dir=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$kbc" run "$dir/scenario.yaml" --checkpoint "$tmp/good.ckpt" --checkpoint-every 20 >/dev/null 2>&1
"$kbc" run "$dir/scenario.yaml" --steps 30 --checkpoint "$tmp/short.ckpt" --checkpoint-every 20 >/dev/null 2>&1
header_bytes=$(head -n 5 "$tmp/good.ckpt" | wc -c)
size=$(sed -n 's/^payload \([0-9]*\) .*/\1/p' "$tmp/good.ckpt")

# write NAME EXPECTATION: the case from stdin, after its two comment lines.
write() {
  { printf '# expect: %s\n# scenario: scenario.yaml\n' "$2"; cat; } >"$dir/$1.ckpt"
}
header() { head -n 5 "$tmp/good.ckpt"; }
payload() { tail -c +"$((header_bytes + 1))" "$tmp/good.ckpt"; }

printf 'trace.csv\n' | write checkpoint_not_a_checkpoint "65 :3:1: error: not a kbc checkpoint"
# The header's errors come before its payload is read: those cases need none.
header | sed '1s/.*/kbc checkpoint 99/' |
  write checkpoint_format_version "65 :3:16: error: checkpoint format version '99'"
header | sed '2s/.*/rules 0123456789abcdef/' |
  write checkpoint_other_rule_base "65 :4:7: error: the checkpoint is of another rule base"
header | sed '3s/.*/scenario 0123456789abcdef/' |
  write checkpoint_other_scenario "65 :5:10: error: the checkpoint is of another scenario"
header | sed '4s/.*/sample 41/' |
  write checkpoint_sample_beyond_steps "65 :6:1: error: expected 'sample K' with K from 1 to the run's 40 steps"
{ header; payload | head -c 100; } |
  write checkpoint_truncated "65 :7:9: error: the checkpoint is truncated"
# One byte of the payload changed: its hash no longer matches.
{ header; payload | head -c 1000; printf 'X'; payload | tail -c +1002; } |
  write checkpoint_corrupt "65 :7:$((9 + ${#size} + 1)): error: the checkpoint is corrupt"
# The state of a 30-sample run under this run's header (its size and hash made to match): it does not fit.
short_bytes=$(head -n 5 "$tmp/short.ckpt" | wc -c)
tail -c +"$((short_bytes + 1))" "$tmp/short.ckpt" >"$tmp/short.payload"
short_size=$(sed -n 's/^payload \([0-9]*\) \(.*\)/\1 \2/p' "$tmp/short.ckpt")
{ header | sed "4s/.*/sample 20/; 5s/.*/payload $short_size/"; cat "$tmp/short.payload"; } |
  write checkpoint_state_of_another_run "65 :7:1: error: the checkpoint does not fit this run"
