#!/usr/bin/env python3
"""The KKT matrix's structure (docs/solvers.md, "The KKT matrix's structure"): the same problem
through variants of a transcription that change only the matrix Ipopt factorises. The variants are
registered in build/lobatto-kkt-study (bench/kkt_study.cpp):

  -exact             the exact pattern of each segment's Hessian block instead of a dense block
  -dense             (radau) dense Hessian blocks instead of its exact pattern
  -separated         the collocation points' states as variables, with interpolation defects
  -separated-exact   the same with the exact Hessian pattern
  -reversed          the NLP's variables and rows numbered in reverse
  -shuffled          the NLP's variables and rows in a fixed random order

Each case's variants are solved --repeat times, alternating in a rotated order. The table gives
the NLP's size, median iterations, solve seconds, Ipopt's factorisation and back-solve CPU
seconds (and the factorisation per iteration), the objective and the ratio of the solve seconds to
the case's first row (the library's own transcription). The last case measures what the phase
times' columns, which couple every segment, cost the factorisation: the same problem with its
final time fixed (so not a variable) and free.

    python3 bench/kkt_structure.py [--lobatto build/lobatto-kkt-study] [--repeat 5] [--out docs/bench/kkt-structure.md]"""
import json
import os
import statistics
import tempfile

from bench_tables import alternating, arguments, emit, solve_record

GL7 = ["gauss-lobatto-7-exact", "gauss-lobatto-7-separated", "gauss-lobatto-7-separated-exact",
       "gauss-lobatto-7-reversed", "gauss-lobatto-7-shuffled"]
LUNAR = ["lunar-transfer", "--case", "A"]
ORBIT = ["orbit-raising", "--segments", "100"]


def transcriptions(args, base, variants):
    return [(t, args + ["--transcription", t]) for t in [base] + variants]


# The time column: orbit raising from its problem file (python/examples), once with tf fixed at
# 3.32 (Ipopt takes it out of the NLP) and once free in [3, 3.32] (maximising r(tf) puts it on its
# upper bound: the same optimum, with a column that couples every segment).
ORBIT_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python", "examples",
                          "orbit_raising.lobatto.json")


def time_column(work):
    with open(ORBIT_FILE) as f:
        problem = json.load(f)
    free = os.path.join(work, "free-tf.lobatto.json")
    problem["phases"][0]["final_time"]["lower"] = 3.0
    with open(free, "w") as f:
        json.dump(problem, f)
    mesh = ["--transcription", "gauss-lobatto-7", "--segments", "100"]
    return [("tf fixed (no time column)", [ORBIT_FILE] + mesh), ("tf free, on its bound", [free] + mesh)]


def cases(work):
    return [
        ("lunar case A", transcriptions(LUNAR, "gauss-lobatto-7", GL7)),
        ("lunar case A, Radau's default mesh",
         transcriptions(LUNAR + ["--segments", "30:9,20:9"], "radau", ["radau-dense"])),
        ("orbit raising, 100 segments", transcriptions(ORBIT, "gauss-lobatto-7", GL7)),
        ("orbit raising, 100 segments", transcriptions(ORBIT, "hermite-simpson",
                                                       ["hermite-simpson-separated", "hermite-simpson-separated-exact"])),
        ("orbit raising, 100 segments", transcriptions(ORBIT, "trapezoid", ["trapezoid-exact"])),
        ("orbit raising, 100 segments", transcriptions(ORBIT, "radau", ["radau-dense"])),
        ("orbit raising from its problem file, GL7, 100 segments", time_column(work)),
    ]


def main():
    ap = arguments(__doc__)
    ap.set_defaults(lobatto="build/lobatto-kkt-study")
    ap.add_argument("--only", help="only the cases whose transcription or label contains this")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="lobatto-kkt-")
    lines = ["Median of %d alternating runs of each variant (`python3 bench/kkt_structure.py`); factorisation "
             "(everything of Ipopt's linear solves but the back solves) and back solves are Ipopt's CPU seconds:"
             % a.repeat, "",
             "| case | variant | variables / rows | Jacobian / Hessian non-zeros | status | iterations | "
             "solve s | factorisation s | factorisation ms / iteration | back solves s | objective | solve s / first |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, variants in cases(work):
        if a.only and not any(a.only in label + " " + v for v, _ in variants):
            continue
        results = alternating(variants, a.repeat, lambda v: solve_record(a.lobatto, v[1], [], os.path.join(work, "p")))
        first = statistics.median(x["seconds"] for x in results[variants[0][0]])
        for v, _ in variants:
            m = {k: statistics.median(x[k] for x in results[v]) for k in ("seconds", "factorization", "backsolve")}
            n = results[v][0]["nlp"]
            its = sorted({x["iterations"] for x in results[v]})
            obj = sorted({"%.8f" % x["objective"] for x in results[v]})
            status = "/".join(sorted({x["status"] for x in results[v]}))
            lines.append("| %s | %s | %d / %d | %d / %d | %s | %s | %.3f | %.3f | %.2f | %.3f | %s | %.2f |" % (
                label, v, n["variables"], n["constraints"], n["jacobian_nonzeros"], n["hessian_nonzeros"], status,
                "/".join(map(str, its)), m["seconds"], m["factorization"],
                1000 * m["factorization"] / statistics.median(x["iterations"] for x in results[v]), m["backsolve"],
                "/".join(obj), m["seconds"] / first))
            print(lines[-1], flush=True)
    emit(lines, a.out)


if __name__ == "__main__":
    main()
