# The harness of the command-line tests (sourced by tests/cli_*.sh, after they set cli to
# the tool): a scratch directory removed at exit, LeakSanitizer told that fontconfig keeps
# its caches to the end on purpose, and
#   ok NAME / bad NAME          count and report a check
#   check NAME CODE FILE...     Python CODE sees the parsed JSON of the first FILE as j
#   expect_fail NAME CODE PATTERN -- ARGS...
#                               the tool exits CODE, says PATTERN on stderr, prints nothing
#   summary                     the counts; the script's status
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf 'leak:libfontconfig\n' > "$tmp/lsan.supp"
export LSAN_OPTIONS="suppressions=$tmp/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok   $1" >&2; }
bad() { failed=$((failed + 1)); echo "FAIL $1" >&2; }
check() {
  local name=$1 code=$2; shift 2
  if $py - "$@" > "$tmp/pyout" 2>&1 <<PY
import json, math, os, sys
j = json.load(open(sys.argv[1]))
$code
PY
  then ok "$name"; else bad "$name: $(tail -3 "$tmp/pyout")"; fi
}
expect_fail() {
  local name=$1 code=$2 pattern=$3; shift 4
  "$cli" "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?
  if [ $rc -eq "$code" ] && grep -q -- "$pattern" "$tmp/err" && [ ! -s "$tmp/out" ]; then ok "$name"
  else bad "$name (exit $rc, stderr: $(cat "$tmp/err"))"; fi
}
summary() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
