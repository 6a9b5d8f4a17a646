#!/usr/bin/env bash
# A lab's fits named by a design file: "material": "@material.json" (fit-rheology's) and
# "inflation": "@law.json" (fit-bend's) or inline, read relative to the design file; every
# command uses them as the options would give them (the same numbers, bit for bit), options
# take precedence, run.json records them and reloads, and bad references are named.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
py=/usr/bin/python3
data="$BC_SOURCE_DIR/tests/data"
mkdir -p "$tmp/lab/fits" "$tmp/elsewhere"

# the lab's fits, as the tool writes them
"$cli" fit-bend "$data/bend_synthetic.csv" --radius 1.6mm --material VPS-16 --out "$tmp/fb" > /dev/null 2>&1
"$cli" fit-rheology "$data/rheology_vps32_synthetic.csv" --base VPS-32 --out "$tmp/fr" > /dev/null 2>&1
cp "$tmp/fb/law.json" "$tmp/lab/fits/law.json"
cp "$tmp/fr/material.json" "$tmp/lab/fits/material.json"
C=$($py -c "import json; print(repr(json.load(open('$tmp/lab/fits/law.json'))['prefactor']))")
A=$($py -c "import json; print(repr(json.load(open('$tmp/lab/fits/law.json'))['exponent']))")
cat > "$tmp/lab/design.json" <<JSON
{"material": "@fits/material.json", "cast": {"radius": "1.6mm", "ca": 3, "wait": "300s"},
 "inflation": "@fits/law.json"}
JSON
inline=$($py -c "import json; m = json.load(open('$tmp/lab/fits/material.json')); print(json.dumps(m))")
cat > "$tmp/inline.json" <<JSON
{"material": $inline, "cast": {"radius": "1.6mm", "ca": 3, "wait": "300s"}}
JSON

same() { # NAME -- the two commands' JSON equal, timings aside
  local name=$1; shift 2
  local a=() b=() side=a
  for x in "$@"; do
    if [ "$x" = "::" ]; then side=b; continue; fi
    if [ $side = a ]; then a+=("$x"); else b+=("$x"); fi
  done
  (cd "$tmp/elsewhere" && "$cli" "${a[@]}" --format json > "$tmp/a.json" 2> "$tmp/a.err"); local ra=$?
  (cd "$tmp/elsewhere" && "$cli" "${b[@]}" --format json > "$tmp/b.json" 2> "$tmp/b.err"); local rb=$?
  if [ $ra -eq 0 ] && [ $rb -eq 0 ] && $py - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, re, sys
def load(p):
    return json.loads(re.sub(r'"(seconds|time_s)":\s*[-+0-9.eE]+', '"t": 0', open(p).read()))
a, b = load(sys.argv[1]), load(sys.argv[2])
a.pop("flags", None); b.pop("flags", None)
assert a == b, "differ"
PY
  then ok "$name"; else bad "$name (exit $ra, $rb: $(cat "$tmp/a.err" "$tmp/b.err" | head -c 300))"; fi
}

# run from another directory: the references are relative to the design file
same "cast: the material from @fits/material.json is the inline material" -- \
  cast "$tmp/lab/design.json" :: cast "$tmp/inline.json"
same "rod: the law from @fits/law.json drives the rod as --prefactor/--exponent do" -- \
  rod "$tmp/lab/design.json" --scenario block --pressure 0:15kPa:4 --length 60mm :: \
  rod "$tmp/inline.json" --scenario block --pressure 0:15kPa:4 --length 60mm --prefactor "$C" --exponent "$A"
same "bend: the scaling law's curve with the design's law" -- \
  bend "$tmp/lab/design.json" --model scaling --pressure 0:20kPa:5 :: \
  bend "$tmp/inline.json" --model scaling --pressure 0:20kPa:5 --prefactor "$C" --exponent "$A"
same "options take precedence over the design's law" -- \
  rod "$tmp/lab/design.json" --scenario free --pressure 10kPa --prefactor 0.3 --exponent 3.5 :: \
  rod "$tmp/inline.json" --scenario free --pressure 10kPa --prefactor 0.3 --exponent 3.5

