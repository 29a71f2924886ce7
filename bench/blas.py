#!/usr/bin/env python3
"""The BLAS under MUMPS (docs/solvers.md, "The BLAS"): each case solved on the system's BLAS
(libblas.so.3 and liblapack.so.3 as Debian's alternatives choose them: OpenBLAS once
scripts/install-deps.sh has run), on ATLAS and on the reference BLAS and LAPACK, picked for one
process by LD_LIBRARY_PATH. The variants alternate in a rotated order --repeat times; the table
gives the median iterations, solve seconds and Ipopt's factorisation CPU seconds (of the last solve:
a refined case's last pass), the iterations of every pass, the whole command's wall seconds and
the ratio of those to the system BLAS's.

    python3 bench/blas.py [--lobatto build/lobatto] [--repeat 5] [--out docs/bench/blas.md]"""
import os
import statistics
import tempfile

from bench_tables import LUNAR_A, ORBIT_RAISING_GL7_100, HARD_LUNAR_POINT, alternating, arguments, emit, solve_record

LIB = "/usr/lib/x86_64-linux-gnu"
CASES = [LUNAR_A, ORBIT_RAISING_GL7_100, HARD_LUNAR_POINT]
VARIANTS = [
    ("system (%s)" % os.path.basename(os.path.dirname(os.path.realpath(LIB + "/libblas.so.3"))), {}),
    ("ATLAS", {"LD_LIBRARY_PATH": LIB + "/atlas"}),
    ("reference", {"LD_LIBRARY_PATH": LIB + "/blas:" + LIB + "/lapack"}),
]


def main():
    ap = arguments(__doc__)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="lobatto-blas-")
    lines = ["Median of %d alternating runs of each (`python3 bench/blas.py`); factorisation is Ipopt's CPU seconds "
             "in its linear solves but the back solves:" % a.repeat, "",
             "| case | BLAS | iterations | solve s | factorisation s | iterations, every pass | command s | objective | "
             "command s / system |", "|---|---|---|---|---|---|---|---|---|"]
    for label, args in CASES:
        results = alternating(VARIANTS, a.repeat,
                              lambda v: solve_record(a.lobatto, args, [], os.path.join(work, "p"), v[1]))
        base = statistics.median(x["wall"] for x in results[VARIANTS[0][0]])
        for v, _ in VARIANTS:
            m = {k: statistics.median(x[k] for x in results[v]) for k in ("seconds", "factorization", "wall")}
            its = sorted({x["iterations"] for x in results[v]})
            every = sorted({x["all_iterations"] for x in results[v]})
            obj = sorted({"%.8f" % x["objective"] for x in results[v]})
            lines.append("| %s | %s | %s | %.3f | %.3f | %s | %.3f | %s | %.2f |" % (
                label, v, "/".join(map(str, its)), m["seconds"], m["factorization"], "/".join(map(str, every)),
                m["wall"], "/".join(obj), m["wall"] / base))
            print(lines[-1], flush=True)
    emit(lines, a.out)


if __name__ == "__main__":
    main()
