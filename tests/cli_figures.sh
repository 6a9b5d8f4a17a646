#!/usr/bin/env bash
# bubblecast figures: every figure written with its data, and each figure's model checked
# against what it must reproduce: Eq. 1's table (tests/data/film_thickness_eq1.csv), Eq. 2's sqrt(R) and
# waiting-time laws, the scaling law's slope, the elastica's blocking force (the propped elastica by shooting, tests/data/blocking_force_elastica.csv),
# the hanging muscles' self-contact limit (the paper: 1 - l/L about 80 %) and their collapse
# in the scaling law's pressure group, the pulling force from zero.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"

if "$cli" figures --out "$tmp/f" --progress none > "$tmp/out" 2> "$tmp/err" && ! grep -q "progress\|figures: [0-9]" "$tmp/err"; then ok "figures: all, no progress with --progress none"
else bad "figures: $(cat "$tmp/err")"; fi
check "figures: each one's svg, png and csv, status ok" '
d = sys.argv[2]
ids = [f["figure"] for f in j["figures"]]
assert ids == ["2b", "2c", "2d", "2d_sample", "3b", "3d", "4d", "4e", "4f"], ids
for f in j["figures"]:
    assert f["status"] == "ok", f
    for name in f["files"]:
        p = os.path.join(d, name)
        assert os.path.getsize(p) > 1000, p
    assert open(os.path.join(d, "fig%s.png" % f["figure"]), "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    head = open(os.path.join(d, "fig%s.csv" % f["figure"])).readline()
    assert head.startswith("series,") and len(head.split(",")) >= 3, head' "$tmp/f/figures.json" "$tmp/f"

# the tables, by series
cat > "$tmp/tables.py" <<'PY'
import csv, os
def series(d, fig):
    out = {}
    with open(os.path.join(d, "fig%s.csv" % fig)) as f:
        rows = list(csv.reader(f))
    for r in rows[1:]:
        out.setdefault(r[0], []).append([float(v) if v else float("nan") for v in r[1:]])
    return out
PY
check "2b: Eq. 1 at its table (tests/data/film_thickness_eq1.csv) to half the last digit, Bretherton at small Ca" '
sys.path.insert(0, os.path.dirname(sys.argv[2])); from tables import series
s = series(sys.argv[3], "2b")
eq1 = dict((round(ca, 12), h) for ca, h in s["eq1"])
for ca, ref in s["table"]:
    h = 1.34 * ca ** (2 / 3) / (1 + 2.65 * 1.34 * ca ** (2 / 3))
    digit = 10 ** (math.floor(math.log10(ref)) - 2)
    assert abs(h - ref) <= 0.5 * digit, (ca, h, ref)
lo = s["eq1"][0]; b = s["bretherton"][0]
assert abs(lo[1] / b[1] - 1) < 0.04 and s["saturation"][0][1] == 1 / 2.65
f = [x for x in j["figures"] if x["figure"] == "2b"][0]["checks"]
assert abs(f["h_i_over_R_at_ca_3"] - 0.3324) < 5e-5' "$tmp/f/figures.json" "$tmp/tables.py" "$tmp/f"

check "2c, 2d: h_f ~ sqrt(R); Eq. 2 (tau_c/(tau_c - tau_w))^((n+1)/2); the band holds it; uniform along 1 m" '
F = dict((x["figure"], x["checks"]) for x in j["figures"])
assert abs(F["2c"]["h_f_eq2_ratio_3.2mm_over_1.6mm"] - math.sqrt(2)) < 1e-12
for c in F["2c"]["casts"]:
    assert abs(c["contact_psi_deg"] - c["contact_psi_deg_shooting"]) < 2.5, c
    assert c["h_f"] < c["h_f_eq2"] < c["max_thickness"]
d = F["2d"]
assert abs(d["ratio_300s_over_0s"] / d["ratio_predicted"] - 1) < 1e-12
assert d["band_at_300s_low"] < d["h_f_memory_at_300s"] < d["h_f_eq2_at_300s"] < d["band_at_300s_high"]
assert 100 < d["h_f_eq2_at_300s"] < 200  # "the membrane thickness is the order 100 um"
s = F["2d_sample"]
assert s["deposit_time_at_1m"] < 300 and s["variation_along_the_sample"] < 0.01, s' "$tmp/f/figures.json"

# (the law's series checks the rescaling; Eq. 3 itself is checked against its closed form in
# test_scaling and python/tests)
check "3b: the law one line of slope 3.72 through 0.52 for every h_f; the models end at limit points" '
sys.path.insert(0, os.path.dirname(sys.argv[2])); from tables import series
s = series(sys.argv[3], "3b")
for key in ("scaling_130um", "scaling_165um", "scaling_273um"):
    pts = [(x, y) for x, y, p in s[key] if x > 0]
    (x0, y0), (x1, y1) = pts[0], pts[-1]
    assert abs(math.log(y1 / y0) / math.log(x1 / x0) - 3.72) < 1e-9
    assert all(abs(y / (0.52 * x ** 3.72) - 1) < 1e-9 for x, y in pts)
for m in [x for x in j["figures"] if x["figure"] == "3b"][0]["checks"]["models"]:
    assert 0.1 < m["limit_kappa_R"] < 0.2 and 1.1 < m["limit_rescaled_pressure"] < 1.7, m
    assert 2.8 < m["exponent"] < 3.9 and 0.2 < m["rescaled_curvature_at_p_1"] < 0.52, m' "$tmp/f/figures.json" "$tmp/tables.py" "$tmp/f"

check "3d: the elastica at the shooting's values (2e-3: 3 decimals and N = 100), above the linear beam" '
sys.path.insert(0, os.path.dirname(sys.argv[2])); from tables import series
s = series(sys.argv[3], "3d")
F = [x for x in j["figures"] if x["figure"] == "3d"][0]["checks"]
assert F["largest_difference_from_shooting"] < 2e-3, F
for (k, f), (k2, fl) in zip(s["elastica"], s["linear"]):
    assert k == k2 and abs(fl - 1.5 * k) < 1e-12 and (k < 0.5 or f > fl), (k, f, fl)' "$tmp/f/figures.json" "$tmp/tables.py" "$tmp/f"

check "4d, 4e: coiled to the self-contact limit near l/L = 0.2; thicker membranes later; one curve in the law group" '
F = dict((x["figure"], x["checks"]) for x in j["figures"])
m = F["4d"]["muscles"]
p = [x["half_contraction_pressure_kPa"] for x in m]
assert p[0] < p[1] < p[2] and 15 < p[0] and p[2] < 34, p
assert all(0.15 < x["least_l_over_L"] < 0.25 for x in m[:2]), m
e = F["4e"]
assert e["spread_in_the_law_group"] < 0.05 and e["spread_in_the_law_group"] < e["spread_in_PR_over_Gh_f"] / 3, e' "$tmp/f/figures.json"

check "4f: force from zero, growing with the elongation, stiffer at higher pressure" '
sys.path.insert(0, os.path.dirname(sys.argv[2])); from tables import series
s = series(sys.argv[3], "4f")
for k in ("P_20kPa", "P_24kPa", "P_28kPa"):
    e, f = zip(*s[k])
    assert abs(f[0]) < 1e-6 and e[0] == 0 and all(b > a for a, b in zip(f, f[1:])), k
st = [x["initial_stiffness_N_per_m"] for x in [x for x in j["figures"] if x["figure"] == "4f"][0]["checks"]["pressures"]]
assert st[0] < st[1] < st[2], st' "$tmp/f/figures.json" "$tmp/tables.py" "$tmp/f"

check "figures: docs/figures/figures.json is what the code gives (1e-6; regenerate with bubblecast figures --out docs/figures)" '
stored = json.load(open(sys.argv[2]))
def same(a, b, path):
    if isinstance(a, dict):
        assert set(a) == set(b) - {"version"} or set(a) - {"version"} == set(b) - {"version"}, path
        for k in a:
            if k != "version":
                same(a[k], b[k], path + "." + k)
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, "%s[%d]" % (path, i))
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-6 * max(abs(a), abs(b), 1e-300), (path, a, b)
    else:
        assert a == b, (path, a, b)