# the law changes the result (the check above is not vacuous)
(cd "$tmp/elsewhere" && "$cli" rod "$tmp/inline.json" --scenario free --pressure 20kPa --format json) > "$tmp/paper.json"
(cd "$tmp/elsewhere" && "$cli" rod "$tmp/lab/design.json" --scenario free --pressure 20kPa --format json) > "$tmp/lab.json"
if $py -c "
import json
a = json.load(open('$tmp/paper.json'))['kappa_n'][0]; b = json.load(open('$tmp/lab.json'))['kappa_n'][0]
assert abs(a - b) > 1e-3 * a, (a, b)
"; then ok "the fitted law gives another kappa_n than the paper's"; else bad "the law has no effect"; fi

# the inflation's model drives the rod
printf '{"material": "VPS-16", "cast": {"radius": "1.6mm"}, "inflation": {"model": "energy"}}\n' > "$tmp/energy.json"
if "$cli" rod "$tmp/energy.json" --scenario free --pressure 5kPa --format json | $py -c "
import json, sys; assert json.load(sys.stdin)['model'] == 'energy'"; then ok "inflation.model drives the rod"
else bad "inflation.model"; fi
if "$cli" rod "$tmp/energy.json" --scenario free --pressure 5kPa --model scaling --format json | $py -c "
import json, sys; assert json.load(sys.stdin)['model'] == 'scaling'"; then ok "--model takes precedence over inflation.model"
else bad "--model precedence"; fi

# the programs use the design's law: the fingers' waits differ from the paper's law's
printf '{"material": "VPS-32", "cast": {"radius": "1.6mm"}, %s "goal": {"fingers": [{"length": "12mm", "angle": "90deg", "pressure": "35kPa"}]}}\n' \
  '"inflation": {"prefactor": 0.3, "exponent": 3.5},' > "$tmp/fing_law.json"
printf '{"material": "VPS-32", "cast": {"radius": "1.6mm"}, "goal": {"fingers": [{"length": "12mm", "angle": "90deg", "pressure": "35kPa"}]}}\n' > "$tmp/fing.json"
"$cli" design "$tmp/fing_law.json" --format json > "$tmp/fl.json" 2> /dev/null
"$cli" design "$tmp/fing.json" --format json > "$tmp/fp.json" 2> /dev/null
if $py -c "
import json
a = json.load(open('$tmp/fl.json'))['fingers'][0]; b = json.load(open('$tmp/fp.json'))['fingers'][0]
assert abs(a['h_f'] - b['h_f']) > 1e-9, (a['h_f'], b['h_f'])
"; then ok "design: the fingers' membranes follow the design's law"; else bad "design ignores the law"; fi

# run.json records the fits and its input reloads as a design with the same results
(cd "$tmp/elsewhere" && "$cli" run "$tmp/lab/design.json" --out "$tmp/run" > /dev/null 2>&1)
$py - "$tmp/run/run.json" "$tmp/reload.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
d = j["input"]
assert d["material"]["source"] == "fits/material.json", d["material"]
assert d["inflation"]["source"] == "fits/law.json" and d["inflation"]["model"] != "x"
json.dump(d, open(sys.argv[2], "w"))
PY
[ $? -eq 0 ] && ok "run.json's input records the material's and the law's files" || bad "run.json records"
same "run.json's input reloads with the same law" -- \
  rod "$tmp/reload.json" --scenario free --pressure 20kPa :: rod "$tmp/lab/design.json" --scenario free --pressure 20kPa
if "$cli" validate "$tmp/lab/design.json" | grep -q "from fits/law.json"; then ok "validate names the law's file"
else bad "validate: $("$cli" validate "$tmp/lab/design.json" 2>&1)"; fi

