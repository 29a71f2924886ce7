#!/usr/bin/env python3
"""Compares two builds of lobatto on one bench measurement, alternating them round by round so
that the machine's slow and fast phases fall on both alike, and reports each build's median time,
its per-segment Jacobian and Hessian times, and the ratio of the medians (B over A).

usage: bench/alternate_builds.py BUILD_A BUILD_B [--rounds N] [-- BENCH_ARGS...]
  BUILD_A, BUILD_B   build folders holding a lobatto executable (e.g. a worktree's build/)
  --rounds N         rounds, each one `lobatto bench --repeat 3` of A then of B (default 10)
  BENCH_ARGS         the measurement (default: lunar case A, gauss-lobatto-7, Ipopt, one thread)
"""
import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile

DEFAULT = ["--problems", "lunar-transfer", "--case", "A", "--transcriptions", "gauss-lobatto-7",
           "--solvers", "ipopt", "--threads", "1"]


def run(build, bench_args, out):
    exe = os.path.join(build, "lobatto")
    subprocess.run([exe, "bench", *bench_args, "--repeat", "3", "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "bench.csv")) as f:
        row = next(csv.DictReader(f))
    return float(row["median_s"]), float(row["jacobian_us_per_segment"]), float(row["hessian_us_per_segment"]), row


def main():
    argv = sys.argv[1:]
    bench_args = DEFAULT
    if "--" in argv:
        i = argv.index("--")
        argv, bench_args = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("build_a")
    p.add_argument("build_b")
    p.add_argument("--rounds", type=int, default=10)
    a = p.parse_args(argv)
    for b in (a.build_a, a.build_b):
        if not os.access(os.path.join(b, "lobatto"), os.X_OK):
            print(f"alternate_builds: no lobatto executable in {b}", file=sys.stderr)
            return 2
    if a.rounds < 1:
        print("alternate_builds: --rounds must be at least 1", file=sys.stderr)
        return 2
    results = {a.build_a: [], a.build_b: []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.rounds):
            for b in (a.build_a, a.build_b):
                median, jac, hess, row = run(b, bench_args, os.path.join(tmp, str(r) + os.path.basename(b)))
                results[b].append((median, jac, hess, row["status"], row["iterations"], row["objective"]))
    print(f"{a.rounds} alternating rounds of `lobatto bench {' '.join(bench_args)} --repeat 3`")
    print("| build | median s | min s | max s | Jacobian us/seg | Hessian us/seg | status | iterations | objective |")
    print("|---|---|---|---|---|---|---|---|---|")
    med = {}
    for b, rs in results.items():
        t = [x[0] for x in rs]
        med[b] = statistics.median(t)
        print(f"| {b} | {med[b]:.4f} | {min(t):.4f} | {max(t):.4f} | {statistics.median(x[1] for x in rs):.2f} | "
              f"{statistics.median(x[2] for x in rs):.2f} | {rs[0][3]} | {rs[0][4]} | {rs[0][5]} |")
    print(f"ratio of medians (B / A): {med[a.build_b] / med[a.build_a]:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
