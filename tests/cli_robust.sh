#!/usr/bin/env bash
# The tool against a hostile machine: what init --force may replace, input tables that never
# end (devices, FIFOs, endless lines), little memory, a full standard output, a full disk,
# SIGTERM and SIGINT in the middle of a run, output directories that cannot be written, and
# options given twice. Each expects a clean exit (0, 1 or 2 as the standards say), a message
# naming the user's path, and no temporary or complete-looking output left behind.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
mnt=""
cleanup() {
  if [ -n "$mnt" ]; then umount "$mnt" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
# hidden leftovers (temporaries) under a directory
hidden() { find "$1" -name '.*' ! -name . 2>/dev/null | head -3; }
# a sanitizer reserves the address space: no ulimit -v under one
sanitized=false
if ldd "$cli" 2>/dev/null | grep -q 'libasan\|libtsan'; then sanitized=true; fi
vlimit=400000
$sanitized && vlimit=unlimited

# ---- init --force replaces only a regular file --------------------------------------
d="$tmp/init"; mkdir -p "$d"
mkfifo "$d/fifo"; mknod "$d/null" c 1 3 2>/dev/null || true; mkdir "$d/dir"
touch "$d/reg"; ln -s reg "$d/link"; ln -s missing "$d/dangling"; ln -s fifo "$d/link_fifo"
for p in fifo null dir dangling link_fifo; do
  [ -e "$d/$p" ] || [ -L "$d/$p" ] || continue
  before=$(stat -c %F "$d/$p")
  timeout 20 "$cli" init "$d/$p" --force > "$tmp/out" 2> "$tmp/err"; rc=$?
  after=$(stat -c %F "$d/$p")
  if [ $rc -eq 2 ] && [ "$before" = "$after" ] && grep -q "$d/$p" "$tmp/err"; then ok "init --force refuses $before $p"
  else bad "init --force $p: exit $rc, $before -> $after, $(cat "$tmp/err")"; fi
done
if "$cli" init "$d/link" --force > /dev/null 2> "$tmp/err" && [ -L "$d/link" ] && [ -s "$d/reg" ] &&
   grep -q "symbolic link" "$tmp/err" && "$cli" validate "$d/reg" > /dev/null; then
  ok "init --force through a link writes its target and says so"
else bad "init --force through a link: $(cat "$tmp/err")"; fi
if [ -z "$(ls -A "$d" | grep -v '^\(fifo\|null\|dir\|reg\|link\|dangling\|link_fifo\)$')" ]; then
  ok "init leaves no temporary"; else bad "init leaves $(ls -A "$d")"; fi

# ---- tables are bounded like design files -----------------------------------------------
mkfifo "$tmp/table_fifo"
printf 'time_s,viscosity_Pa_s\n%05000d,1\n' 0 > "$tmp/long.csv"
{ echo 'time_s,viscosity_Pa_s'; yes '1,2' | head -1000001; } > "$tmp/many.csv"
head -c 17000000 /dev/zero | tr '\0' '#' > "$tmp/big.csv"
for c in "fit-rheology /dev/zero|/dev/zero" "bend --profile /dev/zero|/dev/zero" \
         "rod --scenario free --motion 1s --program /dev/zero|/dev/zero" \
         "fit-rheology $tmp/table_fifo|table_fifo" "fit-rheology $tmp|$tmp" \
         "fit-rheology $tmp/long.csv|long.csv:2" "fit-rheology $tmp/many.csv|many.csv" \
         "bend --profile $tmp/big.csv|big.csv"; do
  args=${c%|*} want=${c#*|}
  # shellcheck disable=SC2086
  ( ulimit -v $vlimit; timeout 20 "$cli" $args ) > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$want" "$tmp/err"; then ok "table refused: $args"
  else bad "table $args: exit $rc, $(head -c 300 "$tmp/err")"; fi
done

# ---- little memory: out of memory is exit 1, never a signal ------------------------------
if $sanitized; then
  echo "skip: memory limits under a sanitizer (it reserves the address space)" >&2
else
  worst=""
  for cmd in "cast" "cast --format json" "bend" "rod --scenario free" "validate $BC_SOURCE_DIR/examples/reference.json" \
             "materials" "init -" "fit-rheology $BC_SOURCE_DIR/tests/data/rheology_vps32_synthetic.csv"; do
    for kb in 20000 30000 36000 38000 40000 42000 45000 50000 60000 80000 120000; do
      # shellcheck disable=SC2086
      ( ulimit -v $kb; timeout 60 "$cli" $cmd ) > /dev/null 2> "$tmp/err"; rc=$?
      # below what the dynamic loader needs, the tool never starts: not its doing
      if [ $rc -eq 127 ] && grep -q "error while loading shared libraries\|cannot allocate TLS" "$tmp/err"; then continue; fi
      if [ $rc -ge 128 ] || { [ $rc -eq 1 ] && ! grep -q "out of memory" "$tmp/err"; } || [ $rc -gt 2 ]; then
        worst="$worst [$cmd at $kb kB: exit $rc $(head -c 120 "$tmp/err")]"
      fi
    done
  done
  if [ -z "$worst" ]; then ok "little memory: success or 'out of memory' exit 1"; else bad "little memory:$worst"; fi
fi

# ---- a full standard output fails every command that prints ------------------------------
ex="$BC_SOURCE_DIR/examples/reference.json"
for c in "--version" "--help" "cast --help" "materials" "materials --format json" "materials --format csv" \
         "cast" "cast --format json" "cast --format csv" "init -" "validate $ex" "validate $ex --format json" \
         "bend" "bend --format json" "bend --format csv" "rod --scenario free" "rod --scenario free --format csv" \
         "fit-rheology $BC_SOURCE_DIR/tests/data/rheology_vps32_synthetic.csv" \
         "init $tmp/full_init.json" "figures --only 2b --out $tmp/full_fig" "run --out $tmp/full_run"; do
  # shellcheck disable=SC2086
  timeout 120 "$cli" $c > /dev/full 2> "$tmp/err"; rc=$?
  if [ $rc -eq 1 ] && grep -q "writing to standard output failed: No space left on device" "$tmp/err"; then
    ok "full stdout: $c"
  else bad "full stdout: $c: exit $rc, $(tail -c 200 "$tmp/err")"; fi
done

# ---- --out: checked before the computation, the user's path in messages -----------------
touch "$tmp/a_file"
for c in cast bend "rod --scenario free" design "figures --only 2b" run \
         "fit-rheology $BC_SOURCE_DIR/tests/data/rheology_vps32_synthetic.csv"; do
  # shellcheck disable=SC2086
  timeout 20 "$cli" $c --out "$tmp/a_file/sub" > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 2 ] && grep -q "$tmp/a_file/sub" "$tmp/err" && ! grep -q '\.tmp' "$tmp/err"; then ok "--out under a file: $c"
  else bad "--out under a file: $c: exit $rc, $(cat "$tmp/err")"; fi
  # shellcheck disable=SC2086
  "$cli" $c --out '' > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "--out" "$tmp/err"; then ok "--out '': $c"; else bad "--out '': $c: exit $rc"; fi
  # shellcheck disable=SC2086
  "$cli" $c --out "$tmp/a_file" > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 2 ] && grep -q "not a directory" "$tmp/err"; then ok "--out a file: $c"; else bad "--out a file: $c: exit $rc $(cat "$tmp/err")"; fi
