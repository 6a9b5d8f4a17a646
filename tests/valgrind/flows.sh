#!/usr/bin/env bash
# The tool's main flows under valgrind's memcheck, on small inputs (a few seconds each):
#   bash tests/valgrind/flows.sh TOOL FLOW
# FLOW: cast, bend_fem, rod_hang, rod_motion, design_mc, run, validate, fit_rheology
# (and probe: the harness's check on tests/valgrind/leak_probe.c, which must FAIL).
# Each flow runs its command(s) on inputs that succeed and on one bad input (exit 2), so
# the error paths are checked for leaks too. A flow fails on any memcheck error (invalid
# read or write, use of uninitialised values, a definite or indirect leak), on an exit code
# other than the expected one, or on a missing output. Third-party noise only is suppressed
# (tests/valgrind/third_party.supp: fontconfig's kept caches, libgomp's thread pool).
# The last line is a summary tools/reliability reads:
#   valgrind: FLOW runs=N errors=N definitely_lost=B indirectly_lost=B possibly_lost=B seconds=S ok|FAIL
set -u
tool=${1:?usage: flows.sh TOOL FLOW}
flow=${2:?usage: flows.sh TOOL FLOW}
case $tool in /*) ;; *) tool=$PWD/$tool ;; esac
[ -x "$tool" ] || { echo "flows.sh: $tool is not an executable" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
valgrind=${VALGRIND:-valgrind}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
# libgomp's thread stacks are "possibly lost" at exit (suppressed); two threads keep the
# parallel paths in the check without the cost of more.
export OMP_NUM_THREADS=2 NO_COLOR=1

runs=0 errors=0 definite=0 indirect=0 possible=0 failed=0
start=$(date +%s.%N)

# bytes in a LEAK SUMMARY line of a valgrind log: "definitely lost: 1,234 bytes in 5 blocks"
leak_bytes() { sed -n "s/.*$1 lost: \([0-9,]*\) bytes.*/\1/p" "$2" | tr -d , | tail -1; }

# vg EXPECTED_EXIT NAME ARGS...: one run of the tool under memcheck
vg() {
  local want=$1 name=$2; shift 2
  local log="$tmp/vg.$runs.log"
  runs=$((runs + 1))
  "$valgrind" --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
    --suppressions="$here/third_party.supp" --log-file="$log" \
    "$tool" "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  local e d i p
  e=$(sed -n 's/.*ERROR SUMMARY: \([0-9,]*\) errors.*/\1/p' "$log" | tr -d , | tail -1)
  d=$(leak_bytes definitely "$log"); i=$(leak_bytes indirectly "$log"); p=$(leak_bytes possibly "$log")
  errors=$((errors + ${e:-1})); definite=$((definite + ${d:-0}))
  indirect=$((indirect + ${i:-0})); possible=$((possible + ${p:-0}))
  if [ -z "$e" ]; then
    failed=$((failed + 1)); echo "FAIL $name: no valgrind summary (exit $rc)" >&2; tail -20 "$log" >&2
  elif [ "$e" -ne 0 ] || [ $rc -ne "$want" ]; then
    failed=$((failed + 1))
    echo "FAIL $name: exit $rc (expected $want), $e memcheck errors" >&2
    tail -5 "$tmp/err" >&2
    grep -v '^==[0-9]*== *$' "$log" | head -60 >&2
  else
    echo "ok   $name (exit $rc, 0 errors)" >&2
  fi
}
need() { # need FILE...: outputs a successful run must leave
  for f in "$@"; do
    if [ ! -s "$f" ]; then failed=$((failed + 1)); echo "FAIL missing output $f" >&2; fi
  done
}

case $flow in
cast)
  vg 0 "cast, 31 points, json, --out" cast --points 31 --format json --out c
  need c/run.json c/profile.csv c/section.svg c/section.png
  vg 2 "cast, a negative radius" cast --radius -1mm ;;
bend_fem)
  vg 0 "bend, the FEM at 3 pressures" bend --model fem --pressure 0:20kPa:3 --points 31 --format json --out b
  need b/run.json b/bend.csv
  vg 2 "bend, a NaN pressure" bend --model fem --pressure 0:nan:3 ;;
rod_hang)
  vg 0 "rod, hanging with contact, 20 segments" rod --scenario hang --nodes 20 --pressure 0:10kPa:5 --out r
  need r/run.json r/rod.csv r/rod.json
  vg 2 "rod, no segments" rod --scenario hang --nodes 0 ;;
rod_motion)
  vg 0 "rod, a 1 s motion" rod --scenario free --motion 1s --nodes 20 --pressure 0:10kPa:5 --out m
  need m/run.json m/motion.csv
  vg 2 "rod motion, a negative viscosity" rod --scenario free --motion 1s --viscosity -1 ;;
design_mc)
  vg 0 "design, 20 Monte Carlo samples on 2 threads" design --samples 20 --threads 2 --out d
  need d/run.json d/design.json d/recipe.md
  vg 2 "design, negative samples" design --samples -3 ;;
run)
  vg 0 "run, the default design" run --out r
  need r/run.json r/report.html r/cast/section.svg
  vg 0 "run, the fingers' goal (with design)" run "$src/examples/fig1c_fingers.json" --out f
  need f/run.json f/report.html f/design/recipe.md ;;
validate)
  for f in "$src"/examples/*.json; do
    vg 0 "validate $(basename "$f")" validate "$f" --format json
  done
  printf '{"material": "VPS-32", "cast": {"raduis": "2mm"}}\n' > typo.json
  vg 2 "validate, a misspelt key" validate typo.json ;;
fit_rheology)
  vg 0 "fit-rheology, the synthetic VPS-32 table" fit-rheology \
    "$src/tests/data/rheology_vps32_synthetic.csv" --base VPS-32 --format json --out f
  need f/run.json f/fit.csv f/material.json
  vg 2 "fit-rheology, an unknown base" fit-rheology \
    "$src/tests/data/rheology_vps32_synthetic.csv" --base no-such-material ;;
probe) # the harness's own check (valgrind_harness): TOOL is tests/valgrind/leak_probe.c
  vg 0 "the leak probe" ;;
*)
  echo "flows.sh: unknown flow '$flow'" >&2; exit 2 ;;
esac

seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
verdict=ok; [ $failed -eq 0 ] || verdict=FAIL
echo "valgrind: $flow runs=$runs errors=$errors definitely_lost=$definite indirectly_lost=$indirect possibly_lost=$possible seconds=$seconds $verdict"
[ $failed -eq 0 ]