# a measured kappa(P) drives the rod: the scaling law's own curve as a table (41 rows to
# 30 kPa) gives the law's kappa_n at a row exactly, and between rows within the chord's error
printf '{"material": "VPS-16", "cast": {"radius": "1.6mm", "ca": 3}}\n' > "$tmp/lab/plain.json"
"$cli" bend "$tmp/lab/plain.json" --model scaling --pressure 0:30kPa:41 --format json > "$tmp/curve.json" 2> /dev/null
$py - "$tmp/curve.json" "$tmp/lab/fits/kappa.csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
with open(sys.argv[2], "w") as f:
    f.write("# kappa(P) of the scaling law, as a lab's table would hold it\npressure_kPa,kappa_1_per_m\n")
    for p, k in zip(j["pressure"], j["scaling"]["kappa"]):
        f.write("%r,%r\n" % (p / 1e3, k))
PY
printf '{"material": "VPS-16", "cast": {"radius": "1.6mm", "ca": 3}, "inflation": {"table": "@fits/kappa.csv"}}\n' > "$tmp/lab/measured.json"
"$cli" rod "$tmp/lab/measured.json" --scenario free --pressure 0:27.75kPa:75 --format json > "$tmp/t.json" 2> "$tmp/t.err"; rt=$?
"$cli" rod "$tmp/lab/plain.json" --scenario free --pressure 0:27.75kPa:75 --format json > "$tmp/s.json" 2> /dev/null
if [ $rt -eq 0 ] && $py - "$tmp/t.json" "$tmp/s.json" <<'PY'
import json, sys
t, s = (json.load(open(p)) for p in sys.argv[1:])
assert t["model"] == "table" and s["model"] == "scaling", (t["model"], s["model"])
worst_row = worst_between = 0
for p, kt, ks in zip(t["pressure"], t["kappa_n"], s["kappa_n"]):
    on_row = abs(p / 750 - round(p / 750)) < 1e-9      # the table's rows every 0.75 kPa
    err = abs(kt - ks) / ks if ks > 0 else abs(kt)
    if on_row: worst_row = max(worst_row, err)
    elif p >= 10e3: worst_between = max(worst_between, err)
assert worst_row < 1e-12, worst_row
# the chord of kappa ~ P^3.72 halfway between rows D = 0.75 kPa apart overshoots by about
# alpha (alpha - 1) / 8 (D / P)^2 = 0.7% at 10 kPa, less above
assert 0 < worst_between < 0.008, worst_between
PY
then ok "a measured kappa(P) table drives the rod (the law's own curve given back at its rows)"
else bad "table model (exit $rt): $(cat "$tmp/t.err")"; fi
expect_fail "beyond the table's last pressure" 1 "no equilibrium at P = 40 kPa" -- rod "$tmp/lab/measured.json" --scenario free --pressure 40kPa
printf '{"inflation": {"model": "table"}}\n' > "$tmp/notable.json"
expect_fail "model table without a table" 2 "inflation.model = table needs" -- validate "$tmp/notable.json"
printf 'pressure_kPa,kappa_1_per_m\n0,0\n10,5\n5,8\n' > "$tmp/lab/down.csv"
printf '{"inflation": {"table": "@down.csv"}}\n' > "$tmp/lab/down.json"
expect_fail "a table whose pressures do not increase" 2 "row 3 of @down.csv: pressure = 5000 Pa: the pressures must increase" -- validate "$tmp/lab/down.json"

# bad references: exit 2, the key and the file named
printf '{"inflation": "@nope.json"}\n' > "$tmp/missing.json"
expect_fail "a missing law file" 2 "inflation: '@nope.json': no such file" -- validate "$tmp/missing.json"
printf '{"inflation": {"prefactor": 0.4, "exponent": 0.5}}\n' > "$tmp/badexp.json"
expect_fail "an exponent out of range" 2 "inflation.exponent = 0.5: must be in (1, 20)" -- validate "$tmp/badexp.json"
printf '{"inflation": {"model": "magic"}}\n' > "$tmp/badmodel.json"
expect_fail "an unknown model" 2 "inflation.model = magic: must be scaling, energy, fem or table" -- validate "$tmp/badmodel.json"
printf '{"mu0": 5}\n' > "$tmp/lab/partial.json"
printf '{"material": "@partial.json"}\n' > "$tmp/lab/usespartial.json"
expect_fail "a material file without a base" 2 "material '@partial.json': material.shear_modulus: missing" -- validate "$tmp/lab/usespartial.json"
summary
