"""The tutorial's double integrator (docs/examples/double_integrator) with the final time tied to
a static parameter T: a cart (x'' = u) moves a distance L from rest to rest, minimising
J = T + (1/2) integral of u^2 dt with |v| <= vmax. The optimum is
J* = L / vmax + (4 sqrt 2 / 3) vmax (docs/tutorial.md derives it)."""
import math

import lobatto as lo


def problem():
    p = lo.Problem("double-integrator-py",
                   description="double integrator, min T + (1/2) int u^2, |v| <= vmax, T a static parameter "
                               "(J* = 4 + 4 sqrt2/3 = 5.885618)")
    L = p.setting("distance", 4, "distance L to travel, rest to rest")
    vmax = p.setting("vmax", 1, "speed limit")
    p.check("setting 'vmax' must be positive", vmax > 0, lower=1)
    p.check("setting 'distance' must be at least (4 sqrt 2 / 3) vmax^2 (so that the speed limit is reached)",
            L - 4.0 * math.sqrt(2.0) / 3.0 * vmax * vmax, lower=0)
    p.parameter("T", 0.1, 100, L / vmax)
    move = p.phase("move")
    move.states([("x", -L, 2 * L), ("v", -2 * vmax, 2 * vmax)])
    move.controls([("u", -10, 10)])
    move.initial_time(0, 0)
    move.final_time(0.1, 100, L / vmax)
    move.initial([0, 0])
    move.final([L, 0])
    move.final("final time is T", lambda x, t, p: t - p["T"], 0, 0)
    move.dynamics(lambda x, u, t: [x["v"], u["u"]])
    move.path("speed limit", lambda x, u, t: x["v"], -vmax, vmax)
    move.integral_cost(lambda x, u, t: 0.5 * u[0] * u[0])
    move.segments(40)
    p.minimize(lambda e: e.parameters()["T"], description="T")  # J = T + the integral cost
    p.published_optimum(L / vmax + 4.0 * math.sqrt(2.0) / 3.0 * vmax, "closed form, J* = L/vmax + (4 sqrt 2/3) vmax")
    return p


if __name__ == "__main__":
    print(lo.solve(problem(), quiet=True).summary_text(), end="")
