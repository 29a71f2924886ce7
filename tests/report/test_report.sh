#!/usr/bin/env bash
# The HTML reports opened in headless Chromium (tests/report/check_report.py): `solve --report`
# and `lobatto report` of a plain problem, a lobatto-solution/2 file with provenance, multipliers
# and text to escape, and the pages of `compare` and `sweep`; every figure inline byte for byte
# its SVG file, every figure drawn. Bad input (no solution.json, no gnuplot) exits 2 first.
#
# usage: test_report.sh LOBATTO
set -u
LOBATTO=$1
CHECK="/usr/bin/python3 $(dirname "$0")/check_report.py"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { passes=$((passes + 1)); }

# Chromium is installed by scripts/install-deps.sh: its absence is a failure, not a skip.
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then
  echo "FAIL chromium is not installed; run scripts/install-deps.sh (it installs Debian's chromium for this test)"
  exit 1
fi
/usr/bin/python3 -c 'import numpy, PIL' 2>/dev/null ||
  { echo "FAIL /usr/bin/python3 lacks numpy or PIL; run scripts/install-deps.sh"; exit 1; }

# --- bad input: exit 2, a clear message, nothing written ------------------------------------
mkdir -p "$work/empty"
"$LOBATTO" report "$work/empty" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "holds no solution.json" "$work/err" && [ ! -e "$work/empty/report.html" ] && ok ||
  { fail "report of a folder without solution.json: not refused with exit 2"; cat "$work/err"; }
"$LOBATTO" report "$work/missing" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "is missing" "$work/err" && [ ! -e "$work/missing" ] && ok ||
  { fail "report of a missing folder: not refused with exit 2"; cat "$work/err"; }
"$LOBATTO" report >/dev/null 2>"$work/err"
[ $? -eq 2 ] && ok || fail "report without a folder: not exit 2"
"$LOBATTO" report "$work/empty" --pdf >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "unknown option '--pdf'" "$work/err" && ok || fail "report --pdf: not refused"

# --- solve --report: the page and its figures -----------------------------------------------
d=$work/brach
start=$SECONDS
if "$LOBATTO" solve brachistochrone --segments 10 --quiet --out "$d" --report >"$work/out" 2>"$work/err"; then ok; else
  fail "solve --report exited $?"; cat "$work/err"; fi
