"""Solving, and the CLI's commands (compare, bench, sweep) in process, through the extension."""

import csv
import json
import operator
import os
import re
import tempfile
from typing import NamedTuple

from ._extension import InputError, native
from .problem import Problem, ProblemFile, load_problem, setting_text
from .solution import SOLUTION_FORMAT, SOLUTION_FORMATS, Solution


def problems():
    """Every registered problem: name, description, settings, cases, default transcription."""
    return native().problems()


def register(problem):
    """Registers a Problem or a problem file with the engine (replacing an earlier one of the same
    name) and returns its name, which the CLI's commands then accept in this process."""
    if isinstance(problem, (Problem, ProblemFile)):
        return native().register_problem(problem.json_text())
    raise InputError("register() takes a lobatto.Problem or a problem file from lobatto.load_problem, got %r" % (problem,))


def _problem_name(problem):
    """A registered name for a name, a path to a problem file, a Problem or a loaded file."""
    if isinstance(problem, (Problem, ProblemFile)):
        return register(problem)
    if isinstance(problem, os.PathLike) or (isinstance(problem, str) and problem.endswith(".json") and os.path.isfile(problem)):
        return register(load_problem(problem))
    if isinstance(problem, str):
        return problem
    raise InputError("a problem is a registered name, a lobatto.Problem or a problem file, got %r" % (problem,))


def _segments(segments):
    """An integer, or one per phase, as a list of ints; "N:D" (N segments of degree D, radau) as it is."""
    def one(n):
        if isinstance(n, str) and re.fullmatch(r"[0-9]+:[0-9]+", n):
            return n
        try:
            if isinstance(n, bool):
                raise TypeError
            return operator.index(n)
        except TypeError:
            raise InputError("segments must be an integer, 'N:D' or a list of them, got %r" % (segments,)) from None

    if isinstance(segments, (list, tuple)) or (hasattr(segments, "__iter__") and not isinstance(segments, str)):
        return [one(n) for n in segments]
    return [one(segments)]


def _guess_text(guess):
    if isinstance(guess, Solution):
        return guess.json_text()
    if isinstance(guess, dict):
        if guess.get("format") not in SOLUTION_FORMATS:
            raise InputError("a guess dict must be a solution (format %r), got format %r" % (SOLUTION_FORMAT, guess.get("format")))
        return json.dumps(guess)
    if isinstance(guess, (str, os.PathLike)):
        path = os.fspath(guess)
        if os.path.isdir(path):
            path = os.path.join(path, "solution.json")
        try:
            with open(path, encoding="utf-8") as f:
                return f.read()
        except OSError as error:
            raise InputError("cannot read the guess %s: %s" % (path, error.strerror or error)) from None
    raise InputError("a guess is a Solution, a solution dict or the path of a solution.json, got %r" % (guess,))


def solve(problem, case=None, settings=None, transcription=None, segments=None, solver="ipopt", options=None,
          guess=None, refine=None, refine_passes=None, threads=1, verify=True, scaling=True, presolve=None,
          quiet=False, refine_degrees=None, dense=None, warm_start=None, refine_objective=None,
          refine_warm_start=True):
    """Solves a problem (a registered name, a Problem, a problem file or its path) and returns
    the Solution; as `lobatto solve`, a solve that does not converge returns its last iterate
    with its status (bad input raises lobatto.InputError). Ctrl-C stops the solve at the next
    iteration, with status "interrupted".

    guess= starts from a solution's states and controls; warm_start= (a Solution, a solution
    dict or a path, as guess) from its multipliers too, with the back end's warm-start options
    (--warm-start). refine_objective= and refine_warm_start=False are --refine-objective and
    --no-warm-start."""
    request = {"problem": _problem_name(problem), "solver": solver, "threads": int(threads),
               "verify": bool(verify), "scaling": bool(scaling), "quiet": bool(quiet)}
    if case:
        request["case"] = case
    if settings:
        request["settings"] = {str(k): setting_text(v) for k, v in settings.items()}
    if transcription:
        request["transcription"] = transcription
    if segments is not None:
        request["segments"] = _segments(segments)
    if options:
        request["options"] = {str(k): setting_text(v) for k, v in options.items()}
    if guess is not None and warm_start is not None:
        raise InputError("give guess= or warm_start= (which is the guess with its multipliers), not both")
    if guess is not None:
        request["guess"] = _guess_text(guess)
    if warm_start is not None:
        request["warm_start"] = _guess_text(warm_start)
    if refine_objective:
        request["refine_objective"] = float(refine_objective)
    if not refine_warm_start:
        request["refine_warm_start"] = False
    if refine:
        request["refine"] = float(refine)
    if refine_passes is not None:
        request["refine_passes"] = int(refine_passes)
    if dense is not None:
        request["dense"] = int(dense)
    if refine_degrees is not None:  # (MIN, MAX): radau's ph refinement, as --refine-degrees MIN:MAX
        lo_degree, hi_degree = refine_degrees
        request["refine_degrees"] = "%d:%d" % (int(lo_degree), int(hi_degree))
    if presolve:
        request["presolve"] = presolve
    outcome = native().solve(request)
    text = outcome.json()
    return Solution(json.loads(text), text, outcome)


