#!/usr/bin/env bash
# Writes the cases of this corpus that are awkward to write by hand: an empty file, binary data,
# text in another encoding, and 5000-deep nesting. The outputs are committed; rerun this only to
# change them. Their expectations are in EXPECTATIONS (or their own first line).
set -eu
cd "$(dirname "$0")"

: > empty.yaml
# A PNG signature and header: NUL and other control bytes a YAML file cannot contain.
printf '\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x10' > binary_garbage.png
# Latin-1 text (0xE9 is e-acute), not UTF-8.
printf 'steps: 10\nname: caf\xe9\n' > yaml_latin1_text.yaml
# UTF-16 with a byte-order mark, as some editors save by default.
printf '\xff\xfes\x00t\x00e\x00p\x00s\x00:\x00 \x001\x000\x00\n\x00' > yaml_utf16.yaml

# 5000 levels of flow nesting inside a scenario key. Block nesting that deep needs 5000 levels of
# indentation, megabytes of spaces; the flow form tests the same recursion in 10 kB.
{
  printf '# expect: 65 :2:%d: error: nesting deeper than 64 levels\nsteps: ' $((7 + 65))
  for ((i = 0; i < 5000; i++)); do printf '['; done
  for ((i = 0; i < 5000; i++)); do printf ']'; done
  printf '\n'
} > yaml_nesting_5000_deep.yaml
{
  printf '# expect: 65 :3:%d: error: nesting deeper than 64 levels\nkbc: 1\nrules: ' $((8 + 64 * 4))
  for ((i = 0; i < 5000; i++)); do printf '{a: '; done
  printf '1'
  for ((i = 0; i < 5000; i++)); do printf '}'; done
  printf '\n'
} > rules_nesting_5000_deep.yaml

# A lone carriage return (old Mac line ending, or a stray byte) inside a key.
printf '# expect: 65 :3:4: error: file has a carriage return without a line feed\nsteps: 10\nsam\rple_time: 1\n' > yaml_lone_carriage_return.yaml
