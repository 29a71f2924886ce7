#!/usr/bin/env bash
# End-to-end checks of `lobatto sweep` on one machine: bad grids are refused before anything
# runs; a 2-key grid with --jobs 2 writes one valid solution.json and one CSV row per point,
# warm-starting the later points; a rerun skips everything and rewrites the CSV byte for byte;
# a garbage result record is not trusted; a sweep killed with SIGKILL resumes; a point whose
# process is killed is a `crashed` row; Ctrl-C leaves `interrupted` rows; one sweep per folder.
#
# usage: test_sweep.sh LOBATTO CHECK_SOLUTION [SHARED_VALIDATOR]
set -u
LOBATTO=$1
VALIDATE=$2        # tests/tools/check_solution.py, the repository's own
SHARED=${3:-}      # ../shared/tools/validate-solution.py: run as well where it exists
source "$(dirname "$0")/validate.sh"
work=$(mktemp -d)
bg=""
trap '[ -n "$bg" ] && kill -KILL $bg 2>/dev/null; rm -rf "$work"' EXIT
failures=0
passes=0

pass() { passes=$((passes + 1)); }
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

check() {  # name expected_exit expected_stderr_fragment -- command...
  local name=$1 want=$2 fragment=$3
  shift 4
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    fail "$name: exit $got, expected $want"; cat "$work/err"; return
  fi
  if [ -n "$fragment" ] && ! grep -qF -- "$fragment" "$work/err"; then
    fail "$name: stderr lacks '$fragment':"; cat "$work/err"; return
  fi
  pass
}

column() {  # CSV column by name, one value per row (no header); fields without quoted commas
  python3 - "$1" "$2" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows: print(r[sys.argv[2]])
PY
}

# Waits (at most 60 s) until the command succeeds.
wait_for() {
  local i
  for i in $(seq 600); do
    if eval "$1"; then return 0; fi
    sleep 0.1
  done
  return 1
}

# --- bad input: exit 2, a clear message, nothing written ------------------------------------
bad=$work/bad
check unknown-key 2 "grid point gg=1: unknown setting 'gg'; valid settings: g" -- \
  "$LOBATTO" sweep brachistochrone --grid gg=1,2 --out "$bad"
check bad-value 2 "setting 'g' must be a finite number, got 'abc'" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1,abc --out "$bad"
check out-of-range-value 2 "grid point g=-1: setting 'g' must be positive" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1,-1 --out "$bad"
check count-zero 2 "--grid g: COUNT must be an integer from 1 to" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1:2:0 --out "$bad"
check short-range 2 "a range is START:STOP:COUNT" -- "$LOBATTO" sweep brachistochrone --grid g=1:2 --out "$bad"
check empty-list 2 "--grid g has no values" -- "$LOBATTO" sweep brachistochrone --grid g= --out "$bad"
check empty-item 2 "--grid g has an empty value" -- "$LOBATTO" sweep brachistochrone --grid g=1,,2 --out "$bad"
check repeated-value 2 "--grid g gives the value '1' twice" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1,2,1 --out "$bad"
check duplicate-key 2 "--grid g is given twice" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1 --grid g=2 --out "$bad"
check no-grid 2 "sweep needs at least one --grid" -- "$LOBATTO" sweep brachistochrone --out "$bad"
check set-and-grid 2 "'g' is both a --set and a --grid key" -- \
  "$LOBATTO" sweep brachistochrone --set g=3 --grid g=1,2 --out "$bad"
check bad-jobs 2 "--jobs takes a positive integer" -- "$LOBATTO" sweep brachistochrone --grid g=1 --jobs 0 --out "$bad"
check unknown-option 2 "unknown option '--guess' for sweep" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1 --guess x --out "$bad"
check bad-transcription 2 "unknown transcription 'simpson'" -- \
  "$LOBATTO" sweep brachistochrone --grid g=1 --transcription simpson --out "$bad"
# The first point is good, the second not: nothing runs before every point is checked.
check later-point-bad 2 "grid point isp=4000,final_radius=-3" -- \
  "$LOBATTO" sweep lunar-transfer --grid isp=4000,5000 --grid final_radius=2,-3 --out "$bad"
if [ -e "$bad" ]; then fail "bad input wrote $bad"; else pass; fi

# --- a 2-key grid, two processes at once ----------------------------------------------------
# The lunar transfer is the registered problem with more than one numeric setting; a coarse
# gauss-lobatto-7 mesh keeps each point under a few seconds.
grid=(lunar-transfer --grid isp=5000,5200 --grid final_radius=2,2.1 --transcription gauss-lobatto-7 --segments 10,8)
s=$work/sweep
check sweep 0 "sweep: 4/4 done, 0 failed" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$s"
rows=$(($(wc -l <"$s/sweep.csv") - 1))
[ "$rows" -eq 4 ] && pass || fail "sweep.csv has $rows rows, expected 4"
head -1 "$s/sweep.csv" | grep -q "^id,isp,final_radius,status,start,objective,iterations,wall_seconds,max_verification_error," &&
  head -1 "$s/sweep.csv" | grep -q ",mass_ratio," && head -1 "$s/sweep.csv" | grep -q ",tof_days," && pass ||
  { fail "sweep.csv header:"; head -1 "$s/sweep.csv"; }
