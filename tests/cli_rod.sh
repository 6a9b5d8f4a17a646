#!/usr/bin/env bash
# The rod command end to end: the five scenarios, the free arc and the blocked cantilever
# against their closed forms, the outputs (CSV, plots, shapes, VTK, run.json), bad input.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
run() {
  local name=$1 out=$2; shift 2
  if "$cli" rod "$@" > "$out" 2> "$tmp/err"; then ok "$name runs"
  else bad "$name runs (exit $?): $(cat "$tmp/err")"; fi
}
muscle="--material VPS-16 --radius 1.6mm --hf 0.17mm --length 320mm"

# free, no gravity: the unloaded rod is its arc, kappa L = 0.5 .. 3 (the 3D angle is unsigned,
# so at most pi): tip at (sin kL / k, (1 - cos kL) / k) to the solver's tolerance (1e-8 L);
# the tip angle, of the tangent at s = L (rod.h), is kappa L.
run "free, natural curvature" "$tmp/free.json" --scenario free --natural-curvature 5:30:6 \
  --length 100mm --nodes 100 --format json
check "free: tip on the arc, tip angle kappa L" '
L, N = 0.1, 100
assert j["scenario"] == "free" and j["model"] == "given" and len(j["kappa_n"]) == 6
assert j["pressure"] == [None] * 6 and j["folds"] == [] and all(j["stable"])
for k, t, a in zip(j["kappa_n"], j["tip"], j["tip_angle"]):
    assert abs(t[0] - math.sin(k * L) / k) < 1e-8 * L, (k, t)
    assert abs(t[1] - (1 - math.cos(k * L)) / k) < 1e-8 * L, (k, t)
    assert abs(t[2]) < 1e-12
    assert abs(a - k * L) < 1e-7, (a, k * L)' "$tmp/free.json"
# In the plane the angle is the signed turn: the arc closes into a circle at kappa L = 2 pi.
run "free, planar circle" "$tmp/circle.json" --scenario free --planar --natural-curvature \
  62.83185307179586 --length 100mm --format json
check "free: the circle closes at kappa L = 2 pi" '
t, a = j["tip"][0], j["tip_angle"][0]
assert math.hypot(t[0], t[1]) < 1e-8 * 0.1, t
assert abs(a - 2 * math.pi) < 1e-7, a' "$tmp/circle.json"
# With its weight (--gravity) the cantilever droops at kappa_n = 0, bends up as P grows.
run "free, gravity, pressures" "$tmp/fg.json" --scenario free --gravity --pressure 0:40kPa:3 \
  --format json
check "free: gravity droops it, pressure lifts it" '
w, B, L = j["rod"]["weight_per_length"], j["rod"]["bending_stiffness"], j["rod"]["length"]
assert j["rod"]["gravity"] and w > 0 and j["pressure"] == [0, 20000, 40000]
y = [t[1] for t in j["tip"]]
assert y[0] < 0 and all(b > a for a, b in zip(y, y[1:])), y
# weight per length = g rho A_solid (no liquid) and B = 3 G I_x of the section
s = j["section"]
assert abs(w - 9.80665 * 1150 * s["solid_area"]) < 1e-12 * w
assert abs(B - 3 * s["shear_modulus"] * s["second_moment"]) < 1e-12 * B' "$tmp/fg.json"

# block: at small kappa_n L the force is the linear beam value 3 B kappa_n / (2 L).
run "block" "$tmp/block.json" --scenario block --natural-curvature 0.2:1:5 --format json
check "block: force within 1% of 3 B kappa_n / (2 L)" '
B, L = j["rod"]["bending_stiffness"], j["rod"]["length"]
assert j["rod"]["plane_contact"] and len(j["force"]) == 5
for k, f, fl, c in zip(j["kappa_n"], j["force"], j["force_linear"], j["contacts"]):
    assert abs(fl - 3 * B * k / (2 * L)) < 1e-12 * fl
    assert abs(f - fl) < 0.01 * fl, (k, f, fl)
    assert c["plane"] >= 1' "$tmp/block.json"

# block traced past the tip-over (VPS-08, R = 2.68 mm, L = 74.2 mm, to 15 kPa): the trace
# gives out on the unstable branch; the run ends there as a physical stop, exit 0, the
# branch kept (stable up to the tip-over at kappa_n L ~ 3, unstable after), the reason warned.
run "block traced past the tip-over" "$tmp/tip.json" --scenario block --material VPS-08 \
  --radius 2.68mm --length 74.2mm --hf 169um --pressure 0:15kPa:41 --format json
if grep -q "tips over sideways" "$tmp/err" && grep -q "no real rod" "$tmp/err"; then
  ok "block traced past the tip-over: the reason warned"
