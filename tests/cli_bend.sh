#!/usr/bin/env bash
# The bend command end to end: sections from a cast, a target membrane, an annulus and a
# measured profile; the outputs; bad input.
set -u
cli="$1"
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok   $1" >&2; }
bad() { failed=$((failed + 1)); echo "FAIL $1" >&2; }
expect_fail() {
  local name=$1 code=$2 pattern=$3; shift 4
  "$cli" "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?
  if [ $rc -eq "$code" ] && grep -q -- "$pattern" "$tmp/err"; then ok "$name"
  else bad "$name (exit $rc, stderr: $(cat "$tmp/err"))"; fi
}

# A cast membrane of 165 um (VPS-16, R = 1.6 mm): the scaling law against its closed form.
if "$cli" bend --material VPS-16 --radius 1.6mm --hf 165um --pressure 0:30kPa:7 --model scaling \
     --length 40mm --format json --out "$tmp/b" > "$tmp/b.json" 2> "$tmp/err"; then ok "bend runs"; else bad "bend runs: $(cat "$tmp/err")"; fi
if $py - "$tmp/b.json" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
s = j["section"]; R, G, hf = s["radius"], s["shear_modulus"], s["h_f"]
assert abs(hf - 165e-6) < 1e-12, hf
P = j["pressure"]; k = j["scaling"]["kappa"]
assert len(P) == len(k) == 7 and P[-1] == 30000
for p, kk in zip(P, k):
    assert abs(kk - 0.52 * (p * R / (G * hf)) ** 3.72 * hf / R**2) <= 1e-12 * max(kk, 1e-300)
