#!/usr/bin/env python3
"""How much a converged optimum depends on the guess at Ipopt's default tolerance: the
brachistochrone (minimum time, free final time) started from guesses whose final time ranges over
0.6-9 s, solved at lobatto's default tol = 1e-8 and at tol = 1e-10 (docs/scaling-and-diagnostics.md,
"Tolerance and the guess"). The guess sets the scales of the times and states (automatic scaling),
and Ipopt's tol applies to the scaled problem, so each guess stops at a slightly different point
within that tolerance.

    PYTHONPATH=build/python python3 bench/guess_dependence.py"""
import lobatto as lo

G = 9.80665


def brachistochrone(tf_guess):
    p = lo.Problem("brachistochrone-guess-%g" % tf_guess)
    d = p.phase("descent")
    d.states([("x", 0, 10), ("y", 0, 10), ("v", 0, 100)])
    d.controls([("theta", 0, 3.141592653589793)])
    d.initial_time(0, 0)
    d.final_time(0.5, 10, guess=tf_guess)
    d.initial([0, 10, 0])
    d.final([10, 5, None])
    d.dynamics(lambda x, u, t: [x[2] * lo.sin(u[0]), -x[2] * lo.cos(u[0]), G * lo.cos(u[0])])
    d.guess(time=[0.0, tf_guess], states=[[0, 10, 0], [10, 5, 9.9]], controls=[[0.05], [1.7]])
    d.segments(20)
    p.minimize(lo.final_time("descent"))
    return p


def main():
    guesses = [0.6, 1.0, 2.0, 5.0, 9.0]
    print("| transcription | tol | t_f over the guesses (min - max) | spread (relative) | iterations |")
    print("|---|---|---|---|---|")
    for transcription in ["hermite-simpson", "gauss-lobatto-7"]:
        for tol in [None, "1e-10"]:
            values, iterations = [], []
            for tg in guesses:
                s = lo.solve(brachistochrone(tg), transcription=transcription, quiet=True,
                             options={"tol": tol} if tol else None)
                assert s.converged, (transcription, tg, s.status)
                values.append(s.objective)
                iterations.append(s.iterations)
            spread = (max(values) - min(values)) / min(values)
            print("| %s | %s | %.10f - %.10f | %.1e | %d-%d |" % (
                transcription, tol or "1e-8 (default)", min(values), max(values), spread,
                min(iterations), max(iterations)))


if __name__ == "__main__":
    main()