else bad "block traced past the tip-over: no reason warned: $(cat "$tmp/err")"; fi
check "block traced past the tip-over: stable, then unstable" '
L = j["rod"]["length"]
st, k = j["stable"], j["kappa_n"]
first = st.index(False)
assert first > 0 and 2.0 < k[first - 1] * L < 3.2 and 2.5 < k[first] * L < 4.0, (first, k)
assert not st[-1] and len(st) >= 20' "$tmp/tip.json"

# hang: the paper's muscle (VPS-16, R = 1.6 mm, h_f = 0.17 mm, L = 320 mm).
run "hang" "$tmp/hang.json" --scenario hang $muscle --pressure 0:15kPa:4 --format json
check "hang: contraction and the dimensionless pressure" '
s, r = j["section"], j["rod"]
assert r["self_contact"] and r["gravity"] and abs(s["h_f"] - 0.17e-3) < 1e-12
c, p, d = j["contraction"], j["pressure"], j["dimensionless_pressure"]
# 1 at P = 0 up to the stretch of the nearly inextensible rod (w L / (2 EA), EA >> B / L^2)
assert abs(c[0] - 1) < 1e-3 and all(0 < x <= 1 + 1e-3 for x in c) and c[-1] < c[0]
for pp, dd in zip(p, d):
    assert abs(dd - pp * s["radius"] / (s["shear_modulus"] * s["h_f"])) < 1e-12 * (dd + 1e-300)
for t, x in zip(j["tip"], c):
    assert abs(math.sqrt(sum(v * v for v in t)) / r["length"] - x) < 1e-12' "$tmp/hang.json"

# Quasi-static loading up and back down (--mode hysteresis): one stable point per value.
run "hang, hysteresis" "$tmp/hyst.json" --scenario hang $muscle --mode hysteresis \
  --pressure 0:16kPa:5 --format json
check "hysteresis: up the pressures and back, every point stable" '
p = j["pressure"]; n = len(j["folds"])
assert j["mode"] == "hysteresis" and all(j["stable"]) and len(p) == 9, (len(p), n)
assert p == [0, 4000, 8000, 12000, 16000, 12000, 8000, 4000, 0], p
c = j["contraction"]; assert abs(c[0] - c[-1]) < 1e-6 and c[4] < c[0]' "$tmp/hyst.json"

# The paper's muscle loaded quasi-statically to 30 kPa coils until its turns touch: the
# contraction reaches the self-contact limit, 1 - l/L near 0.8 (Fig. 4d); a fold's pressure
# is the scaling law's inverse at its kappa_n.
run "hang, sweep to self-contact" "$tmp/coil.json" --scenario hang $muscle --mode sweep \
  --pressure 0:30kPa:31 --format json
check "hang: coils to the self-contact limit" '
s, c = j["section"], j["contraction"]
assert all(j["stable"]) and c[0] > 0.999 and 0.1 < c[-1] < 0.3, c[-1]
assert j["contacts"][-1]["self"] > 0 and j["contacts"][0]["self"] == 0
for f in j["folds"]:
    P = s["shear_modulus"] * s["h_f"] / s["radius"] * (f["kappa_n"] * s["radius"] ** 2 / (0.52 * s["h_f"])) ** (1 / 3.72)
    assert abs(f["pressure"] - P) < 1e-9 * P and 0 < f["pressure"] < 30e3' "$tmp/coil.json"

# pull: at a fixed pressure, the force grows with the elongation from 0.
run "pull" "$tmp/pull.json" --scenario pull $muscle --planar --pressure 15kPa \
  --elongation 0:3mm:4 --format json
check "pull: force against elongation" '
f, e = j["force"], j["elongation"]
assert e == [0, 0.001, 0.002, 0.003] and set(j["pressure"]) == {15000}
assert abs(f[0]) < 1e-6 and all(b > a for a, b in zip(f, f[1:])), f
assert abs(j["tip"][0][1] - j["hang_tip"][1]) < 1e-9' "$tmp/pull.json"

# lift: a mass at the end; the lift is the tip rise over its height at P = 0.
run "lift" "$tmp/lift.json" --scenario lift $muscle --planar --mass 1g --pressure 0:20kPa:3 \
  --format json
check "lift: height against pressure" '
l, t = j["lift"], j["tip"]
assert j["rod"]["mass"] == 0.001 and l[0] == 0 and l[-1] > 0
assert all(abs(x - (tt[1] - j["reference_tip"][1])) < 1e-15 for x, tt in zip(l, t))' "$tmp/lift.json"