b = j["scaling"]; assert abs(b["bending_coefficient"] - math.pi / (2 * 0.04) / b["pressure_90"]) < 1e-12 * b["bending_coefficient"]
PY
then ok "scaling law values and bending coefficient"; else bad "scaling law values"; fi
for f in bend.csv bend.json kappa.svg kappa.png rescaled.svg rescaled.png run.json; do
  if [ -s "$tmp/b/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done
if head -1 "$tmp/b/bend.csv" | grep -q '^pressure_Pa,kappa_scaling_1_per_m'; then ok "bend.csv header has units"; else bad "bend.csv header"; fi

# The default pressure range ends where the scaling law gives kappa R = 1.
"$cli" bend --model scaling --format json > "$tmp/d.json"
if $py -c "
import json; j = json.load(open('$tmp/d.json')); R = j['section']['radius']
assert len(j['pressure']) == 40 and abs(j['scaling']['kappa'][-1] * R - 1) < 1e-9"; then ok "default range"; else bad "default range"; fi

# A measured profile in degrees and micrometres.
$py -c "
import math
print('# a synthetic micrograph profile'); print('psi_deg,h_um')
for i in range(0, 181, 5):
    print(f'{i},{150 + 1200 * (1 - math.cos(math.radians(i))) / 2:.3f}')" > "$tmp/prof.csv"
if "$cli" bend --profile "$tmp/prof.csv" --radius 2.4mm --model scaling --pressure 20kPa --format json > "$tmp/p.json" 2>"$tmp/err" && \
   $py -c "import json; j=json.load(open('$tmp/p.json')); assert abs(j['section']['h_f']-150e-6) < 1e-12"; then
  ok "measured profile"; else bad "measured profile: $(cat "$tmp/err")"; fi
if "$cli" bend --section uniform --thickness 0.3mm --model scaling --pressure 10kPa > /dev/null 2>"$tmp/err"; then ok "uniform section"; else bad "uniform: $(cat "$tmp/err")"; fi

# The FEM: an annulus never bends; a cast section bends away from its membrane and reaches
# a pressure limit point, reported with the points below it; deformed sections drawn.
"$cli" bend --section uniform --thickness 0.4mm --radius 1.6mm --material VPS-16 --model fem \
   --pressure 0:30kPa:4 --format json > "$tmp/a.json" 2> "$tmp/err"
if $py -c "
import json; j = json.load(open('$tmp/a.json')); f = j['fem']
assert f['status'] == 'BC_OK' and len(f['kappa']) == 4
assert all(abs(k) * 1.6e-3 < 1e-9 for k in f['kappa']), f['kappa']
assert f['stretch_axial'][-1] > 1 and f['volume_per_length'][-1] > f['volume_per_length'][0]"; then
  ok "fem: the annulus does not bend"; else bad "fem annulus: $(cat "$tmp/err")"; fi
"$cli" bend --material VPS-16 --radius 1.6mm --hf 165um --model fem,scaling --pressure 0:40kPa:9 \
   --format json --out "$tmp/f" > "$tmp/f.json" 2> "$tmp/err"
if $py -c "
import json; j = json.load(open('$tmp/f.json')); f = j['fem']
assert f['status'] == 'BC_LIMIT_POINT', f['status']
lp = f['limit_point']; assert 15e3 < lp['pressure'] < 40e3
k = f['kappa']; assert all(b > a for a, b in zip(k, k[1:])) and len(k) < 9
assert all(p < lp['pressure'] for p in j['pressure'][:len(k)])"; then
  ok "fem: limit point reported"; else bad "fem limit point: $(cat "$tmp/err")"; fi
if [ -s "$tmp/f/sections.png" ] && [ -s "$tmp/f/sections.svg" ]; then ok "fem: deformed sections drawn"; else bad "fem: deformed sections"; fi

expect_fail "bad pressure range" 2 "expected P or P0:P1:N" -- bend --pressure 0:10kPa
expect_fail "reversed range" 2 "need 0 <= P0 <= P1" -- bend --pressure 10kPa:0:5
expect_fail "bad model" 2 "must be scaling, energy, fem or all" -- bend --model magic
expect_fail "uniform needs thickness" 2 "needs --thickness" -- bend --section uniform
expect_fail "hf with uniform" 2 "does not go with" -- bend --section uniform --thickness 1mm --hf 100um
expect_fail "hf too thin" 2 "thinnest film" -- bend --hf 1um
expect_fail "profile missing" 2 "cannot open" -- bend --profile "$tmp/none.csv"
printf 'psi_deg,h_um\n0,100\n90,5000\n180,900\n' > "$tmp/thick.csv"
expect_fail "profile thicker than R" 2 "must be in (0, 0.0024) m" -- bend --profile "$tmp/thick.csv"
expect_fail "negative length" 2 "must be in (0, 100\] m" -- bend --length -3cm
expect_fail "huge length" 2 "--length .1e30mm.: out of range for a length: must be within 1000 m in magnitude" -- bend --length 1e30mm

# each point says whether it lies within its model's validity: the scaling law where kappa R
# is in its fitted range [1e-2, 1] (or 0 at P = 0), the energy model below its limit point
"$cli" bend --pressure 0:40kPa:9 --format json > "$tmp/valid.json" 2> /dev/null
check "per-point validity: the law's range, the energy model's limit point" '
R = j["section"]["radius"]; P = j["pressure"]
s, e = j["scaling"], j["energy"]
assert len(s["valid"]) == len(P) == len(e["valid"])
for p, k, v in zip(P, s["kappa"], s["valid"]):
    assert v == (k == 0 or 1e-2 <= k * R <= 1), (p, k * R, v)
assert not all(s["valid"]) and any(s["valid"])          # the low pressures fall outside the fit
lim = e["limit_point"]["pressure"]
for i, (p, v) in enumerate(zip(P, e["valid"])):
    assert v == (i < len(e["kappa"]) and p <= lim), (p, lim, v)
assert not e["valid"][-1]                               # 40 kPa is past the limit point
' "$tmp/valid.json"
"$cli" rod --scenario free --pressure 0:40kPa:9 --format json > "$tmp/rvalid.json" 2> /dev/null
check "the rod carries each point's validity on" '
R = j["section"]["radius"]
assert [k == 0 or 1e-2 <= k * R <= 1 for k in j["kappa_n"]] == j["valid"], j["valid"]
' "$tmp/rvalid.json"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
