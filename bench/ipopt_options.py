#!/usr/bin/env python3
"""Ipopt's options on the problems where its own time is the floor (docs/solvers.md, "Ipopt's
options"): each variant of options is solved --repeat times, the variants alternating in a
rotated order so that the machine's drift falls on all of them alike. The table gives, per case
and variant, the median iterations, solve seconds (solution.json solve_seconds), Ipopt's
factorisation and back-solve CPU seconds (solve_time), the objective and the ratio of the solve
seconds to the default's. "default" is what `lobatto solve` runs: lobatto's options and the
problem's own (orbit raising: mumps_scaling=0).

    python3 bench/ipopt_options.py [--lobatto build/lobatto] [--repeat 5] [--out docs/bench/ipopt-options.md]"""
import os
import statistics
import tempfile

from bench_tables import LUNAR_A, ORBIT_RAISING_GL7_100, alternating, arguments, emit, solve_record

CASES = [LUNAR_A, ORBIT_RAISING_GL7_100]
VARIANTS = [
    ("default", []),
    ("mu_strategy=adaptive", ["mu_strategy=adaptive"]),
    ("nlp_scaling_method=none", ["nlp_scaling_method=none"]),
    ("mumps_pivot_order=0 (AMD)", ["mumps_pivot_order=0"]),
    ("mumps_pivot_order=5 (METIS)", ["mumps_pivot_order=5"]),
    ("mumps_pivot_order=6 (QAMD)", ["mumps_pivot_order=6"]),
    ("mumps_pivtol=1e-8", ["mumps_pivtol=1e-8"]),
    ("mumps_scaling=0", ["mumps_scaling=0"]),
    ("mumps_scaling=77 (MUMPS's default)", ["mumps_scaling=77"]),
    ("constr_mult_init_max=0", ["constr_mult_init_max=0"]),
    ("bound_push=bound_frac=1e-4", ["bound_push=1e-4", "bound_frac=1e-4"]),
    ("fixed_variable_treatment=relax_bounds", ["fixed_variable_treatment=relax_bounds"]),
]


def main():
    ap = arguments(__doc__)
    ap.add_argument("--variant", action="append", default=[],
                    help="LABEL=KEY=VALUE[,KEY=VALUE...]: run these variants (and the default) instead")
    a = ap.parse_args()
    if a.variant:
        VARIANTS[:] = [VARIANTS[0]] + [(v.split("=", 1)[0], v.split("=", 1)[1].split(",")) for v in a.variant]
    work = tempfile.mkdtemp(prefix="lobatto-ipopt-")
    lines = ["Median of %d alternating runs of each variant (`python3 bench/ipopt_options.py`); "
             "factorisation (everything of Ipopt's linear solves but the back solves) and back solves are "
             "Ipopt's CPU seconds; \"default\" includes the problem's own options (orbit raising: "
             "mumps_scaling=0):" % a.repeat, "",
             "| case | options | status | iterations | solve s | factorisation s | back solves s | evaluations s | "
             "objective | solve s / default |", "|---|---|---|---|---|---|---|---|---|---|"]
    for label, args in CASES:
        results = alternating(VARIANTS, a.repeat,
                              lambda v: solve_record(a.lobatto, args, v[1], os.path.join(work, "p")))
        base = statistics.median(x["seconds"] for x in results["default"])
        for v, _ in VARIANTS:
            m = {k: statistics.median(x[k] for x in results[v])
                 for k in ("seconds", "factorization", "backsolve", "evaluation")}
            its = sorted({x["iterations"] for x in results[v]})
            obj = sorted({"%.8f" % x["objective"] for x in results[v]})
            status = "/".join(sorted({x["status"] for x in results[v]}))
            lines.append("| %s | %s | %s | %s | %.3f | %.3f | %.3f | %.3f | %s | %.2f |" % (
                label, v, status, "/".join(map(str, its)), m["seconds"], m["factorization"], m["backsolve"],
                m["evaluation"], "/".join(obj), m["seconds"] / base))
            print(lines[-1], flush=True)
    emit(lines, a.out)


if __name__ == "__main__":
    main()