# kappa_n(P) from the energy model: the values bend computes, the rod run on them.
run "free, energy model" "$tmp/en.json" --scenario free --material VPS-16 --radius 1.6mm \
  --hf 165um --length 40mm --model energy --pressure 0:20kPa:5 --format json
"$cli" bend --material VPS-16 --radius 1.6mm --hf 165um --model energy --pressure 0:20kPa:5 \
  --format json > "$tmp/bend.json"
check "energy model: kappa_n as bend gives it" '
b = json.load(open(sys.argv[2]))["energy"]["kappa"]
assert j["model"] == "energy" and len(b) == 5
assert all(abs(x - y) <= 1e-12 * max(abs(y), 1e-300) for x, y in zip(j["kappa_n"], b)), (j["kappa_n"], b)
assert j["kappa_n"][-1] > 0 and j["tip_angle"][-1] > 0' "$tmp/en.json" "$tmp/bend.json"
# In 3D a hanging rod gets a small bend angle, the imperfection that lets it leave the plane.
check "hang: 3D imperfection 0.01 rad, planar none" '
assert j["rod"]["bend_angle"] == 0.01 and not j["rod"]["planar"]
assert json.load(open(sys.argv[2]))["rod"]["bend_angle"] == 0' "$tmp/hang.json" "$tmp/pull.json"

# The outputs of --out, and run.json whose input reloads as a design file.
if "$cli" rod --scenario block --natural-curvature 0.2:1:3 --out "$tmp/o" > /dev/null 2> "$tmp/err"; then
  ok "block --out runs"; else bad "block --out: $(cat "$tmp/err")"; fi
for f in rod.csv rod.json force.svg force.png shapes.svg shapes.png centerlines.vtk.series \
         centerlines/centerline_0000.vtk centerlines/centerline_0002.vtk run.json; do
  if [ -s "$tmp/o/$f" ]; then ok "writes $f"; else bad "writes $f"; fi
done
if head -1 "$tmp/o/rod.csv" | grep -q '^pressure_Pa,kappa_n_1_per_m,tip_x_m,tip_y_m,tip_z_m,tip_angle_rad,force_N,force_linear_N,'; then
  ok "rod.csv header has units"; else bad "rod.csv header: $(head -1 "$tmp/o/rod.csv")"; fi
check "VTK centerlines (segments, in mm) and their series" '
files = j["files"]; assert len(files) == 3 and files[2]["time"] == 1
for f in files:
    text = open(sys.argv[2] + "/" + f["name"]).read().split("\n")
    assert text[0] == "# vtk DataFile Version 3.0" and text[1].endswith("; lengths in mm")
    assert text[2] == "ASCII" and text[3] == "DATASET UNSTRUCTURED_GRID"
    assert text[4] == "POINTS 101 double" and text[106] == "CELLS 100 300"
    assert [l.split() for l in text[107:207]] == [["2", str(i), str(i + 1)] for i in range(100)]
    assert text[207] == "CELL_TYPES 100" and text[208:308] == ["3"] * 100
    pts = [list(map(float, l.split())) for l in text[5:106]]
    assert pts[0] == [0, 0, 0] and abs(pts[-1][0] - 100) < 1' "$tmp/o/centerlines.vtk.series" "$tmp/o"
$py -c "import json; print(json.dumps(json.load(open('$tmp/o/run.json'))['input']))" > "$tmp/design.json"
if "$cli" rod --scenario free --natural-curvature 10 "$tmp/design.json" --format json > "$tmp/re.json" 2> "$tmp/err"; then
  ok "run.json input reloads as a design"; else bad "run.json reload: $(cat "$tmp/err")"; fi
# CSV on stdout: one row per recorded point.
if [ "$("$cli" rod --scenario free --natural-curvature 0:10:7 --format csv | wc -l)" -eq 8 ]; then
  ok "csv rows"; else bad "csv rows"; fi
if "$cli" rod --scenario hang $muscle --planar --pressure 0:10kPa:3 | grep -q 'l/L'; then
  ok "table"; else bad "table"; fi

