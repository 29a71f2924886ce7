#!/usr/bin/env bash
# End-to-end checks of the lobatto command line: bad input is refused with a clear message,
# exit code 2 and nothing written; a solve writes a solution.json of the documented shape; a
# failed solve exits 1, keeps its last iterate and never overwrites a converged result.
set -u
LOBATTO=$1
VALIDATE=$2        # tests/tools/check_solution.py, the repository's own
SHARED=${3:-}      # ../shared/tools/validate-solution.py: run as well where it exists
source "$(dirname "$0")/validate.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

check() {  # name expected_exit expected_stderr_fragment -- command...
  local name=$1 want=$2 fragment=$3
  shift 4
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL $name: exit $got, expected $want"; cat "$work/err"; failures=$((failures + 1)); return
  fi
  if [ -n "$fragment" ] && ! grep -qF -- "$fragment" "$work/err"; then
    echo "FAIL $name: stderr lacks '$fragment':"; cat "$work/err"; failures=$((failures + 1)); return
  fi
  passes=$((passes + 1))
}

nothing_written() {
  if [ -e "$1" ]; then echo "FAIL $2: wrote $1"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
}

check list 0 "" -- "$LOBATTO" list
grep -q "gauss-lobatto-7" "$work/out" && grep -q "orbit-raising" "$work/out" && passes=$((passes + 1)) ||
  { echo "FAIL list: output lacks names"; failures=$((failures + 1)); }

d=$work/bad
check unknown-problem 2 "unknown problem 'nope'; valid:" -- "$LOBATTO" solve nope --out "$d"
check unknown-transcription 2 "unknown transcription 'simpson'; valid:" -- \
  "$LOBATTO" solve orbit-raising --transcription simpson --out "$d"
check unknown-solver 2 "unknown solver 'snopt'; valid:" -- "$LOBATTO" solve orbit-raising --solver snopt --out "$d"
check unknown-case 2 "has no case 'Z'" -- "$LOBATTO" solve orbit-raising --case Z --out "$d"
check unknown-setting 2 "unknown setting 'isp'; valid settings: tf" -- \
  "$LOBATTO" solve orbit-raising --set isp=3 --out "$d"
check malformed-set 2 "--set takes KEY=VALUE" -- "$LOBATTO" solve orbit-raising --set tf --out "$d"
check bad-number 2 "setting 'tf' must be a finite number, got 'abc'" -- \
  "$LOBATTO" solve orbit-raising --set tf=abc --out "$d"
check out-of-range 2 "setting 'limit' must be in (0, 1/6]" -- "$LOBATTO" solve bryson-denham --set limit=2 --out "$d"
check zero-segments 2 "--segments values must be at least 1" -- "$LOBATTO" solve orbit-raising --segments 0 --out "$d"
check bad-segments 2 "--segments takes positive integers" -- "$LOBATTO" solve orbit-raising --segments x --out "$d"
check unknown-ipopt-option 2 "unknown Ipopt option 'max_iters'; closest valid names: max_iter" -- \
  "$LOBATTO" solve orbit-raising --solver-option max_iters=5 --out "$d"
check bad-ipopt-value 2 "Ipopt option 'mu_strategy' does not take 'fast'; valid: monotone, adaptive" -- \
  "$LOBATTO" solve orbit-raising --solver-option mu_strategy=fast --out "$d"
check unknown-flag 2 "unknown option '--fast'" -- "$LOBATTO" solve orbit-raising --fast --out "$d"
check no-command 2 "usage: lobatto" -- "$LOBATTO"
# One line: lobatto 0.1.0 (git abc1234[-dirty] or unknown, GCC 12.2.0, Release); both spellings alike.
version_re='^lobatto [0-9]+\.[0-9]+\.[0-9]+ \(git ([0-9a-f]{7}(-dirty)?|unknown), (GCC|Clang) [0-9]+\.[0-9]+\.[0-9]+, [A-Za-z]+\)$'
check version-flag 0 "" -- "$LOBATTO" --version
cp "$work/out" "$work/version"
check version-command 0 "" -- "$LOBATTO" version
[ "$(wc -l <"$work/out")" -eq 1 ] && grep -qE "$version_re" "$work/out" && cmp -s "$work/out" "$work/version" &&
  passes=$((passes + 1)) || { echo "FAIL version output:"; cat "$work/version" "$work/out"; failures=$((failures + 1)); }
