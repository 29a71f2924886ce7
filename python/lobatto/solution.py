"""Solutions: solution.json (docs/solution-format.md) as Python objects with numpy arrays."""

import json
import math
import os

import numpy as np

from ._extension import InputError, native

SOLUTION_FORMAT = "lobatto-solution/2"
SOLUTION_FORMATS = (SOLUTION_FORMAT, "lobatto-solution/1")  # what is read: /2 written, /1 still read


def _array(rows, width):
    """[point][column] lists (null entries -> NaN) as a 2-D float array, shape (points, width)."""
    a = np.array([[math.nan if v is None else v for v in row] for row in rows], dtype=float)
    return a.reshape(len(rows), width)


def _float(v):
    return math.nan if v is None else float(v)


class _Samples:
    """A phase's samples: time (1-D), states and, for dense output, controls (2-D, [sample][column])."""

    def __init__(self, j, phase):
        self.time = np.array([_float(v) for v in j.get("time", [])], dtype=float)
        self.states = _array(j.get("states", []), len(phase.state_names))
        self.controls = _array(j["controls"], len(phase.control_names)) if "controls" in j else None

    def __repr__(self):
        return "<lobatto samples: %d times>" % len(self.time)


class SolutionPhase:
    """One phase of a solution: time (1-D), states and controls (2-D, [point][state])."""

    def __init__(self, j):
        self.json = j
        self.name = j["name"]
        self.segments = j.get("segments", 0)
        self.state_names = list(j.get("state_names", []))
        self.control_names = list(j.get("control_names", []))
        self.time = np.array([_float(v) for v in j.get("time", [])], dtype=float)
        self.states = _array(j.get("states", []), len(self.state_names))
        self.controls = _array(j.get("controls", []), len(self.control_names))
        self.mesh = np.array(j["mesh"], dtype=float) if j.get("mesh") is not None else None
        # radau: each segment's degree, the costates [point][state] and the Hamiltonian [point]
        self.degrees = np.array(j["degrees"], dtype=int) if j.get("degrees") is not None else None
        self.costates = _array(j["costates"], len(self.state_names)) if j.get("costates") is not None else None
        self.hamiltonian = np.array(j["hamiltonian"], dtype=float) if j.get("hamiltonian") is not None else None
        # dense output (each segment's own interpolants) and the simulated (re-integrated) trajectory
        self.dense = _Samples(j["dense"], self) if isinstance(j.get("dense"), dict) else None
        self.simulation = _Samples(j["simulation"], self) if isinstance(j.get("simulation"), dict) else None
        # units as declared ("" for none), and the problem's derived outputs at the dense samples
        self.time_unit = j.get("time_unit", "")
        self.state_units = list(j.get("state_units", [""] * len(self.state_names)))
        self.control_units = list(j.get("control_units", [""] * len(self.control_names)))
        out = j.get("outputs")
        self.output_names = list(out["names"]) if isinstance(out, dict) else []
        self.output_units = list(out["units"]) if isinstance(out, dict) else []
        self.outputs = _array(out["values"], len(self.output_names)) if isinstance(out, dict) else None

    def __repr__(self):
        return "<lobatto.SolutionPhase %r: %d points, states %s, controls %s>" % (
            self.name, len(self.time), ", ".join(self.state_names), ", ".join(self.control_names))

    def state(self, name):
        """A state's values at every point (1-D array)."""
        return self.states[:, self._column(name, self.state_names, "state")]

    def control(self, name):
        return self.controls[:, self._column(name, self.control_names, "control")]

    def _column(self, name, names, kind):
        if name not in names:
            raise InputError("phase '%s' has no %s '%s'; %ss: %s" % (self.name, kind, name, kind, ", ".join(names) or "none"))
        return names.index(name)


class SolutionPhases:
    """The phases of a solution, indexable by position or by name."""

    def __init__(self, phases):
        self._phases = phases

    def __len__(self):
        return len(self._phases)

    def __iter__(self):
        return iter(self._phases)

    def __getitem__(self, key):
        if isinstance(key, str):
            for p in self._phases:
                if p.name == key:
                    return p
            raise InputError("the solution has no phase '%s'; phases: %s" % (key, ", ".join(self.names) or "none"))
        return self._phases[key]

    @property
    def names(self):
        return [p.name for p in self._phases]

    def __repr__(self):
        return "<phases %s>" % ", ".join(self.names)


