#!/usr/bin/env bash
# Bad input on every option of every command: empty, missing, negative, zero, huge (1e308,
# and 1e308 and 1e30 with the option's unit), NaN, inf, a wrong unit, not a number, an
# unknown word, and the option given twice. Each must exit 2 (bad input) within 20 s, with a
# message that names the option (or its field: "radius = -0.001 m: must be in (0, 1] m"),
# and for a number out of range the allowed range. Any other exit, a signal (a crash, exit
# >= 128), a hang or a message without the option fails. The options come from each
# command's --help: a new option without a line here fails the "every option listed" check.
set -u
cli="$1"
. "$(dirname "$0")/lib_cli.sh"
src=${BC_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
ex="$src/examples/reference.json"
table="$src/tests/data/rheology_vps32_synthetic.csv"
bend="$src/tests/data/bend_synthetic.csv"
bendnoh="$tmp/bend_noh.csv"
stiff="$src/tests/data/stiffness_block.csv"
grep -v '^#' "$bend" | cut -d, -f1-3 > "$bendnoh"
treloar="$src/tests/data/treloar_1944_uniaxial.csv"
# a tensile test as extension and load: a neo-Hookean strip, G = 0.5 MPa, 20 mm, 4 mm^2
ext="$tmp/tensile_ext.csv"
printf 'extension_mm,force_N\n0,0\n5,0.5833\n10,1.0667\n20,1.7500\n40,2.6667\n' > "$ext"
# pictures for measure: a cut section (a disc with a void near its top) and a straight tube
sec="$tmp/section.png" tube="$tmp/tube.png"
/usr/bin/python3 - "$sec" "$tube" <<'PY'
import sys
from PIL import Image, ImageDraw
im = Image.new("L", (600, 600), 230); d = ImageDraw.Draw(im)
d.ellipse((60, 60, 540, 540), fill=40); d.ellipse((150, 80, 450, 380), fill=230)
im.save(sys.argv[1])
im = Image.new("L", (900, 300), 230); d = ImageDraw.Draw(im)
d.rectangle((0, 130, 700, 170), fill=40); d.ellipse((680, 130, 720, 170), fill=40)
im.save(sys.argv[2])
PY
mkdir -p "$tmp/adir"
# a sweep's spec: two casts
swspec="$tmp/sweep.json"
printf '{"command": "cast", "vary": {"cast.radius": ["1.6mm", "2mm"]}, "method": "grid", "outputs": ["h_f"]}\n' > "$swspec"
tried=0 clean=0 no_value=0
failures="$tmp/failures"; : > "$failures"

# One spec a line: command | base arguments | option | kind | unit | wrong unit | a good value
# | classes left out (valid values of that class: zero for a wait from mixing, ...).
# kinds: q (a quantity), n (dimensionless), i (whole number), r (a range V or V0:V1:N),
# e (a word from a list), f (a file), s (a string), b (a flag), p (the positional file).
specs() {
  local castopts="--radius|q|mm|kPa|2mm|
--ca|n|||3|
--speed|q|mm/s|mm|5mm/s|
--flow-rate|q|mL/min|mm|2mL/min|
--film|q|mm|kPa|0.7mm|
--inject-at|q|min|mm|4min|zero
--wait|q|min|mm|5min|zero
--beta|n|||2.65|
--points|i|||181|
--material|e|||VPS-32|
--elastic|e|||neo-hookean|"
  local sectionopts="--hf|q|mm|kPa|0.2mm|
--section|e|||cast|
--thickness|q|mm|kPa|0.3mm|
--profile|f|||-|
--prefactor|n|||0.52|
--exponent|n|||3.72|"
  local c
  for c in cast bend rod design; do
    local base=""
    [ "$c" = rod ] && base="--scenario free"
    while IFS= read -r l; do echo "$c|$base|$l"; done <<< "$castopts"
  done
  for c in bend rod; do
    local base=""
    [ "$c" = rod ] && base="--scenario free"
    while IFS= read -r l; do
      case $l in --thickness*) echo "$c|$base --section uniform|$l" ;; *) echo "$c|$base|$l" ;; esac
    done <<< "$sectionopts"
  done
  cat <<EOF
