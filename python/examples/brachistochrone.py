"""The brachistochrone in the Bryson & Ho / Dymos form (problems/brachistochrone in C++): a bead
slides from (0, 10) to x = 10, y = 5 under gravity in least time; theta is the wire's angle from
the downward vertical."""
import math

import lobatto as lo


def problem():
    p = lo.Problem("brachistochrone-py",
                   description="brachistochrone, minimum time from (0,10) to x=10, y=5 (published tf = 1.80160 s)")
    g = p.setting("g", 9.80665, "gravitational acceleration, m/s^2")
    p.check("setting 'g' must be positive", g > 0, lower=1)
    descent = p.phase("descent")
    descent.states([("x", 0, 10), ("y", 0, 10), ("v", 0, 100)])
    descent.controls([("theta", 0, math.pi)])
    descent.initial_time(0, 0)
    descent.final_time(0.5, 10, guess=2.0)
    descent.initial([0, 10, 0])
    descent.final([10, 5, None])
    descent.segments(20)

    def dynamics(x, u, t):
        v = x["v"]
        return [v * lo.sin(u[0]), -v * lo.cos(u[0]), g * lo.cos(u[0])]

    descent.dynamics(dynamics)
    descent.guess(time=[0.0, 2.0], states=[[0, 10, 0], [10, 5, 9.9]], controls=[[0.05], [1.7]])
    p.minimize(lo.final_time("descent"))
    # The time scales as 1/sqrt(g) (v = sqrt(g) w, t = s / sqrt(g) remove g): the published value
    # at g = 9.80665, scaled.
    p.default_segments("trapezoid", 60)  # as the compiled problem: the trapezoid needs more
    p.published_optimum(1.80160 * lo.sqrt(9.80665 / g), "Dymos brachistochrone, tf = 1.8016 s at g = 9.80665, scaled by sqrt(9.80665 / g)")
    return p


if __name__ == "__main__":
    print(lo.solve(problem(), quiet=True).summary_text(), end="")
