#!/usr/bin/env python3
"""Warm starts against cold solves (docs/warm-starts.md): the lunar transfer (case A) at a
neighbouring design point from the default one's solution, cold, from its states and controls
(--guess) and with its multipliers (--warm-start); and refinement runs whose passes start with the
multipliers and without them (--no-warm-start); and the trapezoid's refinement of the classic
problems (whether it meets its tolerance within the pass limit). Each variant is run --repeat times, the variants
alternating in a rotated order, so that the machine's drift falls on all of them alike; the table
gives the median iterations and wall seconds (the solve's own, solution.json solve_seconds) and
the ratios to the cold solve.

    python3 bench/warm_starts.py [--lobatto build/lobatto] [--repeat 5] [--out docs/bench/warm-starts.md]"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

from bench_tables import arguments, emit, rotated


def run(lobatto, args, out):
    cmd = [lobatto, "solve"] + args + ["--quiet", "--force", "--out", out]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in (0, 1):  # 1: not converged, written with --force (its status is in the table)
        sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr[-2000:]))
    with open(os.path.join(out, "solution.json")) as f:
        return json.load(f)


def refine_seconds(s):
    return sum(p["seconds"] for p in s["refinement"]["passes"])


def main():
    ap = arguments(__doc__)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="lobatto-warm-")
    base = os.path.join(work, "base")
    lunar = ["lunar-transfer", "--case", "A"]
    default = run(a.lobatto, lunar, base)
    start = os.path.join(base, "solution.json")
    lines = ["Lunar transfer (case A, GL7, default mesh) from the default point's solution (TOF %.8f d), "
             "median of %d alternating runs:" % (default["objective"], a.repeat), "",
             "| point | start | iterations | seconds | iterations / cold | seconds / cold | TOF (d) |",
             "|---|---|---|---|---|---|---|"]
    for label, setting in (("Isp 5000 -> 5200 s", "isp=5200"), ("final radius 2 -> 2.1 R_M", "final_radius=2.1"),
                           ("final radius 2 -> 2.2 R_M", "final_radius=2.2")):
        variants = [("cold", []), ("--guess", ["--guess", start]), ("--warm-start", ["--warm-start", start])]
        results = {v: [] for v, _ in variants}
        for r in range(a.repeat):
            for v, extra in rotated(variants, r):
                results[v].append(run(a.lobatto, lunar + ["--set", setting] + extra, os.path.join(work, "p")))
        cold_it = statistics.median(s["iterations"] for s in results["cold"])
        cold_t = statistics.median(s["solve_seconds"] for s in results["cold"])
        for v, _ in variants:
            it = statistics.median(s["iterations"] for s in results[v])
            t = statistics.median(s["solve_seconds"] for s in results[v])
            tof = {round(s["objective"], 8) for s in results[v]}
            lines.append("| %s | %s | %g | %.3f | %.2f | %.2f | %s |" % (label, v, it, t, it / cold_it, t / cold_t,
                                                                        ", ".join("%.8f" % x for x in sorted(tof))))
    lines += ["", "Refinement, passes with the previous pass's multipliers (default) and without "
              "(--no-warm-start), median of %d alternating runs:" % a.repeat, "",
              "| problem | passes start | passes | iterations per pass | seconds (all passes) | objective | status |",
              "|---|---|---|---|---|---|---|"]
    for label, args in (("lunar case A, GL7, --refine 1e-6", lunar + ["--refine", "1e-6"]),
                        ("orbit raising, trapezoid, 20 segments, --refine 1e-7",
                         ["orbit-raising", "--transcription", "trapezoid", "--segments", "20", "--refine", "1e-7"]),
                        ("Van der Pol, trapezoid, 20 segments, --refine 1e-8",
                         ["van-der-pol", "--transcription", "trapezoid", "--segments", "20", "--refine", "1e-8"])):
        variants = [("multipliers", []), ("states only", ["--no-warm-start"])]
        results = {v: [] for v, _ in variants}
        for r in range(a.repeat):
            for v, extra in rotated(variants, r):
                results[v].append(run(a.lobatto, args + extra, os.path.join(work, "r")))
        for v, _ in variants:
            s = results[v][0]  # the iterations are the same in every run; the times are not
            per_pass = [p["iterations"] for p in s["refinement"]["passes"]]
            t = statistics.median(refine_seconds(x) for x in results[v])
            lines.append("| %s | %s | %d | %s | %.3f | %.10g | %s |" % (label, v, len(per_pass), " ".join(map(str, per_pass)),
                                                                       t, s["objective"], s["status"]))
    lines += ["", "Trapezoid refinement of the classic problems (one run each): from each problem's default mesh "
              "to 1e-6, and from 20 segments to 1e-8, at most 6 re-solves:", "",
              "| problem | from | tolerance | status | passes | segments per pass | iterations per pass | objective |",
              "|---|---|---|---|---|---|---|---|"]
    for problem in ("brachistochrone", "orbit-raising", "hypersensitive-nonlinear", "bryson-denham", "van-der-pol",
                    "cart-pole", "free-flying-robot", "goddard-cops", "catmix", "hang-glider"):
        for mesh, tol in ((None, "1e-6"), ("20", "1e-8")):
            args = [problem, "--transcription", "trapezoid", "--refine", tol] + (["--segments", mesh] if mesh else [])
            s = run(a.lobatto, args, os.path.join(work, "t"))
            passes = s["refinement"]["passes"]
            lines.append("| %s | %s | %s | %s | %d | %s | %s | %.10g |" % (
                problem, mesh or "default", tol, s["status"], len(passes),
                " ".join(str(sum(p["segments"])) for p in passes), " ".join(str(p["iterations"]) for p in passes),
                s["objective"]))
    emit(lines, a.out)


if __name__ == "__main__":
    main()
