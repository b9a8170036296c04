#!/bin/sh
# failed_writes.sh KBC SOURCE_DIR WORK_DIR: an output kbc cannot write is an error with its exit code (73
# cannot create, 74 an I/O error such as a full disk), never a silent 0, a half file or a hang; a link, FIFO
# or device planted in the output directory is neither followed nor written into nor handed to gnuplot.
# Every kbc here runs under `timeout`: a hang fails the test (exit 124) instead of stalling it.
kbc=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
sine="$source/scenarios/paper_linear_sine.yaml"
learned="$source/scenarios/paper_linear_sine_learned.yaml"
fail() { echo "FAIL: $*"; exit 1; }

# expect EXPECTED WHAT ARGS...: kbc ARGS exits EXPECTED (stdout to /dev/null, stderr kept in $work/err).
expect() {
  expected=$1 what=$2; shift 2
  timeout 60 "$kbc" "$@" >/dev/null 2>"$work/err"
  status=$?
  [ "$status" -eq "$expected" ] || { cat "$work/err"; fail "$what: exit $status, expected $expected"; }
}
# limited BLOCKS EXPECTED WHAT ARGS...: as expect, with files limited to BLOCKS blocks (ulimit -f), a disk
# that is full for kbc's files (write fails with EFBIG); stderr goes through a pipe, which the limit spares.
limited() {
  blocks=$1 expected=$2 what=$3; shift 3
  status=$( ( trap '' XFSZ; ulimit -f "$blocks"; timeout 60 "$kbc" "$@" 2>&1 >/dev/null; echo "exit $?" ) |
            tee "$work/err" | tail -n 1)
  [ "$status" = "exit $expected" ] || { cat "$work/err"; fail "$what: $status, expected exit $expected"; }
}
says() { grep -qF -- "$1" "$work/err" || { cat "$work/err"; fail "the message is not: $1"; }; }

# A full disk: summary.json cannot be written -> 74; the old summary.json stays whole, no temporary is left.
mkdir "$work/full" && echo '{"old": true}' >"$work/full/summary.json"
limited 0 74 "summary.json on a full disk" run "$sine" --steps 40 --out "$work/full"
says "$work/full/summary.json: error: cannot write: File too large"
[ "$(cat "$work/full/summary.json")" = '{"old": true}' ] || fail "summary.json was changed"
[ "$(ls -A "$work/full")" = summary.json ] || fail "left behind: $(ls -A "$work/full")"

# --save-learned on a full disk -> 74, nothing written; to a device -> 73, the device left alone.
limited 0 74 "--save-learned on a full disk" run "$learned" --steps 40 --save-learned "$work/sine.learned.yaml"
says "$work/sine.learned.yaml: error: cannot write: File too large"
! ls -A "$work" | grep -q learned || fail "a learned file was left: $(ls -A "$work")"
expect 73 "--save-learned /dev/full" run "$learned" --steps 40 --save-learned /dev/full
says "/dev/full: error: is a device, not replaced"
[ -c /dev/full ] || fail "/dev/full is no longer a device"

# trace.csv a FIFO in DIR -> 73 at once (no reader: opening it would block forever), the FIFO untouched.
mkdir "$work/fifo" && mkfifo "$work/fifo/trace.csv"
expect 73 "trace.csv a FIFO" run "$sine" --steps 40 --out "$work/fifo"
says "$work/fifo/trace.csv: error: is a FIFO, not replaced"
[ -p "$work/fifo/trace.csv" ] || fail "the FIFO was replaced"
# plot.gp a FIFO -> 73 as well.
mkdir "$work/fifo_gp" && mkfifo "$work/fifo_gp/plot.gp"
expect 73 "plot.gp a FIFO" run "$sine" --steps 40 --out "$work/fifo_gp"
says "$work/fifo_gp/plot.gp: error: is a FIFO, not replaced"

# trace.csv a link to /dev/zero or to another file: the link is replaced by the data, its target untouched,
# and gnuplot reads the regular file (with the link it read /dev/zero for ever).
mkdir "$work/links" && ln -s /dev/zero "$work/links/trace.csv" && echo precious >"$work/victim" &&
  ln -s "$work/victim" "$work/links/summary.json"
expect 0 "trace.csv a link to /dev/zero" run "$sine" --steps 40 --out "$work/links"
[ -f "$work/links/trace.csv" ] && [ ! -L "$work/links/trace.csv" ] || fail "trace.csv is not a regular file"
[ ! -L "$work/links/summary.json" ] && [ "$(cat "$work/victim")" = precious ] || fail "the summary.json link was followed"
if command -v gnuplot >/dev/null; then [ -s "$work/links/y.svg" ] || fail "no figure drawn"; fi

# A figure's path a FIFO or a link: gnuplot is not run (it would block or write through the link), a warning,
# exit 0 with the data and the script written.
mkdir "$work/figures" && mkfifo "$work/figures/y.svg" && ln -s "$work/victim" "$work/figures/y.png"
expect 0 "figures a FIFO and a link" run "$sine" --steps 40 --out "$work/figures"
if command -v gnuplot >/dev/null; then says "$work/figures/y.svg is not a regular file: gnuplot not run"; fi
[ "$(cat "$work/victim")" = precious ] && [ -s "$work/figures/trace.csv" ] || fail "victim written or no data"

# kbc sweep --out and kbc compile -o: the same writer, the same codes.
limited 0 74 "sweep.csv on a full disk" sweep "$sine" --grid K=0.5,0.6 --steps 40 --jobs 1 --out "$work/sweep"
says "$work/sweep/sweep.csv: error: cannot write: File too large"
[ -z "$(ls -A "$work/sweep")" ] || fail "sweep left: $(ls -A "$work/sweep")"
limited 0 74 "compile on a full disk" compile "$source/rules/paper.yaml" -o "$work/paper_rules.cpp"
says "$work/paper_rules.cpp: error: cannot write: File too large"
expect 73 "compile -o /dev/full" compile "$source/rules/paper.yaml" -o /dev/full
! ls -A "$work" | grep -q paper_rules || fail "compile left a file: $(ls -A "$work")"
[ -c /dev/full ] || fail "/dev/full is no longer a device"

# The results on stdout: a full stdout is an error too.
timeout 60 "$kbc" run "$sine" --steps 40 --format json >/dev/full 2>"$work/err"
status=$?
[ "$status" -eq 74 ] || { cat "$work/err"; fail "stdout /dev/full: exit $status, expected 74"; }
says "kbc: error: cannot write the standard output"
echo "ok: full disk 74, devices and FIFOs 73, links replaced, nothing hung"
