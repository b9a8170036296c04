#!/bin/sh
# kbc compile: the file it writes for rules/paper.yaml is the one the CMake function kbc_compile_rules() wrote (the output is
# deterministic), and every bad input gets its documented exit code, a FILE:LINE:COL error where there is a
# line, and no output file.
#   check_kbc_compile.sh KBC SOURCE_DIR BUILT_PAPER_CPP WORK_DIR
set -u
kbc=$1 src=$2 built=$3 work=$4
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$kbc" compile "$src/rules/paper.yaml" -o "$work/paper.cpp" --symbol test_paper_rules || fail "kbc compile rules/paper.yaml exited $?"
cmp "$work/paper.cpp" "$built" || fail "kbc compile differs from kbc_compile_rules()'s rules/paper.yaml"
[ ! -e "$work/paper.cpp.tmp" ] || fail "the temporary file was left behind"

expect() {  # expect CODE OUTPUT_FILE ARGS...: exit code CODE, OUTPUT_FILE not created
  code=$1 out=$2
  shift 2
  "$kbc" compile "$@" >"$work/stdout" 2>"$work/stderr"
  got=$?
  [ "$got" = "$code" ] || fail "kbc compile $* exited $got, not $code: $(cat "$work/stderr")"
  [ ! -e "$out" ] || fail "kbc compile $* wrote $out"
  [ -s "$work/stderr" ] || fail "kbc compile $* said nothing"
}
expect 64 "$work/a.cpp" "$src/rules/paper.yaml" -o "$work/a.cpp" --symbol "not an identifier"
expect 64 "$work/b.cpp" "$src/rules/paper.yaml" -o "$work/b.cpp" --symbol 9lives
expect 66 "$work/c.cpp" "$work/no_such_rules.yaml" -o "$work/c.cpp"
expect 65 "$work/d.cpp" "$src/tests/bad/expr_host_function_in_condition.yaml" -o "$work/d.cpp"
grep -q "expr_host_function_in_condition.yaml:[0-9]*:[0-9]*: error:" "$work/stderr" || fail "no FILE:LINE:COL error: $(cat "$work/stderr")"
expect 73 "$work/no_such_dir/e.cpp" "$src/rules/paper.yaml" -o "$work/no_such_dir/e.cpp"
echo "kbc compile: output identical to kbc_compile_rules()'s, exit codes 64 64 66 65 73 on bad input"
