#!/usr/bin/env python3
"""Compares two builds of lobatto on one bench measurement, alternating them round by round so
that the machine's slow and fast phases fall on both alike, and reports for every row of the bench
table (problem, case, transcription, back end) each build's median time, its per-segment Jacobian
and Hessian times, and the ratio of the medians (B over A); with several rows, also how many are
faster or slower than 5% and the median of the ratios.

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
    """One `lobatto bench` of the build: its rows by (problem, case, transcription, solver)."""
    exe = os.path.join(build, "lobatto")
    subprocess.run([exe, "bench", *bench_args, "--repeat", "3", "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "bench.csv")) as f:
        return {(r["problem"], r["case"], r["transcription"], r["solver"]): r for r in csv.DictReader(f)}


def median_of(rows, key):
    values = [float(r[key]) for r in rows if r[key] != ""]
    return statistics.median(values) if values else float("nan")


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
            for i, b in enumerate((a.build_a, a.build_b)):
                results[b].append(run(b, bench_args, os.path.join(tmp, "%d-%d" % (r, i))))
    print(f"{a.rounds} alternating rounds of `lobatto bench {' '.join(bench_args)} --repeat 3`")
    print("| problem | transcription | build | median s | min s | max s | Jacobian us/seg | Hessian us/seg | "
          "status | iterations | objective | B / A |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    ratios = []
    for key in results[a.build_a][0]:
        med = {}
        for b in (a.build_a, a.build_b):
            rows = [round_rows[key] for round_rows in results[b] if key in round_rows]
            t = [float(x["median_s"]) for x in rows if x["median_s"] != ""]
            med[b] = statistics.median(t) if t else float("nan")
            ratio = med[b] / med[a.build_a] if b == a.build_b and med[a.build_a] > 0 else float("nan")
            name = key[0] + (" " + key[1] if key[1] else "")
            print(f"| {name} | {key[2]} | {b} | {med[b]:.4f} | {min(t, default=float('nan')):.4f} | "
                  f"{max(t, default=float('nan')):.4f} | {median_of(rows, 'jacobian_us_per_segment'):.2f} | "
                  f"{median_of(rows, 'hessian_us_per_segment'):.2f} | {rows[0]['status']} | {rows[0]['iterations']} | "
                  f"{rows[0]['objective']} | {'' if b == a.build_a else f'{ratio:.3f}'} |")
        ratios.append(med[a.build_b] / med[a.build_a])
    if len(ratios) == 1:
        print(f"ratio of medians (B / A): {ratios[0]:.3f}")
    else:
        print(f"{len(ratios)} rows: B faster by more than 5% on {sum(r < 0.95 for r in ratios)}, slower by more "
              f"than 5% on {sum(r > 1.05 for r in ratios)}; median ratio {statistics.median(ratios):.3f}, "
              f"largest {max(ratios):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