cast||--format|e|||json|
cast||--out|s|||$tmp/o_cast|
cast||$ex|p|||-|
bend||--pressure|r|kPa|mm|0:20kPa:5|zero
bend||--control|e|||pressure|
bend|--control volume|--volume|r|||1:3:5|unit
bend||--elastic|e|||neo-hookean|
bend|--elastic gent|--jm|n|||20|
bend|--elastic mooney-rivlin|--c01|q|kPa|mm|20kPa|zero
bend|--elastic mooney-rivlin --c01 20kPa|--c10|q|kPa|mm|60kPa|
bend|--elastic ogden --ogden-alpha 2|--ogden-mu|q|kPa|mm|300kPa|
bend|--elastic ogden --ogden-mu 300kPa|--ogden-alpha|n|||2|
bend||--model|e|||scaling|
bend||--length|q|mm|kPa|100mm|
bend||--format|e|||json|
bend||--out|s|||$tmp/o_bend|
bend||$ex|p|||-|
rod|--scenario free|--length|q|mm|kPa|100mm|
rod|--scenario free|--pressure|r|kPa|mm|0:20kPa:5|zero
rod|--scenario free|--model|e|||scaling|
rod|--scenario free --model fem|--control|e|||pressure|
rod|--scenario free --model fem --control volume|--volume|r|||1:3:5|unit
rod|--scenario free|--nodes|i|||50|
rod|--scenario free|--shapes|i|||3|zero
rod|--scenario free|--mode|e|||trace|
rod|--scenario free|--bending-stiffness|q|N m^2|mm|1e-5|
rod|--scenario free|--stretch-stiffness|q|N|mm|2.5N|neg zero
rod|--scenario free|--weight-per-length|q|N/m|mm|0.01|neg zero
rod|--scenario free|--liquid-density|q|kg/m^3|mm|1000|zero
rod|--scenario lift|--mass|q|g|mm|2g|zero
rod|--scenario free|--bend-angle|q|deg|mm|10deg|neg zero
rod|--scenario free|--natural-curvature|r| 1/m|mm|0:10:5|neg zero
rod|--scenario pull --material VPS-16 --radius 1.6mm --hf 0.17mm --length 320mm|--elongation|r|mm|kPa|0:50mm:5|zero
rod|--scenario free|--motion|q|s|mm|1s|
rod|--scenario free --motion 1s|--integrator|e|||tr-bdf2|
rod|--scenario free --motion 1s|--tolerance|n|||1e-3|
rod|--scenario free --motion 1s|--program|f|||ramp|
rod|--scenario free --motion 1s --program sine|--period|q|s|mm|0.5s|
rod|--scenario free --motion 1s|--viscosity|q|Pa s|mm|1mPa.s|zero
rod|--scenario free --motion 1s|--surface-at|q|s|mm|0.5s|zero
rod|--scenario free|--progress|e|||none|
rod|--scenario free --motion 1s --out $tmp/o_rodv|--video|e|||gif|
rod|--scenario free --motion 1s --out $tmp/o_rodv|--video-fps|n|||25|
rod|--scenario free|--planar|b|||-|
rod|--scenario free|--gravity|b|||-|
rod||--scenario|e|||free|
rod|--scenario free|--format|e|||json|
rod|--scenario free|--out|s|||$tmp/o_rod|
rod|--scenario free|$ex|p|||-|
design||--model|e|||scaling|
design||--samples|i|||100|
design||--seed|i|||1|zero
design||--threads|i|||1|zero
design||--progress|e|||none|
design||--format|e|||json|
design||--out|s|||$tmp/o_design|
design||$ex|p|||-|
figures||--only|e|||2b|
figures||--out|s|||$tmp/o_fig|
figures||--progress|e|||none|
validate|$ex|--format|e|||json|
validate||$ex|p|||-|
init|-|--kind|e|||cast|
init|-|--force|b|||-|
init||$tmp/new.json|p|||-|
materials||--format|e|||json|
fit-rheology|$table|--name|s|||fit|
fit-rheology|$table|--base|e|||VPS-32|
fit-rheology|$table|--format|e|||json|
fit-rheology|$table|--out|s|||$tmp/o_fit|
fit-rheology||$table|p|||-|
fit-bend|$bend --material VPS-16|--radius|q|mm|kPa|1.6mm|
fit-bend|$bend --radius 1.6mm|--shear-modulus|q|kPa|mm|172kPa|
fit-bend|$bend --radius 1.6mm|--material|e|||VPS-16|
fit-bend|$bend --radius 1.6mm --material VPS-16|--fit|e|||law|
fit-bend|$bend --radius 1.6mm --fit shear_modulus|--prefactor|n|||0.52|
fit-bend|$bend --radius 1.6mm --fit shear_modulus|--exponent|n|||3.72|
fit-bend|$bend --radius 1.6mm --material VPS-16|--range|e|||0.01:1|
fit-bend|$bendnoh --radius 1.6mm --material VPS-16|--hf|q|um|kPa|165um|
fit-bend|$bend --radius 1.6mm --material VPS-16|--format|e|||json|
fit-bend|$bend --radius 1.6mm --material VPS-16|--out|s|||$tmp/o_fb|
fit-bend|--radius 1.6mm --material VPS-16|$bend|p|||-|
measure|section $sec|--scale|e|||200px/mm|
measure|section $sec --scale 200px/mm|--top|e|||up|
measure|section $sec --scale 200px/mm|--points|i|||181|
measure|centerline $tube --scale 20px/mm|--clamp|e|||left|
measure|centerline $tube --scale 20px/mm|--hanging|b|||-|
measure|centerline $tube --scale 20px/mm|--window|q|mm|kPa|2mm|
measure|section $sec --scale 200px/mm|--format|e|||json|
measure|section $sec --scale 200px/mm|--out|s|||$tmp/o_meas|
measure|section --scale 200px/mm|$sec|p|||-|
fit-stiffness|--length 60mm --deflection 4mm --weight-per-length 0.11N/m|--test|e|||sag|
fit-stiffness|--test sag --deflection 4mm --weight-per-length 0.11N/m|--length|q|mm|kPa|60mm|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m|--deflection|q|mm|kPa|4mm|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--deflection-se|q|mm|kPa|0.1mm|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--tip-x|q|mm|kPa|59mm|
fit-stiffness|--test sag --length 60mm --deflection 4mm|--weight-per-length|q|N/m|mm|0.11N/m|
fit-stiffness|--test sag --length 60mm --deflection 4mm|--mass|q|g|mm|0.6g|
fit-stiffness|--test hang --length 100mm --natural-curvature 30 --weight-per-length 0.11N/m|--contraction|n|||0.692|
fit-stiffness|--test hang --length 100mm --natural-curvature 30 --weight-per-length 0.11N/m --contraction 0.692|--contraction-se|n|||0.01|
fit-stiffness|--test hang --length 100mm --natural-curvature 30 --weight-per-length 0.11N/m|--depth|q|mm|kPa|60mm|
fit-stiffness|--test hang --length 100mm --natural-curvature 30 --weight-per-length 0.11N/m --depth 60mm|--depth-se|q|mm|kPa|1mm|
fit-stiffness|--test hang --length 100mm --contraction 0.692 --weight-per-length 0.11N/m|--natural-curvature|q| 1/m|mm|30|
fit-stiffness|--test hang --length 100mm --contraction 0.692 --weight-per-length 0.11N/m --radius 1.6mm --hf 0.17mm --material VPS-16|--pressure|q|kPa|mm|20kPa|
fit-stiffness|--test block $stiff --length 60mm|--gravity|b|||-|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--radius|q|mm|kPa|1.6mm|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--hf|q|mm|kPa|0.17mm|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--shear-modulus|q|kPa|mm|172kPa|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--material|e|||VPS-16|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--nodes|i|||50|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--format|e|||json|
fit-stiffness|--test sag --length 60mm --weight-per-length 0.11N/m --deflection 4mm|--out|s|||$tmp/o_fs|
fit-stiffness|--test block --length 60mm|$stiff|p|||-|
fit-stiffness|--test sag --length 60mm --deflection 4mm|$ex|p|||-|
run||--out|s|||$tmp/o_run|
run||$ex|p|||-|
run|--out $tmp/o_runl|--prefactor|n|||0.52|
run|--out $tmp/o_runl|--exponent|n|||3.72|
design||--prefactor|n|||0.52|
design||--exponent|n|||3.72|
serve||--port|i|||8531|zero
serve||--host|s|||127.0.0.1|
serve||--web|f|||-|
serve||$ex|p|||-|
fit-elastic||$treloar|p|||-|
fit-elastic|$treloar|--model|e|||gent|
fit-elastic|$treloar|--stretch-max|n|||5|
fit-elastic|$treloar|--stretch-min|n|||1|zero
fit-elastic|$ext --area 4mm^2|--gauge-length|q|mm|kPa|20mm|
fit-elastic|$ext --gauge-length 20mm|--area|q|mm^2|kPa|4mm^2|
fit-elastic|$treloar|--format|e|||json|
fit-elastic|$treloar|--out|s|||$tmp/o_fe|
sweep|$swspec|--out|s|||$tmp/o_sw|
sweep|$swspec --out $tmp/o_swr|--resume|b|||-|
sweep|$swspec --out $tmp/o_swt|--threads|i|||1|
sweep|$swspec --out $tmp/o_swp|--progress|e|||none|
sweep|--out $tmp/o_sws|$swspec|p|||-|
EOF
}

