#!/usr/bin/env python3
"""Checks a solution.json against docs/solution-format.md ("lobatto-solution/2", or a "/1" file):
every documented field with its type, consistent sizes, increasing times, finite points, the mesh
fractions, the verification's shape; in a /2 file also the multipliers, and each phase's dense
output, simulation, costates and Hamiltonian where present. The repository's own check, so that its tests need nothing outside it;
../shared/tools/validate-solution.py, where present, is run as well (tests/cli/validate.sh).

usage: check_solution.py SOLUTION.json [--problem NAME]
Exit 0 and "ok: ..." when the file has the documented shape, else 1 and one line per defect.
The numbers themselves are not judged, only their form."""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_manifest import mismatches  # noqa: E402

STATUSES = {"optimal", "acceptable", "infeasible", "iteration_limit", "time_limit", "interrupted", "failed",
            "refinement_not_met"}
TOP = {"format": str, "problem": str, "case": str, "settings": dict, "transcription": str, "solver": str,
       "status": str, "message": str, "objective": (int, float, type(None)), "iterations": int,
       "solve_seconds": (int, float), "max_violation": (int, float, type(None)), "nlp": dict,
       "largest_violations": list, "phases": list, "parameters": list, "verification": dict, "summary": dict}
NLP = ("variables", "constraints", "jacobian_nonzeros", "hessian_nonzeros")
# What lunar-transfer's summary and phases hold (docs/lunar-transfer.md).
LUNAR_SUMMARY = ("tof_days", "mass_ratio", "departure_days_after_perigee", "arrival_days_after_perigee",
                 "earth_revolutions", "moon_revolutions")
LUNAR_STATES = ["a", "l", "P1", "P2", "Q1", "Q2", "Gamma"]
FORMATS = ("lobatto-solution/2", "lobatto-solution/1")
PHASE = {"name": str, "segments": int, "time": list, "state_names": list, "control_names": list, "states": list,
         "controls": list, "mesh": list}


# The provenance block (optional: files written before it lack it), field by field.
PROVENANCE = {"lobatto_version": str, "git_commit": str, "git_dirty": bool, "compiler": str, "build_type": str,
              "build_flags": str, "solver": dict, "solver_options": dict, "date": str, "command_line": list}


def check_provenance(p):
    if not isinstance(p, dict):
        return ["provenance is not an object"]
    bad = ["provenance.%s missing or not a %s" % (k, kind.__name__)
           for k, kind in PROVENANCE.items() if not isinstance(p.get(k), kind)]
    commit = p.get("git_commit")
    if isinstance(commit, str) and commit != "unknown" and not re.fullmatch(r"[0-9a-f]{40}", commit):
        bad.append("provenance.git_commit %r is neither 40 hex digits nor 'unknown'" % commit)
    if isinstance(p.get("date"), str) and not re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", p["date"]):
        bad.append("provenance.date %r is not ISO 8601 UTC (YYYY-MM-DDTHH:MM:SSZ)" % p["date"])
    solver = p.get("solver")
    if isinstance(solver, dict) and not (isinstance(solver.get("name"), str) and isinstance(solver.get("version"), str)):
        bad.append("provenance.solver is not {name, version}")
    if isinstance(p.get("solver_options"), dict) and any(not isinstance(v, str) for v in p["solver_options"].values()):
        bad.append("a provenance.solver_options value is not a string")
    if isinstance(p.get("command_line"), list) and any(not isinstance(a, str) for a in p["command_line"]):
        bad.append("a provenance.command_line argument is not a string")
    return bad


def check_refinement(r, phases):
    """The record of a refined solve: its tolerance, whether it was met, and each pass."""
    if not (isinstance(r, dict) and is_number(r.get("tolerance")) and isinstance(r.get("met"), bool)
            and isinstance(r.get("max_passes"), int) and isinstance(r.get("passes"), list) and r["passes"]):
        return ["refinement is not {tolerance, max_passes, met, passes (at least one)}"]
    bad = []
    for k, p in enumerate(r["passes"]):
        ok = (isinstance(p, dict) and p.get("pass") == k and p.get("status") in STATUSES
              and isinstance(p.get("iterations"), int) and is_number(p.get("seconds"))
              and isinstance(p.get("segments"), list) and len(p["segments"]) == phases
              and isinstance(p.get("max_error"), list) and len(p["max_error"]) == phases
              and all(e is None or is_number(e) for e in p["max_error"]))
        if not ok:
            bad.append("refinement.passes[%d] is not {pass = %d, segments and max_error per phase, objective, "
                       "iterations, status, seconds}" % (k, k))
    return bad


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def is_table(rows, width):
    return isinstance(rows, list) and all(
        isinstance(r, list) and len(r) == width and all(is_number(v) and math.isfinite(v) for v in r) for r in rows)


