"""Bryson-Denham (problems/bryson_denham in C++): a double integrator that must turn around
within x <= l; minimise (1/2) integral of u^2. For l <= 1/6 the optimum is J* = 4 / (9 l)."""
import lobatto as lo


def problem():
    p = lo.Problem("bryson-denham-py",
                   description="Bryson-Denham state-constrained double integrator (J* = 4/(9 l) = 4 for l = 1/9)")
    l = p.setting("limit", "0.111111111111111111", "the bound l on x")
    p.check("setting 'limit' must be in (0, 1/6] (the constrained-arc regime)", l > 0, lower=1)
    p.check("setting 'limit' must be in (0, 1/6] (the constrained-arc regime)", l, upper=1.0 / 6.0)
    arc = p.phase("arc")
    arc.states([("x", -10, l), ("v", -10, 10)])
    arc.controls([("u", -100, 100)])
    arc.time(0.0, 1.0)
    arc.initial([0, 1])
    arc.final([0, -1])
    arc.dynamics(lambda x, u, t: [x[1], u[0]])
    arc.path("x limit", lambda x, u, t: x[0], None, l)
    arc.integral_cost(lambda x, u, t: 0.5 * u[0] * u[0])
    arc.segments(30)
    p.minimize(lo.integral_costs_only())
    p.default_segments("trapezoid", 200)  # as the compiled problem: the trapezoid needs more
    p.published_optimum(4.0 / (9.0 * l), "Bryson & Ho (1975), J* = 4/(9 l)")
    return p


if __name__ == "__main__":
    print(lo.solve(problem(), quiet=True).summary_text(), end="")