done

# ---- options given twice: an error on every command -------------------------------------
for c in "cast --radius 2mm --radius 3mm" "cast --radius=2mm --radius 3mm" "bend --model fem --model scaling" \
         "rod --scenario free --scenario hang" "rod --scenario free --planar --planar" \
         "design --seed 1 --seed 2" "figures --only 2b --only 3d" "validate $ex --format json --format table" \
         "init - --kind cast --kind mold" "materials --format json --format csv" "run --out $tmp/r1 --out $tmp/r2" \
         "fit-rheology $BC_SOURCE_DIR/tests/data/rheology_vps32_synthetic.csv --name a --name b"; do
  opt=$(echo "$c" | grep -o -- '--[a-z-]*' | sort | uniq -d | head -1)
  # shellcheck disable=SC2086
  timeout 20 "$cli" $c > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 2 ] && grep -q -- "option $opt given twice" "$tmp/err" && [ ! -s "$tmp/out" ]; then ok "twice: $c"
  else bad "twice: $c: exit $rc, $(cat "$tmp/err")"; fi
done

# ---- SIGTERM / SIGINT in the middle of a motion: no temporary, nothing complete-looking ----
for sig in TERM INT; do
  out="$tmp/sig_$sig"
  # a script's background job starts with SIGINT ignored (and the tool keeps it so): the
  # signal's default action given back, as in a terminal
  env --default-signal=INT "$cli" rod --scenario free --motion 1s --pressure 0:30kPa:400 --out "$out" > /dev/null 2>&1 &
  pid=$!
  for _ in $(seq 400); do [ -e "$out/motion.json" ] && break; sleep 0.05; done
  sleep 0.2
  kill -$sig $pid; wait $pid; rc=$?
  left=$(hidden "$out")
  if [ $rc -ge 128 ] && [ -z "$left" ] && [ ! -e "$out/run.json" ]; then ok "SIG$sig mid-motion: status $rc, no temporary, no run.json"
  else bad "SIG$sig mid-motion: status $rc, left '$left', run.json $(ls "$out"/run.json 2>/dev/null)"; fi