grep -q "written.*$d/report.html" "$work/out" && ok || fail "solve --report does not list report.html"
svgs=("$d"/plots/*.svg)
[ "${#svgs[@]}" -eq 3 ] && ok || fail "solve --report: ${#svgs[@]} SVG files in plots/, expected 3 (states, controls, costates)"
$CHECK "$CHROMIUM" "$d/report.html" --svg "${svgs[@]}" --text "Constraint report" "Verification" \
  "brachistochrone" "descent" && ok || fail "the brachistochrone report (above)"
echo "solve --report and its check took $((SECONDS - start)) s"

# No gnuplot: refused before the solve, nothing written; `report` likewise.
mkdir -p "$work/nopath"
PATH=$work/nopath "$LOBATTO" solve brachistochrone --segments 5 --quiet --report --out "$work/ng" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "gnuplot is not on PATH" "$work/err" && [ ! -e "$work/ng/solution.json" ] && ok ||
  { fail "solve --report without gnuplot: not refused with exit 2 before solving"; cat "$work/err"; }
cp -r "$d" "$work/brach2" && rm -f "$work/brach2/report.html"
PATH=$work/nopath "$LOBATTO" report "$work/brach2" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "gnuplot is not on PATH" "$work/err" && [ ! -e "$work/brach2/report.html" ] && ok ||
  { fail "report without gnuplot: not refused with exit 2"; cat "$work/err"; }

# --- a lobatto-solution/2 file: provenance, multipliers, and text that must be escaped -------
v2=$work/v2
mkdir -p "$v2"
/usr/bin/python3 - "$d/solution.json" "$v2/solution.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["format"] = "lobatto-solution/2"
j["message"] = "<script>alert('x')</script> & done"
j["provenance"] = {"lobatto_version": "0.9.0", "git_commit": "abc123", "git_dirty": False, "compiler": "GCC 12.2.0",
                   "build_type": "Release", "solver": {"name": "ipopt", "version": "3.11.9"},
                   "solver_options": {"tol": "1e-08", "max_iter": "3000"}, "date": "2026-12-24T19:00:00Z",
                   "command_line": ["lobatto", "solve", "brachistochrone", "--set", "note=<b>"]}
j["multipliers"] = {"constraints": [{"name": "small row", "value": 1e-3}, {"name": "big row", "value": -42.5},
                                    {"name": "middle row", "value": 2.0}],
                    "bounds": [{"name": "descent.x[0]", "lower": 0.5, "upper": 0.0}]}
j["phases"][0]["state_units"] = ["m", "m", "m/s"][:len(j["phases"][0]["state_names"])]
j["phases"][0]["time_unit"] = "s"
json.dump(j, open(sys.argv[2], "w"))
PY
"$LOBATTO" report "$v2" >"$work/out" 2>"$work/err"
status=$?
[ $status -eq 0 ] && ok || { fail "report of a /2 file exited $status"; cat "$work/err"; }
$CHECK "$CHROMIUM" "$v2/report.html" --svg "$v2"/plots/*.svg --text "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; done" \
  "Provenance" "<details>" "abc123" "note=&lt;b&gt;" "Multiplier report" "[m/s]" "0 to 1.8016038 s" &&
  ok || fail "the /2 report (above)"
grep -q "<script>alert" "$v2/report.html" && fail "the solver message went into the page unescaped" || ok
/usr/bin/python3 - "$v2/report.html" <<'PY' && ok || fail "multipliers not in order of |value|"
import sys
h = open(sys.argv[1]).read()
i = [h.index(n) for n in ("big row", "middle row", "small row")]
sys.exit(0 if i == sorted(i) else 1)
PY
"$LOBATTO" report "$d/plots" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "holds no solution.json" "$work/err" && ok || fail "report of plots/: not refused"
echo '{"format": "lobatto-solution/9"}' >"$work/empty/solution.json"
"$LOBATTO" report "$work/empty" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "reads lobatto-solution/1 and lobatto-solution/2" "$work/err" && ok ||
  { fail "report of an unknown format: not refused"; cat "$work/err"; }
echo '{"format": 7}' >"$work/empty/solution.json"
"$LOBATTO" report "$work/empty" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "reads lobatto-solution/1 and lobatto-solution/2" "$work/err" && ok ||
  { fail "report of a format that is no string: not refused with exit 2"; cat "$work/err"; }

# --- compare's page -------------------------------------------------------------------------
c=$work/compare
if "$LOBATTO" compare brachistochrone --transcriptions trapezoid,hermite-simpson --segments "5;10" --out "$c" \
  >"$work/out" 2>"$work/err"; then ok; else fail "compare exited $?"; cat "$work/err"; fi
$CHECK "$CHROMIUM" "$c/report.html" --svg "$c"/*.svg --text "Observed rates" "hermite-simpson" && ok ||
  fail "compare's report (above)"
/usr/bin/python3 "$(dirname "$0")/../tools/check_manifest.py" "$c/compare.files.json" report.html >"$work/m" 2>&1 && ok ||
  { fail "compare's report.html is not in its manifest:"; cat "$work/m"; }

# --- sweep's page ---------------------------------------------------------------------------
s=$work/sweep
if "$LOBATTO" sweep brachistochrone --grid g=9.81,5 --segments 5 --out "$s" >"$work/out" 2>"$work/err"; then ok; else
  fail "sweep exited $?"; cat "$work/err"; fi
grep -q "written.*$s/report.html" "$work/out" && ok || fail "sweep does not list report.html"
$CHECK "$CHROMIUM" "$s/report.html" --text "Counts" "optimal" "sweep.json" && ok || fail "sweep's report (above)"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
