"""The orbit raising of orbit_raising.py split at tf/2 into two phases of 20 segments each (the
nodes of the 40-segment single phase), joined by a nonlinear link: r, theta and vr continuous,
the angular momentum r vt continuous, and the time continuous (the second phase's initial time is
free, so the link is what fixes it at tf/2)."""
import lobatto as lo
from orbit_raising import add_transfer


def problem():
    p = lo.Problem("orbit-raising-two-phase-py",
                   description="orbit raising in two phases linked at tf/2 by continuity of r, theta, vr, r vt and t")
    tf = p.setting("tf", 3.32, "final time (canonical units)")
    first = add_transfer(p, "first", tf, range(0, 6))
    first.time(0.0, tf / 2)
    first.initial([1, 0, 0, 1])
    first.segments(20)
    second = add_transfer(p, "second", tf, range(5, 11))
    second.initial_time(0.0, tf, guess=tf / 2)
    second.final_time(tf, tf)
    second.final("circular", lambda x, t: x[3] - 1.0 / lo.sqrt(x[0]), 0, 0)
    second.final_state("vr", 0)
    second.segments(20)
    p.link("first", "second", "junction",
           lambda xa, ta, xb, tb: [xb["r"] - xa["r"], xb["theta"] - xa["theta"], xb["vr"] - xa["vr"],
                                   xb["r"] * xb["vt"] - xa["r"] * xa["vt"], tb - ta],
           lower=[0] * 5, upper=[0] * 5)
    p.maximize(lo.final_value("second", "r"))
    p.published_optimum(1.52528, "Bryson & Ho (1975), r(tf) = 1.525 (for tf = 3.32)")
    return p


if __name__ == "__main__":
    print(lo.solve(problem(), quiet=True).summary_text(), end="")