expect_fail "scenario required" 2 "--scenario is required" -- rod
expect_fail "unknown scenario" 2 "--scenario 'float': must be free, block, hang, pull or lift" -- rod --scenario float
expect_fail "bad pressure range" 2 "--pressure '0:10kPa': expected P or P0:P1:N" -- rod --scenario free --pressure 0:10kPa
expect_fail "reversed pressures" 2 "--pressure '10kPa:0:5': need 0 <= P0 <= P1" -- rod --scenario free --pressure 10kPa:0:5
expect_fail "empty range" 2 "--natural-curvature: the range's ends are equal" -- rod --scenario free --natural-curvature 3:3:4
expect_fail "bad unit" 2 "--length '3kg': unknown unit 'kg' for a length" -- rod --scenario free --length 3kg
expect_fail "negative length" 2 "--length -3cm: must be in (0, 100\] m" -- rod --scenario free --length -3cm
expect_fail "nodes range" 2 "--nodes '1': the number of segments must be a whole number in \[2, 10000000\]" -- rod --scenario free --nodes 1
expect_fail "bending stiffness" 2 "--bending-stiffness -1: must be in (0, 1000\] N m^2" -- rod --scenario free --bending-stiffness -1
expect_fail "stiffness unit" 2 "unknown unit 'N' for a bending stiffness" -- rod --scenario free --bending-stiffness 3N
expect_fail "lift needs a mass" 2 "--scenario lift needs --mass M" -- rod --scenario lift
expect_fail "negative mass" 2 "--mass -2g: must be in \[0, 1000\] kg" -- rod --scenario lift --mass -2g
expect_fail "huge mass" 2 "--mass .1e308g.: out of range for a mass: must be within 10000 kg in magnitude" -- rod --scenario lift --mass 1e308g
expect_fail "mass without lift" 2 "--mass goes with --scenario lift" -- rod --scenario hang --mass 2g
expect_fail "pull takes one pressure" 2 "pull takes one pressure" -- rod --scenario pull --pressure 0:10kPa:3
expect_fail "elongation without pull" 2 "--elongation goes with --scenario pull" -- rod --scenario hang --elongation 0:1mm:3
expect_fail "gravity when hanging" 2 "--gravity goes with --scenario free or block" -- rod --scenario hang --gravity
expect_fail "pressure and curvature" 2 "--pressure and --natural-curvature" -- rod --scenario free --pressure 1kPa --natural-curvature 3
expect_fail "bad mode" 2 "--mode 'jump': must be trace, sweep or hysteresis" -- rod --scenario hang --mode jump
expect_fail "one model" 2 "the rod takes one model" -- rod --scenario free --model scaling,fem
expect_fail "too short to hang" 2 "need L > 2 pi R" -- rod --scenario hang --length 10mm
expect_fail "unknown option" 2 "rod: unknown option '--colour'" -- rod --scenario free --colour red
expect_fail "bend angle in the plane" 2 "--bend-angle 0.1 rad: the planar rod" -- rod --scenario hang --planar --bend-angle 0.1
expect_fail "bend angle range" 2 "--bend-angle 4: must be in \[-pi, pi\] rad" -- rod --scenario hang --bend-angle 4
# A failed computation exits 1 and leaves no --out directory: no fem equilibrium past the
# section's pressure limit point.
expect_fail "beyond the fem limit point" 1 "the fem model has no equilibrium at P = 100 kPa" -- \
  rod --scenario free --material VPS-16 --radius 1.6mm --hf 165um --model fem --pressure 100kPa --out "$tmp/none"
if [ ! -e "$tmp/none" ]; then ok "nothing written on failure"; else bad "nothing written on failure"; fi
expect_fail "density with weight" 2 "does not go with --liquid-density" -- rod --scenario free --weight-per-length 0.1 --liquid-density 1000
# A liquid denser than the rod floats it: the net weight is negative.
if "$cli" rod --scenario free --gravity --liquid-density 1000kg/m3 --natural-curvature 0 --format json > "$tmp/float.json" 2> "$tmp/err"; then ok "floating rod runs"; else bad "floating rod: $(cat "$tmp/err")"; fi
check "buoyancy: net weight w = g (rho A_s - rho_l (A_s + A_v))" '
s, w = j["section"], j["rod"]["weight_per_length"]
assert abs(w - 9.80665 * (1150 * s["solid_area"] - 1000 * (s["solid_area"] + s["void_area"]))) < 1e-12 * abs(w)
assert w < 0 and j["tip"][0][1] > 0' "$tmp/float.json"

