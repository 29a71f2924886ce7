"""The package with the engine (lobatto._lobatto) and the CLI: Python-built problems reach the
compiled-in problems' optima, a saved problem file solved by the CLI takes the same iterates,
solutions save and load, bad input is refused, the commands run, and Ctrl-C stops a solve.

Skipped only when the extension is not built and LOBATTO_CLI is unset (see conftest.py)."""
import json
import math
import os
import queue
import signal
import subprocess
import sys
import threading
import time

import pytest

import lobatto as lo
from conftest import EXAMPLES

import brachistochrone
import bryson_denham
import double_integrator
import orbit_raising
import orbit_raising_two_phase

TRANSCRIPTIONS = ("trapezoid", "hermite-simpson", "gauss-lobatto-7", "radau")
TWINS = [(brachistochrone, "brachistochrone"), (orbit_raising, "orbit-raising"), (bryson_denham, "bryson-denham")]
EXAMPLE_MODULES = [brachistochrone, orbit_raising, orbit_raising_two_phase, bryson_denham, double_integrator]


def relative(a, b):
    return abs(a - b) / abs(b)


@pytest.mark.parametrize("transcription", TRANSCRIPTIONS)
@pytest.mark.parametrize("module,compiled", TWINS, ids=[t[1] for t in TWINS])
def test_python_problems_reach_the_compiled_optima(engine, module, compiled, transcription):
    py = lo.solve(module.problem(), transcription=transcription, quiet=True)
    cpp = lo.solve(compiled, transcription=transcription, quiet=True)
    assert py.converged and cpp.converged, (py.message, cpp.message)
    assert [p.segments for p in py.phases] == [p.segments for p in cpp.phases]
    assert relative(py.objective, cpp.objective) < 1e-6, (py.objective, cpp.objective)
    assert py.problem == module.problem().name and py.transcription == transcription


def test_a_setting_changes_the_python_problem_as_the_compiled_one(engine):
    py = lo.solve(bryson_denham.problem(), settings={"limit": 0.1}, quiet=True)
    cpp = lo.solve("bryson-denham", settings={"limit": 0.1}, quiet=True)
    assert py.converged and relative(py.objective, cpp.objective) < 1e-6
    assert py.settings == {"limit": "0.1"}
    assert relative(py.objective, 4 / 0.9) < 1e-3


def test_settings_outside_the_examples_checks_are_refused_like_the_compiled_ones(engine, cli, tmp_path):
    with pytest.raises(lo.InputError, match=r"setting 'limit' must be in \(0, 1/6\] \(the constrained-arc regime\) \(got 0.5\)"):
        lo.solve(bryson_denham.problem(), settings={"limit": 0.5}, quiet=True)
    with pytest.raises(lo.InputError, match="setting 'limit' must be in"):
        lo.solve("bryson-denham", settings={"limit": 0.5}, quiet=True)
    with pytest.raises(lo.InputError, match="setting 'g' must be positive"):
        lo.solve(brachistochrone.problem(), settings={"g": -1}, quiet=True)
    r = subprocess.run([cli, "solve", os.path.join(EXAMPLES, "double_integrator.lobatto.json"), "--set", "distance=1",
                        "--out", str(tmp_path / "bad")], capture_output=True, text=True)
    assert r.returncode == 2 and "setting 'distance' must be at least" in r.stderr, r.stderr
    assert not (tmp_path / "bad").exists()


def test_the_two_phase_orbit_raising_is_the_single_phase_on_40_segments(engine):
    # Not on trapezoid: there the control at the junction, one variable of the single phase, is
    # two (each phase's end), a different NLP whose optimum is 9e-5 higher.
    for transcription in ("hermite-simpson", "gauss-lobatto-7"):
        two = lo.solve(orbit_raising_two_phase.problem(), transcription=transcription, quiet=True)
        one = lo.solve("orbit-raising", transcription=transcription, segments=40, quiet=True)
        assert two.converged and one.converged
        a, b = two.phases
        assert a.time[-1] == pytest.approx(3.32 / 2, abs=1e-12) and b.time[0] == pytest.approx(3.32 / 2, abs=1e-9)
        assert relative(two.objective, one.objective) < 1e-6, (two.objective, one.objective)


