#!/usr/bin/env bash
# The cast command end to end: the default job, its outputs, every format, and bad input
# tried on purpose (exit 2, a message naming the field, nothing half-written left behind).
set -u
cli="$1"
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok   $1" >&2; }
bad() { failed=$((failed + 1)); echo "FAIL $1" >&2; }

# expect_fail NAME CODE PATTERN -- ARGS: the command exits CODE and stderr matches PATTERN.
expect_fail() {
  local name=$1 code=$2 pattern=$3; shift 4
  "$cli" "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?
  if [ $rc -eq "$code" ] && grep -q -- "$pattern" "$tmp/err" && ! grep -qi nan "$tmp/out"; then ok "$name"
  else bad "$name (exit $rc, stderr: $(cat "$tmp/err"))"; fi
}

# The default job: the paper's reference actuator.
if "$cli" cast --out "$tmp/default" > "$tmp/table" 2> "$tmp/err"; then ok "default job runs"; else bad "default job: $(cat "$tmp/err")"; fi
for f in profile.csv section.svg section.png cast.json run.json; do
  if [ -s "$tmp/default/$f" ]; then ok "default job writes $f"; else bad "default job writes $f"; fi
done
if head -1 "$tmp/default/profile.csv" | grep -q '^psi_rad,psi_deg,h_m$'; then ok "profile.csv header has units"; else bad "profile.csv header"; fi
if ! ls -A "$tmp/default" | grep -q '^\.'; then ok "no temporary files left"; else bad "temporary files left"; fi
if grep -q "placeholder_material" "$tmp/table"; then ok "table shows the placeholder flag"; else bad "table flag"; fi

# JSON: the keys the issue promises, with the right types, and the same numbers as cast.json.
"$cli" cast --format json > "$tmp/cast.json" 2> "$tmp/err"
if $py - "$tmp/cast.json" "$tmp/default/cast.json" "$tmp/default/run.json" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1])); k = json.load(open(sys.argv[2])); run = json.load(open(sys.argv[3]))
for key in ["h_i", "h_f", "ca", "bond", "solid_area", "void_area", "second_moment"]:
    assert isinstance(j[key], (int, float)) and math.isfinite(j[key]) and j[key] > 0, key
    assert j[key] == k[key], key
assert "placeholder_material" in j["flags"]
p = j["profile"]; assert len(p["psi"]) == len(p["h"]) == 181
assert abs(p["psi"][-1] - math.pi) < 1e-12 and p["psi"][0] == 0
assert abs(p["h"][0] - j["h_f"]) < 1e-12
# the reference actuator: Ca = 3 gives h_i/R = 0.332 (the paper's Eq. 1, beta = 2.65;
# tests/data/film_thickness_eq1.csv)
assert abs(j["h_i"] / j["radius"] - 0.332) < 0.001, j["h_i"] / j["radius"]
assert run["version"] and run["command_line"][:2] == ["bubblecast", "cast"]
assert run["input"]["material"]["name"] == "VPS-32" and run["input"]["cast"]["radius"] == 0.0024
PY
then ok "json output"; else bad "json output"; fi

# CSV to stdout is the profile.
"$cli" cast --format csv --points 37 > "$tmp/p.csv"
if [ "$(wc -l < "$tmp/p.csv")" -eq 38 ]; then ok "csv output"; else bad "csv output"; fi

# A design file, overridden on the command line; units everywhere.
cat > "$tmp/d.json" <<'J'
{
  // VPS-16 muscle
  "material": "VPS-16",
  "cast": {"radius": "1.6mm", "speed": "3 mm/s", "wait": "4min", "inject_at": "2min"}
}
J
if "$cli" cast "$tmp/d.json" --radius 2.4mm --format json > "$tmp/d.out" 2>"$tmp/err" && \
   $py -c "import json,sys; j=json.load(open('$tmp/d.out')); assert j['radius']==0.0024 and j['material']=='VPS-16'"; then
  ok "design file + override"; else bad "design file + override: $(cat "$tmp/err")"; fi

# The bundled example is the default job.
"$cli" cast "$BC_SOURCE_DIR/examples/reference.json" --format json > "$tmp/ex.json" 2>"$tmp/err"
if $py -c "
import json; a = json.load(open('$tmp/ex.json')); b = json.load(open('$tmp/cast.json'))
assert a == b, [k for k in a if a[k] != b[k]]"; then ok "examples/reference.json = default job"; else bad "examples/reference.json: $(cat "$tmp/err")"; fi