# A design's mold (issue 5): the curved arc of examples/ keeps its half circle unpressurised
# and folds out of its plane, downwards, when inflated; the turned halves bend both ways.
ex="$BC_SOURCE_DIR/examples"
run "mold: half circle" "$tmp/arc.json" --scenario free "$ex/curved_arc.json" --pressure 0:30kPa:4 --format json
check "mold: the half circle unpressurised, folding down when inflated" '
t = j["tip"]
assert abs(t[0][0]) < 1e-9 and abs(t[0][1] - 0.05) < 1e-9 and abs(t[0][2]) < 1e-12, t[0]
assert abs(j["rod"]["length"] - math.pi * 0.025) < 1e-12
assert all(t[i + 1][2] < t[i][2] < 1e-12 for i in range(1, 3)), t
assert j["kappa_n"][-1] > 10' "$tmp/arc.json"
run "mold: turned halves" "$tmp/turn.json" --scenario free "$ex/turned_halves.json" --pressure 0:30kPa:4 --format json
check "mold: the turned halves bend both ways (an S: the tip drops, its tangent comes back)" '
t, k, a = j["tip"], j["kappa_n"][-1], j["tip_angle"][-1]
L = 0.08
assert k * L / 2 > 1, k
assert t[-1][2] < -0.2 * L and a < 0.25 * k * L, (t[-1], a, k * L)' "$tmp/turn.json"
if "$cli" rod --scenario free "$ex/turned_halves.json" --pressure 0:30kPa:3 --out "$tmp/moldout" > /dev/null 2> "$tmp/err" &&
   [ -s "$tmp/moldout/shapes_xz.png" ] && [ -s "$tmp/moldout/shapes.svg" ] && grep -q '"mold"' "$tmp/moldout/run.json" &&
   [ "$(stat -c %s "$tmp/moldout/surface.stl")" -eq $((84 + 50 * (2 * 24 * 100 + 2 * 24))) ] &&
   [ "$(grep -c '^f ' "$tmp/moldout/surface.obj")" -eq $((2 * 24 * 100 + 2 * 24)) ]; then
  ok "mold: --out writes the x-z view of shapes leaving their plane, the surface (STL, OBJ), and the mold in run.json"
else bad "mold: --out: $(cat "$tmp/err")"; fi
run "mold: two recipes" "$tmp/rec.json" --scenario free "$ex/two_recipes.json" --pressure 0:20kPa:3 --format json
check "mold: two recipes, the tip angle the sum of each half's kappa L" '
r = j["rod"]["recipe_segments"][0]
k, L, f = j["kappa_n"][-1], 0.08, r["kappa_factor"]
assert r["h_f"] > j["section"]["h_f"] and 0 < f < 1, (r, j["section"]["h_f"])
assert abs(j["tip_angle"][-1] - k * L * (1 + f) / 2) < 1e-9 * k * L, (j["tip_angle"][-1], k * L * (1 + f) / 2)' "$tmp/rec.json"
expect_fail "mold: segments refuse --hf" 2 "go with the cast section only" -- rod --scenario free "$ex/two_recipes.json" --hf 0.2mm
# --motion: a pressure step in a viscous liquid relaxes onto the static shape; the outputs
run "motion: step" "$tmp/mstep.json" --scenario free "$ex/turned_halves.json" --motion 20s --program step --pressure 0:30kPa:6 --viscosity 0.1Pa.s --format json
run "motion: static at 30 kPa" "$tmp/mstat.json" --scenario free "$ex/turned_halves.json" --pressure 30kPa --format json
check "motion: the step relaxes onto the static shape, at rest" '
s = json.load(open(sys.argv[2]))
a, b = j["tip"][-1], s["tip"][-1]
assert max(abs(a[i] - b[i]) for i in range(3)) < 1e-9, (a, b)
assert j["kinetic_energy"][-1] < 1e-20 and j["pressure"][1] == 30000 and len(j["time"]) == 6
assert j["time"][-1] == 20 and j["stats"]["steps"] > 5' "$tmp/mstep.json" "$tmp/mstat.json"
printf 'time_s,pressure_kPa\n0,0\n0.1,10\n0.3,10\n0.4,20\n' > "$tmp/prog.csv"
if "$cli" rod --scenario free "$ex/curved_arc.json" --motion 0.6s --program "$tmp/prog.csv" --pressure 0:1kPa:7 --viscosity 1mPa.s --out "$tmp/mout" --format json > "$tmp/mtab.json" 2> "$tmp/err"; then ok "motion: a table program runs"; else bad "motion: table program: $(cat "$tmp/err")"; fi
check "motion: the table program interpolated and held; the frames written" '
import os
d = sys.argv[2]
p = j["pressure"]
assert [round(x) for x in p] == [0, 10000, 10000, 10000, 20000, 20000, 20000], p
rows = open(os.path.join(d, "motion.csv")).read().strip().split("\n")
assert len(rows) == 8 and rows[0].startswith("time_s,pressure_Pa")
ser = json.load(open(os.path.join(d, "centerlines.vtk.series")))
assert [round(f["time"], 9) for f in ser["files"]] == [round(0.1 * k, 9) for k in range(7)]
import xml.etree.ElementTree as ET
pvd = ET.parse(os.path.join(d, "centerlines.pvd")).getroot().find("Collection")
sets = pvd.findall("DataSet")
assert [round(float(e.get("timestep")), 9) for e in sets] == [round(0.1 * k, 9) for k in range(7)]
for e in sets:
    assert e.get("file").endswith(".vtu")
    piece = ET.parse(os.path.join(d, e.get("file"))).getroot().find("UnstructuredGrid/Piece")
    assert piece.get("NumberOfPoints") == "101" and piece.get("NumberOfCells") == "100"
    pts = piece.find("Points/DataArray").text.split()
    assert len(pts) == 303
