#!/usr/bin/env bash
# Micrometres as a person reads them: "µm" (U+00B5) in every table the tool prints, in the
# recipes design writes, in the figures' descriptions and the membrane plots' data beside
# them, never the ASCII stand-in "um"; the machine names (CSV columns such as h_f_um, JSON
# keys) stay ASCII; input takes 165um, 165µm and 165μm alike.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
ex="${BC_SOURCE_DIR:-$(dirname "$0")/..}/examples"

# "um" as a unit word: after a number or a bracket, not inside a name like h_f_um
no_ascii_um() { ! grep -qP '(\d|\[|\d )um\b|\bum\]|\buL/' "$1"; }

if "$cli" cast > "$tmp/cast.txt" 2> "$tmp/err" && grep -q "membrane h_f (apex) .* µm$" "$tmp/cast.txt" &&
   no_ascii_um "$tmp/cast.txt"; then ok "cast: the table in µm"
else bad "cast: $(grep h_f "$tmp/cast.txt") $(cat "$tmp/err")"; fi

for form in 165um 165µm 165μm; do
  "$cli" bend --material VPS-16 --radius 1.6mm --hf "$form" --pressure 0:20kPa:3 > "$tmp/bend_$form.txt" 2> "$tmp/err"
  if grep -q "^bend of a cast section, R = 1.6 mm, h_f = 165 µm," "$tmp/bend_$form.txt" &&
     no_ascii_um "$tmp/bend_$form.txt"; then ok "bend --hf $form: read as 165 µm, printed in µm"
  else bad "bend --hf $form: $(head -1 "$tmp/bend_$form.txt") $(cat "$tmp/err")"; fi
done
if cmp -s "$tmp/bend_165um.txt" "$tmp/bend_165µm.txt" && cmp -s "$tmp/bend_165um.txt" "$tmp/bend_165μm.txt"; then
  ok "bend: the three spellings of the micrometre give the same output"; else bad "bend: the spellings differ"; fi

# the fingers' design: its table's header aligned (µ is two bytes, one column) and its recipe
if "$cli" design "$ex/fig1c_fingers.json" --out "$tmp/des" > "$tmp/des.txt" 2> "$tmp/err"; then
  ok "design: the fingers run"; else bad "design: $(cat "$tmp/err")"; fi
check "design: µm in the table, its columns aligned, and in the recipe" '
import re
text = open(sys.argv[2], encoding="utf-8").read().split("\n")
head = [l for l in text if l.lstrip().startswith("finger ")][0]
row = [l for l in text if l.split()[:1] == ["0"]][0]
names = ["finger", "L [mm]", "angle", "P [kPa]", "kappa [1/m]", "h_f [\u00b5m]", "tau_w [s]", "order"]
# each column right-aligned under its name, counted in characters (what a terminal shows)
ends = [head.index(n) + len(n) for n in names]
assert ends == [m.end() for m in re.finditer(r"\S+", row)], (head, row)
rec = open(os.path.join(sys.argv[3], "recipe.md"), encoding="utf-8").read()
assert "membrane h_f [\u00b5m]" in rec and "\u00b5L/s" in rec, rec[:400]' "$tmp/des/program.json" "$tmp/des.txt" "$tmp/des"
if no_ascii_um "$tmp/des.txt" && no_ascii_um "$tmp/des/recipe.md"; then ok "design: no ASCII um left"
else bad "design: $(grep -nP '(\d|\[|\d )um\b|\bum\]|\buL/' "$tmp/des.txt" "$tmp/des/recipe.md")"; fi

if "$cli" design "$ex/fig4c_grip_and_lift.json" --out "$tmp/lift" > "$tmp/lift.txt" 2> "$tmp/err" &&
   grep -q "^gripper: .*h_f = [0-9.]* µm$" "$tmp/lift.txt" && no_ascii_um "$tmp/lift.txt" &&
   grep -q "membrane h_f \[µm\]" "$tmp/lift/recipe.md" && no_ascii_um "$tmp/lift/recipe.md"; then
  ok "design: the gripper and muscle's table and recipe in µm"
else bad "design lift: $(head -3 "$tmp/lift.txt") $(cat "$tmp/err")"; fi

# the figures: the descriptions say µm, the series and the CSV columns keep their ASCII names
if "$cli" figures --only 2d,3b --out "$tmp/f" --progress none > /dev/null 2> "$tmp/err"; then
  ok "figures 2d, 3b run"; else bad "figures: $(cat "$tmp/err")"; fi
check "figures: 3b described in µm; the series and columns ASCII (scaling_130um, h_f_um)" '
F = dict((x["figure"], x) for x in j["figures"])
assert F["3b"]["shows"].endswith("h_f = 130, 165, 273 \u00b5m"), F["3b"]["shows"]
head = open(os.path.join(sys.argv[2], "fig2d.csv")).readline().strip()
assert head == "series,tau_w_s,h_f_um", head
assert any(l.startswith("scaling_130um,") for l in open(os.path.join(sys.argv[2], "fig3b.csv")))' "$tmp/f/figures.json" "$tmp/f"
summary
