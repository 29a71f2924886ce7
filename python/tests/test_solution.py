"""Solution objects from solution.json dicts (docs/solution-format.md), and lobatto.load."""
import json

import numpy as np
import pytest

import lobatto as lo


def solution_dict():
    return {
        "format": "lobatto-solution/1", "problem": "two-phase", "case": "", "settings": {"g": "9.8"},
        "transcription": "hermite-simpson", "solver": "ipopt", "status": "optimal", "message": "Ipopt: SUCCESS",
        "objective": 1.5, "iterations": 12, "solve_seconds": 0.01, "max_violation": None,
        "nlp": {"variables": 10, "constraints": 8, "jacobian_nonzeros": 30, "hessian_nonzeros": 20},
        "largest_violations": [], "parameters": [2.0],
        "phases": [
            {"name": "a", "segments": 1, "time": [0, 0.5, 1], "state_names": ["x", "v"], "control_names": ["u"],
             "states": [[0, 0], [0.25, 0.5], [1, None]], "controls": [[1], [0], [-1]], "mesh": [1.0]},
            {"name": "b", "segments": 1, "time": [1, 2], "state_names": ["x"], "control_names": [],
             "states": [[1], [2]], "controls": [[], []]},
        ],
        "verification": {"a": {"max_abs_error": {"x": 1e-9, "v": 2e-9}, "final_abs_error": {"x": 0, "v": 0}}},
        "summary": {"tof_days": 3.0},
    }


def test_solution_from_a_dict():
    s = lo.Solution(solution_dict())
    assert s.converged and s.status == "optimal" and s.objective == 1.5 and s.iterations == 12
    assert np.isnan(s.max_violation) and s.settings == {"g": "9.8"} and s.summary == {"tof_days": 3.0}
    assert s.nlp["variables"] == 10 and s.verification["a"]["max_abs_error"]["v"] == 2e-9
    assert s.parameters.tolist() == [2.0] and s.message == "Ipopt: SUCCESS" and s.case == ""
    assert len(s.phases) == 2 and [p.name for p in s.phases] == ["a", "b"]
    a = s.phases["a"]
    assert a is s.phases[0]
    assert a.time.tolist() == [0, 0.5, 1] and a.states.shape == (3, 2) and a.controls.shape == (3, 1)
    assert a.state("v")[1] == 0.5 and np.isnan(a.state("v")[2]) and a.control("u").tolist() == [1, 0, -1]
    assert a.mesh.tolist() == [1.0] and a.segments == 1
    b = s.phases[1]
    assert b.controls.shape == (2, 0) and b.state_names == ["x"] and b.mesh is None
    with pytest.raises(lo.InputError, match="no phase 'c'; phases: a, b"):
        s.phases["c"]
    with pytest.raises(lo.InputError, match="phase 'a' has no state 'y'; states: x, v"):
        a.state("y")
    with pytest.raises(lo.InputError, match="read from a file"):
        s.summary_text()
    d = solution_dict()
    d["status"] = "interrupted"
    assert not lo.Solution(d).converged


def test_load_reads_a_file_or_a_folder_and_refuses_other_files(tmp_path):
    (tmp_path / "solution.json").write_text(json.dumps(solution_dict()))
    for path in (tmp_path, tmp_path / "solution.json", str(tmp_path)):
        s = lo.load(path)
        assert s.objective == 1.5 and s.json == solution_dict()
        assert s.json_text() == (tmp_path / "solution.json").read_text()
    (tmp_path / "p.json").write_text('{"format": "lobatto-problem/1", "name": "x"}')
    with pytest.raises(lo.InputError, match="is not a lobatto solution .*it is a problem file, read by lobatto.load_problem"):
        lo.load(tmp_path / "p.json")
    (tmp_path / "n.json").write_text("[1, 2")
    with pytest.raises(lo.InputError, match="is not JSON"):
        lo.load(tmp_path / "n.json")
    (tmp_path / "o.json").write_text('{"format": "lobatto-solution/1", "phases": []}')
    with pytest.raises(lo.InputError, match="not a complete lobatto solution: no 'status'"):
        lo.load(tmp_path / "o.json")
    with pytest.raises(lo.InputError, match="cannot read"):
        lo.load(tmp_path / "missing.json")