for f in ["surface.stl", "tip_motion.png", "shapes_xz.svg", "run.json"] + ["frames/frame_%04d.png" % k for k in range(7)]:
    assert os.path.getsize(os.path.join(d, f)) > 0, f' "$tmp/mtab.json" "$tmp/mout"
expect_fail "motion: not with --natural-curvature" 2 "follows a pressure program" -- rod --scenario free --motion 1s --natural-curvature 5
expect_fail "motion: --period with sine only" 2 "goes with --program sine" -- rod --scenario free --motion 1s --period 0.1s
expect_fail "motion: a period below 1 us" 2 "--period 1e-320: must be in \[1e-06, 100000\] s" -- rod --scenario free --motion 1s --program sine --period 1e-320
printf 'time_s,pressure_Pa\n0,0\n0,10\n' > "$tmp/badprog.csv"
expect_fail "motion: table times must increase" 2 "the times must increase" -- rod --scenario free --motion 1s --program "$tmp/badprog.csv"
# a design's network: a straight continuation is the single rod; the fish tail's branches
# mirror each other
printf '{"material": "VPS-32", "cast": {"radius": "2.4mm", "ca": 3, "wait": "300s"}, "network": {"branches": [{"length": "48mm"}, {"parent": 0, "length": "32mm"}]}}' > "$tmp/net2.json"
run "network: straight continuation" "$tmp/n2.json" --scenario free "$tmp/net2.json" --pressure 20kPa --gravity --nodes 60 --format json
run "network: the single rod" "$tmp/s2.json" --scenario free --material VPS-32 --radius 2.4mm --ca 3 --wait 300s --length 80mm --pressure 20kPa --gravity --nodes 100 --format json
check "network: a straight continuation is the single rod (within 1e-6 L: the junction differs at O(h^3))" '
s = json.load(open(sys.argv[2]))
a, b = j["network"]["branches"][1]["tip"][-1], s["tip"][-1]
assert max(abs(a[i] - b[i]) for i in range(3)) < 0.08e-6, (a, b)
assert j["mismatch"][-1] < 1e-11' "$tmp/n2.json" "$tmp/s2.json"
if "$cli" rod --scenario free "$ex/fig1f_fish_tail.json" --pressure 0:20kPa:3 --gravity --out "$tmp/fish" --format json > "$tmp/fish.json" 2> "$tmp/err"; then ok "network: the fish tail runs"; else bad "network: fish tail: $(cat "$tmp/err")"; fi
check "network: the fish tail's branches mirror each other; its files" '
import os
d = sys.argv[2]
b = j["network"]["branches"]
for v in range(3):
    t1, t2 = b[1]["tip"][v], b[2]["tip"][v]
    assert abs(t1[0] - t2[0]) < 1e-12 and abs(t1[1] - t2[1]) < 1e-12 and abs(t1[2] + t2[2]) < 1e-12, (t1, t2)
    assert abs(t1[2]) > 0.01
tri = sum(2 * 24 * br["segments"] + 48 for br in b)
assert os.path.getsize(os.path.join(d, "surface.stl")) == 84 + 50 * tri
for f in ("network.json", "network.csv", "shapes.png", "shapes_xz.svg", "centerlines.vtk.series", "run.json"):
    assert os.path.getsize(os.path.join(d, f)) > 0, f