check version-arguments 2 "version takes no arguments, got 'x'" -- "$LOBATTO" version x
nothing_written "$d" "bad input"

ok=$work/ok
check solve 0 "" -- "$LOBATTO" solve orbit-raising --transcription hermite-simpson --out "$ok" --quiet
if validate "$ok/solution.json" >"$work/v" 2>&1; then passes=$((passes + 1)); else
  echo "FAIL validate:"; cat "$work/v"; failures=$((failures + 1)); fi
grep -q '"status": "optimal"' "$ok/solution.json" && [ -s "$ok/transfer.csv" ] && passes=$((passes + 1)) ||
  { echo "FAIL solve: no optimal status or CSV"; failures=$((failures + 1)); }
# Its provenance: the command line as given, the back end's options in force (defaults too).
if python3 - "$ok/solution.json" "$LOBATTO" "$ok" >"$work/p" 2>&1 <<'PY'
import json, re, sys
p = json.load(open(sys.argv[1]))["provenance"]
assert p["command_line"] == [sys.argv[2], "solve", "orbit-raising", "--transcription", "hermite-simpson",
                             "--out", sys.argv[3], "--quiet"], p["command_line"]
assert p["solver"]["name"] == "ipopt" and re.fullmatch(r"\d+\.\d+\.\d+", p["solver"]["version"]), p["solver"]
o = p["solver_options"]
assert float(o["tol"]) == 1e-8 and o["mu_strategy"] == "monotone" and o["max_iter"] == "3000", o
assert re.fullmatch(r"[0-9a-f]{40}|unknown", p["git_commit"]) and isinstance(p["git_dirty"], bool), p
assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", p["date"]), p["date"]
PY
then passes=$((passes + 1)); else echo "FAIL solution.json provenance:"; cat "$work/p"; failures=$((failures + 1)); fi
# Where the solve's time went: Ipopt's own factorisations and back solves are part of it.
if python3 - "$ok/solution.json" >"$work/p" 2>&1 <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["solve_time"]
assert 0 < t["factorization_seconds"] and 0 < t["backsolve_seconds"], t
assert 0 < t["derivative_seconds"] <= t["evaluation_seconds"] <= s["solve_seconds"], (t, s["solve_seconds"])
PY
then passes=$((passes + 1)); else echo "FAIL solution.json solve_time:"; cat "$work/p"; failures=$((failures + 1)); fi

check progress 0 "iter" -- "$LOBATTO" solve brachistochrone --out "$work/progress"

check failed-solve 1 "" -- "$LOBATTO" solve orbit-raising --solver-option max_iter=3 --out "$ok" --quiet
grep -q '"status": "optimal"' "$ok/solution.json" && passes=$((passes + 1)) ||
  { echo "FAIL failed solve overwrote the converged solution.json"; failures=$((failures + 1)); }
grep -q '"status": "iteration_limit"' "$ok/failed/solution.json" && passes=$((passes + 1)) ||
  { echo "FAIL failed solve did not keep its last iterate in failed/"; failures=$((failures + 1)); }
grep -q "largest violations:" "$work/out" && passes=$((passes + 1)) ||
  { echo "FAIL failed solve did not list the largest violations"; failures=$((failures + 1)); }

