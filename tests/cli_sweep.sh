#!/usr/bin/env bash
# sweep end to end: the blocking force of a Latin hypercube of recipes (Jones et al., Nature
# 599, 229, 2021, Fig. 3d) stored in DIR/results.sqlite and DIR/results.csv, which agree row
# for row; a sweep killed with SIGKILL mid-run and resumed loses no row and repeats none, its
# final CSV the uninterrupted one's bit for bit, as is the CSV of --threads 2; an existing
# store refused without --resume, another spec refused on resume; bad specs exit 2 naming
# the key; bubblecast validate checks specs.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
src=${BC_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}

spec() { # spec SAMPLES SEED > file
  cat <<EOF
{
  // the blocking force at 8 and 12 kPa, two elastomers, the radius and the length
  "base": {"material": "VPS-16", "cast": {"radius": "1.6mm", "ca": 3}},
  "command": "rod",
  "options": {"scenario": "block", "pressure": "0:12kPa:4", "length": "50mm", "hf": "165um",
              "nodes": 40},
  "vary": {"material": ["VPS-16", "VPS-32"], "cast.radius": {"from": "1.4mm", "to": "2.4mm"},
           "options.length": {"from": "30mm", "to": "60mm"}},
  "method": "lhs", "samples": $1, "seed": $2,
  "outputs": ["force", {"key": "force", "at": "8kPa"}, "tip_angle", "section.h_f"]
}
EOF
}
spec 24 5 > "$tmp/small.json"
spec 1500 5 > "$tmp/big.json"

# end to end: the files, the CSV against the database, the rows against the command itself
"$cli" sweep "$tmp/small.json" --out "$tmp/s" --progress none > "$tmp/out" 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && [ ! -s "$tmp/out" ]; then ok "sweep runs (exit 0, nothing on stdout)"
else bad "sweep (exit $rc): $(cat "$tmp/err")"; fi
for f in results.sqlite results.csv summary.png summary.svg summary_2.png run.json; do
  if [ -s "$tmp/s/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done
if $py - "$tmp/s" "$cli" <<'PY'
import csv, json, math, sqlite3, subprocess, sys
d, cli = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(d + "/results.csv")))
db = sqlite3.connect(d + "/results.sqlite")
db.row_factory = sqlite3.Row
assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
dbrows = db.execute("SELECT * FROM results ORDER BY sample").fetchall()
assert len(rows) == len(dbrows) == 24, (len(rows), len(dbrows))
assert [int(r["sample"]) for r in rows] == list(range(24))
cols = ["cast_radius_m", "options_length_m", "force", "force_at_8000Pa", "tip_angle", "section_h_f"]
assert list(rows[0].keys()) == ["sample", "material"] + cols + ["status", "message"], rows[0].keys()
for r, q in zip(rows, dbrows):
    assert r["material"] == q["material"] and r["status"] == q["status"] == "ok"
    for c in cols:
        assert float(r[c]) == q[c], (c, r[c], q[c])   # %.17g: the same double