assert len(json.load(open(os.path.join(d, "centerlines.vtk.series")))["files"]) == 3' "$tmp/fish.json" "$tmp/fish"
# curved branches: a stem and its continuation cast as one arc of 20/m are that arc, node
# for node, at no pressure (the natural shape is exact)
printf '{"material": "VPS-32", "cast": {"radius": "2.4mm", "ca": 3, "wait": "300s"}, "network": {"branches": [{"length": "30mm", "curvature": "20 1/m"}, {"parent": 0, "length": "40mm", "curvature": 20}, {"parent": 0, "length": "20mm", "turn": "90deg"}]}}' > "$tmp/carc.json"
run "network: curved branches" "$tmp/carc.json.out" --scenario free "$tmp/carc.json" --pressure 0 --format json
check "network: two branches cast as one arc are the arc of their total length" '
b = j["network"]["branches"]
c, L = 20, 0.07
t = b[1]["tip"][-1]
assert abs(t[0] - math.sin(c * L) / c) < 1e-14 and abs(t[1]) < 1e-14 and abs(t[2] - (1 - math.cos(c * L)) / c) < 1e-14, t
assert b[1]["curvature"] == 20' "$tmp/carc.json.out"
printf '{"network": {"branches": [{"length": "30mm", "curvature": "300 1/m"}]}}' > "$tmp/closed.json"
expect_fail "network: a branch closing on itself refused" 2 "network.branches\[0\].curvature = 300 1/m: the branch would close" -- rod --scenario free "$tmp/closed.json"
# the fish tail in motion: flapping in water under a sine of pressure, all branches in one
# system; the branches mirror each other in every frame, the amplitude is reported
if "$cli" rod --scenario free "$ex/fig1f_fish_tail.json" --motion 2s --program sine --period 1s --pressure 0:20kPa:9 --viscosity 1e-3 --nodes 40 --out "$tmp/flap" --format json > "$tmp/flap.json" 2> "$tmp/err"; then ok "network motion: the fish tail flaps"; else bad "network motion: $(cat "$tmp/err")"; fi
check "network motion: mirrored branches, the amplitude, its files" '
import os
d = sys.argv[2]
b = j["network"]["branches"]
assert j["time"] == [0.25 * k for k in range(9)], j["time"]
for v in range(9):
    t1, t2 = b[1]["tip"][v], b[2]["tip"][v]
    assert abs(t1[0] - t2[0]) < 1e-10 and abs(t1[1] - t2[1]) < 1e-10 and abs(t1[2] + t2[2]) < 1e-10, (v, t1, t2)
# the amplitude: half the largest distance between two positions of each tip over the last period
for k in range(3):
    tips = [b[k]["tip"][v] for v in range(4, 9)]
    m = max(sum((p[i] - q[i]) ** 2 for i in range(3)) ** 0.5 for p in tips for q in tips)
    assert abs(j["amplitude"][k] - m / 2) < 1e-12 and m > 1e-3, (k, j["amplitude"][k], m)
assert j["amplitude_window"] == 1 and j["stats"]["steps"] > 0 and j["stats"]["rejected"] >= 0
assert all(k >= 0 for k in j["kinetic"]) and j["kinetic"][0] == 0
for f in ("network.json", "network.csv", "tip_motion.png", "tip_motion.svg", "shapes_xz.png", "centerlines.pvd", "surface.stl", "run.json"):
    assert os.path.getsize(os.path.join(d, f)) > 0, f