# Issue 26: settings outside their domain, meshes and guesses that do not fit, empty names, output
# folders that cannot take the files: each refused before any work (exit 2, nothing written).
check tf-zero 2 "setting 'tf' must be in (0, 13.35" -- "$LOBATTO" solve orbit-raising --set tf=0 --out "$d"
check tf-negative 2 "setting 'tf' must be in (0," -- "$LOBATTO" solve orbit-raising --set tf=-1 --out "$d"
check tf-past-the-mass 2 "the mass is spent" -- "$LOBATTO" solve orbit-raising --set tf=20 --out "$d"
check trailing-comma 2 "--segments takes positive integers separated by commas, got '10,'" -- \
  "$LOBATTO" solve orbit-raising --segments 10, --out "$d"
check empty-transcription 2 "--transcription needs a name" -- "$LOBATTO" solve orbit-raising --transcription "" --out "$d"
check empty-solver 2 "--solver needs a name" -- "$LOBATTO" solve orbit-raising --solver "" --out "$d"
check list-extra 2 "list takes no arguments, got 'orbit-raising'" -- "$LOBATTO" list orbit-raising
check empty-mesh-in-list 2 "--segments takes meshes separated by ';'" -- \
  "$LOBATTO" compare orbit-raising --segments '10;;20' --out "$d"
echo '{"format": "lobatto-solution/1", "phases": []}' >"$work/nophases.json"
check mesh-no-phases 2 "has no phases, so no mesh" -- "$LOBATTO" solve orbit-raising --mesh "$work/nophases.json" --out "$d"
touch "$work/a-file"
check out-under-a-file 2 "cannot be created" -- "$LOBATTO" solve orbit-raising --out "$work/a-file/sub"
check out-is-a-file 2 "is not a folder" -- "$LOBATTO" solve orbit-raising --out "$work/a-file"
check out-empty 2 "--out needs a folder name" -- "$LOBATTO" solve orbit-raising --out ""
mkdir -p "$work/jsondir/solution.json"
check solution-json-a-folder 2 "solution.json is a folder" -- "$LOBATTO" solve orbit-raising --out "$work/jsondir"
check plot-bad-out 2 "is not a folder" -- "$LOBATTO" plot "$work/nophases.json" --out "$work/a-file"
check compare-bad-out 2 "is not a folder" -- "$LOBATTO" compare orbit-raising --segments 5 --out "$work/a-file"
check bench-bad-out 2 "is not a folder" -- "$LOBATTO" bench --problems brachistochrone --out "$work/a-file"
check sweep-bad-out 2 "is not a folder" -- "$LOBATTO" sweep orbit-raising --grid tf=3,3.1 --out "$work/a-file"
check hsl-not-installed 2 "linear_solver' ma27 needs libhsl.so, which does not load here; valid here: mumps" -- \
  "$LOBATTO" solve orbit-raising --solver-option linear_solver=ma27 --out "$d"
check huge-mesh 2 "at most 10000000 segments, got 2147483647" -- "$LOBATTO" solve orbit-raising --segments 2147483647 --out "$d"
check large-mesh 2 "this mesh's NLP would take about" -- "$LOBATTO" solve orbit-raising --segments 5000000 --out "$d"
check huge-mesh-sweep 2 "use fewer segments, or --max-memory BYTES" -- \
  "$LOBATTO" sweep orbit-raising --grid tf=3,3.1 --segments 1000000 --out "$d"
check small-max-memory 2 "more than the 0.001 GB that --max-memory allows" -- \
  "$LOBATTO" solve orbit-raising --max-memory 1000000 --out "$d"
check bad-max-memory 2 "--max-memory takes a size in bytes" -- "$LOBATTO" solve orbit-raising --max-memory 8X --out "$d"
check solve-help 0 "" -- "$LOBATTO" solve --help
grep -q "^solve options:" "$work/out" && passes=$((passes + 1)) || { echo "FAIL solve --help"; failures=$((failures + 1)); }
nothing_written "$d" "bad input (issue 26)"
[ -z "$(ls "$work/jsondir/solution.json")" ] && passes=$((passes + 1)) || { echo "FAIL wrote into solution.json/"; failures=$((failures + 1)); }