same(j, stored, "$")' "$tmp/f/figures.json" "${BC_SOURCE_DIR:-$(dirname "$0")/..}/docs/figures/figures.json"
check "figures: docs/figures/*.csv are what the code gives (1e-6 of each column's largest value)" '
import csv, glob
new_dir, old_dir = sys.argv[2], sys.argv[3]
names = sorted(os.path.basename(p) for p in glob.glob(os.path.join(new_dir, "*.csv")))
assert names == sorted(os.path.basename(p) for p in glob.glob(os.path.join(old_dir, "*.csv"))), names
for name in names:
    a = list(csv.reader(open(os.path.join(new_dir, name))))
    b = list(csv.reader(open(os.path.join(old_dir, name))))
    assert a[0] == b[0] and len(a) == len(b), name
    cols = len(a[0])
    scale = [max([abs(float(r[c])) for r in a[1:] if r[c]] + [1e-300]) for c in range(1, cols)]
    for ra, rb in zip(a[1:], b[1:]):
        assert ra[0] == rb[0], (name, ra[0], rb[0])
        for c in range(1, cols):
            if ra[c] or rb[c]:
                assert abs(float(ra[c]) - float(rb[c])) <= 1e-6 * scale[c - 1], (name, ra, rb)' "$tmp/f/figures.json" "$tmp/f" "${BC_SOURCE_DIR:-$(dirname "$0")/..}/docs/figures"

# one figure alone, the progress as JSON, and the refusals
"$cli" figures --only 3d --out "$tmp/g" --progress json > "$tmp/out" 2> "$tmp/err"
if grep -q '"progress": "figures"' "$tmp/err" && [ -f "$tmp/g/fig3d.png" ] && [ ! -e "$tmp/g/fig2b.png" ]; then ok "figures --only 3d, progress json"
else bad "figures --only: $(cat "$tmp/err")"; fi
expect_fail "figures: an unknown figure" 2 "unknown figure '5a'" -- figures --only 2b,5a --out "$tmp/h"
expect_fail "figures: an empty name in the list" 2 "an empty name in the list" -- figures --only 2b, --out "$tmp/h"
expect_fail "figures: a figure named twice" 2 "figure .2b. named twice" -- figures --only 2b,2b --out "$tmp/h"
expect_fail "figures: an unknown option" 2 "unknown option" -- figures --bogus 1
expect_fail "figures: an unknown option, no value" 2 "unknown option '--bogus'" -- figures --bogus
expect_fail "figures: no figure named" 2 "an empty name in the list" -- figures --only , --out "$tmp/h"
[ ! -e "$tmp/h" ] && ok "figures: nothing written on bad input" || bad "figures: $tmp/h written"
summary