spec, h = db.execute("SELECT text, hash FROM spec").fetchone()
assert "blocking force" in spec and len(h) == 16
# three rows against `bubblecast rod` run on the same design and options
for r in rows[:3]:
    design = {"material": r["material"], "cast": {"radius": float(r["cast_radius_m"]), "ca": 3}}
    open(d + "/d.json", "w").write(json.dumps(design))
    out = subprocess.run([cli, "rod", d + "/d.json", "--scenario", "block", "--pressure",
                          "0:12kPa:4", "--hf", "165um", "--nodes", "40", "--length",
                          repr(float(r["options_length_m"])), "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    j = json.loads(out)
    assert j["force"][-1] == float(r["force"]), (j["force"][-1], r["force"])
    assert j["force"][j["pressure"].index(8000)] == float(r["force_at_8000Pa"])
    assert j["tip_angle"][-1] == float(r["tip_angle"])
    assert j["section"]["h_f"] == float(r["section_h_f"])
run = json.load(open(d + "/run.json"))
assert run["complete"] and run["results"]["computed"] == 24 and run["results"]["ok"] == 24
assert run["input"]["hash"] == h and run["input"]["spec"] == spec
PY
then ok "the CSV is the database row for row; rows are bubblecast rod's numbers bit for bit"
else bad "CSV, database and the direct runs agree"; fi

# an existing store is refused without --resume, naming the option; nothing is changed
cp "$tmp/s/results.csv" "$tmp/s.csv"
expect_fail "a second sweep into the same --out is refused" 2 "resume it (--resume)" -- \
  sweep "$tmp/small.json" --out "$tmp/s" --progress none
if cmp -s "$tmp/s.csv" "$tmp/s/results.csv"; then ok "the refused sweep left the results alone"
else bad "the refused sweep left the results alone"; fi
spec 24 6 > "$tmp/other.json"
expect_fail "resuming with another spec is refused" 2 "made by another spec" -- \
  sweep "$tmp/other.json" --out "$tmp/s" --resume --progress none
expect_fail "--resume without a store is refused" 2 "no sweep to resume" -- \
  sweep "$tmp/small.json" --out "$tmp/none" --resume --progress none
# a complete sweep resumed computes nothing and writes the same CSV
"$cli" sweep "$tmp/small.json" --out "$tmp/s" --resume --progress none 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && grep -q "24 held already, 0 computed" "$tmp/err" &&
   cmp -s "$tmp/s.csv" "$tmp/s/results.csv"; then ok "a complete sweep resumed computes nothing"
else bad "complete sweep resumed (exit $rc): $(cat "$tmp/err")"; fi

# the uninterrupted sweep on two threads, and one killed with SIGKILL mid-run then resumed
"$cli" sweep "$tmp/big.json" --out "$tmp/full" --threads 2 --progress none 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] || bad "uninterrupted sweep (exit $rc): $(cat "$tmp/err")"
"$cli" sweep "$tmp/big.json" --out "$tmp/killed" --progress none 2> /dev/null &
pid=$!
held=0
for _ in $(seq 1 400); do
  sleep 0.05
  held=$($py -c "import sqlite3,sys
try: print(sqlite3.connect(sys.argv[1]).execute('SELECT count(*) FROM results').fetchone()[0])
except Exception: print(0)" "$tmp/killed/results.sqlite" 2> /dev/null)
  [ "${held:-0}" -ge 50 ] && break
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
after=$($py -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('SELECT count(*) FROM results').fetchone()[0])" "$tmp/killed/results.sqlite")
if [ "$after" -ge 50 ] && [ "$after" -lt 1500 ]; then ok "killed mid-run with $after of 1500 rows stored"
else bad "the kill came mid-run ($after of 1500 rows stored)"; fi
if [ ! -e "$tmp/killed/run.json" ]; then ok "a killed sweep has no run.json"; else bad "a killed sweep has no run.json"; fi
"$cli" sweep "$tmp/big.json" --out "$tmp/killed" --resume --progress none 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && grep -q "$after held already, $((1500 - after)) computed" "$tmp/err"; then
  ok "--resume computes only the $((1500 - after)) missing rows"
else bad "resume (exit $rc): $(cat "$tmp/err")"; fi
if cmp -s "$tmp/full/results.csv" "$tmp/killed/results.csv"; then
  ok "the resumed CSV is the uninterrupted one (--threads 2) bit for bit"
else bad "the resumed CSV is the uninterrupted one bit for bit"; fi
"$cli" sweep "$tmp/small.json" --out "$tmp/t2" --threads 2 --progress none 2> /dev/null
if cmp -s "$tmp/s.csv" "$tmp/t2/results.csv"; then ok "--threads 2 gives the CSV of 1 thread bit for bit"
else bad "--threads 2 gives the same CSV"; fi
if $py - "$tmp/killed/results.sqlite" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
n, d, lo, hi = db.execute("SELECT count(*), count(DISTINCT sample), min(sample), max(sample) FROM results").fetchone()
assert (n, d, lo, hi) == (1500, 1500, 0, 1499), (n, d, lo, hi)
PY
then ok "no row lost or repeated"; else bad "no row lost or repeated"; fi

# optimise: NLopt from the sweep's best row; the best design's file and options, run by the
# command itself, give the optimum's outputs bit for bit
cat > "$tmp/opt.json" <<'EOF2'
{"base": {"material": "VPS-16", "cast": {"radius": "1.6mm", "ca": 3}},
 "command": "rod",
 "options": {"scenario": "block", "pressure": "0:15kPa:4", "length": "50mm", "hf": "165um", "nodes": 40},
 "vary": {"cast.radius": {"from": "1.2mm", "to": "2.4mm"}, "options.length": {"from": "30mm", "to": "80mm"},
          "options.hf": {"from": "130um", "to": "273um", "log": true}},
 "method": "lhs", "samples": 12, "seed": 4, "outputs": ["force", "tip_angle"],
 "optimise": {"maximise": "force", "subject_to": {"tip_angle": {"max": 0.4}}, "evaluations": 40}}
EOF2
"$cli" sweep "$tmp/opt.json" --out "$tmp/o" --progress none 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && [ -s "$tmp/o/optimum.json" ] && [ -s "$tmp/o/optimum_design.json" ] && grep -q "^optimise: " "$tmp/err"; then ok "optimise: optimum.json and its design file"
else bad "optimise (exit $rc): $(cat "$tmp/err")"; fi
len=$($py -c "import json,sys; print(json.load(open(sys.argv[1]))['options']['length'])" "$tmp/o/optimum.json")
"$cli" rod "$tmp/o/optimum_design.json" --scenario block --pressure 0:15kPa:4 --length "$len" --nodes 40 --format json > "$tmp/o/rerun.json" 2> "$tmp/err"
check "optimise: the design file and options give the optimum's outputs, within the constraint" '
o = json.load(open(sys.argv[2]))
assert o["feasible"] and "hf" not in o["options"] and o["design"]["cast"]["wait"] > 0, o
assert j["force"][-1] == o["outputs"]["force"], (j["force"][-1], o["outputs"])
assert j["tip_angle"][-1] == o["outputs"]["tip_angle"] <= 0.4
import csv
rows = list(csv.DictReader(open(sys.argv[3])))
best = max(float(r["force"]) for r in rows
           if r["status"] == "ok" and r["tip_angle"] and float(r["tip_angle"]) <= 0.4)
assert o["outputs"]["force"] >= best, (o["outputs"]["force"], best)' "$tmp/o/rerun.json" "$tmp/o/optimum.json" "$tmp/o/results.csv"
printf '{"command": "cast", "vary": {"cast.wait": {"from": "100s", "to": "800s"}}, "samples": 2, "outputs": ["h_f"], "optimise": {"maximise": "h_g"}}' > "$tmp/badopt.json"
expect_fail "optimise: an objective not among the outputs" 2 "optimise.maximise = 'h_g': not one of the outputs" -- sweep "$tmp/badopt.json" --out "$tmp/bo"

# the progress as JSON lines
"$cli" sweep "$tmp/small.json" --out "$tmp/p" --progress json 2> "$tmp/err" > /dev/null
if grep -q '{"progress": "sweep", "done": 24, "total": 24}' "$tmp/err"; then ok "--progress json"
else bad "--progress json: $(head -3 "$tmp/err")"; fi

# a row the command refuses is stored invalid with its message, the sweep goes on
cat > "$tmp/rows.json" <<'EOF'
{"command": "rod", "options": {"scenario": "free", "hf": "165um", "pressure": "10kPa", "nodes": 20},
 "vary": {"cast.radius": {"from": "0.1mm", "to": "2mm"}},
 "rows": [["1.6mm"], ["0.12mm"]], "outputs": ["tip_angle"]}
EOF
"$cli" sweep "$tmp/rows.json" --out "$tmp/r" --progress none 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && $py - "$tmp/r/results.csv" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert r[0]["status"] == "ok" and float(r[0]["tip_angle"]) > 0
assert r[1]["status"] == "invalid" and r[1]["tip_angle"] == "" and "h_f" in r[1]["message"], r[1]
PY
then ok "a refused row is invalid with its message, its outputs empty"
else bad "invalid row (exit $rc): $(cat "$tmp/err")"; fi

# the design programs: a second finger's activation pressure past what the film allows is
# infeasible, with the program's message
cat > "$tmp/des.json" <<'EOF'
{"base": {"material": "VPS-32", "cast": {"radius": "1.6mm", "ca": 3, "inject_at": "60s"},
          "goal": {"fingers": [{"length": "12mm", "angle": "90deg", "pressure": "35kPa"},
                               {"length": "12mm", "angle": "90deg", "pressure": "40kPa"}]}},
 "command": "design",
 "vary": {"goal.fingers.1.pressure": {"from": "36kPa", "to": "400kPa", "log": true, "points": 5}},
 "method": "grid", "outputs": ["feasible", "fingers.1.wait"]}
EOF
"$cli" sweep "$tmp/des.json" --out "$tmp/des" --progress none 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && $py - "$tmp/des/results.csv" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
assert [x["status"] for x in r] == ["ok"] * 3 + ["infeasible"] * 2, [x["status"] for x in r]
assert float(r[0]["goal_fingers_1_pressure_Pa"]) == 36000 and float(r[4]["goal_fingers_1_pressure_Pa"]) == 400000
assert r[0]["feasible"] == "1" and float(r[0]["fingers_1_wait"]) > 0
assert r[4]["feasible"] == "0" and r[4]["fingers_1_wait"] == "" and "thicker than the film" in r[4]["message"]
PY
then ok "design rows past the film's reach are infeasible, with the program's message"
else bad "design sweep (exit $rc): $(cat "$tmp/err")"; fi

# bad specs: exit 2, the key named, nothing written
bad_spec() { # name pattern json
  printf '%s\n' "$3" > "$tmp/bad.json"
  expect_fail "bad spec: $1" 2 "$2" -- sweep "$tmp/bad.json" --out "$tmp/bad" --progress none
  if [ ! -e "$tmp/bad" ]; then ok "bad spec: $1: no --out left"; else bad "bad spec: $1: no --out left"; rm -rf "$tmp/bad"; fi
  expect_fail "validate, bad spec: $1" 2 "$2" -- validate "$tmp/bad.json"
}
base='"command": "rod", "options": {"scenario": "block"}, "samples": 4, "outputs": ["force"]'
bad_spec "a design key misspelt" 'vary.cast.radus.from: cast.radus: unknown key (did you mean "radius"?)' \
  "{$base, \"vary\": {\"cast.radus\": {\"from\": \"1mm\", \"to\": \"2mm\"}}}"
bad_spec "a value out of range" 'vary.cast.radius.from: cast.radius = -0.001 m: must be finite and > 0' \
  "{$base, \"vary\": {\"cast.radius\": {\"from\": \"-1mm\", \"to\": \"2mm\"}}}"
bad_spec "a wrong unit" "vary.options.length.to: --length '2kPa': unknown unit 'kPa' for a length" \
  "{$base, \"vary\": {\"options.length\": {\"from\": \"20mm\", \"to\": \"2kPa\"}}}"
bad_spec "an unknown output" "outputs\\[0\\] = 'forse': not a key of the rod's JSON (did you mean \"force\"?)" \
  '{"command": "rod", "options": {"scenario": "block"}, "samples": 4, "outputs": ["forse"], "vary": {"material": ["VPS-08"]}}'
bad_spec "an unknown material" 'vary.material\[1\]' \
  "{$base, \"vary\": {\"material\": [\"VPS-08\", \"VPS-99\"]}}"
bad_spec "samples out of range" 'samples = 0: must be a whole number in \[1, 10000000\]' \
  '{"command": "rod", "options": {"scenario": "block"}, "samples": 0, "outputs": ["force"], "vary": {"material": ["VPS-08"]}}'

# validate says what a spec holds
"$cli" validate "$tmp/small.json" --format json > "$tmp/v.json" 2> "$tmp/err"
check "validate reads a spec" '
assert j["kind"] == "sweep" and j["command"] == "rod" and j["method"] == "lhs" and j["samples"] == 24
assert [v["column"] for v in j["variables"]] == ["material", "cast_radius_m", "options_length_m"]
assert j["outputs"] == ["force", "force_at_8000Pa", "tip_angle", "section_h_f"]' "$tmp/v.json"
"$cli" validate "$src/examples/sweeps/block_force.json" > /dev/null 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ]; then ok "the example spec is valid"; else bad "example spec: $(cat "$tmp/err")"; fi
summary