def check_samples(block, where, names, widths, bad):
    """A {time, <name>: [sample][width]} block: increasing finite times, one row per time."""
    if not isinstance(block, dict):
        bad.append("%s is not an object" % where)
        return
    t = block.get("time")
    if not isinstance(t, list) or len(t) < 2 or not all(is_number(v) and math.isfinite(v) for v in t):
        bad.append("%s.time is not a list of finite numbers" % where)
        return
    if any(b < a for a, b in zip(t, t[1:])):
        bad.append("%s.time is decreasing" % where)
    for name, width in zip(names, widths):
        rows = block.get(name)
        if not is_table(rows, width) or len(rows) != len(t):
            bad.append("%s.%s is not %d rows of %d finite numbers" % (where, name, len(t), width))


def check_phase_v2(p, where, nx, nu):
    bad = []
    n = len(p.get("time", []))
    if "costates" in p or "hamiltonian" in p:
        if not is_table(p.get("costates"), nx) or len(p["costates"]) != n:
            bad.append("%s: costates is not %d rows of %d finite numbers" % (where, n, nx))
        h = p.get("hamiltonian")
        if not isinstance(h, list) or len(h) != n or not all(is_number(v) and math.isfinite(v) for v in h):
            bad.append("%s: hamiltonian is not %d finite numbers" % (where, n))
    if "dense" not in p:
        bad.append("%s: no dense output" % where)
    else:
        check_samples(p["dense"], where + ".dense", ("states", "controls"), (nx, nu), bad)
        d = p["dense"].get("time") if isinstance(p["dense"], dict) else None
        if isinstance(d, list) and n and d and (d[0] != p["time"][0] or d[-1] != p["time"][-1]):
            bad.append("%s.dense does not span the phase's points" % where)
    if "simulation" in p:
        check_samples(p["simulation"], where + ".simulation", ("states",), (nx,), bad)
    return bad


def check_multipliers(m):
    if not isinstance(m, dict) or not isinstance(m.get("constraints"), list):
        return ["multipliers.constraints is missing or not a list"]
    for kind in ("constraints", "defects"):
        for i, e in enumerate(m.get(kind, [])):
            if not (isinstance(e, dict) and isinstance(e.get("name"), str) and is_number(e.get("value"))):
                return ["multipliers.%s[%d] is not {name, value}" % (kind, i)]
            bad = check_place(e, "multipliers.%s[%d]" % (kind, i))
            if bad:
                return bad
    # A solve with multipliers has those of the defects too (a file written before 2026-12-25 has no list).
    if m["constraints"] and "defects" in m and not m["defects"]:
        return ["multipliers.defects is empty while multipliers.constraints is not"]
    for i, e in enumerate(m.get("bounds", [])):
        if not (isinstance(e, dict) and isinstance(e.get("name"), str) and is_number(e.get("lower")) and
                is_number(e.get("upper")) and e["lower"] >= 0 and e["upper"] >= 0):
            return ["multipliers.bounds[%d] is not {name, lower >= 0, upper >= 0}" % i]
        bad = check_place(e, "multipliers.bounds[%d]" % i)
        if bad:
            return bad
    return []


def check_place(e, where):
    """A multiplier's place (docs/solution-format.md): phase and family together, tau in [0, 1]."""
    if "family" not in e:
        return [] if "tau" not in e else ["%s has a tau but no family" % where]
    if not (isinstance(e.get("phase"), str) and isinstance(e["family"], str)):
        return ["%s: its place is not {phase, family[, tau, density, weight]}" % where]
    if "tau" in e and not (is_number(e["tau"]) and 0 <= e["tau"] <= 1):
        return ["%s: tau %r is not in [0, 1]" % (where, e["tau"])]
    if "weight" in e and not (is_number(e["weight"]) and e["weight"] >= 0):
        return ["%s: weight %r is not >= 0" % (where, e["weight"])]
    return []