rows = open(os.path.join(d, "network.csv")).read().split()
assert rows[0].startswith("time_s,pressure_Pa") and len(rows) == 1 + 27
assert json.load(open(os.path.join(d, "centerlines.vtk.series")))["files"][-1]["time"] == 2
assert all(os.path.getsize(os.path.join(d, "frames", "frame_%04d.png" % k)) > 0 for k in range(9))' "$tmp/flap.json" "$tmp/flap"
# the surface of a chosen frame: each ring's centre (the mean of its 24 vertices) on that
# frame's centerline
if "$cli" rod --scenario free "$ex/fig1f_fish_tail.json" --motion 2s --program sine --period 1s --pressure 0:20kPa:9 --viscosity 1e-3 --nodes 40 --surface-at 1s --out "$tmp/flap1" --format json > "$tmp/flap1.json" 2> "$tmp/err"; then ok "network motion: --surface-at runs"; else bad "network motion: --surface-at: $(cat "$tmp/err")"; fi
check "network motion: the surface is the chosen frame's" '
import os
assert j["surface_frame"] == 4
lines = open(os.path.join(sys.argv[2], "surface.obj")).read().split("\n")
v = [[float(t) for t in l.split()[1:4]] for l in lines if l.startswith("v ")]
n0 = j["network"]["branches"][0]["segments"] + 1
tip = j["network"]["branches"][0]["tip"][4]
ring = v[24 * (n0 - 1):24 * n0]  # the stem'"'"'s last ring, in mm
c = [sum(p[i] for p in ring) / 24 for i in range(3)]
assert max(abs(c[i] - 1e3 * tip[i]) for i in range(3)) < 1e-6, (c, tip)
tip8 = j["network"]["branches"][0]["tip"][8]
assert max(abs(c[i] - 1e3 * tip8[i]) for i in range(3)) > 1e-3' "$tmp/flap1.json" "$tmp/flap1"
# progress on long runs: an object a frame with --progress json, a line a tenth otherwise
"$cli" rod --scenario free "$ex/turned_halves.json" --motion 0.2s --pressure 0:20kPa:11 --progress json > /dev/null 2> "$tmp/prog"
if $py -c '
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
assert [l["done"] for l in lines] == list(range(1, 12)) and all(l["total"] == 11 and l["progress"] == "rod motion" for l in lines)' "$tmp/prog"; then ok "motion: --progress json gives one object a frame"; else bad "motion: --progress json: $(cat "$tmp/prog")"; fi
"$cli" rod --scenario free "$ex/turned_halves.json" --motion 0.2s --pressure 0:20kPa:21 > /dev/null 2> "$tmp/prog"
if [ "$(grep -c '^rod motion: ' "$tmp/prog")" -eq 10 ]; then ok "motion: sparse progress lines when stderr is not a terminal"; else bad "motion: progress lines: $(cat "$tmp/prog")"; fi
"$cli" rod --scenario hang $muscle --mode hysteresis --pressure 0:16kPa:5 --progress json > /dev/null 2> "$tmp/prog"
if $py - "$tmp/prog" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
assert [l["done"] for l in lines] == list(range(1, 10)) and all(l["total"] == 9 and l["progress"] == "rod sweep" for l in lines), lines
PY
then ok "sweep: --progress json gives one object an equilibrium, up and back down"; else bad "sweep: --progress json: $(cat "$tmp/prog")"; fi
expect_fail "motion: a bad --progress" 2 "must be auto, json or none" -- rod --scenario free --motion 1s --progress bar
expect_fail "motion: --surface-at within the motion" 2 "must be within the motion, 0 to 2 s" -- rod --scenario free "$ex/fig1f_fish_tail.json" --motion 2s --surface-at 3s
expect_fail "motion: --program needs --motion" 2 "go with --motion T" -- rod --scenario free --program sine
expect_fail "network motion: 3D only" 2 "in 3D" -- rod --scenario free "$ex/fig1f_fish_tail.json" --motion 1s --planar
expect_fail "network: free scenario only" 2 "branched actuators run with the free scenario" -- rod --scenario hang "$ex/fig1f_fish_tail.json"
printf '{"network": {"branches": [{"length": "48mm"}, {"parent": 3, "length": "32mm"}]}}' > "$tmp/badnet.json"
expect_fail "network: a parent after its child refused" 2 "network.branches\[1\].parent = 3: must be in \[0, 0\]" -- rod --scenario free "$tmp/badnet.json"
# a mold's segment cast in a narrower tube: the surface takes each node's outer radius (the
# mesh's volume the sum of its frusta, to the STL's single precision)
if "$cli" rod --scenario free "$ex/stepped_radius.json" --pressure 0 --out "$tmp/srad" > /dev/null 2> "$tmp/err"; then ok "mold: a stepped radius runs"; else bad "mold: stepped radius: $(cat "$tmp/err")"; fi
check "mold: the surface of a stepped tube has the frusta's volume" '
import struct, math
b = open(sys.argv[2], "rb").read()
n = struct.unpack("<I", b[80:84])[0]
V = 0
for t in range(n):
    f = struct.unpack("<12f", b[84 + 50 * t:84 + 50 * t + 48])
    a, p, c = f[3:6], f[6:9], f[9:12]
    V += (a[0] * (p[1] * c[2] - p[2] * c[1]) - a[1] * (p[0] * c[2] - p[2] * c[0]) + a[2] * (p[0] * c[1] - p[1] * c[0])) / 6
k = 12 * math.sin(2 * math.pi / 24)
rad = [2.4 if j < 50 else (2.0 if j == 50 else 1.6) for j in range(101)]
V0 = sum(0.8 / 3 * k * (rad[j] ** 2 + rad[j + 1] ** 2 + rad[j] * rad[j + 1]) for j in range(100))
assert abs(V / V0 - 1) < 1e-6, (V, V0)
seg = j["results"]["rod"]["recipe_segments"][0]
assert seg["radius"] == 1.6e-3 and seg["from"] == 0.04, seg' "$tmp/srad/run.json" "$tmp/srad/surface.stl"
expect_fail "mold: straight-tube scenarios refused" 2 "runs with the free scenario" -- rod --scenario hang "$ex/curved_arc.json"
expect_fail "mold: --length refused" 2 "the design's mold sets the length, 78.5398 mm" -- rod --scenario free "$ex/curved_arc.json" --length 10mm
expect_fail "mold: --planar refused" 2 "three-dimensional" -- rod --scenario free "$ex/curved_arc.json" --planar
printf '{"mold": {"pieces": [{"type": "arc", "radius": "25mm"}]}}' > "$tmp/badmold.json"
expect_fail "mold: a bad piece named" 2 "mold.pieces\[0\]: the arc needs \"angle\"" -- rod --scenario free "$tmp/badmold.json"

summary