# ---- the CLI's commands ----


class CommandResult(NamedTuple):
    """What compare/bench/sweep return: the exit code, and the CSV they wrote (path, rows as
    dicts of strings; None and [] when it was not written)."""

    exit_code: int
    path: str
    rows: list


def _value(v, key):
    if isinstance(v, (list, tuple)):
        if key == "segments_meshes":  # compare: meshes separated by ';', phases by ','
            return ";".join(_value(m, "segments") for m in v)
        return ",".join(_value(x, key) for x in v)
    if isinstance(v, (Problem, ProblemFile)):
        return register(v)
    return setting_text(v)


def _flags(options, meshes=False):
    """Keyword options as CLI flags: case="A" -> --case A, settings={...} -> --set k=v ...,
    options={...} -> --solver-option k=v ..., lists joined with commas, True -> a bare flag,
    verify=False -> --no-verify, None/False -> nothing."""
    args = []
    for key, value in options.items():
        if key == "verify":
            if value is False:
                args.append("--no-verify")
            continue
        if value is None or value is False:
            continue
        if key == "settings":
            for k, v in value.items():
                args += ["--set", "%s=%s" % (k, setting_text(v))]
            continue
        if key in ("options", "solver_options"):
            for k, v in value.items():
                args += ["--solver-option", "%s=%s" % (k, setting_text(v))]
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif key == "segments" and meshes and isinstance(value, (list, tuple)):
            args += [flag, _value(value, "segments_meshes")]
        else:
            args += [flag, _value(value, key)]
    return args


def _run(args, csv_path):
    code = native().run([str(a) for a in args])
    rows = []
    if os.path.isfile(csv_path):
        with open(csv_path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    else:
        csv_path = None
    return CommandResult(code, csv_path, rows)


def compare(problem, out, **options):
    """`lobatto compare`: every transcription against mesh size; returns compare.csv's rows.
    segments=[10, 20] are two meshes; [[20, 10], [40, 30]] two meshes of a two-phase problem."""
    out = os.fspath(out)
    return _run(["compare", _problem_name(problem), "--out", out] + _flags(options, meshes=True),
                os.path.join(out, "compare.csv"))


def bench(out=None, **options):
    """`lobatto bench`; problems=[...] may hold Problems. Without `out`, a temporary folder."""
    out = tempfile.mkdtemp(prefix="lobatto-bench-") if out is None else os.fspath(out)
    return _run(["bench", "--out", out] + _flags(options), os.path.join(out, "bench.csv"))


def sweep(problem, grid, out, **options):
    """`lobatto sweep`: grid = {setting: [values] or "START:STOP:COUNT"}; returns sweep.csv's rows."""
    out = os.fspath(out)
    if not grid:
        raise InputError("sweep needs a grid: {setting: [values]} or {setting: 'START:STOP:COUNT'}")
    args = ["sweep", _problem_name(problem), "--out", out]
    for key, values in grid.items():
        args += ["--grid", "%s=%s" % (key, values if isinstance(values, str) else _value(list(values), key))]
    return _run(args + _flags(options), os.path.join(out, "sweep.csv"))