done
# a rerun into a directory that holds a complete run: killed, it no longer looks complete
out="$tmp/rerun"
"$cli" rod --scenario free --motion 1s --out "$out" > /dev/null 2>&1
check "a whole motion says complete" 'assert j["complete"] is True' "$out/run.json"
"$cli" rod --scenario free --motion 1s --pressure 0:30kPa:400 --out "$out" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 400); do [ -e "$out/run.json" ] || break; sleep 0.02; done
sleep 0.5; kill -TERM $pid; wait $pid
if [ ! -e "$out/run.json" ] && [ -z "$(hidden "$out")" ]; then ok "killed rerun leaves no run.json"; else bad "killed rerun left run.json or a temporary"; fi

# a rerun that fails on bad input: the earlier record goes, a user's own run.json stays
out="$tmp/rerun_bad"
"$cli" cast --out "$out" > /dev/null 2>&1
"$cli" cast --radius -1mm --out "$out" > /dev/null 2>&1
if [ ! -e "$out/run.json" ]; then ok "a failed rerun removes the earlier run.json"; else bad "a failed rerun kept the earlier run.json"; fi
echo '{"material": "VPS-32"}' > "$out/run.json"
"$cli" cast --radius -1mm --out "$out" > /dev/null 2>&1
if grep -q VPS-32 "$out/run.json" 2>/dev/null; then ok "a run.json the tool did not write is kept"; else bad "a user's run.json was removed"; fi

# ---- a full disk: a small tmpfs -------------------------------------------------------------
mnt="$tmp/small"; mkdir -p "$mnt"
if mount -t tmpfs -o size=200k tmpfs "$mnt" 2>/dev/null; then
  "$cli" run --out "$mnt/run" > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 1 ]; then ok "run on a full disk exits 1"; else bad "run on a full disk: exit $rc"; fi
  if [ -z "$(hidden "$mnt")" ]; then ok "run on a full disk: no temporary"; else bad "run on a full disk leaves $(hidden "$mnt")"; fi
  if [ ! -e "$mnt/run/run.json" ] || $py -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if j['complete'] is False and j['failed'] else 1)" "$mnt/run/run.json"; then
    ok "run on a full disk does not look complete"; else bad "run on a full disk looks complete"; fi
  if ! grep -q '\.tmp\|/\.[a-z]' "$tmp/err"; then ok "full disk: messages name the user's files"; else bad "full disk messages: $(grep '\.tmp\|/\.[a-z]' "$tmp/err" | head -2)"; fi
  rm -rf "${mnt:?}"/*
  "$cli" rod --scenario free --motion 1s --out "$mnt/motion" > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 1 ] && [ ! -e "$mnt/motion/run.json" ] && [ -z "$(hidden "$mnt")" ]; then ok "motion on a full disk: exit 1, no run.json, no temporary"
  else bad "motion on a full disk: exit $rc, $(ls -A "$mnt/motion" 2>/dev/null | tr '\n' ' ')"; fi
  rm -rf "${mnt:?}"/*
  umount "$mnt"
  # read-only: found before computing
  if mount -t tmpfs -o ro,size=100k tmpfs "$mnt" 2>/dev/null; then
    "$cli" cast --out "$mnt" > "$tmp/out" 2> "$tmp/err"; rc=$?
    if [ $rc -eq 2 ] && grep -q "cannot write there: Read-only file system" "$tmp/err"; then ok "read-only --out: exit 2 before computing"
    else bad "read-only --out: exit $rc, $(cat "$tmp/err")"; fi
    umount "$mnt"
  fi
  mnt=""
else
  mnt=""
  echo "skip: the full-disk checks need to mount a tmpfs (not permitted here)" >&2
fi

summary
