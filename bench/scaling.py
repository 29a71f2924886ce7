#!/usr/bin/env python3
"""Scaling and the iteration counts (docs/solvers.md, "Scaling"): every problem of `lobatto list`
(lunar-transfer as case A) on every transcription, solved with lobatto's automatic scaling (from
the guess and the bounds, docs/scaling-and-diagnostics.md) on or off and Ipopt's own
gradient-based scaling on or off, the four variants alternating in a rotated order, --repeat
times. Ipopt's tolerance applies to the problem it sees, the scaled one, so the table also gives
the largest violation of the unscaled problem at the end (solution.json max_violation).

Every solve is capped at 30 s of CPU (max_cpu_time; an unscaled solve can run much longer), and
is run once by default: the iterations do not change from run to run, and the seconds of one run
say only differences beyond about 10%.

The first table has a row per problem and transcription (iterations, median solve seconds and
that violation per variant); the second sums them up per variant: solves that did not end
optimal, total iterations, the median of the iterations' and the seconds' ratios to the default.

    python3 bench/scaling.py [--lobatto build/lobatto] [--repeat 1] [--out docs/bench/scaling.md]"""
import os
import statistics
import subprocess
import tempfile

from bench_tables import alternating, arguments, emit, solve_record

VARIANTS = [
    ("default (lobatto auto, Ipopt gradient-based)", [], []),
    ("lobatto auto only", [], ["nlp_scaling_method=none"]),
    ("Ipopt gradient-based only", ["--scaling", "none"], []),
    ("none", ["--scaling", "none"], ["nlp_scaling_method=none"]),
]
CAP = ["max_cpu_time=30"]
TRANSCRIPTIONS = ["trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau"]


def problems(lobatto):
    out = subprocess.run([lobatto, "list"], check=True, capture_output=True, text=True).stdout.splitlines()
    names, listing = [], False
    for line in out:
        if not line.startswith(" "):
            listing = line.startswith("problems:")
        elif listing and not line.startswith("      "):
            names.append(line.split()[0])
    return [(n, ["--case", "A"] if n == "lunar-transfer" else []) for n in names]


def main():
    ap = arguments(__doc__)
    ap.set_defaults(repeat=1)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="lobatto-scaling-")
    labels = [v for v, _, _ in VARIANTS]
    lines = ["Medians of %d alternating runs (`python3 bench/scaling.py`), each capped at 30 s of CPU; per variant: iterations, solve seconds, "
             "the unscaled problem's largest violation at the end (status if not optimal):" % a.repeat, "",
             "| problem | transcription | " + " | ".join(labels) + " |", "|---|---|" + "---|" * len(labels)]
    summary = {v: {"not optimal": 0, "iterations": 0, "its ratio": [], "s ratio": []} for v in labels}
    for name, extra in problems(a.lobatto):
        for t in TRANSCRIPTIONS:
            args = [name] + extra + ["--transcription", t]
            runs = alternating(VARIANTS, a.repeat,
                               lambda v: solve_record(a.lobatto, args + v[1], v[2] + CAP, os.path.join(work, "p")))
            cells, base = [], None
            for v in labels:
                x = runs[v][-1]
                s = statistics.median(y["seconds"] for y in runs[v])
                base = base or (x["iterations"], s)
                status = "" if x["status"] == "optimal" else " " + x["status"]
                cells.append("%d, %.3f s, %.1e%s" % (x["iterations"], s, x["max_violation"], status))
                summary[v]["not optimal"] += x["status"] != "optimal"
                summary[v]["iterations"] += x["iterations"]
                if base[0] > 0 and base[1] > 0:
                    summary[v]["its ratio"].append(x["iterations"] / base[0])
                    summary[v]["s ratio"].append(s / base[1])
            lines.append("| %s | %s | %s |" % (name + (" A" if extra else ""), t, " | ".join(cells)))
            print(lines[-1], flush=True)
    lines += ["", "| variant | not optimal | iterations in all | median iterations / default | "
              "median seconds / default |", "|---|---|---|---|---|"]
    for v in labels:
        m = summary[v]
        lines.append("| %s | %d | %d | %.2f | %.2f |" % (v, m["not optimal"], m["iterations"],
                                                        statistics.median(m["its ratio"]),
                                                        statistics.median(m["s ratio"])))
    emit(lines, a.out)


if __name__ == "__main__":
    main()
