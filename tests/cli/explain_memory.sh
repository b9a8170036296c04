#!/usr/bin/env bash
# kbc explain keeps only the samples up to the last one asked for: explaining sample 5 of a run of 10^8
# samples fits in 1 GB of address space (it kept ~95 bytes for each of the 10^8 samples, 9.5 GB) and says
# the same as the explanation of the scenario's own 2000 samples. Not under ASan (its shadow memory
# needs more address space than the limit): label asan_slow.
#   tests/cli/explain_memory.sh KBC SOURCE_DIR
set -u
kbc=$1
scenario=$2/scenarios/paper_linear_sine.yaml
short=$(mktemp) long=$(mktemp)
trap 'rm -f "$short" "$long"' EXIT
"$kbc" explain "$scenario" --step 5,150 >"$short" || { echo "FAIL: kbc explain --step 5,150 failed"; exit 1; }
(ulimit -v 1000000 && exec "$kbc" explain "$scenario" --steps 100000000 --step 5,150) >"$long"
status=$?
if [[ $status -ne 0 ]]; then
  echo "FAIL: kbc explain --steps 100000000 --step 5,150 in 1 GB of address space: exit $status"
  exit 1
fi
if ! cmp -s "$short" "$long"; then
  echo "FAIL: explaining samples 5 and 150 of a longer run says otherwise:"
  diff "$short" "$long" | head -10
  exit 1
fi
echo "explaining samples 5 and 150 of 10^8 fits in 1 GB and says the same as of 2000"