def test_the_double_integrator_with_a_parameter_has_the_tutorial_optimum(engine):
    s = lo.solve(double_integrator.problem(), transcription="hermite-simpson", quiet=True)
    assert s.converged
    # docs/tutorial.md: the C++ version on the same mesh, and the closed form
    assert relative(s.objective, 5.885622701483775) < 1e-6
    assert relative(s.objective, 4 + 4 * math.sqrt(2) / 3) < 1e-6
    assert s.parameters[0] == pytest.approx(s.phases[0].time[-1], abs=1e-9)


def cli_solve(cli, path, transcription, out):
    r = subprocess.run([cli, "solve", str(path), "--transcription", transcription, "--quiet", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode in (0, 1), r.stderr
    with open(os.path.join(out, "solution.json"), encoding="utf-8") as f:
        return json.load(f)


@pytest.mark.parametrize("module", EXAMPLE_MODULES, ids=[m.__name__ for m in EXAMPLE_MODULES])
def test_a_saved_file_solved_by_the_cli_takes_the_same_iterates(cli, module, tmp_path):
    problem = module.problem()
    path = problem.save(tmp_path / (module.__name__ + ".lobatto.json"))
    for transcription in TRANSCRIPTIONS:
        py = lo.solve(problem, transcription=transcription, quiet=True)
        j = cli_solve(cli, path, transcription, tmp_path / transcription)
        assert j["status"] == py.status == "optimal"
        assert j["iterations"] == py.iterations
        assert relative(j["objective"], py.objective) <= 1e-12, (j["objective"], py.objective)
        assert j["problem"] == problem.name


def test_the_committed_files_solve_from_the_cli_and_from_python(cli, tmp_path):
    path = os.path.join(EXAMPLES, "brachistochrone.lobatto.json")
    j = cli_solve(cli, path, "hermite-simpson", tmp_path)
    for problem in (path, lo.load_problem(path)):
        s = lo.solve(problem, transcription="hermite-simpson", quiet=True)
        assert s.iterations == j["iterations"] and relative(s.objective, j["objective"]) <= 1e-12


def test_solutions_save_load_and_warm_start(engine, tmp_path):
    s = lo.solve(brachistochrone.problem(), quiet=True)
    assert s.converged and "brachistochrone-py" in s.summary_text() and "optimal" in s.summary_text()
    written = s.save(tmp_path / "a")
    assert written == str(tmp_path / "a" / "solution.json")
    assert (tmp_path / "a" / "descent.csv").read_text().splitlines()[0] == "time,x,y,v,theta"
    back = lo.load(tmp_path / "a")
    assert back.objective == s.objective and back.iterations == s.iterations
    assert (back.phases["descent"].states == s.phases["descent"].states).all()
    assert back.phases[0].state("y")[0] == 10 and back.phases[0].time[-1] == pytest.approx(s.objective)
    back.save(tmp_path / "b")
    assert lo.load(tmp_path / "b").json == back.json
    assert (tmp_path / "b" / "descent.csv").read_text() == (tmp_path / "a" / "descent.csv").read_text()
    # a warm start from the solution, as an object, a dict or a path: the same data, the same iterates
    warm = [lo.solve(brachistochrone.problem(), guess=g, quiet=True)
            for g in (s, s.json, tmp_path / "a", str(tmp_path / "a" / "solution.json"))]
    assert all(w.converged and relative(w.objective, s.objective) < 1e-9 for w in warm)
    assert len({(w.iterations, w.objective) for w in warm}) == 1
    # a failed solve never replaces a converged solution.json
    f = lo.solve(brachistochrone.problem(), options={"max_iter": 1}, quiet=True)
    assert not f.converged and f.status == "iteration_limit"
    assert f.save(tmp_path / "a") == os.path.join(str(tmp_path / "a"), "failed", "solution.json")
    assert lo.load(tmp_path / "a").converged and lo.load(tmp_path / "a" / "failed").status == "iteration_limit"
    loaded_failure = lo.load(tmp_path / "a" / "failed")
    assert loaded_failure.save(tmp_path / "a") == os.path.join(str(tmp_path / "a"), "failed", "solution.json")


def test_radau_degrees_from_the_builder_and_the_solve_and_costates_in_the_solution(engine):
    p = brachistochrone.problem()
    p.phases[0].segments(6).segment_degrees([3, 4, 5, 6, 7, 8])
    s = lo.solve(p, transcription="radau", quiet=True)
    assert s.converged and relative(s.objective, 1.8016) < 1e-5
    ph = s.phases[0]
    assert list(ph.degrees) == [3, 4, 5, 6, 7, 8] and len(ph.time) == 1 + sum(ph.degrees)
    assert ph.costates.shape == ph.states.shape and ph.hamiltonian.shape == ph.time.shape
    assert abs(ph.hamiltonian + 1).max() < 1e-3  # minimum time: H = -1
    t = lo.solve(brachistochrone.problem(), transcription="radau", segments=["8:6"], quiet=True)
    assert list(t.phases[0].degrees) == [6] * 8
    r = lo.solve(brachistochrone.problem(), transcription="radau", segments=["4:3"], refine=1e-8,
                 refine_degrees=(3, 6), quiet=True)
    assert r.converged and max(r.phases[0].degrees) <= 6 and len(r.phases[0].degrees) > 4
    # a problem's own degrees are radau's: the fixed schemes leave them out; asked for, they refuse them
    assert lo.solve(p, transcription="hermite-simpson", quiet=True).converged
    with pytest.raises(lo.InputError, match="fixed degree"):
        lo.solve(brachistochrone.problem(), transcription="hermite-simpson", segments=["8:6"], quiet=True)


def two_steps(states=None):
    """A cart moved 1 to the right in two phases joined by continuity; min int u^2 / 2, fixed times."""
    p = lo.Problem("two-steps")
    for name, t0, t1 in (("first", 0.0, 1.0), ("second", 1.0, 2.0)):
        ph = p.phase(name)
        ph.states([("x", -5, 5), ("v", -5, 5)]).controls([("u", -20, 20)])
        ph.initial_time(t0, t0).final_time(t1, t1)
        ph.dynamics(lambda x, u, t: [x["v"], u[0]])
        ph.integral_cost(lambda x, u, t: 0.5 * u[0] * u[0])
        ph.segments(8)
    p.phases[0].initial([0, 0])
    p.phases[1].final([1, 0])
    p.link_continuity("first", "second", states=states)
    p.minimize(lo.integral_costs_only())
    return p


def test_continuity_by_named_states(engine):
    # x'' = u, distance 1 from rest to rest in T = 2: J* = 6 / T^3 = 0.75
    s = lo.solve(two_steps(["x", "v"]), quiet=True)
    assert s.converged and relative(s.objective, 0.75) < 1e-6
    # only v linked: x may jump at the junction, so nothing needs to move
    t = lo.solve(two_steps(["v"]), quiet=True)
    assert t.converged and t.objective < 1e-6
    with pytest.raises(lo.InputError, match="nope"):
        lo.solve(two_steps(["x", "nope"]), quiet=True)


def test_problems_lists_compiled_and_registered_problems(engine):
    names = {p["name"]: p for p in lo.problems()}
    assert {"brachistochrone", "orbit-raising", "bryson-denham", "lunar-transfer"} <= set(names)
    assert lo.register(orbit_raising.problem()) == "orbit-raising-py"
    p = {q["name"]: q for q in lo.problems()}["orbit-raising-py"]
    assert p["settings"] == [{"name": "tf", "default": "3.32", "description": "final time (canonical units)"}]
    assert p["default_transcription"] == "hermite-simpson" and p["cases"] == []
    assert any(c["name"] == "A" for c in names["lunar-transfer"]["cases"])


def test_bad_input_is_refused(engine, cli, tmp_path):
    with pytest.raises(lo.InputError, match="unknown problem 'no-such-problem'"):
        lo.solve("no-such-problem", quiet=True)
    with pytest.raises(lo.InputError, match="unknown setting 'gravity'"):
        lo.solve(brachistochrone.problem(), settings={"gravity": 9}, quiet=True)
    with pytest.raises(lo.InputError, match="unknown transcription"):
        lo.solve("brachistochrone", transcription="euler", quiet=True)
    with pytest.raises(lo.InputError, match="compiled-in problem is named 'brachistochrone'"):
        p = brachistochrone.problem()
        p.name = "brachistochrone"
        lo.register(p)
    with pytest.raises(lo.InputError, match="setting 'g' must be a finite number"):
        lo.solve(brachistochrone.problem(), settings={"g": "heavy"}, quiet=True)
    j = brachistochrone.problem().to_json()
    j["phases"][0]["dynamics"]["nodes"][2] = ["sine", 1]
    bad = tmp_path / "bad.lobatto.json"
    bad.write_text(json.dumps(j))
    r = subprocess.run([cli, "solve", str(bad), "--quiet", "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "unknown operation 'sine'" in r.stderr
    assert not (tmp_path / "out").exists()
    with pytest.raises(lo.InputError, match="unknown operation 'sine'"):
        lo.solve(str(bad), quiet=True)


def test_compare_bench_and_sweep(engine, tmp_path):
    problem = brachistochrone.problem()
    c = lo.compare(problem, tmp_path / "compare", transcriptions=["trapezoid", "hermite-simpson"], segments=[4, 8])
    assert c.exit_code == 0 and c.path == str(tmp_path / "compare" / "compare.csv") and len(c.rows) == 4
    assert {r["transcription"] for r in c.rows} == {"trapezoid", "hermite-simpson"}
    b = lo.bench(tmp_path / "bench", problems=[problem, "brachistochrone"], transcriptions=["hermite-simpson"],
                 segments=5, repeat=1)
    assert b.exit_code == 0 and len(b.rows) == 2 and b.path.endswith("bench.csv")
    s = lo.sweep(problem, {"g": [9.5, 9.80665]}, tmp_path / "sweep", segments=[10])
    assert s.exit_code == 0 and len(s.rows) == 2 and s.path.endswith("sweep.csv")
    assert all(r["status"] == "optimal" for r in s.rows)
    with pytest.raises(lo.InputError):
        lo.compare(problem, tmp_path / "c2", transcriptions=["euler"])


CHILD = r"""
import sys
sys.path.insert(0, %r)
import lobatto as lo
import orbit_raising
problem = orbit_raising.problem()
print("started", flush=True)
s = lo.solve(problem, transcription="hermite-simpson", segments=3000)
print("status", s.status, s.iterations, flush=True)
"""


def test_ctrl_c_stops_a_python_solve_with_status_interrupted(engine):
    child = subprocess.Popen([sys.executable, "-c", CHILD % EXAMPLES], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    lines = queue.Queue()

    def read(stream, tag):
        for line in stream:
            lines.put((tag, line))
        lines.put((tag, None))

    for stream, tag in ((child.stdout, "out"), (child.stderr, "err")):
        threading.Thread(target=read, args=(stream, tag), daemon=True).start()

    def wait_for(predicate, seconds, what):
        end = time.monotonic() + seconds
        seen = []
        while time.monotonic() < end:
            try:
                tag, line = lines.get(timeout=max(0.01, end - time.monotonic()))
            except queue.Empty:
                break
            seen.append((tag, line))
            if line is not None and predicate(tag, line):
                return line
        pytest.fail("no %s within %d s; the child wrote %r" % (what, seconds, seen[-10:]))

    try:
        wait_for(lambda tag, line: tag == "out" and line.startswith("started"), 60, "'started'")
        started = time.monotonic()
        # The solve's own SIGINT handler is in place once the back end iterates.
        wait_for(lambda tag, line: tag == "err" and line.startswith("  iter"), 120, "first iteration")
        time.sleep(max(0.0, 1.0 - (time.monotonic() - started)))
        child.send_signal(signal.SIGINT)
        line = wait_for(lambda tag, line: tag == "out" and line.startswith("status"), 120, "status line")
        assert line.split()[1] == "interrupted", line
        assert child.wait(timeout=30) == 0
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()


def test_a_solution_has_units_dense_output_simulation_and_costates(engine, tmp_path):
    p = brachistochrone.problem()
    d = p.phases[0]
    d.time_unit("s")
    d.states([lo.Var("x", 0, 10, unit="m"), ("y", 0, 10, 0.0, 0.0, "m"), lo.Var("v", 0, 100, unit="m/s")])
    s = lo.solve(p, transcription="hermite-simpson", segments=[6], dense=4, quiet=True)
    ph = s.phases[0]
    assert s.json["format"] == "lobatto-solution/2"
    assert ph.time_unit == "s" and ph.state_units == ["m", "m", "m/s"] and ph.control_units == [""]
    # hermite-simpson has points at 0, 1/2 and 1 of a segment: 4 steps a segment hit every one
    assert len(ph.dense.time) == 6 * 4 + 1 and ph.dense.states.shape == (25, 3) and ph.dense.controls.shape == (25, 1)
    assert set(ph.time) <= set(ph.dense.time)
    assert ph.simulation.time[0] == ph.time[0] and ph.simulation.states.shape[1] == 3
    assert ph.costates.shape == ph.states.shape and abs(ph.hamiltonian + 1).max() < 0.1
    s.save(tmp_path / "u")
    assert (tmp_path / "u" / "descent.csv").read_text().splitlines()[0] == "time [s],x [m],y [m],v [m/s],theta"
    assert len((tmp_path / "u" / "descent-dense.csv").read_text().splitlines()) == 26
    with pytest.raises(lo.InputError, match="unit"):
        lo.Var("x", 0, 1, unit=3)
    cl = s.json["provenance"]["command_line"]
    assert cl[0] == sys.executable and cl[1:] == sys.argv


def test_a_refinement_that_misses_its_tolerance_is_not_converged(engine):
    met = lo.solve("orbit-raising", transcription="gauss-lobatto-7", segments=6, refine=1e-7, quiet=True)
    assert met.converged and met.refinement["met"] and met.refinement["passes"][-1]["max_error"][0] <= 1e-7
    missed = lo.solve("orbit-raising", transcription="trapezoid", segments=10, refine=1e-12, refine_passes=1,
                      quiet=True)
    assert missed.status == "refinement_not_met" and not missed.converged
    assert not missed.refinement["met"] and len(missed.refinement["passes"]) == 2
    assert all(p["status"] == "optimal" for p in missed.refinement["passes"])
    assert lo.solve("orbit-raising", quiet=True).refinement is None


def test_warm_start_with_multipliers(engine, tmp_path):
    # A Python-built problem from its own solution: the multipliers make it a few iterations, the
    # states and controls alone more; on another mesh they are carried by place.
    s = lo.solve(orbit_raising.problem(), transcription="hermite-simpson", quiet=True)
    assert s.converged and s.json["multipliers"]["defects"]
    primal = lo.solve(orbit_raising.problem(), transcription="hermite-simpson", guess=s, quiet=True)
    warm = [lo.solve(orbit_raising.problem(), transcription="hermite-simpson", warm_start=w, quiet=True)
            for w in (s, s.json, s.save(tmp_path / "a"))]
    assert all(w.converged and w.json["warm_start"] == {"multipliers": "the same NLP"} for w in warm)
    assert all(w.iterations <= 3 < primal.iterations for w in warm), ([w.iterations for w in warm], primal.iterations)
    assert all(relative(w.objective, s.objective) < 1e-9 for w in warm)
    finer = lo.solve(orbit_raising.problem(), transcription="hermite-simpson", segments=80, warm_start=s, quiet=True)
    assert finer.converged and finer.json["warm_start"]["multipliers"].startswith("by place")
    with pytest.raises(lo.InputError, match="not both"):
        lo.solve(orbit_raising.problem(), guess=s, warm_start=s, quiet=True)
    old = dict(s.json, multipliers={k: v for k, v in s.json["multipliers"].items() if k != "defects"})
    with pytest.raises(lo.InputError, match="no multipliers of every row"):
        lo.solve(orbit_raising.problem(), warm_start=old, quiet=True)


def test_refinement_passes_with_and_without_multipliers_and_the_objective_criterion(engine):
    warm = lo.solve("orbit-raising", transcription="trapezoid", segments=20, refine=1e-7, quiet=True)
    primal = lo.solve("orbit-raising", transcription="trapezoid", segments=20, refine=1e-7, refine_warm_start=False,
                      quiet=True)
    assert warm.converged and primal.converged
    later = lambda s: sum(p["iterations"] for p in s.refinement["passes"][1:])
    assert len(warm.refinement["passes"]) > 1 and later(warm) < later(primal), (later(warm), later(primal))
    # the trapezoid's objective settles as h^2: to 1e-6 a few passes after the segments meet 1e-7
    settled = lo.solve("orbit-raising", transcription="trapezoid", segments=20, refine=1e-7, refine_objective=1e-6,
                       quiet=True)
    passes = settled.refinement["passes"]
    assert settled.converged and len(passes) > len(warm.refinement["passes"]), (len(passes), len(warm.refinement["passes"]))
    assert abs(passes[-1]["objective"] - passes[-2]["objective"]) <= 1e-6 * (1 + passes[-1]["objective"])
    unsettled = lo.solve("orbit-raising", transcription="trapezoid", segments=20, refine=1e-7, refine_objective=1e-12,
                         refine_passes=3, quiet=True)
    assert unsettled.status == "refinement_not_met" and "the objective still changed" in unsettled.message
