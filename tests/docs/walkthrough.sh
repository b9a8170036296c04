#!/usr/bin/env bash
# The "Your first rule" walk-through of rules/README.md, run as a reader runs it: its shell block (the
# fenced block after <!-- walkthrough commands -->) in a fresh directory that has the repository's rules/
# and scenarios/, with this kbc first on the PATH. Every command must succeed, and every line of the
# output the README shows (the block after <!-- walkthrough output -->) must be a line of what they print.
#   walkthrough.sh KBC SOURCE_DIR
set -euo pipefail
kbc="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
source_dir="$(cd "$2" && pwd)"
readme="$source_dir/rules/README.md"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

block() {  # the fenced block after the marker line $1
  awk -v marker="$1" '
    $0 == marker { armed = 1; next }
    armed && /^```/ { if (inside) exit; inside = 1; next }
    inside { print }' "$readme"
}
block "<!-- walkthrough commands -->" > "$work/commands.sh"
block "<!-- walkthrough output -->" > "$work/expected.txt"
[ -s "$work/commands.sh" ] || { echo "rules/README.md has no walk-through commands" >&2; exit 1; }
[ -s "$work/expected.txt" ] || { echo "rules/README.md has no walk-through output" >&2; exit 1; }

mkdir "$work/repo"
ln -s "$source_dir/rules" "$work/repo/rules"
ln -s "$source_dir/scenarios" "$work/repo/scenarios"
mkdir "$work/bin"
ln -s "$kbc" "$work/bin/kbc"
echo "== the walk-through's commands:"
cat "$work/commands.sh"
set +e
(cd "$work/repo" && PATH="$work/bin:$PATH" bash -euo pipefail "$work/commands.sh") > "$work/actual.txt" 2>&1
code=$?
set -e
echo "== what they printed:"
cat "$work/actual.txt"
if [ "$code" -ne 0 ]; then
  echo "a command of the walk-through failed (exit $code)" >&2
  exit 1
fi
missing=0
while IFS= read -r line; do
  [ -z "$line" ] && continue
  if ! grep -qxF -- "$line" "$work/actual.txt"; then
    echo "rules/README.md shows a line the walk-through did not print: $line" >&2
    missing=1
  fi
done < "$work/expected.txt"
[ "$missing" -eq 0 ] || exit 1
echo "the walk-through of rules/README.md runs and prints what it shows"