# values VALUE KIND UNIT WRONG: the bad values of a kind, one a line, "class<TAB>value"
# (<missing> for an option given last without its value).
values() {
  local kind=$1 u=$2 w=$3
  case $kind in
  q|n)
    printf 'empty\t\nmissing\t<missing>\nneg\t-1%s\nzero\t0%s\nhuge\t1e308\nhuge\t1e308%s\nhuge\t1e30%s\n' "$u" "$u" "$u" "$u"
    printf 'nan\tnan\nnan\tNaN%s\ninf\tinf\ninf\t-inf%s\nword\tabc\n' "$u" "$u"
    [ -n "$w" ] && printf 'unit\t5%s\n' "$w"
    [ "$kind" = n ] && printf 'unit\t5mm\n'
    ;;
  r)
    printf 'empty\t\nmissing\t<missing>\nneg\t-1%s\nzero\t0%s\nhuge\t1e308%s\nhuge\t1e30%s\nnan\tnan\ninf\tinf%s\nword\tabc\nunit\t5%s\n' "$u" "$u" "$u" "$u" "$u" "$w"
    printf 'huge\t0:1e308%s:5\nneg\t0:1%s:0\nhuge\t0:1%s:1e308\nnan\t0:nan:5\nword\t0:1%s\nword\t0:1%s:5:5\nneg\t0:1%s:-3\n' "$u" "$u" "$u" "$u" "$u" "$u"
    ;;
  i)
    printf 'empty\t\nmissing\t<missing>\nneg\t-1\nzero\t0\nhuge\t1e308\nhuge\t99999999999999999999\nword\t2.5\nnan\tnan\ninf\tinf\nword\tabc\n'
    ;;
  e) printf 'empty\t\nmissing\t<missing>\nword\tbogus\nnan\tnan\nword\t1e308\n' ;;
  f) printf 'empty\t\nmissing\t<missing>\nfile\t/nonexistent/x.csv\nfile\t/dev/zero\nfile\t%s\n' "$tmp/adir" ;;
  s) printf 'empty\t\nmissing\t<missing>\n' ;;
  b) printf 'word\t=yes\n' ;;
  p) printf 'file\t/nonexistent/design.json\nfile\t/dev/zero\nfile\t%s\nfile\t%s\n' "$tmp/adir" "$tmp/fifo" ;;
  esac
}

