"""Bryson & Ho's orbit raising (problems/orbit_raising in C++): maximise the final radius reached
in a fixed time tf = 3.32 with constant thrust of free direction, from the circular orbit r = 1 to
a circular orbit."""
import math

import lobatto as lo

THRUST, MASS_RATE = 0.1405, 0.0749


def dynamics(x, u, t):
    r, vr, vt = x["r"], x["vr"], x["vt"]
    a = THRUST / (1.0 - MASS_RATE * t)
    return [vr,
            vt / r,
            vt * vt / r - 1.0 / (r * r) + a * u[0],
            -vr * vt / r + a * u[1]]


def guess(tf, k):
    """Point k of 10 of the guess: r grows, thrust along the velocity."""
    t, r = tf * k / 10.0, 1.0 + 0.5 * k / 10.0
    return t, [r, t, 0.0, 1.0 / math.sqrt(r)], [0.0, 1.0]


def add_transfer(p, name, tf, points):
    """A phase of the transfer, with the orbit-raising states, controls, dynamics and thrust
    constraint, and the guess at the given points k of 10."""
    ph = p.phase(name)
    ph.states([("r", 0.5, 5), ("theta", -1, 20), ("vr", -5, 5), ("vt", -5, 5)])
    ph.controls([("u1", -1.1, 1.1), ("u2", -1.1, 1.1)])
    ph.dynamics(dynamics)
    ph.path("unit thrust", lambda x, u, t: u[0] * u[0] + u[1] * u[1], 1, 1)
    rows = [guess(tf, k) for k in points]
    ph.guess(time=[r[0] for r in rows], states=[r[1] for r in rows], controls=[r[2] for r in rows])
    return ph


def problem():
    p = lo.Problem("orbit-raising-py",
                   description="Bryson & Ho orbit raising: maximise r(tf), tf = 3.32 (published r_f = 1.52528)")
    tf = p.setting("tf", 3.32, "final time (canonical units)")
    transfer = add_transfer(p, "transfer", tf, range(11))
    transfer.time(0.0, tf)
    transfer.initial([1, 0, 0, 1])
    transfer.final("circular", lambda x, t: x[3] - 1.0 / lo.sqrt(x[0]), 0, 0)
    transfer.final_state("vr", 0)
    transfer.segments(40)
    p.maximize(lo.final_value("transfer", "r"))
    p.default_segments("trapezoid", 100)  # as the compiled problem: the trapezoid needs more
    p.published_optimum(1.52528, "Bryson & Ho (1975), r(tf) = 1.525 (for tf = 3.32)")
    return p


if __name__ == "__main__":
    print(lo.solve(problem(), quiet=True).summary_text(), end="")