# Mesh refinement, and a second solve on the refined mesh stored in solution.json.
ref=$work/refine
check refine 0 "refine: tolerance met" -- "$LOBATTO" solve orbit-raising --transcription gauss-lobatto-7 \
  --segments 6 --refine 1e-7 --out "$ref" --quiet
check mesh 0 "" -- "$LOBATTO" solve orbit-raising --transcription gauss-lobatto-7 --mesh "$ref/solution.json" \
  --out "$work/mesh" --quiet
python3 - "$ref/solution.json" "$work/mesh/solution.json" <<'PY' && passes=$((passes + 1)) || { echo "FAIL mesh: not repeated"; failures=$((failures + 1)); }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["phases"][0]["mesh"] == b["phases"][0]["mesh"], "meshes differ"
assert abs(a["objective"] - b["objective"]) < 1e-9, (a["objective"], b["objective"])
r = a["refinement"]
assert r["met"] and r["tolerance"] == 1e-7 and a["status"] == "optimal", r
assert [p["pass"] for p in r["passes"]] == list(range(len(r["passes"]))) and r["passes"][-1]["max_error"][0] <= 1e-7, r
assert "refinement" not in b, "a solve without --refine records a refinement"
PY
# A tolerance that the pass limit cannot reach: every pass optimal, the outcome not converged (exit
# 1, status refinement_not_met, the passes recorded), and not written over the converged solution.
check refine-not-met 1 "refine: tolerance NOT met after 2 passes" -- "$LOBATTO" solve orbit-raising \
  --transcription trapezoid --segments 10 --refine 1e-12 --refine-passes 1 --out "$ref" --quiet
grep -q "^refinement     tolerance 1e-12 NOT met after 2 passes" "$work/out" && passes=$((passes + 1)) ||
  { echo "FAIL refine-not-met: no refinement line"; cat "$work/out"; failures=$((failures + 1)); }
python3 - "$ref/solution.json" "$ref/failed/solution.json" <<'PY' && passes=$((passes + 1)) || { echo "FAIL refine-not-met: files"; failures=$((failures + 1)); }
import json, sys
kept, failed = (json.load(open(p)) for p in sys.argv[1:])
assert kept["status"] == "optimal" and kept["transcription"] == "gauss-lobatto-7", "the converged solution was overwritten"
r = failed["refinement"]
assert failed["status"] == "refinement_not_met" and not r["met"] and len(r["passes"]) == 2, (failed["status"], r)
assert all(p["status"] == "optimal" for p in r["passes"]) and r["passes"][-1]["max_error"][0] > 1e-12, r
assert "tolerance 1e-12 not met after 2 passes" in failed["message"], failed["message"]
PY
check bad-refine 2 "--refine takes a positive number" -- "$LOBATTO" solve orbit-raising --refine -1 --out "$work/x"

# radau: ph refinement, and its mesh file's degrees solved on again; degrees out of range or for a
# transcription of fixed degree are refused.
rref=$work/radau-refine
check radau-refine 0 "refine: tolerance met" -- "$LOBATTO" solve orbit-raising --transcription radau \
  --segments 6:4 --refine 1e-7 --out "$rref" --quiet
check radau-mesh 0 "" -- "$LOBATTO" solve orbit-raising --transcription radau --mesh "$rref/solution.json" \
  --out "$work/radau-mesh" --quiet
python3 - "$rref/solution.json" "$work/radau-mesh/solution.json" <<'PY' && passes=$((passes + 1)) || { echo "FAIL radau-mesh: not repeated"; failures=$((failures + 1)); }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
pa, pb = a["phases"][0], b["phases"][0]
assert pa["degrees"] == pb["degrees"] and max(pa["degrees"]) > 4, (pa["degrees"], pb["degrees"])
assert pa["mesh"] == pb["mesh"], "meshes differ"
assert abs(a["objective"] - b["objective"]) < 1e-9, (a["objective"], b["objective"])
assert len(pa["costates"]) == len(pa["time"]) and len(pa["hamiltonian"]) == len(pa["time"])
PY
check radau-degree-range 2 "a degree is 1 to 20" -- "$LOBATTO" solve orbit-raising --transcription radau \
  --segments 5:21 --out "$work/x"
