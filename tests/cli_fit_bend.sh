#!/usr/bin/env bash
# fit-bend end to end: a table drawn from the paper's scaling law (Eq. 3, C = 0.52,
# alpha = 3.72, G = 172 kPa, tests/data/bend_synthetic.csv) gives its values back within
# their standard errors, the rows outside the law's range are left out and named, the
# outputs are written (law.json, fit.csv, the collapse plot, run.json), and bad tables and
# options are refused with exit 2 and nothing written.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
py=/usr/bin/python3
data="$BC_SOURCE_DIR/tests/data/bend_synthetic.csv"

"$cli" fit-bend "$data" --radius 1.6mm --material VPS-16 --format json --out "$tmp/fit" \
  > "$tmp/fit.json" 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && $py - "$tmp/fit.json" "$tmp/fit/law.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); law = json.load(open(sys.argv[2]))
for k, true in [("prefactor", 0.52), ("exponent", 3.72)]:
    assert abs(j[k] - true) < 3 * j[k + "_se"], (k, j[k], j[k + "_se"])
assert j["rows"] == 32 and j["used"] == 30 and j["dof"] == 28, j
assert j["points"]["kept"][30:] == [False, False] and "outside_fit" in j["flags"]
assert "2 of 32 rows left out" in j["message"]
assert abs(j["rms_log_residual"] - 0.05) < 0.02   # the 5% scatter drawn
assert law["model"] == "scaling" and law["prefactor"] == j["prefactor"]
assert law["exponent"] == j["exponent"] and law["rows"] == 30
PY
then ok "C and alpha recovered within 3 standard errors; 2 of 32 rows left out"
else bad "fit (exit $rc): $(cat "$tmp/err")"; fi
for f in law.json fit.csv collapse.svg collapse.png run.json; do
  if [ -s "$tmp/fit/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done

# G alone at the paper's C and alpha
"$cli" fit-bend "$data" --radius 1.6mm --fit shear_modulus --format json > "$tmp/g.json" 2> "$tmp/err"
if $py - "$tmp/g.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert abs(j["shear_modulus"] - 172e3) < 3 * j["shear_modulus_se"], j["shear_modulus"]
assert j["prefactor"] == 0.52 and j["exponent"] == 3.72 and j["dof"] == 29
PY
then ok "G recovered within 3 standard errors at the paper's C and alpha"; else bad "G fit: $(cat "$tmp/err")"; fi

# the table's columns in other units give the same fit
$py - "$data" "$tmp/si.csv" <<'PY'
import sys
rows = [l for l in open(sys.argv[1]) if not l.startswith("#")]
with open(sys.argv[2], "w") as f:
    f.write("kappa_1_per_mm,h_f_m,pressure_Pa,radius_m,shear_modulus_MPa\n")
    for l in rows[1:]:
        a, p, k, h = l.strip().split(",")
        f.write("%r,%r,%r,0.0016,0.172\n" % (float(k) / 1e3, float(h) * 1e-6, float(p) * 1e3))
PY
"$cli" fit-bend "$tmp/si.csv" --format json > "$tmp/si.json" 2> "$tmp/err"
if $py - "$tmp/fit.json" "$tmp/si.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for k in ("prefactor", "exponent", "prefactor_se", "exponent_se"):
    assert abs(a[k] - b[k]) <= 1e-9 * abs(a[k]), (k, a[k], b[k])
PY
then ok "columns in SI and other units (per-row R and G) give the same fit"; else bad "units: $(cat "$tmp/err")"; fi

# bad tables and options: exit 2, the file and line or the option named, nothing written
printf 'pressure_kPa,kappa_1_per_m\n10,5\n20,40\n30,200\n' > "$tmp/noh.csv"
expect_fail "no membrane" 2 "no membrane: a column (h_f_um, h_f_mm, h_f_m) or --hf" -- fit-bend "$tmp/noh.csv" --radius 1.6mm --material VPS-16
printf 'pressure_kPa,kappa_1_per_m,h_f_um\n10,5,165\n20,abc,165\n' > "$tmp/nan.csv"
expect_fail "a value not a number" 2 "nan.csv:3: kappa_1_per_m = 'abc': not a finite number" -- fit-bend "$tmp/nan.csv" --radius 1.6mm --material VPS-16
expect_fail "a column and its option" 2 "--hf: the table has a membrane column (h_f_um): give one" -- fit-bend "$data" --radius 1.6mm --material VPS-16 --hf 165um
expect_fail "G fitted and given" 2 "--fit shear_modulus finds G" -- fit-bend "$data" --radius 1.6mm --fit shear_modulus --material VPS-16
expect_fail "too few rows in range" 2 "0 of 3 rows have kappa R in the law's range" -- fit-bend "$tmp/noh.csv" --radius 1.6mm --material VPS-16 --hf 1mm --range 0.5:1
expect_fail "a bad range" 2 "--range '1:0.5': must be K0:K1 with 0 <= K0 < K1" -- fit-bend "$data" --radius 1.6mm --material VPS-16 --range 1:0.5
printf 'pressure_kPa,kappa_1_per_m,h_f_um\n10,5,165\n' > "$tmp/one.csv"
"$cli" fit-bend "$tmp/one.csv" --radius 1.6mm --material VPS-16 --out "$tmp/nothing" > /dev/null 2>&1; rc=$?
if [ $rc -eq 2 ] && [ ! -e "$tmp/nothing" ]; then ok "a failed fit leaves no output directory"
else bad "failed fit (exit $rc) left $(ls "$tmp/nothing" 2>/dev/null)"; fi
summary
