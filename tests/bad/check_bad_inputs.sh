#!/usr/bin/env bash
# Runs `kbc validate` on every bad input in DIR and checks that each is refused the way its
# expectation says: the exit code, a located `FILE:LINE:COL: error: MESSAGE` line, and no sign of
# a crash. Usage: check_bad_inputs.sh KBC_BINARY DIR
#
# Cases: every regular file directly in DIR (except this script, CMakeLists.txt, EXPECTATIONS and
# *.md), and every file in a subdirectory whose first line is an expectation or that EXPECTATIONS
# lists (the other files there, such as CSV tables and helper rule bases, are data the cases use).
#
# An expectation is the first line of the case, `# expect: CODE [WHERE: error: TEXT]`, or a line
# `NAME<TAB>expect: ...` in DIR/EXPECTATIONS (NAME relative to DIR) for files that cannot carry a
# comment. WHERE is `:LINE:COL` for the case itself, `PATH:LINE:COL` for another file (relative to
# the case's directory, e.g. the CSV table a scenario reads), or `PATH` alone for a missing file.
# TEXT must appear in the message.
#
# A learned file (kbc run --load-learned) is checked against a scenario: its second line names it,
# `# scenario: PATH` (relative to the case's directory), and the case runs as
# `kbc validate PATH --learned CASE`; a case in a directory named checkpoint runs as
# `kbc validate PATH --checkpoint CASE` (kbc run --resume's file).
set -u

if [[ $# -ne 2 || ! -x $1 || ! -d $2 ]]; then
  echo "usage: $0 KBC_BINARY DIR" >&2
  exit 64
fi
kbc=$1
dir=${2%/}
timeout_seconds=10
passed=0
failed=0

# The expectation of case $1 (its first line, or its EXPECTATIONS entry), without "expect: ".
expectation_of() {
  local file=$1 rel=${1#"$dir"/} line
  if [[ -f $dir/EXPECTATIONS ]]; then
    line=$(awk -F'\t' -v name="$rel" '$1 == name { print $2; exit }' "$dir/EXPECTATIONS")
    if [[ -n $line ]]; then
      printf '%s\n' "${line#expect: }"
      return
    fi
  fi
  line=$(head -n 1 -- "$file" 2>/dev/null | tr -d '\r')
  if [[ $line == "# expect: "* ]]; then
    printf '%s\n' "${line#"# expect: "}"
  fi
}

# The scenario that learned-file case $1 is checked against (its second line), or nothing.
scenario_of() {
  local line
  line=$(sed -n 2p -- "$1" 2>/dev/null | tr -d '\r\0')
  if [[ $line == "# scenario: "* ]]; then
    printf '%s\n' "$(dirname -- "$1")/${line#"# scenario: "}"
  fi
}

# Escapes $1 for use as a literal inside an extended regular expression.
literal() { printf '%s' "$1" | sed -e 's/[][\.*^$+?(){}|/]/\\&/g'; }

# Checks one case; prints `ok NAME` or `FAIL NAME: why`.
check() {
  local file=$1 expect code rest where text err status
  expect=$(expectation_of "$file")
  if [[ -z $expect ]]; then
    echo "FAIL $file: no expectation (first line '# expect: ...' or an EXPECTATIONS entry)"
    return 1
  fi
  code=${expect%% *}
  rest=${expect#"$code"}
  rest=${rest# }
  where=""
  text=""
  if [[ $rest == *": error: "* ]]; then
    where=${rest%%": error: "*}
    text=${rest#*": error: "}
  elif [[ $rest == "error: "* ]]; then
    text=${rest#"error: "}
  fi

  local command=(validate "$file") scenario
  scenario=$(scenario_of "$file")
  if [[ -n $scenario ]]; then
    command=(validate "$scenario" --learned "$file")
    [[ $(basename -- "$(dirname -- "$file")") == checkpoint ]] && command=(validate "$scenario" --checkpoint "$file")
  fi
  err=$(mktemp)
  timeout "$timeout_seconds" "$kbc" "${command[@]}" >/dev/null 2>"$err"
  status=$?
  local stderr_text
  stderr_text=$(cat "$err")
  rm -f "$err"

  if [[ $status -eq 124 ]]; then
    echo "FAIL $file: no answer within ${timeout_seconds} s"
    return 1
  fi
  if grep -qE 'internal error|terminate|Segmentation|Sanitizer' <<<"$stderr_text"; then
    echo "FAIL $file: crashed or internal error: $(grep -m1 -E 'internal error|terminate|Segmentation|Sanitizer' <<<"$stderr_text")"
    return 1
  fi
  if [[ $status -ne $code ]]; then
    echo "FAIL $file: exit code $status, expected $code; stderr: $(head -n 3 <<<"$stderr_text" | tr '\n' '|')"
    return 1
  fi

  # The line the expectation asks for: FILE:LINE:COL: error: ... TEXT ...
  local pattern file_part location
  if [[ -z $where ]]; then
    pattern="^$(literal "$file"):[0-9]+:[0-9]+: error: "
    [[ $code -eq 66 ]] && pattern="^.+: error: "
  elif [[ $where == :* ]]; then
    pattern="^$(literal "$file")$(literal "$where"): error: "
  else
    file_part=${where%%:*}
    location=${where#"$file_part"}
    # The other file is named by its path from the case's directory; kbc prints it joined to the
    # case's own directory, so compare the end of the path.
    pattern="^(.*/)?$(literal "$file_part")$(literal "$location"): error: "
  fi
  local matching
  matching=$(grep -E -- "$pattern" <<<"$stderr_text")
  if [[ -z $matching ]]; then
    echo "FAIL $file: no line matching '${where:-FILE:LINE:COL}: error:'; stderr: $(head -n 3 <<<"$stderr_text" | tr '\n' '|')"
    return 1
  fi
  if [[ -n $text ]] && ! grep -qF -- "$text" <<<"$matching"; then
    echo "FAIL $file: '$text' is not in: $(head -n 3 <<<"$matching" | tr '\n' '|')"
    return 1
  fi
  # Every diagnostic must be a located error line (or `FILE: error:` for a missing file).
  local stray allowed='^.+:[0-9]+:[0-9]+: (error|warning): '
  [[ $code -eq 66 ]] && allowed="$allowed|^.+: error: "
  stray=$(grep -vE "$allowed" <<<"$stderr_text" | grep -v '^$' | head -n 1)
  if [[ -n $stray ]]; then
    echo "FAIL $file: stderr line without FILE:LINE:COL: $stray"
    return 1
  fi
  echo "ok $file"
}

cases=()
while IFS= read -r -d '' f; do
  case ${f##*/} in
    check_bad_inputs.sh | CMakeLists.txt | EXPECTATIONS | *.md | generate.sh) continue ;;
  esac
  cases+=("$f")
done < <(find "$dir" -mindepth 1 -maxdepth 1 -type f -print0 | sort -z)
while IFS= read -r -d '' f; do
  [[ -n $(expectation_of "$f") ]] && cases+=("$f")
done < <(find "$dir" -mindepth 2 -type f -print0 | sort -z)

for f in "${cases[@]}"; do
  if check "$f"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
done
echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