check fixed-degree 2 "gauss-lobatto-7 has a fixed degree" -- "$LOBATTO" solve orbit-raising \
  --transcription gauss-lobatto-7 --segments 5:4 --out "$work/x"
check zero-degree 2 "--segments degrees must be at least 1" -- "$LOBATTO" solve orbit-raising --segments 5:0 --out "$work/x"
check bad-refine-degrees 2 "--refine-degrees takes MIN:MAX" -- "$LOBATTO" solve orbit-raising --transcription radau \
  --refine 1e-6 --refine-degrees 9:3 --out "$work/x"

# Ctrl-C during a solve: the last iterate is written with status "interrupted", exit 1.
int=$work/interrupted
"$LOBATTO" solve lunar-transfer --case C --segments 80,60 --out "$int" --quiet >"$work/out" 2>"$work/err" &
pid=$!
sleep 2
kill -INT "$pid"
wait "$pid"
got=$?
if [ "$got" -eq 1 ] && grep -q '"status": "interrupted"' "$int/solution.json"; then passes=$((passes + 1)); else
  echo "FAIL interrupt: exit $got"; cat "$work/err"; failures=$((failures + 1)); fi

# SIGTERM and SIGHUP keep the last iterate as Ctrl-C does (issue 26, item 7).
for sig in TERM HUP; do
  int=$work/interrupted-$sig
  "$LOBATTO" solve lunar-transfer --case C --segments 80,60 --out "$int" --quiet >"$work/out" 2>"$work/err" &
  pid=$!
  sleep 2
  kill -$sig "$pid"
  wait "$pid"
  got=$?
  if [ "$got" -eq 1 ] && grep -q '"status": "interrupted"' "$int/solution.json"; then passes=$((passes + 1)); else
    echo "FAIL SIG$sig: exit $got"; cat "$work/err"; failures=$((failures + 1)); fi
done

# A closed pipe on stdout (a reader that stops after a line) does not cost the solution.
pipe=$work/pipe
"$LOBATTO" solve orbit-raising --out "$pipe" 2>/dev/null | head -1 >/dev/null
got=${PIPESTATUS[0]}
if [ "$got" -eq 0 ] && grep -q '"status": "optimal"' "$pipe/solution.json"; then passes=$((passes + 1)); else
  echo "FAIL closed stdout: exit $got"; failures=$((failures + 1)); fi

# A guess with no phase of the problem's names is refused, not read into the wrong phase.
python3 - "$ok/solution.json" "$work/renamed.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["phases"][0]["name"] = "elsewhere"
json.dump(j, open(sys.argv[2], "w"))
PY
check guess-phase-name 2 "the guess has phases 'elsewhere', the problem 'transfer': none in common" -- \
  "$LOBATTO" solve orbit-raising --guess "$work/renamed.json" --out "$work/renamed"
nothing_written "$work/renamed" "guess of another phase"

# --warm-start: the solution's multipliers too, so the same problem is done in a few iterations
# (a guess alone takes more) and says it came from the same NLP; another mesh is carried by
# place. A file without the defects' multipliers is refused with exit 2, before any work.
check warm-start 0 "" -- "$LOBATTO" solve orbit-raising --transcription hermite-simpson \
  --warm-start "$ok/solution.json" --out "$work/warm" --quiet
check warm-start-mesh 0 "" -- "$LOBATTO" solve orbit-raising --transcription hermite-simpson --segments 60 \
  --warm-start "$ok/solution.json" --out "$work/warm-mesh" --quiet
