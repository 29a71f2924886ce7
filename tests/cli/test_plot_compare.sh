#!/usr/bin/env bash
# End-to-end checks of `lobatto compare`, `lobatto plot` and `lobatto solve --plot` (gnuplot):
# the compare table has one row per transcription and mesh and its plots exist, one kind of error
# per axis; a plain problem gets its states/controls figures, drawn from the dense output when the
# file has it (more samples than points), with units, the common time axis, the simulation and
# the costates when given; the lunar transfer gets its figures, bodies and frames; the robustness
# report marks the points it does not draw as curves.
#
# usage: test_plot_compare.sh LOBATTO
set -u
LOBATTO=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { passes=$((passes + 1)); }
nonempty() {  # name file...
  local name=$1 f
  shift
  for f in "$@"; do
    if [ -s "$f" ]; then ok; else fail "$name: $f missing or empty"; fi
  done
}
is_png() { head -c 8 "$1" | od -An -c | grep -q 'P   N   G' && ok || fail "$1 is not a PNG"; }

# compare: 5 transcriptions (radau at degrees 4 and 8) x 2 meshes
d=$work/compare
if "$LOBATTO" compare orbit-raising --segments "5;10" --out "$d" >"$work/out" 2>"$work/err"; then ok; else
  fail "compare exited $?"; cat "$work/err"; fi
rows=$(($(wc -l <"$d/compare.csv") - 1))
[ "$rows" -eq 10 ] && ok || fail "compare.csv has $rows data rows, expected 10"
manifest=$(dirname "$0")/../tools/check_manifest.py
python3 "$manifest" "$d/compare.files.json" compare.csv compare.md verification-vs-variables.png >"$work/m" 2>&1 && ok ||
  { fail "compare's files do not match compare.files.json:"; cat "$work/m"; }
head -1 "$d/compare.csv" | grep -q "transcription,order,segments" && ok || fail "compare.csv header: $(head -1 "$d/compare.csv")"
nonempty compare "$d/compare.md" "$d/verification-vs-variables.png" "$d/verification-vs-time.png" \
  "$d/objective-vs-segments.png" "$d/verification-vs-variables.svg"
is_png "$d/verification-vs-variables.png"
[ "$(grep -c '^[0-9]*/10 ' "$work/err")" -eq 10 ] && ok || { fail "compare progress lines:"; cat "$work/err"; }
grep -q '^radau:8,15,' "$d/compare.csv" && ok || fail "compare.csv has no radau:8 row of order 15"
grep -q "^target 1e-06" "$work/out" && ok || fail "compare prints no target summary"
# one kind of error per axis: the verification figures' y axes each name one
gp=$d/verification-vs-variables.gp
grep -q 'set ylabel "absolute state error' "$gp" && ok || fail "verification-vs-variables: no absolute-error axis"
grep 'set ylabel' "$gp" | grep -q -i 'relative.*state\|state.*relative' && fail "verification-vs-variables mixes error kinds on an axis" || ok
grep -q 'set key below' "$gp" && ! grep -q 'set key inside' "$gp" && ok || fail "verification-vs-variables: a key inside the plot"
"$LOBATTO" compare orbit-raising --segments "5;x" --out "$work/bad" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q -- "--segments takes meshes" "$work/err" && [ ! -e "$work/bad" ] && ok ||
  fail "compare with a bad --segments list: not refused with exit 2"

# plot of a plain problem (no series): states and controls per phase
b=$work/brach
"$LOBATTO" solve brachistochrone --segments 10 --quiet --out "$b" >/dev/null 2>&1 || fail "brachistochrone solve"
if "$LOBATTO" plot "$b/solution.json" >"$work/out" 2>"$work/err"; then ok; else fail "plot exited $?"; cat "$work/err"; fi
python3 "$manifest" "$b/plots/plots.files.json" states-descent.png states-descent.gp >"$work/m" 2>&1 && ok ||
  { fail "the plots do not match plots.files.json:"; cat "$work/m"; }
nonempty plot "$b/plots/states-descent.png" "$b/plots/controls-descent.png" "$b/plots/states-descent.svg"
grep -q "written.*states-descent.png" "$work/out" && ok || fail "plot does not list the files written"
grep -q 'no dense output' "$b/plots/states-descent.gp" && fail "a solution with dense output is plotted without it" || ok
# an older file (format 1, no dense output): the plot says its lines are straight between points
mkdir -p "$work/old"
python3 - "$b/solution.json" "$work/old/solution.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["format"] = "lobatto-solution/1"
for p in j["phases"]:
    for k in ("dense", "simulation", "costates", "hamiltonian", "time_unit", "state_units", "control_units"):
        p.pop(k, None)