def check(s, problem=None):
    bad = []
    if not isinstance(s, dict):
        return ["the document is not a JSON object"]
    for k, kind in TOP.items():
        if k not in s:
            bad.append("missing field '%s'" % k)
        elif not isinstance(s[k], kind) or isinstance(s[k], bool):
            bad.append("'%s' is a %s" % (k, type(s[k]).__name__))
    if s.get("format") not in FORMATS:
        bad.append("format is %r, expected one of %s" % (s.get("format"), ", ".join(repr(f) for f in FORMATS)))
    v2 = s.get("format") == FORMATS[0]
    if v2:
        bad += check_multipliers(s.get("multipliers"))
    if s.get("status") not in STATUSES:
        bad.append("status %r is none of %s" % (s.get("status"), ", ".join(sorted(STATUSES))))
    if "refinement" in s:
        bad += check_refinement(s["refinement"], len(s.get("phases", [])))
    if problem is not None and s.get("problem") != problem:
        bad.append("problem is %r, expected %r" % (s.get("problem"), problem))
    if any(not isinstance(v, str) for v in s.get("settings", {}).values()):
        bad.append("a setting's value is not a string")
    for k in NLP:
        v = s.get("nlp", {}).get(k) if isinstance(s.get("nlp"), dict) else None
        if not isinstance(v, int) or isinstance(v, bool) or v < 0:
            bad.append("nlp.%s is not a non-negative integer" % k)
    for i, w in enumerate(s.get("largest_violations", [])):
        if not (isinstance(w, dict) and isinstance(w.get("name"), str) and is_number(w.get("value")) and w["value"] > 0):
            bad.append("largest_violations[%d] is not {name, positive value}" % i)
    if any(not is_number(v) for v in s.get("parameters", [])):
        bad.append("a parameter is not a number")
    names = []
    for i, p in enumerate(s.get("phases", [])):
        where = "phases[%d]" % i
        if not isinstance(p, dict):
            bad.append("%s is not an object" % where)
            continue
        names.append(p.get("name"))
        where += " (%s)" % p.get("name")
        for k, kind in PHASE.items():
            if not isinstance(p.get(k), kind):
                bad.append("%s: '%s' missing or not a %s" % (where, k, kind.__name__))
        t, xs, us = p.get("time", []), p.get("states", []), p.get("controls", [])
        if not (len(t) == len(xs) == len(us)) or len(t) < 2:
            bad.append("%s: time/states/controls lengths %d/%d/%d" % (where, len(t), len(xs), len(us)))
        if not all(is_number(v) and math.isfinite(v) for v in t):
            bad.append("%s: a time is not a finite number" % where)
        elif any(b <= a for a, b in zip(t, t[1:])):
            bad.append("%s: time is not strictly increasing" % where)
        nx, nu = len(p.get("state_names", [])), len(p.get("control_names", []))
        if len(set(p.get("state_names", []) + p.get("control_names", []))) != nx + nu:
            bad.append("%s: state and control names are not distinct" % where)
        if any(not isinstance(x, list) or len(x) != nx for x in xs) or any(not isinstance(u, list) or len(u) != nu for u in us):
            bad.append("%s: a state or control row does not match its names" % where)
        elif any(not (is_number(v) and math.isfinite(v)) for row in xs + us for v in row):
            bad.append("%s: non-finite numbers in the states or controls" % where)
        if v2:
            bad += check_phase_v2(p, where, nx, nu)
        mesh = p.get("mesh", [])
        if isinstance(mesh, list) and mesh:
            if len(mesh) != p.get("segments") or any(not is_number(f) or f <= 0 for f in mesh) or abs(sum(mesh) - 1) > 1e-9:
                bad.append("%s: mesh is not %s positive fractions summing to 1" % (where, p.get("segments")))
    if s.get("problem") == "lunar-transfer":
        if names != ["earth-departure", "lunar-arrival"]:
            bad.append("lunar-transfer phases are %s, expected earth-departure, lunar-arrival" % names)
        bad += ["summary lacks '%s'" % k for k in LUNAR_SUMMARY if k not in s.get("summary", {})]
        bad += ["%s: state_names %s" % (p.get("name"), p.get("state_names"))
                for p in s.get("phases", []) if isinstance(p, dict) and p.get("state_names") != LUNAR_STATES]
    if "provenance" in s:
        bad += check_provenance(s["provenance"])
    if "solve_time" in s:  # optional: files written before 2026-12-25 lack it
        t = s["solve_time"]
        keys = ("evaluation_seconds", "derivative_seconds", "factorization_seconds", "backsolve_seconds")
        if not isinstance(t, dict) or any(not isinstance(t.get(k), (int, float)) or t[k] < 0 for k in keys):
            bad.append("solve_time is not {%s} of non-negative numbers" % ", ".join(keys))
    ver = s.get("verification", {})
    for phase, v in ver.items() if isinstance(ver, dict) else []:
        if phase not in names:
            bad.append("verification names a phase '%s' that the solution does not have" % phase)
        for k in ("max_abs_error", "final_abs_error"):
            errors = v.get(k) if isinstance(v, dict) else None
            if not isinstance(errors, dict) or any(not (is_number(e) or e is None) for e in errors.values()):
                bad.append("verification.%s.%s is not an object of numbers" % (phase, k))
    return bad


def check_files(s, folder):
    """The CSVs beside a solution.json are its own: each listed in its `files` with that size and
    FNV-1a checksum (a set cut short or mixed with another run's fails here)."""
    files = s.get("files") if isinstance(s, dict) else None
    if files is None:
        return []
    if not isinstance(files, dict):
        return ["files is not an object"]
    return ["files.%s: %s%s" % (name, name, why) for name, why in mismatches(folder, files)]


def main(argv):
    if len(argv) < 2 or (len(argv) > 2 and (len(argv) != 4 or argv[2] != "--problem")):
        print(__doc__.strip())
        return 2
    try:
        with open(argv[1]) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        print("cannot read %s: %s" % (argv[1], e))
        return 1
    bad = check(s, argv[3] if len(argv) == 4 else None) + check_files(s, os.path.dirname(argv[1]))
    for b in bad:
        print(b)
    if not bad:
        print("ok: %s, %d phases" % (s.get("problem"), len(s.get("phases", []))))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