class Solution:
    """A solution: the fields of solution.json as attributes, phases as numpy arrays.

    `json` is the whole dict. A solution returned by lobatto.solve also has summary_text() (the
    summary the CLI prints) and saves exactly as the CLI does.
    """

    def __init__(self, j, text=None, outcome=None):
        if not isinstance(j, dict) or j.get("format") not in SOLUTION_FORMATS:
            fmt = j.get("format") if isinstance(j, dict) else None
            raise InputError("not a lobatto solution (format %r, expected %r)" % (fmt, SOLUTION_FORMAT))
        self.json = j
        self._text = text
        self._outcome = outcome
        self.problem = j.get("problem", "")
        self.case = j.get("case", "")
        self.settings = dict(j.get("settings", {}))
        self.transcription = j.get("transcription", "")
        self.solver = j.get("solver", "")
        self.status = j.get("status", "")
        self.message = j.get("message", "")
        self.objective = _float(j.get("objective"))
        self.iterations = j.get("iterations", 0)
        self.solve_seconds = _float(j.get("solve_seconds"))
        self.max_violation = _float(j.get("max_violation"))
        self.nlp = dict(j.get("nlp", {}))
        self.largest_violations = list(j.get("largest_violations", []))
        self.parameters = np.array([_float(v) for v in j.get("parameters", [])], dtype=float)
        self.verification = dict(j.get("verification", {}))
        self.link_verification = list(j.get("link_verification", []))
        # a refined solve's record (tolerance, max_passes, met, passes), None without refine=
        self.refinement = j.get("refinement")
        self.summary = dict(j.get("summary", {}))
        self.phases = SolutionPhases([SolutionPhase(p) for p in j.get("phases", [])])

    @property
    def converged(self):
        """Only status "optimal" counts as converged (as the CLI's exit code 0)."""
        return self.status == "optimal"

    def __repr__(self):
        return "<lobatto.Solution %s: %s, objective %r, %d iterations>" % (
            self.problem, self.status, self.objective, self.iterations)

    def json_text(self):
        """solution.json's text (as the engine wrote it, when it did)."""
        if self._text is None:
            self._text = json.dumps(self.json, sort_keys=True, indent=1)
        return self._text

    def summary_text(self):
        """The summary `lobatto solve` prints (for a solution returned by lobatto.solve)."""
        if self._outcome is None:
            raise InputError("summary_text() is for a solution returned by lobatto.solve; this one was read from a file")
        return self._outcome.summary_text()

    def save(self, directory, force=False):
        """Writes DIR/solution.json and one CSV per phase, as `lobatto solve --out DIR` does, and
        returns the solution.json written. As there, a solution that did not converge goes to
        DIR/failed/ when DIR holds a converged one (unless force)."""
        directory = os.fspath(directory)
        if self._outcome is not None:
            return self._outcome.save(directory, force)
        target = os.path.join(directory, "solution.json")
        if not self.converged and not force and _is_converged_file(target):
            directory = os.path.join(directory, "failed")
            target = os.path.join(directory, "solution.json")
        native().save_solution(self.json_text(), directory)
        return target


def _is_converged_file(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f).get("status") == "optimal"
    except (OSError, ValueError, AttributeError):
        return False


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as error:
        raise InputError("cannot read %s: %s" % (path, error.strerror or error)) from None
    try:
        return json.loads(text), text
    except ValueError as error:
        raise InputError("%s is not JSON: %s" % (path, error)) from None


def load(path):
    """Reads a solution.json (the file, or a folder holding one); other files are refused."""
    path = os.fspath(path)
    if os.path.isdir(path):
        path = os.path.join(path, "solution.json")
    j, text = _read_json(path)
    fmt = j.get("format") if isinstance(j, dict) else None
    if fmt not in SOLUTION_FORMATS:
        hint = ""
        if isinstance(fmt, str) and fmt.startswith("lobatto-problem/"):
            hint = "; it is a problem file, read by lobatto.load_problem"
        raise InputError("%s is not a lobatto solution (format %r, expected %r)%s" % (path, fmt, SOLUTION_FORMAT, hint))
    for key in ("phases", "status", "objective"):
        if key not in j:
            raise InputError("%s is not a complete lobatto solution: no '%s'" % (path, key))
    return Solution(j, text)