# Bad input, on purpose.
expect_fail "negative radius" 2 "radius = -0.002 m" -- cast --radius -2mm
expect_fail "tau_w >= tau_c" 2 "wait_time = 900 s: must be in \[0, 900) s" -- cast --wait 15min
expect_fail "NaN" 2 "not a finite number" -- cast --ca nan
expect_fail "unknown unit" 2 "unknown unit 'parsec'" -- cast --radius 2parsec
expect_fail "unknown material" 2 "VPS-99" -- cast --material VPS-99
expect_fail "unknown option" 2 "unknown option '--radios'" -- cast --radios 2mm
expect_fail "missing value" 2 "--wait needs a value" -- cast --wait
expect_fail "missing design file" 2 "cannot open" -- cast "$tmp/none.json"
echo '{"cast": {"raduis": "2mm"}}' > "$tmp/typo.json"
expect_fail "unknown JSON key" 2 "did you mean \"radius\"" -- cast "$tmp/typo.json"
printf '{\n "cast": {\n  "radius": 2e-3,\n }\n}\n' > "$tmp/broken.json"
expect_fail "malformed JSON" 2 "broken.json:4:" -- cast "$tmp/broken.json"
expect_fail "film above saturation" 2 "R / beta" -- cast --film 1mm
expect_fail "inject after wait" 2 "inject_time" -- cast --inject-at 400s --wait 300s
expect_fail "unknown command" 2 "unknown command" -- castt
expect_fail "beta below 1" 2 "beta = 0.5: must be in (1, 10\]" -- cast --beta 0.5
expect_fail "two drives" 2 "give one of --ca, --speed" -- cast --ca 3 --speed 5mm/s
expect_fail "space before unit" 2 "looks like a unit" -- cast --radius 2.4 mm
expect_fail "hexadecimal" 2 "in decimal" -- cast --radius 0x10mm
expect_fail "empty --out" 2 "needs a directory name" -- cast --out ""
expect_fail "directory as design" 2 "not a regular file" -- cast "$tmp"
printf '{"cast": {"radius": "2mm", "radius": "3mm"}}' > "$tmp/dup.json"
expect_fail "duplicate key" 2 "appears twice" -- cast "$tmp/dup.json"
if "$cli" cast --format json > /dev/full 2>/dev/null; then bad "write error to stdout ignored"; else ok "write error to stdout fails"; fi
# run.json's input reloads as a design file and keeps the placeholder flag.
$py -c "import json; json.dump(json.load(open('$tmp/default/run.json'))['input'], open('$tmp/in.json', 'w'))"
if "$cli" cast "$tmp/in.json" --format json | $py -c "import json,sys; j=json.load(sys.stdin); assert 'placeholder_material' in j['flags']"; then
  ok "run.json input reloads"; else bad "run.json input reloads"; fi

# A failed run leaves no output directory behind.
"$cli" cast --radius -1mm --out "$tmp/never" 2>/dev/null
if [ ! -e "$tmp/never" ]; then ok "nothing written on bad input"; else bad "output left on bad input"; fi

# materials and help
if "$cli" materials --format json | $py -c "import json,sys; m=json.load(sys.stdin); assert [x['name'] for x in m]==['VPS-08','VPS-16','VPS-32'] and m[2]['shear_modulus']==368000"; then ok "materials json"; else bad "materials json"; fi
if "$cli" materials | grep -q "placeholder"; then ok "materials table"; else bad "materials table"; fi
if "$cli" cast --help | grep -q -- "--flow-rate"; then ok "cast --help"; else bad "cast --help"; fi
if "$cli" --version | grep -q "^bubblecast [0-9]"; then ok "--version"; else bad "--version"; fi

# what the user typed is echoed as text: control characters and bytes that are not UTF-8
# written \xNN, valid UTF-8 kept
expect_fail "a control character in a value echoed as \\x01" 2 "--format '\\\\x01b'" -- cast --format $'\x01b'
expect_fail "a byte that is not UTF-8 echoed as \\xFF, UTF-8 kept" 2 'material = "café\\xFF"' -- cast --material $'caf\xc3\xa9\xff'
if LC_ALL=C grep -q $'[\x01\xff]' "$tmp/err"; then bad "the raw bytes reached stderr"; else ok "no raw control or non-UTF-8 byte on stderr"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
