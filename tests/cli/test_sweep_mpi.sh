#!/usr/bin/env bash
# `mpirun -np 3 lobatto sweep` (rank 0 hands out points, two worker ranks solve them) gives the
# same rows as the local run: same ids, statuses and objectives (to 1e-6, whatever the warm
# starts); a rerun under mpirun skips every point; --jobs is refused under mpirun; a worker
# whose point process is killed reports it as `crashed` and carries on.
#
# usage: test_sweep_mpi.sh LOBATTO MPIEXEC
set -u
LOBATTO=$1
MPIEXEC=$2
work=$(mktemp -d)
bg=""
trap '[ -n "$bg" ] && kill -KILL $bg 2>/dev/null; rm -rf "$work"' EXIT
failures=0
passes=0
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
# Root in a container, and more ranks than cores on a small machine.
mpi=("$MPIEXEC" --allow-run-as-root --oversubscribe)

grid=(brachistochrone --grid g=9:10:6 --transcription hermite-simpson --segments 20)
"$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$work/local" >"$work/out" 2>"$work/err" && pass ||
  { fail "local sweep"; cat "$work/err"; }
start=$(date +%s%N)
"${mpi[@]}" -np 3 "$LOBATTO" sweep "${grid[@]}" --out "$work/mpi" >"$work/out" 2>"$work/err" && pass ||
  { fail "mpirun sweep"; cat "$work/err"; }
echo "mpirun -np 3: $((($(date +%s%N) - start) / 1000000)) ms for 6 points"
grep -q "sweep: 6/6 done, 0 failed" "$work/err" && pass || { fail "mpi progress"; cat "$work/err"; }
python3 - "$work/local/sweep.csv" "$work/mpi/sweep.csv" <<'PY' && pass || fail "rows differ"
import csv, sys
a, b = ([r for r in csv.DictReader(open(p))] for p in sys.argv[1:])
assert [r["id"] for r in a] == [r["id"] for r in b], ([r["id"] for r in a], [r["id"] for r in b])
for x, y in zip(a, b):
    assert x["status"] == y["status"] == "optimal", (x["id"], x["status"], y["status"])
    assert abs(float(x["objective"]) - float(y["objective"])) <= 1e-6, (x["id"], x["objective"], y["objective"])
assert any(r["start"].startswith("neighbour:") for r in b), "no warm start under MPI"
PY
[ "$(ls "$work"/mpi/points/*/solution.json | wc -l)" -eq 6 ] && pass || fail "mpi: solution.json files missing"

cp "$work/mpi/sweep.csv" "$work/first.csv"
"${mpi[@]}" -np 3 "$LOBATTO" sweep "${grid[@]}" --out "$work/mpi" >"$work/out" 2>"$work/err" && pass ||
  { fail "mpirun rerun"; cat "$work/err"; }
grep -q "sweep: skipped 6 of 6 points" "$work/err" && cmp -s "$work/first.csv" "$work/mpi/sweep.csv" && pass ||
  { fail "mpi rerun did not skip, or changed the CSV"; cat "$work/err"; }

"${mpi[@]}" -np 2 "$LOBATTO" sweep "${grid[@]}" --jobs 2 --out "$work/jobs" >"$work/out" 2>"$work/err"
[ $? -ne 0 ] && grep -q "\-\-jobs is for one machine" "$work/err" && [ ! -e "$work/jobs" ] && pass ||
  { fail "--jobs under mpirun was not refused"; cat "$work/err"; }
[ "$(grep -c "\-\-jobs is for one machine" "$work/err")" -eq 1 ] && pass ||
  { fail "the bad-input message was printed by more than one rank"; cat "$work/err"; }

# One worker rank, two slow points: each point process is killed as it appears; the worker
# survives both and the job ends with two crashed rows (exit 1).
slow=(lunar-transfer --grid isp=5000,5001 --segments 80,60 --no-verify)
"${mpi[@]}" -np 2 "$LOBATTO" sweep "${slow[@]}" --out "$work/crash" >"$work/out" 2>"$work/err" &
bg=$!
for _ in $(seq 600); do
  kill -0 "$bg" 2>/dev/null || break
  for rank in $(pgrep -P "$bg"); do pkill -KILL -P "$rank"; done
  sleep 0.1
done
wait "$bg"
got=$?
bg=""
[ "$got" -eq 1 ] && pass || { fail "crash under mpirun: exit $got, expected 1"; cat "$work/err"; }
[ "$(grep -c "killed by signal 9" "$work/crash/sweep.csv" 2>/dev/null)" -eq 2 ] && pass ||
  { fail "crash under mpirun: expected two crashed rows"; cat "$work/crash/sweep.csv" "$work/err"; }

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