[ "$(column "$s/sweep.csv" status | sort -u)" = optimal ] && pass || { fail "statuses:"; column "$s/sweep.csv" status; }
n=0
for id in "isp=5000,final_radius=2" "isp=5000,final_radius=2.1" "isp=5200,final_radius=2" "isp=5200,final_radius=2.1"; do
  if validate "$s/points/$id/solution.json" --problem lunar-transfer >"$work/v" 2>&1; then n=$((n + 1)); else
    fail "validate $id:"; cat "$work/v"; fi
done
[ "$n" -eq 4 ] && pass
# The two points handed out last had a converged point to start from (directly or by bisection
# towards it when the step was too large).
starts=$(column "$s/sweep.csv" start | tail -2 | grep -cE "^(neighbour|bisection):")
[ "$starts" -eq 2 ] && pass || { fail "the later points were not warm-started:"; column "$s/sweep.csv" start; }

# --- --refine: every point is a refinement run; its tolerance is part of the sweep -----------
r=$work/refine
check refine 0 "sweep: 2/2 done, 0 failed" -- \
  "$LOBATTO" sweep brachistochrone --grid g=9.81,10 --transcription trapezoid --segments 4 --refine 1e-5 --out "$r"
for id in g=9.81 g=10; do
  grep -q "refine: tolerance met" "$r/points/$id/solve.log" && pass || { fail "refine $id:"; cat "$r/points/$id/solve.log"; }
  segs=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['phases'][0]['mesh']))" "$r/points/$id/solution.json" 2>&1)
  [ "$segs" -gt 4 ] 2>/dev/null && pass || fail "refine $id: final mesh has '$segs' segments, expected more than 4"
done
check refine-other-tolerance 2 "holds another sweep" -- \
  "$LOBATTO" sweep brachistochrone --grid g=9.81,10 --transcription trapezoid --segments 4 --refine 1e-6 --out "$r"

# --- a rerun skips every point and rewrites the same CSV ------------------------------------
cp "$s/sweep.csv" "$work/first.csv"
cp "$s/points/isp=5200,final_radius=2/result.json" "$work/first-result.json"
check rerun 0 "sweep: skipped 4 of 4 points" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$s"
cmp -s "$s/sweep.csv" "$work/first.csv" && pass || fail "rerun changed sweep.csv"
cmp -s "$s/points/isp=5200,final_radius=2/result.json" "$work/first-result.json" && pass ||
  fail "rerun solved a finished point again"

# --- a half-written record is not trusted -------------------------------------------------
head -c 60 "$work/first-result.json" >"$s/points/isp=5200,final_radius=2/result.json"
echo '{"format": "lobatto-sweep-point/1", "id": 3}' >"$s/points/isp=5000,final_radius=2/result.json"
check garbage-record 0 "sweep: skipped 2 of 4 points" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$s"
[ "$(column "$s/sweep.csv" status | grep -c optimal)" -eq 4 ] && pass || { fail "after garbage records:"; cat "$s/sweep.csv"; }

# --- issue 26: a solution.json truncated or deleted is solved again; trailing text after the
# JSON of sweep.json makes it not a sweep.json; with sweep.json deleted, a sweep of other options
# does not adopt the records (they carry the sweep's identity) ---------------------------------
head -c 100 "$s/points/isp=5200,final_radius=2/solution.json" >"$work/t" && mv "$work/t" "$s/points/isp=5200,final_radius=2/solution.json"
rm "$s/points/isp=5000,final_radius=2/solution.json"
check truncated-solution 0 "sweep: skipped 2 of 4 points" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$s"
validate "$s/points/isp=5200,final_radius=2/solution.json" --problem lunar-transfer >"$work/v" 2>&1 && pass ||
  { fail "the truncated point was not solved again:"; cat "$work/v"; }
# A record or a solution that is a folder, or a point's folder that is a file, is not trusted
# either: solved again.
rm "$s/points/isp=5200,final_radius=2/result.json" && mkdir "$s/points/isp=5200,final_radius=2/result.json"
rm "$s/points/isp=5000,final_radius=2/solution.json" && mkdir "$s/points/isp=5000,final_radius=2/solution.json"
rm -r "$s/points/isp=5000,final_radius=2.1" && echo "not a folder" >"$s/points/isp=5000,final_radius=2.1"
check folder-record 0 "sweep: skipped 1 of 4 points" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$s"
[ -f "$s/points/isp=5200,final_radius=2/result.json" ] && [ -f "$s/points/isp=5000,final_radius=2/solution.json" ] &&
  [ -f "$s/points/isp=5000,final_radius=2.1/solution.json" ] && pass ||
  fail "a point whose result.json or solution.json was a folder (or whose folder was a file) was not solved again"
