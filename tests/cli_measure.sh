#!/usr/bin/env bash
# measure end to end: pictures drawn by a small generator (Python with PIL and numpy) from
# known geometry - the section the default recipe casts (bubblecast cast's profile, R = 2.4
# mm) at 200 px/mm, turned by 25 degrees, light on dark; a tube bent into an arc of 100
# degrees over 36 mm with a rounded free end at 20 px/mm, dark on light - each blurred
# (2 px), unevenly lit (30%) and noisy (5% of the contrast). The section's R and h_f, the
# centerline's length, mean curvature and tip angle come back; --out writes the profile,
# the overlay (a PNG), the JSON and run.json; `bubblecast bend --profile` takes the profile
# written; a JPEG measures as the PNG; bad pictures and options are refused (exit 2, or 1 when nothing is found) with
# nothing written.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"

"$cli" cast --format json > "$tmp/cast.json" 2> "$tmp/err" || bad "cast: $(cat "$tmp/err")"
if ! $py - "$tmp" <<'PY' 2> "$tmp/gen.err"
import json, math, sys
import numpy as np
from PIL import Image, ImageDraw, ImageFilter
d = sys.argv[1]
rng = np.random.default_rng(2385)

def develop(cover, fg, bg, name):
    # coverage (0-1, antialiased) -> blurred, lit by 1 -+ 0.15 along the diagonal, noisy
    img = Image.fromarray((cover * 255).astype(np.uint8)).filter(ImageFilter.GaussianBlur(2))
    c = np.asarray(img, dtype=float) / 255
    h, w = c.shape
    yy, xx = np.mgrid[0:h, 0:w]
    light = 1 + 0.3 * (0.5 * (xx / w + yy / h) - 0.5)
    v = light * (c * fg + (1 - c) * bg) + 0.05 * abs(fg - bg) * rng.standard_normal(c.shape)
    Image.fromarray(np.clip(np.rint(v), 0, 255).astype(np.uint8)).save(f"{d}/{name}")

def coverage(w, h, draw, ss=4):
    big = Image.new("L", (w * ss, h * ss), 0)
    draw(ImageDraw.Draw(big), ss)
    return np.asarray(big.resize((w, h), Image.BOX), dtype=float) / 255

# the section: the cast's profile h(psi), R = 2.4 mm, at 200 px/mm, the top turned by 25 deg
cast = json.load(open(f"{d}/cast.json"))
R = cast["radius"] * 200e3
psi, hh = cast["profile"]["psi"], cast["profile"]["h"]
w, h = int(2 * R + 140), int(2 * R + 100)
cx, cy, rot = w / 2 + 3.3, h / 2 - 2.2, math.radians(25)
def thick(p):
    return float(np.interp(p, psi, hh)) * 200e3
def section(dr, ss):
    dr.ellipse([(cx - R) * ss, (cy - R) * ss, (cx + R) * ss, (cy + R) * ss], fill=255)
    pts = []
    for k in range(2000):
        a = 2 * math.pi * k / 2000
        rv = R - thick(a if a <= math.pi else 2 * math.pi - a)
        pts.append(((cx + rv * math.sin(a + rot)) * ss, (cy - rv * math.cos(a + rot)) * ss))
    dr.polygon(pts, fill=0)
develop(coverage(w, h, section), 190, 60, "section.png")

# the tube: an arc of 100 deg over L = 36 mm, radius a = 1.6 mm, at 20 px/mm, a rounded end
L, a, turn = 36e-3 * 20e3, 1.6e-3 * 20e3, math.radians(100)
rho = L / turn
x0, y0 = 3 * a, 3 * a + rho * (1 - math.cos(turn))
def tube(dr, ss):
    n = 400
    pts = [((x0 + rho * math.sin(turn * i / n)) * ss, (y0 - rho * (1 - math.cos(turn * i / n))) * ss)
           for i in range(n + 1)]
    # the tube as quadrilaterals between the offset curves (a butt end at the clamp)
    for i in range(n):
        t0, t1 = turn * i / n, turn * (i + 1) / n
        def off(t, s):
            r = rho - s * a
            return ((x0 + r * math.sin(t)) * ss, (y0 - rho + r * math.cos(t)) * ss)
        dr.polygon([off(t0, 1), off(t1, 1), off(t1, -1), off(t0, -1)], fill=255)
    ex, ey = pts[-1]
    dr.ellipse([ex - a * ss, ey - a * ss, ex + a * ss, ey + a * ss], fill=255)
