"""The examples: their committed problem files are what the scripts write now, and they read like
the compiled-in problems they restate (same names of settings, bounds, meshes)."""
import json
import os

import pytest

import write_problem_files
from conftest import EXAMPLES


@pytest.mark.parametrize("name", sorted(write_problem_files.texts()))
def test_committed_problem_files_are_fresh(name):
    text = write_problem_files.texts()[name]
    path = os.path.join(EXAMPLES, name)
    assert os.path.isfile(path), "%s is missing: run python/examples/write_problem_files.py" % path
    with open(path, encoding="utf-8") as f:
        committed = f.read()
    assert committed == text, "%s is stale: run python/examples/write_problem_files.py and commit it" % path


def test_writing_twice_gives_the_same_bytes(tmp_path):
    write_problem_files.main(["", str(tmp_path / "a")])
    write_problem_files.main(["", str(tmp_path / "b")])
    for name in write_problem_files.EXAMPLES:
        a = (tmp_path / "a" / (name + ".lobatto.json")).read_bytes()
        assert a == (tmp_path / "b" / (name + ".lobatto.json")).read_bytes()
        assert json.loads(a)["format"] == "lobatto-problem/1"


def test_the_two_phase_guess_is_the_single_phase_guess_split():
    one = json.loads(write_problem_files.texts()["orbit_raising.lobatto.json"])["phases"][0]["guess"]
    two = json.loads(write_problem_files.texts()["orbit_raising_two_phase.lobatto.json"])["phases"]
    a, b = two[0]["guess"], two[1]["guess"]
    assert a["time"] + b["time"][1:] == one["time"]
    assert a["states"] + b["states"][1:] == one["states"]
    assert a["controls"] + b["controls"][1:] == one["controls"]
    assert [p["segments"] for p in two] == [20, 20]
