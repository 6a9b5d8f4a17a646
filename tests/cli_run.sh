#!/usr/bin/env bash
# The run command end to end: the default design's chain into one directory, run.json with
# the resolved input and every stage, and a self-contained report whose numbers are the
# stages' JSON values; a design with a goal adds its recipe; a failing stage is reported,
# the others still run, exit 1.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
ex=$(cd "$(dirname "$0")/../examples" && pwd)

if "$cli" run --out "$tmp/r" > "$tmp/out" 2> "$tmp/err"; then ok "run: the default design"; else bad "run: $(cat "$tmp/err")"; fi
check "run: run.json, every stage ok, the report holds the JSON's numbers" '
import re
d = sys.argv[2]
assert j["version"] and j["input"]["cast"]["radius"] == 0.0024
st = {s["stage"]: s for s in j["results"]["stages"]}
assert sorted(st) == ["bend", "cast", "rod"] and all(s["status"] == 0 for s in st.values())
rep = open(os.path.join(d, "report.html")).read()
assert rep.startswith("<!DOCTYPE html>") and rep.count("<svg") >= 4
assert not re.search(r"(src|href)=\"(?!#)", rep)  # self-contained: only internal references
# the inlined figures keep their own glyphs: every id once, every reference to one of them
ids = re.findall(r"id=\"([^\"]*)\"", rep)
refs = set(re.findall(r"href=\"#([^\"]*)\"", rep)) | set(re.findall(r"url\(#([^)]*)\)", rep))
assert len(ids) == len(set(ids)), [i for i in set(ids) if ids.count(i) > 1][:5]
assert refs <= set(ids), sorted(refs - set(ids))[:5]
cast = json.load(open(os.path.join(d, "cast", "cast.json")))
for key, scale in (("h_i", 1e6), ("h_f", 1e6), ("h_f_eq2", 1e6), ("bending_stiffness", 1)):
    cell = "<td>%.6g</td>" % (cast[key] * scale)
    assert cell in rep, (key, cell)
rod = json.load(open(os.path.join(d, "rod", "rod.json")))
for p, a in zip(rod["pressure"], rod["tip_angle"]):
    cell = "<tr><td>%.6g</td><td>%.6g</td>" % (p / 1e3, a * 180 / math.pi)
    assert cell in rep, cell
bend = json.load(open(os.path.join(d, "bend", "bend.json")))
for i in range(3, len(bend["pressure"]), 4):
    cell = "<tr><td>%.6g</td><td>%.6g</td></tr>" % (bend["pressure"][i] / 1e3, bend["scaling"]["kappa"][i])
    assert cell in rep, cell
assert "placeholder_material" in rep' "$tmp/r/run.json" "$tmp/r"
if "$cli" run "$ex/fig1c_fingers.json" --out "$tmp/f" > /dev/null 2> "$tmp/err"; then ok "run: a design with a goal"; else bad "run: fingers: $(cat "$tmp/err")"; fi
check "run: the recipe in the report" '
d = sys.argv[2]
rep = open(os.path.join(d, "report.html")).read()
assert [s["stage"] for s in j["results"]["stages"]] == ["cast", "bend", "rod", "design"]
prog = json.load(open(os.path.join(d, "design", "program.json")))
assert "blow the bubble through at" in rep and "%.2f s: turn finger 0" % prog["fingers"][0]["wait"] in rep' "$tmp/f/run.json" "$tmp/f"
if "$cli" run "$ex/fig1f_fish_tail.json" --out "$tmp/n" > /dev/null 2> "$tmp/err"; then ok "run: a branched actuator"; else bad "run: fish tail: $(cat "$tmp/err")"; fi
check "run: every branch tip at every pressure in the report" '
d = sys.argv[2]
rep = open(os.path.join(d, "report.html")).read()
net = json.load(open(os.path.join(d, "rod", "network.json")))
br = net["network"]["branches"]
assert len(br) == 3
for i, p in enumerate(net["pressure"]):
    row = "<tr><td>%.6g</td>" % (p / 1e3) + "".join(
        "<td>%.6g, %.6g, %.6g</td>" % tuple(v * 1e3 for v in b["tip"][i]) for b in br) + "</tr>"
    assert row in rep, row' "$tmp/n/run.json" "$tmp/n"
printf '{"material": "VPS-32", "cast": {"radius": "1.6mm", "ca": 3}, "goal": {"fingers": [{"length": "12mm", "angle": "90deg", "pressure": "20kPa"}]}}' > "$tmp/thin.json"
"$cli" run "$tmp/thin.json" --out "$tmp/t" > "$tmp/out" 2> "$tmp/err"; rc=$?
if [ $rc -eq 1 ] && grep -q "design: infeasible" "$tmp/err" && grep -q "design  FAILED" "$tmp/out" && grep -q 'class="fail"' "$tmp/t/report.html" && [ -s "$tmp/t/cast/cast.json" ]; then ok "run: a failing stage reported, the others run"; else bad "run: failing stage (exit $rc): $(cat "$tmp/err")"; fi
expect_fail "run: no --format csv" 2 "--format table|json" -- run --format csv
# --format json prints the chain's results, each stage's as its command prints it
"$cli" run --format json --out "$tmp/j" > "$tmp/chain.json" 2> /dev/null; rc=$?
"$cli" cast --format json > "$tmp/cast.json" 2> /dev/null
if [ $rc -eq 0 ] && /usr/bin/python3 - "$tmp/chain.json" "$tmp/cast.json" <<'PY'
import json, sys
chain = json.load(open(sys.argv[1])); cast = json.load(open(sys.argv[2]))
stages = {s["stage"]: s for s in chain["stages"]}
assert set(stages) >= {"cast", "bend", "rod"}, stages.keys()
assert stages["cast"]["result"] == cast, "the chain's cast differs from bubblecast cast's"
PY
then ok "run --format json: the chain's stages, the cast as cast prints it"; else bad "run --format json (exit $rc)"; fi
summary
