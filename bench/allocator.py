#!/usr/bin/env python3
"""The allocator's effect on solve time (docs/solvers.md, "The allocator"): each case solved with
the allocator as lobatto sets it (freed memory kept for reuse) and with glibc's defaults
(LOBATTO_KEEP_MALLOC_DEFAULTS=1), the two alternating in a rotated order --repeat times. The
table gives the medians of the whole command's wall, user and system seconds and of the solve's
own seconds (solution.json solve_seconds), and the ratio of the wall medians.

    python3 bench/allocator.py [--lobatto build/lobatto] [--repeat 5] [--out docs/bench/allocator.md]"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from bench_tables import LUNAR_A, ORBIT_RAISING_GL7_100, HARD_LUNAR_POINT, alternating, arguments, emit

CASES = [LUNAR_A, ORBIT_RAISING_GL7_100, HARD_LUNAR_POINT]
VARIANTS = [("kept for reuse", {}), ("glibc defaults", {"LOBATTO_KEEP_MALLOC_DEFAULTS": "1"})]


def run(lobatto, args, env_extra, out):
    env = dict(os.environ)
    env.pop("LOBATTO_KEEP_MALLOC_DEFAULTS", None)
    env.update(env_extra)
    cmd = [lobatto, "solve"] + args + ["--quiet", "--force", "--no-verify", "--out", out]
    start = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):
        sys.exit("failed (%d): %s\n%s" % (code, " ".join(cmd), p.stderr.read()[-2000:]))
    with open(os.path.join(out, "solution.json")) as f:
        s = json.load(f)
    return {"wall": wall, "user": usage.ru_utime, "sys": usage.ru_stime, "solve": s["solve_seconds"],
            "iterations": s["iterations"], "objective": s["objective"], "status": s["status"]}


def main():
    ap = arguments(__doc__)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="lobatto-alloc-")
    lines = ["Median of %d alternating runs of each (`python3 bench/allocator.py`):" % a.repeat, "",
             "| case | allocator | wall s | user s | system s | solve s | iterations | objective | wall / glibc defaults |",
             "|---|---|---|---|---|---|---|---|---|"]
    for label, args in CASES:
        results = alternating(VARIANTS, a.repeat, lambda v: run(a.lobatto, args, v[1], os.path.join(work, "p")))
        base = statistics.median(x["wall"] for x in results["glibc defaults"])
        for v, _ in VARIANTS:
            m = {k: statistics.median(x[k] for x in results[v]) for k in ("wall", "user", "sys", "solve")}
            its = sorted({x["iterations"] for x in results[v]})
            obj = sorted({"%.8f" % x["objective"] for x in results[v]})
            lines.append("| %s | %s | %.2f | %.2f | %.2f | %.2f | %s | %s | %.2f |" % (
                label, v, m["wall"], m["user"], m["sys"], m["solve"], "/".join(map(str, its)), "/".join(obj),
                m["wall"] / base))
        print("\n".join(lines[-2:]), flush=True)
    emit(lines, a.out)


if __name__ == "__main__":
    main()