wt = int(x0 + rho * math.sin(turn) + 4 * a) if turn < math.pi / 2 else int(x0 + rho + 4 * a)
ht = int(y0 + 3 * a)
develop(coverage(wt, ht, tube), 70, 200, "tube.png")
Image.open(f"{d}/tube.png").save(f"{d}/tube.jpg", quality=90)
json.dump({"L": L / 20e3, "kappa": turn / (L / 20e3), "turn": turn}, open(f"{d}/tube.json", "w"))

Image.new("L", (200, 150), 128).save(f"{d}/blank.png")
PY
then bad "the generator: $(tail -3 "$tmp/gen.err")"; fi

# the section
"$cli" measure section "$tmp/section.png" --scale 200px/mm --format json --out "$tmp/sec" \
  > "$tmp/sec.json" 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ]; then ok "measure section runs"; else bad "measure section (exit $rc): $(cat "$tmp/err")"; fi
check "section: R within 0.5%, h_f within 2%, the top at 25 deg, void found" '
cast = json.load(open(os.path.join(os.path.dirname(sys.argv[1]), "cast.json")))
assert abs(j["radius"] / cast["radius"] - 1) < 0.005, (j["radius"], cast["radius"])
assert abs(j["h_f"] / cast["profile"]["h"][0] - 1) < 0.02, (j["h_f"], cast["profile"]["h"][0])
assert abs(math.degrees(j["top_angle"]) - 25) < 0.5, j["top_angle"]
assert j["quality"]["void_found"] is True and j["quality"]["circle_rms"] < 2e-6
assert j["picture"]["elastomer"] == "lighter"
p = j["profile"]; assert len(p["psi"]) == 181 and p["psi"][0] == 0 and abs(p["psi"][-1] - math.pi) < 1e-12
assert all(b > a for a, b in zip(p["psi"], p["psi"][1:]))' "$tmp/sec.json"
for f in profile.csv overlay.png section.json run.json; do
  if [ -s "$tmp/sec/$f" ]; then ok "section writes $f"; else bad "section writes $f"; fi
done
if head -c 8 "$tmp/sec/overlay.png" | od -An -c | grep -q 'P   N   G'; then ok "the overlay is a PNG"
else bad "the overlay is not a PNG"; fi
if head -2 "$tmp/sec/profile.csv" | grep -q '^psi_deg,h_um$'; then ok "profile.csv: psi_deg,h_um"
else bad "profile.csv header: $(head -2 "$tmp/sec/profile.csv")"; fi
"$cli" measure section "$tmp/section.png" --scale 5um/px --format csv > "$tmp/prof.csv" 2> "$tmp/err"
if cmp -s "$tmp/prof.csv" "$tmp/sec/profile.csv"; then ok "--format csv prints profile.csv (5um/px = 200px/mm)"
else bad "--format csv differs from profile.csv: $(cat "$tmp/err")"; fi
"$cli" bend --profile "$tmp/sec/profile.csv" --pressure 0:20kPa:11 --format json > "$tmp/bend.json" 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ]; then ok "bend --profile takes the measured profile"; else bad "bend --profile (exit $rc): $(cat "$tmp/err")"; fi
"$cli" bend --pressure 0:20kPa:11 --format json > "$tmp/bend_cast.json" 2> "$tmp/err"
check "bend of the measured profile: the energy model's kappa within 1% of the cast's" '
c = json.load(open(sys.argv[2]))
assert j["section"]["kind"] == "profile" and j["pressure"] == c["pressure"]
ks, kc = j["energy"]["kappa"], c["energy"]["kappa"]
n = 0
for p, a, b in zip(j["pressure"], ks, kc):
    if p > 0 and a is not None and b is not None and b > 0.05:
        assert abs(a / b - 1) < 0.01, (p, a, b); n += 1
assert n >= 5, n' "$tmp/bend.json" "$tmp/bend_cast.json"

# the centerline
"$cli" measure centerline "$tmp/tube.png" --scale 20px/mm --format json --out "$tmp/cl" \
  > "$tmp/cl.json" 2> "$tmp/err"; rc=$?
if [ $rc -eq 0 ]; then ok "measure centerline runs"; else bad "measure centerline (exit $rc): $(cat "$tmp/err")"; fi
check "centerline: length and mean curvature within 1%, tip angle within 1 deg" '
t = json.load(open(os.path.join(os.path.dirname(sys.argv[1]), "tube.json")))
assert abs(j["length"] / t["L"] - 1) < 0.01, (j["length"], t["L"])
assert abs(j["mean_curvature"] / t["kappa"] - 1) < 0.01, (j["mean_curvature"], t["kappa"])
assert abs(math.degrees(j["tip_angle"] - t["turn"])) < 1, math.degrees(j["tip_angle"])
assert abs(j["length_to_tip"] - j["length"] - j["tube_radius"]) < 1e-12
assert abs(j["tube_radius"] / 1.6e-3 - 1) < 0.03 and j["clamp"] == "left"
assert "hang_depth" not in j and j["picture"]["elastomer"] == "darker"' "$tmp/cl.json"
for f in centerline.csv overlay.png centerline.json run.json; do
  if [ -s "$tmp/cl/$f" ]; then ok "centerline writes $f"; else bad "centerline writes $f"; fi