cp "$s/sweep.json" "$work/sweep.json.good"
echo "garbage" >>"$s/sweep.json"
check sweep-json-trailing-text 2 "is not a lobatto-sweep/1 file" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$s"
cp "$work/sweep.json.good" "$s/sweep.json"
o=$work/other-options
cp -r "$s" "$o"
rm "$o/sweep.json"
# (Hermite-Simpson on the grid's 10,8 segments is too coarse for the lunar case: a point's solve
# then turns on round-off.)
check other-options 0 "sweep: 4/4 done" -- "$LOBATTO" sweep "${grid[@]}" --transcription hermite-simpson \
  --segments 40,30 --jobs 2 --out "$o"
grep -q "skipped" "$work/err" && fail "a sweep of other options adopted the records" || pass
[ "$(column "$o/sweep.csv" status | grep -c optimal)" -eq 4 ] && pass || { fail "other options:"; cat "$o/sweep.csv"; }

# --- another sweep in the same folder is refused --------------------------------------------
check other-sweep 2 "holds another sweep (segments is" -- \
  "$LOBATTO" sweep lunar-transfer --grid isp=5000 --grid final_radius=2 --out "$s"
flock "$s/.sweep.lock" sleep 30 >/dev/null 2>&1 &
locker=$!
wait_for "! flock -n $s/.sweep.lock true" || fail "locked: the lock was not taken"
check locked 2 "another sweep is running in" -- "$LOBATTO" sweep "${grid[@]}" --out "$s"
pkill -P "$locker"  # the sleep holding the lock, then flock
kill "$locker" 2>/dev/null
wait "$locker" 2>/dev/null

# --- kill -9 the sweep in the middle; the rerun does the rest -------------------------------
k=$work/killed
"$LOBATTO" sweep "${grid[@]}" --jobs 1 --out "$k" >"$work/k.out" 2>"$work/k.err" &
bg=$!
wait_for "[ \$(ls $k/points/*/result.json 2>/dev/null | wc -l) -ge 1 ]" || fail "killed: no point finished"
kill -KILL "$bg"
wait "$bg" 2>/dev/null
bg=""
done_at_kill=$(ls "$k"/points/*/result.json 2>/dev/null | wc -l)
sleep 1  # the point in flight dies with its parent (PR_SET_PDEATHSIG): no record appears later
[ "$(ls "$k"/points/*/result.json 2>/dev/null | wc -l)" -eq "$done_at_kill" ] && pass ||
  fail "a point process outlived its killed sweep"
[ "$done_at_kill" -lt 4 ] && pass || fail "killed: every point had finished before the kill (test proves nothing)"
check resumed 0 "sweep: skipped $done_at_kill of 4 points" -- "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$k"
[ "$(column "$k/sweep.csv" status | grep -c optimal)" -eq 4 ] && pass || { fail "resumed:"; cat "$k/sweep.csv"; }

# --- a point process killed by a signal is a crashed row; the sweep goes on -----------------
# One slow point (a fine mesh) and one quick one; the slow point's process is killed.
slow=(lunar-transfer --grid final_radius=2 --grid isp=5000 --segments 240,180 --no-verify)  # about 4 s a point
c=$work/crashed
"$LOBATTO" sweep "${slow[@]}" --out "$c" >"$work/c.out" 2>"$work/c.err" &
bg=$!
wait_for "pgrep -P $bg >/dev/null" || fail "crash: no point process appeared"
sleep 0.5
pkill -KILL -P "$bg"
wait "$bg"
got=$?
bg=""
[ "$got" -eq 1 ] && pass || { fail "crash: exit $got, expected 1"; cat "$work/c.err"; }
[ "$(column "$c/sweep.csv" status)" = crashed ] && grep -q "killed by signal 9" "$c/sweep.csv" && pass ||
  { fail "crash: no crashed row"; cat "$c/sweep.csv"; }
grep -q "1/1 done, 1 failed" "$work/c.err" && pass || { fail "crash: progress"; cat "$work/c.err"; }

# --- Ctrl-C: the running point writes its last iterate as interrupted -----------------------
i=$work/interrupted
"$LOBATTO" sweep "${slow[@]}" --out "$i" >"$work/i.out" 2>"$work/i.err" &
bg=$!
wait_for "pgrep -P $bg >/dev/null" || fail "interrupt: no point process appeared"
sleep 1
kill -INT "$bg"
wait "$bg"
got=$?
bg=""
[ "$got" -eq 1 ] && pass || { fail "interrupt: exit $got, expected 1"; cat "$work/i.err"; }
[ "$(column "$i/sweep.csv" status)" = interrupted ] &&
  grep -q '"status": "interrupted"' "$i/points/final_radius=2,isp=5000/solution.json" && pass ||
  { fail "interrupt: no interrupted row"; cat "$i/sweep.csv"; }
# An interrupted point is counted as not done, not as failed (issue 26, item 8).
grep -q "1 points: 0 converged, 0 not converged, 1 not done (interrupted)" "$work/i.out" && pass ||
  { fail "interrupt: the summary counts the interrupted point as failed:"; cat "$work/i.out"; }

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