python3 - "$ok/solution.json" "$work/warm/solution.json" "$work/warm-mesh/solution.json" <<'PY' && passes=$((passes + 1)) || { echo "FAIL warm-start: files"; failures=$((failures + 1)); }
import json, sys
cold, warm, mesh = (json.load(open(p)) for p in sys.argv[1:])
assert warm["warm_start"] == {"multipliers": "the same NLP"}, warm.get("warm_start")
assert warm["iterations"] <= 3 < cold["iterations"], (warm["iterations"], cold["iterations"])
assert abs(warm["objective"] - cold["objective"]) < 1e-9, (warm["objective"], cold["objective"])
assert mesh["warm_start"]["multipliers"].startswith("by place "), mesh["warm_start"]
assert "warm_start" not in cold and cold["multipliers"]["defects"], "a cold solve's defects' multipliers"
PY
python3 - "$ok/solution.json" "$work/no-defects.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
del j["multipliers"]["defects"]
json.dump(j, open(sys.argv[2], "w"))
PY
check warm-start-old-file 2 "has no multipliers of every row" -- \
  "$LOBATTO" solve orbit-raising --warm-start "$work/no-defects.json" --out "$work/old-warm"
nothing_written "$work/old-warm" "warm start from a file without the defects' multipliers"
check warm-start-missing 2 "cannot read" -- "$LOBATTO" solve orbit-raising --warm-start "$work/nope.json" --out "$work/x"

# Two solves into one folder at once: each leaves its own complete set (the manifest in
# solution.json matches the CSVs), no temporary file, no abort (issue 26, items 1-2).
pair=$work/pair
for k in $(seq 20); do
  "$LOBATTO" solve brachistochrone --quiet --out "$pair" >/dev/null 2>&1 &
  a=$!
  "$LOBATTO" solve bryson-denham --quiet --out "$pair" >/dev/null 2>&1 &
  b=$!
  wait $a; ea=$?
  wait $b; eb=$?
  if [ "$ea" -eq 0 ] && [ "$eb" -eq 0 ]; then passes=$((passes + 1)); else
    echo "FAIL concurrent solves: exits $ea $eb"; failures=$((failures + 1)); fi
  python3 - "$pair" <<'PY' && passes=$((passes + 1)) || { echo "FAIL concurrent solves left a mixed set"; failures=$((failures + 1)); }
import glob, json, os, sys
d = sys.argv[1]
j = json.load(open(os.path.join(d, "solution.json")))
for name, f in j["files"].items():
    data = open(os.path.join(d, name), "rb").read()
    h = 14695981039346656037
    for c in data:
        h = ((h ^ c) * 1099511628211) % 2**64
    assert len(data) == f["bytes"] and "%016x" % h == f["fnv1a64"], name
assert not glob.glob(os.path.join(d, "*.tmp*")), glob.glob(os.path.join(d, "*.tmp*"))
PY
done

# Solves killed at random moments: solution.json always parses, and a CSV that its manifest
# accepts holds that solution's own points (never another run's); orphaned temporaries are gone
# after the next complete solve.
kd=$work/killed
for k in $(seq 10); do
  "$LOBATTO" solve orbit-raising --segments $((10 + k)) --quiet --out "$kd" >/dev/null 2>&1 &
  pid=$!
  sleep "0.$((RANDOM % 9 + 1))"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  [ -e "$kd/solution.json" ] || continue
  python3 - "$kd" <<'PY' && passes=$((passes + 1)) || { echo "FAIL killed solve left a set that passes for one run"; failures=$((failures + 1)); }
import csv, json, os, sys
d = sys.argv[1]
j = json.load(open(os.path.join(d, "solution.json")))
for name, f in j.get("files", {}).items():
    data = open(os.path.join(d, name), "rb").read()
    h = 14695981039346656037
    for c in data:
        h = ((h ^ c) * 1099511628211) % 2**64
    if len(data) != f["bytes"] or "%016x" % h != f["fnv1a64"]:
        continue  # the manifest refuses it: a reader does not pair them
    rows = list(csv.reader(data.decode().splitlines()))[1:]
    dense = name.endswith("-dense.csv")
    phase = [p for p in j["phases"] if p["name"] + ("-dense.csv" if dense else ".csv") == name][0]
    times = phase["dense"]["time"] if dense else phase["time"]
    assert len(rows) == len(times), name
    assert all(abs(float(r[0]) - t) <= 1e-12 * max(1, abs(t)) for r, t in zip(rows, times)), name
