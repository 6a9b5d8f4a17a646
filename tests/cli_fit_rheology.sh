#!/usr/bin/env bash
# fit-rheology end to end: the synthetic VPS-32 table gives back its parameters, the outputs
# are written, and bad tables are refused with the line number.
set -u
cli="$1"
py=/usr/bin/python3
data="$BC_SOURCE_DIR/tests/data"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok   $1" >&2; }
bad() { failed=$((failed + 1)); echo "FAIL $1" >&2; }

if "$cli" fit-rheology "$data/rheology_vps32_synthetic.csv" --format json --out "$tmp/fit" > "$tmp/fit.json" 2> "$tmp/err"; then
  ok "fit runs"; else bad "fit runs: $(cat "$tmp/err")"; fi
# Generated from mu0 = 7.1 Pa s, tau_c = 900 s, n = 2 with ~1% noise: each within 3 SE.
if $py - "$tmp/fit.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for k, true in [("mu0", 7.1), ("tau_c", 900.0), ("n", 2.0)]:
    assert abs(j[k] - true) < 3 * j[k + "_se"], (k, j[k], j[k + "_se"])
assert abs(j["tau_c"] - 900) / 900 < 0.01
m = j["material"]; assert m["cure_time"] == j["tau_c"] and m["mu0"] == j["mu0"]
PY
then ok "parameters recovered within 3 standard errors"; else bad "parameters recovered"; fi
for f in fit.csv fit.svg fit.png material.json run.json; do
  if [ -s "$tmp/fit/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done
# The fitted material pastes into a design file that cast reads back.
if $py -c "
import json; m = json.load(open('$tmp/fit/material.json'))
m = m.get('material', m); m['base'] = 'VPS-32'; m.pop('placeholders', None)
json.dump({'material': m, 'cast': {'radius': '2.4mm'}}, open('$tmp/design.json', 'w'))" && \
   "$cli" cast "$tmp/design.json" --format json > /dev/null 2> "$tmp/err"; then
  ok "fitted material casts"; else bad "fitted material casts: $(cat "$tmp/err")"; fi

printf 'time_s,viscosity_Pa_s\n0,7\n100,8\nabc,9\n300,12\n' > "$tmp/bad.csv"
"$cli" fit-rheology "$tmp/bad.csv" > /dev/null 2> "$tmp/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "bad.csv:4: time_s" "$tmp/err"; then ok "bad value names its line"; else bad "bad value (exit $rc: $(cat "$tmp/err"))"; fi
"$cli" fit-rheology "$tmp/missing.csv" > /dev/null 2> "$tmp/err"; rc=$?
if [ $rc -eq 2 ]; then ok "missing file exits 2"; else bad "missing file (exit $rc)"; fi

# a value that overflows once in SI (1e308 h) is refused with its line and the range
printf 'time_h,viscosity_Pa_s\n1,2\n1e308,3\n' > "$tmp/huge.csv"
"$cli" fit-rheology "$tmp/huge.csv" > /dev/null 2> "$tmp/err"; rc=$?
if [ $rc -eq 2 ] && grep -q "huge.csv:3: time_h = 1e+308: out of range for a time: must be within 1e+07 s" "$tmp/err"; then ok "a time that overflows in SI exits 2 with the range"
else bad "huge time (exit $rc): $(cat "$tmp/err")"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
