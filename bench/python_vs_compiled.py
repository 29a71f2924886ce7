#!/usr/bin/env python3
"""Problems built in Python against the same problems compiled in C++: whole-solve time on the same
mesh (Ipopt, gauss-lobatto-7, alternating runs in one session), the time from `python3 -c` to a
solved brachistochrone, and the derivative time per point of graph-evaluated against compiled
dynamics (lobatto bench's second table).

    PYTHONPATH=build/python python3 bench/python_vs_compiled.py [--rounds N] [--build build]

Solve time is the back end's wall time (solution.json's solve_seconds), so process start and
problem building are not in it; the start-to-solved figure is all of it."""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python", "examples"))

import lobatto as lo  # noqa: E402
import orbit_raising  # noqa: E402


def double_integrator_free_time():
    """The tutorial's problem exactly as docs/examples/double_integrator states it in C++ (free final
    time in the objective, no parameter), so that both sides are the same NLP."""
    L, vmax = 4.0, 1.0
    p = lo.Problem("double-integrator-free-time-py")
    move = p.phase("move")
    move.states([("x", -L, 2 * L), ("v", -2 * vmax, 2 * vmax)])
    move.controls([("u", -10, 10)])
    move.initial_time(0, 0)
    move.final_time(0.1, 100, L / vmax)
    move.initial([0, 0])
    move.final([L, 0])
    move.dynamics(lambda x, u, t: [x[1], u[0]])
    move.path("speed limit", lambda x, u, t: x[1], -vmax, vmax)
    move.integral_cost(lambda x, u, t: 0.5 * u[0] * u[0])
    move.segments(40)
    p.minimize(lo.final_time("move"))
    return p


def compiled_double_integrator(program, out):
    """The tutorial's own program (built in the tree from docs/examples/double_integrator)."""
    subprocess.run([program, "solve", "double-integrator", "--transcription", "gauss-lobatto-7", "--quiet",
                    "--no-verify", "--out", out], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "solution.json")) as f:
        j = json.load(f)
    return j["solve_seconds"], j["objective"], j["iterations"]


def solve_seconds(problem):
    s = lo.solve(problem, transcription="gauss-lobatto-7", quiet=True, verify=False)
    if not s.converged:
        raise SystemExit("not converged: %s" % s.message)
    return s.solve_seconds, s.objective, s.iterations


STARTUP = """
import lobatto as lo
p = lo.Problem("brachistochrone-startup")
ph = p.phase("descent")
ph.states([("x", 0, 10), ("y", 0, 10), ("v", 0, 100)])
ph.controls([("theta", 0, 3.141592653589793)])
ph.initial_time(0, 0); ph.final_time(0.5, 10, 2.0)
ph.initial([0, 10, 0]); ph.final([10, 5, None])
ph.dynamics(lambda x, u, t: [x[2] * lo.sin(u[0]), -x[2] * lo.cos(u[0]), 9.80665 * lo.cos(u[0])])
ph.segments(20)
p.minimize(lo.final_time("descent"))
s = lo.solve(p, quiet=True)
assert s.converged, s.status
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    args = ap.parse_args()
    tutorial = os.path.join(args.build, "examples", "double_integrator")
    tmp = tempfile.mkdtemp(prefix="lobatto-bench-")

    rows = []
    pairs = [("orbit-raising", lambda: solve_seconds("orbit-raising"), lambda: solve_seconds(orbit_raising.problem())),
             ("double integrator", lambda: compiled_double_integrator(tutorial, os.path.join(tmp, "di")),
              lambda: solve_seconds(double_integrator_free_time()))]
    for name, compiled, graph in pairs:
        tc, tg = [], []
        for _ in range(args.rounds):  # alternating, so that a slow phase of the machine hits both
            c, g = compiled(), graph()
            if abs(c[1] - g[1]) > 1e-6 * abs(c[1]):
                raise SystemExit("%s: objectives differ: %.12g vs %.12g" % (name, c[1], g[1]))
            tc.append(c[0])
            tg.append(g[0])
        rows.append((name, statistics.median(tc), statistics.median(tg), c[2], g[2]))

    env = dict(os.environ)
    starts = []
    for _ in range(5):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", STARTUP], check=True, env=env)
        starts.append(time.perf_counter() - t)

    points = os.path.join(tmp, "points")
    r = lo.bench(out=points, problems="orbit-raising,%s" % os.path.join(HERE, "..", "python", "examples",
                                                                           "orbit_raising.lobatto.json"),
                 transcriptions="gauss-lobatto-7", solvers="ipopt", repeat=3)
    with open(os.path.join(points, "points.csv")) as f:
        point_rows = list(csv.DictReader(f))

    print("| problem (gauss-lobatto-7, Ipopt, %d rounds alternating) | compiled median s | Python-built median s | ratio | iterations |" % args.rounds)
    print("|---|---|---|---|---|")
    for name, c, g, ic, ig in rows:
        print("| %s | %.4f | %.4f | %.2f | %d / %d |" % (name, c, g, g / c, ic, ig))
    print()
    print("python3 -c, import to solved brachistochrone (hermite-simpson, 20 segments): median %.2f s (%.2f-%.2f) over 5"
          % (statistics.median(starts), min(starts), max(starts)))
    print()
    print("| problem | " + " | ".join(k for k in point_rows[0] if k not in ("problem",)) + " |")
    print("|---|" + "---|" * (len(point_rows[0]) - 1))
    for row in point_rows:
        print("| %s | " % row["problem"] + " | ".join(v for k, v in row.items() if k != "problem") + " |")
    return 0 if all(g / c <= 1.5 for _, c, g, _, _ in rows) and statistics.median(starts) < 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
