"""docs/constraints.md from Python: integral constraints, end conditions and objectives that read
controls, control rates and continuity, and control links, written to a problem file and solved
by the engine, reach the closed-form optima that tests/test_integral_constraints.cpp and
tests/test_control_smoothness.cpp assert for the C++ builder; and the hanging chain written in
Python is the library's."""
import json

import pytest

import lobatto as lo

TRANSCRIPTIONS = ("trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau")
# The ramp's optima are vertices of many active bounds, where an interior point stops about m mu
# away (1e-6 at Ipopt's default tol): tol 1e-10, as in tests/test_control_smoothness.cpp.
TIGHT = {"tol": 1e-10}


def area_problem():
    """min int u^2, x' = u, x(0) = x(1) = 0, int x = 1: J = 12."""
    p = lo.Problem("area-py")
    arc = p.phase("arc")
    arc.states([("x", -10, 10)]).controls([("u", -20, 20)]).time(0, 1).initial([0]).final([0])
    arc.dynamics(lambda x, u, t: [u[0]])
    arc.integral_cost(lambda x, u, t: u[0] * u[0])
    arc.integral_constraint("area", lambda x, u, t: x[0], 1, 1)
    arc.segments(16)
    return p


def ramp_phase(p, name, t0, tf, segments):
    ph = p.phase(name)
    ph.states([("x", -10, 10)]).controls([("u", 0, 1)]).time(t0, tf).segments(segments)
    ph.dynamics(lambda x, u, t: [u["u"]])
    ph.control_rate("u", -2, 2).control_continuity("u")
    return ph


@pytest.mark.parametrize("transcription", TRANSCRIPTIONS)
def test_an_integral_constraint_reaches_the_isoperimetric_optimum(engine, transcription):
    s = lo.solve(area_problem(), transcription=transcription, quiet=True)
    assert s.converged, s.message
    # the trapezoid integrates x at second order; the others exactly
    assert abs(s.objective - 12) < (0.2 if transcription == "trapezoid" else 1e-5), s.objective


@pytest.mark.parametrize("transcription", TRANSCRIPTIONS)
def test_end_points_rates_and_end_controls_in_the_objective(engine, transcription):
    # x' = u, 0 <= u <= 1, |u'| <= 2, u(0) = 0; maximise x(1) - u(1)/4: 0.5625 at u(1) = 0.5
    p = lo.Problem("ramp-py")
    ph = ramp_phase(p, "ramp", 0, 1, 20)
    ph.initial([0]).initial_point("u starts at 0", lambda x, u, t: u["u"], 0, 0)
    p.maximize(lambda e: e.final_state("ramp")["x"] - 0.25 * e.final_control("ramp")["u"])
    s = lo.solve(p, transcription=transcription, quiet=True, options=TIGHT)
    assert s.converged, s.message
    assert abs(s.objective - 0.5625) < 1e-6, s.objective
    ph.final_point("u ends high", lambda x, u, t: u[0], 0.75, None).segments(40)
    s = lo.solve(p, transcription=transcription, quiet=True, options=TIGHT)
    assert s.converged, s.message
    assert abs(s.objective - (0.75 - 1 / 64 - 0.1875)) < 1e-6, s.objective


@pytest.mark.parametrize("transcription", TRANSCRIPTIONS)
def test_a_control_link_carries_the_control_across_phases(engine, transcription):
    def solved(linked):
        p = lo.Problem("two-ramps-py")
        a = ramp_phase(p, "first", 0, 0.25, 5)
        ramp_phase(p, "second", 0.25, 1, 15)
        a.initial([0]).initial_control("u", 0)
        p.link_continuity("first", "second")
        if linked:
            p.link_controls("first", "second", ["u"])
        p.maximize(lo.final_value("second", "x"))
        s = lo.solve(p, transcription=transcription, quiet=True, options=TIGHT)
        assert s.converged, s.message
        return s.objective
    assert abs(solved(True) - 0.75) < 1e-6
    assert abs(solved(False) - 0.8125) < 1e-6


def test_the_problem_file_holds_the_new_pieces(engine):
    p = lo.Problem("pieces-py")
    ph = ramp_phase(p, "ramp", 0, 1, 4)
    ph.control_continuity("u", rate=True).integral_constraint("area", lambda x, u, t: x[0], None, 2)
    ph.final_point("end", lambda x, u, t: u[0] + x[0], 0, None)
    p.maximize(lambda e: e.initial_control(0)[0] + e.final_state(0)[0])
    j = json.loads(p.json_text())["phases"][0]
    assert j["control_smoothness"] == [{"control": "u", "continuous": True, "rate_continuous": True,
                                        "rate_lower": -2.0, "rate_upper": 2.0}]
    assert [c["name"] for c in j["integral_constraints"]] == ["area"]
    assert [(c["name"], c["ends"]) for c in j["end_points"]] == [("end", "final")]
    mayer = json.loads(p.json_text())["objective"]["mayer"]
    assert ["u0", 0, 0] in mayer["nodes"]


def test_bad_pieces_are_refused(engine):
    p = lo.Problem("bad-py")
    ramp_phase(p, "ramp", 0, 1, 4).control_rate("v", -1, 1)
    p.maximize(lo.final_value("ramp", "x"))
    with pytest.raises(lo.InputError, match="control_rate/control_continuity\\('v'\\) names no control of the phase; "
                                            "controls are: u"):
        p.to_json()
    q = lo.Problem("bad-end-py")
    ramp_phase(q, "ramp", 0, 1, 4).boundary("b", lambda x0, t0, xf, tf: xf[0], 0, 1)
    q.maximize(lambda e: e.final_control("ramp")["w"])
    with pytest.raises(lo.InputError, match="w"):
        q.to_json()


def test_the_hanging_chain_in_python_is_the_librarys(engine):
    p = lo.Problem("hanging-chain-py")
    chain = p.phase("chain")
    chain.states([("x", -10, 10)]).controls([("u", -50, 50)]).time(0, 1).initial([1]).final([3])
    chain.dynamics(lambda x, u, t: [u[0]])
    chain.integral_cost(lambda x, u, t: x[0] * lo.sqrt(1 + u[0] * u[0]))
    chain.integral_constraint("length", lambda x, u, t: lo.sqrt(1 + u[0] * u[0]), 4, 4)
    times = [k / 20 for k in range(21)]
    chain.guess(times, [[4 * 2 * t * (0.5 * t - 0.25) + 1] for t in times], [[4 * 2 * (t - 0.25)] for t in times])
    chain.segments(20)
    py = lo.solve(p, transcription="radau", quiet=True)
    cpp = lo.solve("hanging-chain", transcription="radau", segments=[20], quiet=True)
    assert py.converged and cpp.converged, (py.message, cpp.message)
    assert abs(py.objective - cpp.objective) < 1e-9 * cpp.objective
    assert abs(py.objective - 5.0684801110) < 1e-6  # the catenary's