j.pop("files", None)
json.dump(j, open(sys.argv[2], "w"))
PY
"$LOBATTO" plot "$work/old/solution.json" >/dev/null 2>&1 && grep -q 'no dense output' "$work/old/plots/states-descent.gp" && ok ||
  fail "a plot without dense output does not say so"

# rows of data block NAME in a gnuplot script
block_rows() { awk -v b="\$$2 << EOD" '$0 == b {on = 1; next} $0 == "EOD" {on = 0} on && NF {n++} END {print n + 0}' "$1"; }
# The producer side (dense output, simulation, units, common time) as solution-format.md has it,
# added to the real solution: dense samples at 8 per interval, linear (their values do not matter
# here), the simulation the points shifted, fake costates when the transcription gave none.
python3 - "$b/solution.json" "$work/v2.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["time_axis"] = {"name": "time since release", "unit": "s"}
for ph in j["phases"]:
    t, x, u = ph["time"], ph["states"], ph["controls"]
    lerp = lambda a, b, w: [p + w * (q - p) for p, q in zip(a, b)]
    dt, dx, du = [t[0]], [x[0]], [u[0]]
    for k in range(len(t) - 1):
        for i in range(1, 9):
            dt.append(t[k] + (t[k + 1] - t[k]) * i / 8)
            dx.append(lerp(x[k], x[k + 1], i / 8))
            du.append(lerp(u[k], u[k + 1], i / 8))
    ph["dense"] = {"time": dt, "states": dx, "controls": du}
    ph["simulation"] = {"time": t, "states": [[v + 1e-3 for v in r] for r in x]}
    ph["time_unit"] = "s"
    ph["state_units"] = ["m", "m", "m/s"][:len(ph["state_names"])]
    ph["control_units"] = ["rad"] * len(ph["control_names"])
    ph["common_time"] = {"scale": 2.0, "offset": 100.0}
    if "costates" not in ph:
        ph["costates"] = [[0.1 * k] * len(ph["state_names"]) for k in range(len(t))]
        ph["hamiltonian"] = [-1.0] * len(t)
json.dump(j, open(sys.argv[2], "w"))
PY
v=$work/v2plots
if "$LOBATTO" plot "$work/v2.json" --out "$v" >"$work/out" 2>"$work/err"; then ok; else fail "plot of the v2 file exited $?"; cat "$work/err"; fi
gp=$v/states-descent.gp
npoints=$(python3 -c "import json; print(len(json.load(open('$work/v2.json'))['phases'][0]['time']))")
ndense=$(block_rows "$gp" dense)
[ "$(block_rows "$gp" points)" -eq "$npoints" ] && [ "$ndense" -gt $((4 * npoints)) ] && ok ||
  fail "states-descent.gp: $ndense dense rows for $npoints points (the dense output is not what is drawn)"