mkfifo "$tmp/fifo"
# one try: the arguments as given; name: what the message must name
try() {
  local label=$1 name=$2 class=$3 value=$4; shift 4
  tried=$((tried + 1))
  timeout 20 "$cli" "$@" > "$tmp/out" 2> "$tmp/err" < /dev/null; local rc=$?
  local msg; msg=$(head -c 600 "$tmp/err" | tr '\n' ' ')
  local why=""
  if [ $rc -eq 124 ]; then why="hangs (over 20 s)"
  elif [ $rc -ge 128 ]; then why="killed by a signal (exit $rc)"
  elif [ $rc -ne 2 ]; then why="exit $rc"
  else
    local bare=${name#--} under
    under=$(echo "$bare" | tr '-' '_')
    if ! grep -qiF -e "$name" -e "$bare" -e "$under" "$tmp/err"; then why="the message does not name $name"
    elif [ "$class" = neg ] || [ "$class" = zero ] || [ "$class" = huge ]; then
      grep -qE 'must be|in \[|in \(|at most|at least|[<>]|between|whole number' "$tmp/err" ||
        why="the message gives no allowed range"
    fi
  fi
  if [ -z "$why" ]; then
    clean=$((clean + 1))
    if [ -n "$value" ] && [ "$value" != "<missing>" ] && ! grep -qF -- "$value" "$tmp/err"; then
      no_value=$((no_value + 1))
      echo "$label: $msg" >> "$tmp/no_value"
    fi
  else
    echo "$label: $why: $msg" >> "$failures"
  fi
}

while IFS='|' read -r cmd base opt kind unit wrong good skip; do
  [ -n "$cmd" ] || continue
  # shellcheck disable=SC2206
  basev=($base)
  while IFS=$'\t' read -r class value; do
    case " $skip " in *" $class "*) continue ;; esac
    label="$cmd ${base:+$base }$opt '$value'"
    if [ "$kind" = p ]; then
      try "$cmd '$value'" "$value" "$class" "$value" "$cmd" "${basev[@]}" "$value"
    elif [ "$kind" = b ]; then
      try "$label" "$opt" "$class" "$opt$value" "$cmd" "${basev[@]}" "$opt$value"
    elif [ "$value" = "<missing>" ]; then
      try "$cmd $base $opt (no value)" "$opt" "$class" "" "$cmd" "${basev[@]}" "$opt"
    else
      try "$label" "$opt" "$class" "$value" "$cmd" "${basev[@]}" "$opt" "$value"
    fi
  done < <(values "$kind" "$unit" "$wrong" | awk '!seen[$0]++')
  # the option twice: an error naming it, whatever the values
  if [ "$kind" != p ]; then
    if [ "$kind" = b ]; then
      try "$cmd $base $opt twice" "$opt" twice "" "$cmd" "${basev[@]}" "$opt" "$opt"
    else
      try "$cmd $base $opt twice" "$opt" twice "" "$cmd" "${basev[@]}" "$opt" "$good" "$opt" "$good"
    fi
  fi