PY
done
"$LOBATTO" solve orbit-raising --segments 8 --quiet --out "$kd" >/dev/null 2>&1
ls "$kd" | grep -q "\.tmp\." && { echo "FAIL orphaned temporaries stayed"; ls "$kd"; failures=$((failures + 1)); } || passes=$((passes + 1))

# A write that fails part-way through a set (here a file-size limit, as a full disk would) replaces
# none of the previous set's files: every file is written before any is renamed into place.
full=$work/full
"$LOBATTO" solve orbit-raising --out "$full" --quiet >/dev/null 2>&1
cp "$full/solution.json" "$work/full-before.json"
(ulimit -f 12; "$LOBATTO" solve orbit-raising --set tf=3.3 --out "$full" --quiet >"$work/out" 2>"$work/err"; echo $? >"$work/code")
[ "$(cat "$work/code")" -eq 2 ] && grep -q "cannot write '$full/.*': File too large" "$work/err" &&
  passes=$((passes + 1)) || { echo "FAIL a write past the file-size limit: exit $(cat "$work/code")"; cat "$work/err"; failures=$((failures + 1)); }
cmp -s "$full/solution.json" "$work/full-before.json" && validate "$full/solution.json" >"$work/v" 2>&1 &&
  passes=$((passes + 1)) || { echo "FAIL a failed write changed the previous set:"; cat "$work/v"; failures=$((failures + 1)); }
ls -a "$full" | grep -q "\.tmp\." && { echo "FAIL a failed write left temporaries"; ls -a "$full"; failures=$((failures + 1)); } ||
  passes=$((passes + 1))

lunar=$work/lunar
check lunar 0 "" -- "$LOBATTO" solve lunar-transfer --case A --out "$lunar" --quiet
if validate "$lunar/solution.json" --problem lunar-transfer >"$work/v" 2>&1; then passes=$((passes + 1)); else
  echo "FAIL validate lunar:"; cat "$work/v"; failures=$((failures + 1)); fi
grep -q "Herman & Conway (1998), Table 1" "$work/out" && grep -q "tof_days" "$work/out" && passes=$((passes + 1)) ||
  { echo "FAIL lunar summary lacks the Table 1 column"; cat "$work/out"; failures=$((failures + 1)); }
check lunar-bad-isp 2 "setting 'isp' must be positive" -- "$LOBATTO" solve lunar-transfer --set isp=-1 --out "$work/x"
nothing_written "$work/x" "lunar bad input"
# Domains declared with the settings (SettingDomain, SettingRelation), checked before the problem is built.
check lunar-bad-word 2 "setting 'ephemeris' must be one of paper, consistent, got 'exact'" -- \
  "$LOBATTO" solve lunar-transfer --set ephemeris=exact --out "$work/x"
check lunar-bad-flag 2 "setting 'third_body' must be true or false, got 'maybe'" -- \
  "$LOBATTO" solve lunar-transfer --set third_body=maybe --out "$work/x"
check lunar-retrograde 2 "setting 'final_inclination' must be in [0, 180) (180 is singular" -- \
  "$LOBATTO" solve lunar-transfer --set final_inclination=180 --out "$work/x"
check lunar-relation 2 "settings: switch_radius must exceed final_radius, got switch_radius=3, final_radius=5" -- \
  "$LOBATTO" solve lunar-transfer --set final_radius=5 --set switch_radius=3 --out "$work/x"