grep -q "dense output: each segment" "$gp" && ! grep -q "no dense output" "$gp" && ok || fail "states-descent.gp: dense line not titled as such"
# the SVG draws the dense samples: some path has more vertices than there are points
vertices=$(python3 -c "
import re, sys
d = re.findall(r\"<path[^>]* d='([^']*)'\", open('$v/states-descent.svg').read())
print(max((len(re.findall(r'[-0-9.]+,[-0-9.]+', p)) for p in d), default=0))")
[ "$vertices" -gt "$npoints" ] && ok || fail "states-descent.svg: longest path has $vertices vertices for $npoints points"
grep -q 'set ylabel "v, m/s"' "$gp" && grep -q 'set ylabel "x, m"' "$gp" && ok || fail "states-descent.gp: no units on the y axes"
grep -q 'set ylabel "[a-z]*, rad"' "$v/controls-descent.gp" && ok || fail "controls-descent.gp: no unit on the y axis"
grep -q 'set xlabel "time since release, s"' "$gp" && ok || fail "states-descent.gp: not on the common time axis"
first=$(awk '$0 == "$dense << EOD" {getline; print $1; exit}' "$gp")
[ "$first" = 100 ] && ok || fail "states-descent.gp: the first dense time is $first, not the common time 100 + 2 t0"
[ "$(block_rows "$gp" simulation)" -eq "$npoints" ] && grep -q "simulation (the verification" "$gp" && ok ||
  fail "states-descent.gp: no simulation drawn"
nonempty costates "$v/costates-descent.png" "$v/costates-descent.svg"
grep -q 'set title "Hamiltonian"' "$v/costates-descent.gp" && ok || fail "costates-descent.gp: no Hamiltonian panel"
python3 - "$work/v2.json" "$work/nocost.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for ph in j["phases"]:
    ph.pop("costates", None), ph.pop("hamiltonian", None)
json.dump(j, open(sys.argv[2], "w"))
PY
"$LOBATTO" plot "$work/nocost.json" --out "$work/nocost" >/dev/null 2>&1 || fail "plot without costates"
[ -e "$work/nocost/states-descent.png" ] && [ ! -e "$work/nocost/costates-descent.png" ] && ok ||
  fail "a costates figure without costates (or no states figure)"
python3 -c "
import json; j = json.load(open('$work/v2.json')); j['phases'][0]['dense']['states'][3] = [1.0]
json.dump(j, open('$work/bad.json', 'w'))"
"$LOBATTO" plot "$work/bad.json" --out "$work/badplots" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "dense states has a row of 1 values" "$work/err" && ok || fail "a malformed dense block: not refused with exit 2"

"$LOBATTO" plot "$work/none.json" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "cannot read" "$work/err" && ok || fail "plot of a missing file: not refused with exit 2"

# solve --plot on the lunar transfer: the six figures
l=$work/lunar
if "$LOBATTO" solve lunar-transfer --case A --plot --quiet --out "$l" >"$work/out" 2>"$work/err"; then ok; else
  fail "lunar solve --plot exited $?"; cat "$work/err"; fi
for f in trajectory-earth-departure trajectory-lunar-arrival semimajor-axis-radius eccentricity inclination thrust-angles; do
  nonempty lunar "$l/plots/$f.png" "$l/plots/$f.svg"
done
is_png "$l/plots/trajectory-earth-departure.png"
nonempty lunar "$l/plots/states-earth-departure.png" "$l/plots/controls-lunar-arrival.png"
t=$l/plots/trajectory-earth-departure.gp
grep -q 'Earth (radius 6378.14 km, to scale)' "$t" && grep -q 'moon (radius 1737.4 km, to scale) at the phase end' "$t" &&
  grep -q 'set view equal xyz' "$t" && grep -q 'ECI (Earth-centred inertial)' "$t" && ok ||
  fail "trajectory-earth-departure: no Earth and moon to scale on equal axes, or no frame"
t=$l/plots/trajectory-lunar-arrival.gp
grep -q 'moon (radius 1737.4 km, to scale)' "$t" && grep -q 'filledcurves' "$t" && grep -q 'set size ratio -1' "$t" &&
  grep -q "moon-centred non-rotating: X-Y the moon's orbital plane" "$t" && ok ||
  fail "trajectory-lunar-arrival: no moon to scale on equal axes, or no frame"
grep -q "inclination to the Earth's equator" "$l/plots/inclination.gp" &&
  grep -q "inclination to the moon's orbital plane" "$l/plots/inclination.gp" && ok ||
  fail "inclination.gp: the reference planes are not named"
grep -q 'α (out of the orbit plane' "$l/plots/thrust-angles.gp" && grep -q 'β (in the orbit plane' "$l/plots/thrust-angles.gp" &&
  grep -q 'set ylabel "α and β, deg"' "$l/plots/thrust-angles.gp" && ok || fail "thrust-angles.gp: alpha and beta not defined"
grep -h '^set key' "$l"/plots/*.gp | grep -v -q 'below\|at screen\|off' && fail "a lunar figure has a key inside its plot" || ok

# robustness report: a failed and an unverified point are marked, not dropped
r=$work/sweep
mkdir -p "$r/points/p1" "$r/points/p2" "$r/points/p3" "$r/points/p4"
cat >"$r/sweep.csv" <<'CSV'
id,status,message,isp,final_radius,initial_inclination,gamma0,tof_days,mass_ratio,wall_seconds,start,iterations
p1,optimal,,3000,2,28.5,1e-4,33.1,0.91,10,default,50
p2,optimal,,5000,2,28.5,1e-4,33.5,0.94,10,default,50
p3,optimal,,4000,2,28.5,1e-4,33.3,0.93,10,default,50
p4,iteration_limit,too many,4500,2,28.5,1e-4,,,10,default,3000
CSV
for p in p1 p2; do
  echo '{"phases":[{"name":"e","states":[[10]]}],"verification":{"e":{"final_abs_error":{"a":1e-7}}}}' >"$r/points/$p/solution.json"
done
echo '{"phases":[{"name":"e","states":[[10]]}],"verification":{}}' >"$r/points/p3/solution.json"
if python3 "$(dirname "$0")/../../scripts/robustness-report.py" "$r" "$r/report" >"$work/out" 2>"$work/err"; then ok; else
  fail "robustness-report exited $?"; cat "$work/err"; fi
grep -q "title 'converged, not verified'" "$r/report/tof.gp" && grep -q "failed, no value (1" "$r/report/tof.gp" &&
  grep -q "at first 4500, graph" "$r/report/tof.gp" && ok || fail "robustness-report: unverified or failed points not marked"
nonempty robustness "$r/report/tof.png" "$r/report/mass.svg"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
