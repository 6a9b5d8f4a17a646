#!/usr/bin/env bash
# scripts/examples end to end: every design of examples/ runs, with its pictures and files;
# the mold designs' shapes leave their plane (the x-z view and the surface are written).
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
if bash "$BC_SOURCE_DIR/scripts/examples" "$tmp/ex" "$cli" > "$tmp/log" 2>&1; then ok "scripts/examples runs"
else bad "scripts/examples: $(tail -5 "$tmp/log")"; fi
# their results against the stored digest (tools/examples_digest.py: every number of every
# run.json, within 1e-6)
if $py "$BC_SOURCE_DIR/tools/examples_digest.py" --compare "$BC_SOURCE_DIR/tests/data/examples_digest.json" "$tmp/ex" > "$tmp/dig" 2>&1; then ok "the examples' results as stored"
else bad "the examples' results differ from tests/data/examples_digest.json: $(head -20 "$tmp/dig")"; fi
for f in "$BC_SOURCE_DIR"/examples/*.json; do
  name=$(basename "$f" .json)
  d="$tmp/ex/$name"
  if grep -q '"goal"' "$f"; then
    if { [ -s "$d/design.json" ] || [ -s "$d/muscle.json" ]; } && [ -s "$d/recipe.md" ] && [ -s "$d/program.json" ] && ls "$d"/*.png > /dev/null 2>&1; then ok "$name: the design, its recipe and pictures"
    else bad "$name: missing outputs: $(ls "$d" 2>&1 | tr '\n' ' ')"; fi
  elif grep -q '"mold"\|"network"' "$f"; then
    if [ -s "$d/shapes.png" ] && [ -s "$d/shapes_xz.svg" ] && [ -s "$d/surface.stl" ] && [ -s "$d/surface.obj" ] &&
       [ -s "$d/centerlines.vtk.series" ] && [ -s "$d/run.json" ]; then ok "$name: shapes (x-y, x-z), surface, centerlines, run.json"
    else bad "$name: missing outputs: $(ls "$d" 2>&1 | tr '\n' ' ')"; fi
  else
    if [ -s "$d/run.json" ] && ls "$d"/*.png > /dev/null 2>&1; then ok "$name: cast outputs"
    else bad "$name: missing outputs: $(ls "$d" 2>&1 | tr '\n' ' ')"; fi
  fi
done
summary