nothing_written "$work/x" "lunar settings outside their domains"
"$LOBATTO" list >"$work/list" 2>&1 && grep -qF "in (0, 1/6] (the constrained-arc regime)" "$work/list" &&
  grep -qF "relation switch_radius must exceed final_radius" "$work/list" && passes=$((passes + 1)) ||
  { echo "FAIL list does not show the settings' domains and relations"; cat "$work/list"; failures=$((failures + 1)); }

# lobatto bench writes its tables: one solve row per combination, one per-point row per phase.
bench=$work/bench
check bench 0 "done" -- "$LOBATTO" bench --problems brachistochrone --transcriptions trapezoid --segments 5 \
  --repeat 1 --out "$bench"
if [ "$(grep -c '^brachistochrone,,trapezoid,ipopt' "$bench/bench.csv")" -eq 1 ] &&
  [ "$(grep -c '^brachistochrone,,' "$bench/points.csv")" -eq 1 ] && grep -q "second derivatives µs" "$bench/bench.md"; then
  passes=$((passes + 1))
else
  echo "FAIL bench tables:"; cat "$bench/bench.csv" "$bench/points.csv"; failures=$((failures + 1))
fi
# A CSV reader sees the header's columns in every row: Ipopt's algorithm holds a comma, so it is quoted.
if python3 - "$bench/bench.csv" "$bench/points.csv" <<'PY'
import csv, sys
for path in sys.argv[1:]:
    rows = list(csv.reader(open(path, newline="")))
    assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), (path, rows)
row = dict(zip(*list(csv.reader(open(sys.argv[1], newline="")))[:2]))
assert row["algorithm"] == "interior point, exact Hessian" and row["threads"] == "1", row
# Ipopt's own split: its factorisations and back solves take some of the time, never more than all.
assert 0 < float(row["factorization_share"]) < 1 and 0 < float(row["backsolve_share"]) < 1, row
PY
then passes=$((passes + 1)); else echo "FAIL bench.csv columns:"; cat "$bench/bench.csv"; failures=$((failures + 1)); fi
manifest=$(dirname "$0")/../tools/check_manifest.py
python3 "$manifest" "$bench/bench.files.json" bench.csv points.csv bench.md >"$work/m" 2>&1 && passes=$((passes + 1)) ||
  { echo "FAIL bench's files do not match bench.files.json:"; cat "$work/m"; failures=$((failures + 1)); }
# Two benches into one folder take turns under its lock: both finish, and the set left is one
# run's whole (the manifest matches every file).
for k in 1 2; do
  "$LOBATTO" bench --problems brachistochrone --transcriptions trapezoid --segments $((4 + k)) --repeat 1 \
    --out "$work/bench-pair" >"$work/pair$k" 2>&1 &
done
wait %1 && wait %2 && python3 "$manifest" "$work/bench-pair/bench.files.json" >"$work/m" 2>&1 && passes=$((passes + 1)) ||
  { echo "FAIL two benches into one folder:"; cat "$work/m" "$work/pair1" "$work/pair2"; failures=$((failures + 1)); }
check bench-bad-repeat 2 "--repeat" -- "$LOBATTO" bench --repeat 0
# A back end with options of its own: two variants of one back end side by side.
bench2=$work/bench2
check bench-solver-spec 0 "done" -- "$LOBATTO" bench --problems brachistochrone --transcriptions trapezoid \
  --segments 5 --repeat 1 --solvers ceres,ceres:method=al --out "$bench2"
if grep -q '^brachistochrone,,trapezoid,ceres,augmented Lagrangian,' "$bench2/bench.csv" &&
  grep -q '^brachistochrone,,trapezoid,ceres,SQP with filter line search,' "$bench2/bench.csv"; then
  passes=$((passes + 1))
else
  echo "FAIL bench solver spec rows:"; cat "$bench2/bench.csv"; failures=$((failures + 1))
fi
check bench-bad-solver-spec 2 "ceres option 'method' takes al or sqp" -- "$LOBATTO" bench --problems brachistochrone \
  --solvers ceres:method=newton --out "$work/bench3"
nothing_written "$work/bench3" "bench bad solver spec"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
