"""check_solution.py finds each kind of defect it is for, and passes a well-formed file."""
import copy
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_solution import check  # noqa: E402

GOOD = {
    "format": "lobatto-solution/1", "problem": "p", "case": "", "settings": {"tf": "3.32"},
    "transcription": "trapezoid", "solver": "ipopt", "status": "optimal", "message": "Ipopt: SUCCESS",
    "objective": 1.5, "iterations": 10, "solve_seconds": 0.1, "max_violation": 1e-9,
    "nlp": {"variables": 9, "constraints": 6, "jacobian_nonzeros": 20, "hessian_nonzeros": 10},
    "largest_violations": [{"name": "defect x", "value": 1e-9}],
    "phases": [{"name": "a", "segments": 2, "time": [0, 0.5, 1], "state_names": ["x"], "control_names": ["u"],
                "states": [[0], [1], [2]], "controls": [[1], [1], [1]], "mesh": [0.5, 0.5]}],
    "parameters": [], "verification": {"a": {"max_abs_error": {"x": 1e-9}, "final_abs_error": {"x": 1e-10}}},
    "summary": {},
    "provenance": {"lobatto_version": "0.1.0", "git_commit": "685c6a4924d14cf83cf6e0ced79fa3f5f4fecae6",
                   "git_dirty": False, "compiler": "GCC 12.2.0", "build_type": "Release", "build_flags": "-O3",
                   "solver": {"name": "ipopt", "version": "3.11.9"}, "solver_options": {"tol": "1e-08"},
                   "date": "2026-12-24T19:00:00Z", "command_line": ["lobatto", "solve", "p"]},
}


def broken(change):
    s = copy.deepcopy(GOOD)
    change(s)
    return check(s)


def test_a_well_formed_solution_passes():
    assert check(GOOD) == []
    assert check(GOOD, "p") == []


def test_each_defect_is_named():
    assert broken(lambda s: s.pop("verification")) == ["missing field 'verification'"]
    assert "format is 'lobatto-solution/3'" in broken(lambda s: s.update(format="lobatto-solution/3"))[0]
    assert "status 'done'" in broken(lambda s: s.update(status="done"))[0]
    assert broken(lambda s: s["nlp"].pop("hessian_nonzeros")) == ["nlp.hessian_nonzeros is not a non-negative integer"]
    assert "not strictly increasing" in broken(lambda s: s["phases"][0].update(time=[0, 1, 1]))[0]
    assert "lengths 3/2/3" in broken(lambda s: s["phases"][0]["states"].pop())[0]
    assert "does not match its names" in broken(lambda s: s["phases"][0]["controls"][1].append(2))[0]
    assert "mesh is not 2 positive fractions" in broken(lambda s: s["phases"][0].update(mesh=[0.7, 0.7]))[0]
    assert "a setting's value is not a string" in broken(lambda s: s["settings"].update(tf=3.32))[0]
    assert "names a phase 'b'" in broken(lambda s: s["verification"].update(b=s["verification"]["a"]))[0]
    assert check(GOOD, "q") == ["problem is 'p', expected 'q'"]
    assert "lunar-transfer phases" in broken(lambda s: s.update(problem="lunar-transfer"))[0]


GOOD2 = copy.deepcopy(GOOD)
GOOD2["format"] = "lobatto-solution/2"
GOOD2["multipliers"] = {"constraints": [{"name": "a: final x", "value": -0.5}],
                        "bounds": [{"name": "a: x at point 1", "lower": 0.0, "upper": 2.5}]}
GOOD2["phases"][0].update(
    costates=[[1], [1], [1]], hamiltonian=[-1, -1, -1],
    dense={"time": [0, 0.25, 0.5, 0.75, 1], "states": [[0], [0.5], [1], [1.5], [2]], "controls": [[1]] * 5},
    simulation={"time": [0, 0.5, 1], "states": [[0], [1], [2]]})


def broken2(change):
    s = copy.deepcopy(GOOD2)
    change(s)
    return check(s)


def test_a_version_2_solution_passes():
    assert check(GOOD2) == []


def test_each_defect_of_the_version_2_fields_is_named():
    assert broken2(lambda s: s.pop("multipliers")) == ["multipliers.constraints is missing or not a list"]
    assert "is not {name, value}" in broken2(lambda s: s["multipliers"]["constraints"][0].pop("value"))[0]
    assert "is not {name, lower >= 0" in broken2(lambda s: s["multipliers"]["bounds"][0].update(lower=-1))[0]
    assert "no dense output" in broken2(lambda s: s["phases"][0].pop("dense"))[0]
    assert "dense.states is not 5 rows" in broken2(lambda s: s["phases"][0]["dense"]["states"].pop())[0]
    assert "dense.time is decreasing" in broken2(lambda s: s["phases"][0]["dense"].update(time=[0, 0.5, 0.25, 0.75, 1]))[0]
    assert "does not span" in broken2(lambda s: s["phases"][0]["dense"].update(time=[0, 0.25, 0.5, 0.75, 0.9]))[0]
    assert "costates is not 3 rows of 1" in broken2(lambda s: s["phases"][0]["costates"].pop())[0]
    assert "hamiltonian is not 3 finite" in broken2(lambda s: s["phases"][0].update(hamiltonian=[0, 1]))[0]
    assert "simulation.states is not 3 rows" in broken2(lambda s: s["phases"][0]["simulation"]["states"][1].append(3))[0]


def test_provenance_is_optional_and_checked_when_present():
    assert broken(lambda s: s.pop("provenance")) == []
    assert broken(lambda s: s["provenance"].update(git_commit="unknown")) == []
    assert "neither 40 hex digits" in broken(lambda s: s["provenance"].update(git_commit="abc1234"))[0]
    assert broken(lambda s: s["provenance"].update(git_dirty="no")) == ["provenance.git_dirty missing or not a bool"]
    assert "not ISO 8601" in broken(lambda s: s["provenance"].update(date="2026-12-24 19:00"))[0]
    assert "solver_options value" in broken(lambda s: s["provenance"]["solver_options"].update(tol=1e-8))[0]
    assert "{name, version}" in broken(lambda s: s["provenance"]["solver"].pop("version"))[0]
    assert broken(lambda s: s.update(provenance=[])) == ["provenance is not an object"]