done
"$cli" measure centerline "$tmp/tube.png" --scale 20px/mm --hanging --format json > "$tmp/hang.json" 2> "$tmp/err"
check "--hanging: the depth below the clamp and the end-to-end distance" '
t = json.load(open(os.path.join(os.path.dirname(sys.argv[1]), "tube.json")))
rho = t["L"] / t["turn"]
assert abs(j["end_to_end"] / (2 * rho * math.sin(t["turn"] / 2)) - 1) < 0.01, j["end_to_end"]
assert abs(j["hang_depth"] / (-rho * (1 - math.cos(t["turn"]))) - 1) < 0.01, j["hang_depth"]' "$tmp/hang.json"
"$cli" measure centerline "$tmp/tube.png" --scale 20px/mm > "$tmp/table" 2> "$tmp/err"
if grep -q "tip angle" "$tmp/table" && grep -q "one tube radius" "$tmp/table"; then ok "the table"
else bad "the table: $(cat "$tmp/table" "$tmp/err")"; fi

"$cli" measure centerline "$tmp/tube.jpg" --scale 20px/mm --format json > "$tmp/jpg.json" 2> "$tmp/err"
check "a JPEG of the tube measures the same within 0.2%" '
p = json.load(open(os.path.join(os.path.dirname(sys.argv[1]), "cl.json")))
assert abs(j["length"] / p["length"] - 1) < 2e-3 and abs(j["mean_curvature"] / p["mean_curvature"] - 1) < 2e-3' "$tmp/jpg.json"

# bad pictures and options
printf 'psi_deg,h_um\n0,150\n' > "$tmp/text.png"
: > "$tmp/empty.png"
expect_fail "a text file is not an image" 2 "not an image" -- measure section "$tmp/text.png" --scale 200px/mm
expect_fail "an empty file" 2 "empty" -- measure centerline "$tmp/empty.png" --scale 20px/mm
expect_fail "a missing file" 2 "cannot read" -- measure section "$tmp/nothing.png" --scale 200px/mm
expect_fail "a blank picture: no section" 1 "no section found" -- measure section "$tmp/blank.png" --scale 200px/mm
expect_fail "a blank picture: no actuator" 1 "no actuator found" -- measure centerline "$tmp/blank.png" --scale 20px/mm
expect_fail "the tube has no void" 1 "no void found" -- measure section "$tmp/tube.png" --scale 200px/mm
expect_fail "no scale" 2 "scale is needed" -- measure section "$tmp/section.png"
expect_fail "a scale without a unit" 2 "scale '200'" -- measure section "$tmp/section.png" --scale 200
expect_fail "a scale in furlongs" 2 "unknown length unit" -- measure section "$tmp/section.png" --scale 200px/furlong
expect_fail "a bad --top" 2 "thinnest or up" -- measure section "$tmp/section.png" --scale 200px/mm --top down
expect_fail "a bad --clamp" 2 "left, right, top or bottom" -- measure centerline "$tmp/tube.png" --scale 20px/mm --clamp middle
expect_fail "a bad --points" 2 "from 3 to 4097" -- measure section "$tmp/section.png" --scale 200px/mm --points 2
expect_fail "--hanging is the centerline's" 2 "unknown option '--hanging'" -- measure section "$tmp/section.png" --scale 200px/mm --hanging
expect_fail "no subcommand" 2 "section or centerline" -- measure
expect_fail "an unknown subcommand" 2 "must be section or centerline" -- measure tube "$tmp/tube.png"
expect_fail "two pictures" 2 "one picture only" -- measure section "$tmp/section.png" "$tmp/tube.png" --scale 200px/mm
"$cli" measure section "$tmp/blank.png" --scale 200px/mm --out "$tmp/never" > /dev/null 2>&1
if [ ! -e "$tmp/never" ]; then ok "nothing written when nothing is found"; else bad "--out left: $(ls -A "$tmp/never")"; fi
"$cli" measure --help > "$tmp/help" 2>&1
if grep -q "measure section IMAGE --scale" "$tmp/help"; then ok "--help"; else bad "--help"; fi

summary