done < <(specs)

# every option of every command's --help is listed above
specs | cut -d'|' -f1,3 | sort -u > "$tmp/listed"
for c in cast bend rod design figures validate init materials fit-rheology fit-bend fit-stiffness fit-elastic measure run serve sweep; do
  "$cli" $c --help | grep -oE '^ {2,4}--[a-z][a-z-]*' | tr -d ' ' | while read -r o; do
    [ "$o" = --help ] && continue
    grep -qxF "$c|$o" "$tmp/listed" || echo "$c $o"
  done
done > "$tmp/unlisted"
if [ -s "$tmp/unlisted" ]; then bad "options without bad-input cases: $(tr '\n' ',' < "$tmp/unlisted")"
else ok "every option of every command has bad-input cases"; fi

echo "bad input: $tried tried, $clean rejected cleanly (exit 2, the option named), $((tried - clean)) not;" \
     "$no_value of the clean messages do not repeat the value as typed" >&2
if [ -s "$tmp/no_value" ]; then
  echo "value not repeated as typed (the SI value instead, or none), e.g.:" >&2
  cut -c1-160 "$tmp/no_value" | awk -F"'" '!seen[$1]++' | head -20 | sed 's/^/  /' >&2
fi
if [ -s "$failures" ]; then
  sed 's/^/  not clean: /' "$failures" >&2
  bad "bad input rejected cleanly ($((tried - clean)) of $tried not)"
else ok "bad input rejected cleanly ($tried of $tried)"; fi
summary
