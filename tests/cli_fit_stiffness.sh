#!/usr/bin/env bash
# fit-stiffness end to end: a cantilever's sag (small: the linear beam within (d/L)^2; large:
# the elastica, the linear beam flagged), a blocking-force curve computed by the rod engine at
# B = 2.7e-5 N m^2 with a 2% scatter (tests/data/stiffness_block.csv) gives B back within its
# standard errors, a hanging rod's contraction, the outputs written (fit.json, the plot,
# run.json), and a sag no B gives, bad options and tables refused.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
py=/usr/bin/python3
data="$BC_SOURCE_DIR/tests/data/stiffness_block.csv"

"$cli" fit-stiffness --test sag --length 60mm --deflection 1.2mm --weight-per-length 0.11N/m \
  --deflection-se 0.05mm --format json > "$tmp/small.json" 2> "$tmp/err"
check "small sag: the linear beam within (d/L)^2, B_se = B sigma / d" '
B, lin = j["bending_stiffness"], j["linear_stiffness"]
assert abs(lin - 0.11 * 0.06**4 / (8 * 1.2e-3)) < 1e-12 * lin
assert abs(B / lin - 1) < (1.2 / 60)**2 and not j["nonlinear"], (B, lin)
assert abs(j["bending_stiffness_se"] / (B * 0.05 / 1.2) - 1) < 0.01, j["bending_stiffness_se"]
assert j["engine"]["solves"] > 3 and j["test"] == "sag"' "$tmp/small.json"

"$cli" fit-stiffness --test sag --length 60mm --deflection 40mm --weight-per-length 0.11N/m \
  --out "$tmp/big" > "$tmp/big.txt" 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ] && grep -q "the engine was needed" "$tmp/big.txt"; then ok "large sag: the linear beam flagged"
else bad "large sag (exit $rc): $(cat "$tmp/err")"; fi
check "large sag: B of the elastica, w L^3 / B near 8.8" '
assert j["nonlinear"] and j["linear_error"] > 0.5
assert abs(j["numbers"]["load_number"] - 8.78) < 0.05, j["numbers"]
assert abs(j["model"] - 0.04) < 1e-9 and len(j["shape"]["x"]) == 101' "$tmp/big/fit.json"
# BC_UPDATE_FIGURES=1 regenerates the documentation's figure (docs/calibration.md)
[ "${BC_UPDATE_FIGURES:-0}" = 1 ] && cp "$tmp/big/fit.png" "$BC_SOURCE_DIR/docs/figures/fit_stiffness_sag.png"
for f in fit.json fit.svg fit.png run.json; do
  if [ -s "$tmp/big/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done
check "run.json records the input" '
assert j["input"]["test"] == "sag" and abs(j["input"]["deflection"] - 0.04) < 1e-15' "$tmp/big/run.json"

# the weight from the mass of the free length gives the same B
"$cli" fit-stiffness --test sag --length 60mm --deflection 40mm --mass "$($py -c 'print(0.11*0.06/9.81*1000)')g" \
  --format json > "$tmp/mass.json" 2> "$tmp/err"
if $py - "$tmp/big/fit.json" "$tmp/mass.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert abs(a["bending_stiffness"] / b["bending_stiffness"] - 1) < 1e-9
PY
then ok "--mass gives the weight per length"; else bad "--mass: $(cat "$tmp/err")"; fi

"$cli" fit-stiffness --test block "$data" --length 60mm --format json --out "$tmp/block" \
  > "$tmp/block.json" 2> "$tmp/err"
check "block: B recovered within 3 standard errors, chi^2 per dof near 1" '
B, se = j["bending_stiffness"], j["bending_stiffness_se"]
assert abs(B - 2.7e-5) < 3 * se and se < 0.02 * B, (B, se)
assert j["dof"] == 7 and 0.1 < j["chi2_dof"] < 3, j["chi2_dof"]
assert len(j["rows"]["model_force"]) == 8' "$tmp/block.json"
if [ -s "$tmp/block/fit.png" ]; then ok "block: the plot"; else bad "block: the plot"; fi

"$cli" fit-stiffness --test hang --length 100mm --contraction 0.692 --natural-curvature 30 \
  --weight-per-length 0.11N/m --contraction-se 0.01 --format json > "$tmp/hang.json" 2> "$tmp/err"
check "hang: B and its gravity number" '
B = j["bending_stiffness"]
assert abs(B / 1e-4 - 1) < 0.02, B
assert abs(j["numbers"]["gravity_number"] - 0.11 / (B * 30**3)) < 1e-9
assert j["stiff_limit"] < 0.692 < j["limp_limit"]' "$tmp/hang.json"

# a table in pressures: kappa_n from the scaling law (Eq. 3) at R, h_f and the material's G
printf 'pressure_kPa,force_mN\n10,3\n20,9\n' > "$tmp/p.csv"
"$cli" fit-stiffness --test block "$tmp/p.csv" --length 60mm --radius 1.6mm --hf 0.17mm --material VPS-16 \
  --format json > "$tmp/p.json" 2> "$tmp/err"
check "block in pressures: the law's kappa_n" '
k = j["rows"]["kappa"]
assert 0 < k[0] < k[1] and j["bending_stiffness"] > 0 and j["dof"] == 1, j["rows"]' "$tmp/p.json"
expect_fail "pressures without the law's R" 2 "needs R, G and h_f: the tube's radius R is not given" -- fit-stiffness --test block "$tmp/p.csv" --length 60mm

expect_fail "a sag no B gives" 1 "no B in \[1e-09, 1\] N m^2 gives a 40 mm sag of a 60 mm rod weighing 1e-06 N/m: the sag is more" -- fit-stiffness --test sag --length 60mm --deflection 40mm --weight-per-length 1e-6N/m
expect_fail "a contraction no B gives" 1 "no B in" -- fit-stiffness --test hang --length 100mm --contraction 0.3 --natural-curvature 30 --weight-per-length 0.11N/m
expect_fail "a sag longer than the rod" 2 "--deflection 70 mm: must be less than --length, 60 mm" -- fit-stiffness --test sag --length 60mm --deflection 70mm --weight-per-length 0.11N/m
expect_fail "an option of another test" 2 "--contraction does not go with --test sag" -- fit-stiffness --test sag --length 60mm --deflection 4mm --weight-per-length 0.11N/m --contraction 0.5
expect_fail "no weight" 2 "weight_per_length: not given" -- fit-stiffness --test sag --length 60mm --deflection 4mm
printf 'kappa_1_per_m,force_mN\n10,abc\n' > "$tmp/bad.csv"
expect_fail "a force not a number" 2 "bad.csv:2: force_mN = 'abc'" -- fit-stiffness --test block "$tmp/bad.csv" --length 60mm
printf 'force_mN\n10\n' > "$tmp/nok.csv"
expect_fail "no curvature column" 2 "give a kappa_1_per_m or a pressure_kPa" -- fit-stiffness --test block "$tmp/nok.csv" --length 60mm
"$cli" fit-stiffness --test sag --length 60mm --deflection 40mm --weight-per-length 1e-6N/m --out "$tmp/nothing" > /dev/null 2>&1; rc=$?
if [ $rc -eq 1 ] && [ ! -e "$tmp/nothing" ]; then ok "a failed fit leaves no output directory"
else bad "failed fit (exit $rc) left $(ls "$tmp/nothing" 2>/dev/null)"; fi
summary
