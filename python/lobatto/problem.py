"""Problems built in Python: phases, parameters, links, the objective, settings and cases.

The names mirror the C++ `Phase` and `Problem` (framework/phase.h, framework/problem.h). Builder
calls may come in any order: the functions are traced, and every name resolved, when the problem
is written (`to_json()`, `save()`, or a solve), into the JSON of docs/problem-format.md.
"""

import inspect
import json
import math
import os

import numpy as np

from . import graph as _graph
from .symbolic import InputError, Sym, Vector, is_number, tracing

FORMAT = "lobatto-problem/1"
TRANSCRIPTIONS = ("trapezoid", "hermite-simpson", "gauss-lobatto-7")


def setting_text(v):
    """A setting's or option's value as the engine reads it: strings as given, numbers by repr."""
    if isinstance(v, str):
        return v
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, Sym):
        raise InputError("a setting's value must be a plain number or a string, not an expression (%r)" % (v,))
    if is_number(v):
        if isinstance(v, (int, np.integer)):
            return str(int(v))
        return repr(float(v))
    raise InputError("a setting's value must be a number or a string, got a %s (%r)" % (type(v).__name__, v))


class Var:
    """A state or control: name, bounds (None: unbounded), scale (0: automatic), period and unit.

    As lobatto::VariableSpec: `period` > 0 declares an angle-like control, unchanged by
    u -> u + period (see docs/tutorial.md); `unit` (e.g. "km") is written with the solution.
    """

    __slots__ = ("name", "lower", "upper", "scale", "period", "unit")

    def __init__(self, name, lower=None, upper=None, scale=0.0, period=0.0, unit=""):
        if not isinstance(name, str) or not name:
            raise InputError("a state or control needs a non-empty name, got %r" % (name,))
        if not isinstance(unit, str):
            raise InputError("the unit of %r must be a string such as 'km', got %r" % (name, unit))
        self.name, self.lower, self.upper, self.scale, self.period = name, lower, upper, scale, period
        self.unit = unit

    @classmethod
    def of(cls, spec, kind, owner):
        if isinstance(spec, Var):
            return spec
        if isinstance(spec, str):
            return cls(spec)
        if isinstance(spec, (tuple, list)) and 1 <= len(spec) <= 6:
            return cls(*spec)
        raise InputError(
            "%s: a %s is a Var, a name, or a tuple (name, lower, upper[, scale[, period[, unit]]]), got %r"
            % (owner, kind, spec)
        )

    def to_json(self, what):
        j = {
            "name": self.name,
            "lower": _graph.number(self.lower, what + " lower bound", "lower"),
            "upper": _graph.number(self.upper, what + " upper bound", "upper"),
            "scale": _graph.number(self.scale, what + " scale"),
            "period": _graph.number(self.period, what + " period"),
        }
        if self.unit:
            j["unit"] = self.unit
        return j

    def __repr__(self):
        return "Var(%r, %r, %r, scale=%r, period=%r, unit=%r)" % (
            self.name, self.lower, self.upper, self.scale, self.period, self.unit)


# ---- calling the user's functions ----


def _form(f, counts, what, shapes):
    """Which of the allowed argument counts f takes: the smallest that its required positional
    parameters fit (a parameter with a default is not passed)."""
    if not callable(f):
        raise InputError("%s must be a function taking %s, got a %s" % (what, shapes, type(f).__name__))
    try:
        sig = inspect.signature(f)
    except (TypeError, ValueError):
        raise InputError("%s: cannot read the parameters of %r; pass a function taking %s" % (what, f, shapes)) from None
    required = positional = 0
    varargs = False
    for prm in sig.parameters.values():
        if prm.kind in (prm.POSITIONAL_ONLY, prm.POSITIONAL_OR_KEYWORD):
            positional += 1
            required += prm.default is prm.empty
        elif prm.kind == prm.VAR_POSITIONAL:
            varargs = True
        elif prm.kind == prm.KEYWORD_ONLY and prm.default is prm.empty:
            raise InputError("%s has a keyword-only parameter '%s' without a default; it must take %s" % (what, prm.name, shapes))
    for n in sorted(counts):
        if required <= n and (n <= positional or varargs):
            return n
    raise InputError("%s takes %d argument%s; it must take %s" % (what, required, "" if required == 1 else "s", shapes))


def _values(result, what):
    """A function's returned values as a list (a list, tuple, 1-D array, or one value)."""
    if isinstance(result, np.ndarray):
        if result.ndim > 1:
            raise InputError("%s returned an array of shape %s; it must return a flat list of values" % (what, result.shape))
        values = [result[()]] if result.ndim == 0 else list(result)
    elif isinstance(result, (list, tuple, Vector)):
        values = list(result)
    else:
        values = [result]
    for i, v in enumerate(values):
        if not (isinstance(v, Sym) or is_number(v)):
            if len(values) == 1:
                raise InputError("%s returned %r; it must return %s" % (what, v, "numbers or lobatto expressions"))
            raise InputError("%s returned a %s (%r) as value %d; values must be numbers or lobatto expressions"
                             % (what, type(v).__name__, v, i))
    return values


def _one(result, what):
    values = _values(result, what)
    if len(values) != 1:
        raise InputError("%s returned %d values; it must return one value" % (what, len(values)))
    return values[0]


def _names(items):
    return ", ".join(v.name for v in items) or "none"


# ---- phases ----


class Phase:
    """A phase: states, controls, times, endpoint conditions, dynamics, path constraints,
    integral cost, mesh and guess. Created by Problem.phase(name); every method returns the
    phase, so calls chain as in C++."""

    def __init__(self, problem, name):
        self._problem = problem
        self.name = name
        self._states = []
        self._controls = []
        self._t0 = (0.0, 0.0, None)
        self._tf = None
        self._time_period = None
        self._time_unit = ""
        self._ends = {"initial": [], "final": []}  # endpoint bound calls, applied in order
        self._dynamics = None
        self._path = []
        self._boundary = []
        self._integral = None
        self._integral_constraints = []
        self._end_points = []
        self._smoothness = {}  # control name -> [rate lower, rate upper, continuous, rate continuous]
        self._control_ends = []  # (end, control, lower, upper)
        self._segments = 10
        self._degrees = None
        self._mesh = None
        self._guess = None

    def __repr__(self):
        return "<lobatto.Phase %r: states %s; controls %s>" % (self.name, _names(self._states), _names(self._controls))

    def _what(self, text):
        return "phase '%s' %s" % (self.name, text)

    # -- variables --
    def states(self, specs):
        self._states = [Var.of(s, "state", self._what("states")) for s in specs]
        return self

    def controls(self, specs):
        self._controls = [Var.of(s, "control", self._what("controls")) for s in specs]
        return self

    @property
    def state_names(self):
        return [v.name for v in self._states]

    @property
    def control_names(self):
        return [v.name for v in self._controls]

    # -- times --
    def time(self, t0, tf):
        """Both times fixed."""
        self.initial_time(t0, t0)
        return self.final_time(tf, tf)

    def initial_time(self, lower, upper, guess=None):
        self._t0 = (lower, upper, guess)
        return self

    def final_time(self, lower, upper, guess=None):
        self._tf = (lower, upper, guess)
        return self

    def time_unit(self, unit):
        """The unit of the phase's time (e.g. "s"), written with the solution."""
        if not isinstance(unit, str):
            raise InputError("%s: time_unit takes a string such as 's', got %r" % (self._what("time unit"), unit))
        self._time_unit = unit
        return self

    def time_period(self, period):
        """The phase is unchanged when all its times shift by `period` (see Phase::time_period)."""
        self._time_period = period
        return self

    # -- endpoint conditions --
    def initial(self, *args):
        """initial([value per state]) fixes the initial states (None: free), or
        initial(name, f(x, t[, p]), lower, upper) adds an initial-point condition."""
        return self._end("initial", args)

    def final(self, *args):
        """final([value per state]), or final(name, f(x, t[, p]), lower, upper)."""
        return self._end("final", args)

    def _end(self, end, args):
        if len(args) == 1:
            self._ends[end].append(("values", args[0]))
            return self
        if len(args) == 4 and isinstance(args[0], str):
            name, f, lower, upper = args
            what = self._what("%s condition '%s'" % (end, name))
            n = _form(f, (2, 3), what, "(x, t) or (x, t, p)")
            self._boundary.append((name, end, f, n, lower, upper))
            return self
        raise InputError("phase '%s': %s() takes a list of values (one per state) or (name, function, lower, upper), "
                         "got %d arguments" % (self.name, end, len(args)))

    def initial_state(self, state, lower, upper=Ellipsis):
        """Bounds on one initial state by name: (state, value) fixes it, (state, lower, upper)."""
        self._ends["initial"].append(("state", state, lower, lower if upper is Ellipsis else upper))
        return self

    def final_state(self, state, lower, upper=Ellipsis):
        self._ends["final"].append(("state", state, lower, lower if upper is Ellipsis else upper))
        return self

    def boundary(self, name, f, lower, upper):
        """lower <= f(x0, t0, xf, tf[, p]) <= upper."""
        what = self._what("boundary '%s'" % name)
        n = _form(f, (4, 5), what, "(x0, t0, xf, tf) or (x0, t0, xf, tf, p)")
        self._boundary.append((name, "both", f, n, lower, upper))
        return self

    # -- along the phase --
    def dynamics(self, f):
        """f(x, u, t) or f(x, u, p, t), returning one derivative per state."""
        self._dynamics = (f, _form(f, (3, 4), self._what("dynamics"), "(x, u, t) or (x, u, p, t)"))
        return self

    def path(self, name, f, lower, upper):
        """lower <= f(x, u, t) (or f(x, u, p, t)) <= upper along the phase."""
        what = self._what("path '%s'" % name)
        self._path.append((name, f, _form(f, (3, 4), what, "(x, u, t) or (x, u, p, t)"), lower, upper))
        return self

    def integral_cost(self, f):
        """Adds the integral of f(x, u, t) (or f(x, u, p, t)) over the phase to the objective."""
        self._integral = (f, _form(f, (3, 4), self._what("integral cost"), "(x, u, t) or (x, u, p, t)"))
        return self

    def integral_constraint(self, name, f, lower, upper):
        """lower <= the integral of f(x, u, t) (or f(x, u, p, t)) over the phase <= upper: an
        isoperimetric constraint, by the transcription's quadrature."""
        what = self._what("integral constraint '%s'" % name)
        self._integral_constraints.append((name, f, _form(f, (3, 4), what, "(x, u, t) or (x, u, p, t)"), lower, upper))
        return self

    def initial_point(self, name, f, lower, upper):
        """lower <= f(x, u, t) (or f(x, u, p, t)) <= upper at the phase's first point only: an end
        condition that reads the controls."""
        return self._end_point("initial", name, f, lower, upper)

    def final_point(self, name, f, lower, upper):
        """lower <= f(x, u, t) (or f(x, u, p, t)) <= upper at the phase's last point only."""
        return self._end_point("final", name, f, lower, upper)

    def _end_point(self, end, name, f, lower, upper):
        what = self._what("%s point '%s'" % (end, name))
        self._end_points.append((name, end, f, _form(f, (3, 4), what, "(x, u, t) or (x, u, p, t)"), lower, upper))
        return self

    def initial_control(self, control, lower, upper=Ellipsis):
        """Bounds on a control at the phase's first point: (control, value) fixes it, (control,
        lower, upper) bounds it, within the control's own bounds."""
        self._control_ends.append(("initial", control, lower, lower if upper is Ellipsis else upper))
        return self

    def final_control(self, control, lower, upper=Ellipsis):
        """Bounds on a control at the phase's last point."""
        self._control_ends.append(("final", control, lower, lower if upper is Ellipsis else upper))
        return self

    # -- controls between points --
    def _smooth(self, control, what):
        if not isinstance(control, str):
            raise InputError(self._what("%s: the control is named by a string, got %r" % (what, control)))
        return self._smoothness.setdefault(control, [None, None, False, False])

    def control_rate(self, control, lower, upper):
        """lower <= du/dt <= upper for a control, at every point of every segment (the rate of the
        segment's control interpolant)."""
        entry = self._smooth(control, "control_rate()")
        entry[0], entry[1] = lower, upper
        return self

    def control_continuity(self, control, rate=False):
        """The control's interpolants meet between segments (radau's otherwise need not), and with
        rate=True their rates too."""
        entry = self._smooth(control, "control_continuity()")
        entry[2] = True
        entry[3] = entry[3] or bool(rate)
        return self

    # -- mesh and guess --
    def segments(self, n):
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise InputError("phase '%s': segments must be an integer of at least 1, got %r" % (self.name, n))
        self._segments, self._mesh = int(n), None
        if self._degrees is not None and len(self._degrees) > 1 and len(self._degrees) != n:
            self._degrees = None  # as Phase::segments does: per-segment degrees that no longer fit
        return self

    def segment_degrees(self, degrees):
        """The polynomial degree of each segment for transcription='radau': one integer for every
        segment, or a list with one per segment."""
        d = [degrees] if isinstance(degrees, (int, np.integer)) else list(degrees)
        if not d or any(isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1 for v in d):
            raise InputError("phase '%s': segment degrees are an integer of at least 1 or a list of them, got %r"
                             % (self.name, degrees))
        self._degrees = [int(v) for v in d]
        return self

    def mesh(self, fractions):
        """Segment lengths as fractions of the phase (normalised to sum 1)."""
        f = [_graph.number(v, self._what("mesh")) for v in fractions]
        if not f or any(not isinstance(v, float) or not v > 0 for v in f):
            raise InputError("phase '%s': a mesh is a non-empty list of positive numbers, got %r" % (self.name, fractions))
        self._mesh, self._segments = f, None
        if self._degrees is not None and len(self._degrees) > 1 and len(self._degrees) != len(f):
            self._degrees = None
        return self

    def guess(self, time, states, controls=None):
        """Initial guess: states (and controls) at the given times, interpolated onto the mesh.
        Rows are [point][state]; numpy arrays are accepted."""
        self._guess = (time, states, controls)
        return self

    # -- writing --
    def _leaves(self, op, specs, kind, k=None):
        syms = [Sym(op, (i,) if k is None else (i, k), label=v.name) for i, v in enumerate(specs)]
        return Vector(syms, [v.name for v in specs], kind, "phase '%s'" % self.name)

    def _endpoint(self, end, k):
        op = "x0" if end == "initial" else "xf"
        x = self._leaves(op, self._states, "state", k)
        t = Sym("t0" if end == "initial" else "tf", (k,), label="%s of %s" % ("t0" if end == "initial" else "tf", self.name))
        return x, t

    def _end_bounds(self, end):
        lower = [v.lower for v in self._states]
        upper = [v.upper for v in self._states]
        for call in self._ends[end]:
            if call[0] == "values":
                values = call[1]
                values = values.tolist() if isinstance(values, np.ndarray) else list(values)
                if len(values) != len(self._states):
                    raise InputError("phase '%s': %s() takes %d values (one per state: %s), got %d"
                                     % (self.name, end, len(self._states), _names(self._states), len(values)))
                for i, v in enumerate(values):
                    if v is None or (is_number(v) and math.isnan(float(v))):
                        continue  # free: the state's own bounds
                    lower[i] = upper[i] = v
            else:
                _, state, lo, hi = call
                names = self.state_names
                if state not in names:
                    raise InputError("phase '%s': %s_state('%s'): unknown state; valid: %s"
                                     % (self.name, end, state, _names(self._states)))
                i = names.index(state)
                lower[i], upper[i] = lo, hi
        names = self.state_names
        return {
            "lower": [_graph.number(v, self._what("%s value of '%s' (lower)" % (end, n)), "lower") for v, n in zip(lower, names)],
            "upper": [_graph.number(v, self._what("%s value of '%s' (upper)" % (end, n)), "upper") for v, n in zip(upper, names)],
        }

    def _time_json(self, spec, what):
        lower, upper, guess = spec
        return {
            "lower": _graph.number(lower, self._what(what + " lower bound"), "lower"),
            "upper": _graph.number(upper, self._what(what + " upper bound"), "upper"),
            "guess": _graph.number(guess, self._what(what + " guess")),
        }

    def _guess_json(self):
        time, states, controls = self._guess
        rows = lambda v: v.tolist() if isinstance(v, np.ndarray) else [r.tolist() if isinstance(r, np.ndarray) else list(r) for r in v]
        time = time.tolist() if isinstance(time, np.ndarray) else list(time)
        states = rows(states)
        if controls is None:
            if self._controls:
                raise InputError("phase '%s' guess: controls are needed (one row per time, %d values: %s)"
                                 % (self.name, len(self._controls), _names(self._controls)))
            controls = [[] for _ in time]
        controls = rows(controls)
        for label, table, specs in (("states", states, self._states), ("controls", controls, self._controls)):
            if len(table) != len(time):
                raise InputError("phase '%s' guess: %d times but %d rows of %s" % (self.name, len(time), len(table), label))
            for r, row in enumerate(table):
                if len(row) != len(specs):
                    raise InputError("phase '%s' guess: %s row %d has %d values; it needs one per %s (%d: %s)"
                                     % (self.name, label, r, len(row), label[:-1], len(specs), _names(specs)))
        what = self._what("guess")
        return {
            "time": [_graph.number(v, what + " time") for v in time],
            "states": [[_graph.number(v, what + " state") for v in row] for row in states],
            "controls": [[_graph.number(v, what + " control") for v in row] for row in controls],
        }

    def _to_json(self, k, params):
        if self._dynamics is None:
            raise InputError("phase '%s' has no dynamics: call dynamics(f) with f(x, u, t) returning one value per state" % self.name)
        if self._tf is None:
            raise InputError(
                "phase '%s' has no final time: call time(t0, tf) for fixed times, or final_time(lower, upper[, guess]) "
                "(and initial_time(...) if it is not a fixed 0)" % self.name)
        for kind, specs in (("state", self._states), ("control", self._controls)):
            seen = set()
            for v in specs:
                if v.name in seen:
                    raise InputError("phase '%s': two %ss are named '%s'" % (self.name, kind, v.name))
                seen.add(v.name)
        x = self._leaves("x", self._states, "state")
        u = self._leaves("u", self._controls, "control")
        t = Sym("t", (), label="t")

        def point(f, n, what):
            with tracing(what):
                return f(x, u, params, t) if n == 4 else f(x, u, t)

        j = {
            "name": self.name,
            "states": [v.to_json(self._what("state '%s'" % v.name)) for v in self._states],
            "controls": [v.to_json(self._what("control '%s'" % v.name)) for v in self._controls],
            "initial_time": self._time_json(self._t0, "initial time"),
            "final_time": self._time_json(self._tf, "final time"),
            "initial": self._end_bounds("initial"),
            "final": self._end_bounds("final"),
        }
        what = self._what("dynamics")
        f, n = self._dynamics
        values = _values(point(f, n, what), what)
        if len(values) != len(self._states):
            raise InputError("%s returned %d value%s; it must return one per state (%d: %s)"
                             % (what, len(values), "" if len(values) == 1 else "s", len(self._states), _names(self._states)))
        with tracing(what):
            j["dynamics"] = _graph.graph(values, _graph.point_leaves())
        j["path"] = []
        for name, f, n, lower, upper in self._path:
            what = self._what("path '%s'" % name)
            value = _one(point(f, n, what), what)
            with tracing(what):
                fn = _graph.graph([value], _graph.point_leaves())
            j["path"].append({"name": name, "function": fn, "lower": _graph.number(lower, what + " lower bound", "lower"),
                              "upper": _graph.number(upper, what + " upper bound", "upper")})
        j["boundary"] = []
        for name, end, f, n, lower, upper in self._boundary:
            what = self._what(("boundary '%s'" if end == "both" else end + " condition '%s'") % name)
            with tracing(what):
                if end == "both":
                    x0, t0 = self._endpoint("initial", k)
                    xf, tf = self._endpoint("final", k)
                    result = f(x0, t0, xf, tf, params) if n == 5 else f(x0, t0, xf, tf)
                    allowed = _graph.endpoint_leaves([k], [k])
                else:
                    xe, te = self._endpoint(end, k)
                    result = f(xe, te, params) if n == 3 else f(xe, te)
                    allowed = _graph.endpoint_leaves([k] if end == "initial" else [], [k] if end == "final" else [])
            value = _one(result, what)
            with tracing(what):
                fn = _graph.graph([value], allowed)
            j["boundary"].append({"name": name, "ends": end, "function": fn,
                                  "lower": _graph.number(lower, what + " lower bound", "lower"),
                                  "upper": _graph.number(upper, what + " upper bound", "upper")})
        if self._integral_constraints:
            j["integral_constraints"] = []
        for name, f, n, lower, upper in self._integral_constraints:
            what = self._what("integral constraint '%s'" % name)
            value = _one(point(f, n, what), what)
            with tracing(what):
                fn = _graph.graph([value], _graph.point_leaves())
            j["integral_constraints"].append({
                "name": name, "function": fn, "lower": _graph.number(lower, what + " lower bound", "lower"),
                "upper": _graph.number(upper, what + " upper bound", "upper")})
        if self._end_points:
            j["end_points"] = []
        for name, end, f, n, lower, upper in self._end_points:
            what = self._what("%s point '%s'" % (end, name))
            value = _one(point(f, n, what), what)
            with tracing(what):
                fn = _graph.graph([value], _graph.point_leaves())
            j["end_points"].append({
                "name": name, "ends": end, "function": fn,
                "lower": _graph.number(lower, what + " lower bound", "lower"),
                "upper": _graph.number(upper, what + " upper bound", "upper")})
        if self._control_ends:
            j["control_ends"] = []
        for end, control, lower, upper in self._control_ends:
            what = self._what("%s_control('%s')" % (end, control))
            j["control_ends"].append({"control": control, "ends": end,
                                      "lower": _graph.number(lower, what + " lower bound", "lower"),
                                      "upper": _graph.number(upper, what + " upper bound", "upper")})
        if self._smoothness:
            j["control_smoothness"] = []
        for control, (lower, upper, continuous, rate_continuous) in self._smoothness.items():
            if control not in self.control_names:
                raise InputError("phase '%s': control_rate/control_continuity('%s') names no control of the phase; "
                                 "controls are: %s" % (self.name, control, _names(self._controls) or "none"))
            what = self._what("control '%s' rate" % control)
            entry = {"control": control, "continuous": continuous, "rate_continuous": rate_continuous}
            if lower is not None:
                entry["rate_lower"] = _graph.number(lower, what + " lower bound", "lower")
                entry["rate_upper"] = _graph.number(upper, what + " upper bound", "upper")
            j["control_smoothness"].append(entry)
        if self._integral is None:
            j["integral_cost"] = None
        else:
            what = self._what("integral cost")
            f, n = self._integral
            value = _one(point(f, n, what), what)
            with tracing(what):
                j["integral_cost"] = _graph.graph([value], _graph.point_leaves())
        if self._mesh is not None:
            j["mesh"] = list(self._mesh)
        else:
            j["segments"] = self._segments
        if self._degrees is not None:
            j["degrees"] = list(self._degrees)
        if self._guess is not None:
            j["guess"] = self._guess_json()
        if self._time_period is not None:
            j["time_period"] = _graph.number(self._time_period, self._what("time period"))
        if self._time_unit:
            j["time_unit"] = self._time_unit
        return j


# ---- objectives ----


class Endpoints:
    """What an objective function f(e) reads: every phase's initial and final states and times
    (phase by name or index), and the parameters."""

    def __init__(self, problem):
        self._problem = problem

    def _phase(self, phase):
        return self._problem._phase_index(phase, "objective")

    def initial_state(self, phase):
        k = self._phase(phase)
        return self._problem.phases[k]._endpoint("initial", k)[0]

    def final_state(self, phase):
        k = self._phase(phase)
        return self._problem.phases[k]._endpoint("final", k)[0]

    def initial_time(self, phase):
        k = self._phase(phase)
        return self._problem.phases[k]._endpoint("initial", k)[1]

    def final_time(self, phase):
        k = self._phase(phase)
        return self._problem.phases[k]._endpoint("final", k)[1]

    def parameters(self):
        return self._problem._parameter_vector()

    def initial_control(self, phase):
        """The controls at the phase's first point."""
        return self._controls(phase, "u0")

    def final_control(self, phase):
        """The controls at the phase's last point."""
        return self._controls(phase, "uf")

    def _controls(self, phase, op):
        k = self._phase(phase)
        ph = self._problem.phases[k]
        return ph._leaves(op, ph._controls, "control", k)


class Objective:
    """The Mayer part of an objective: build(problem) -> (Sym, number or None; description)."""

    def __init__(self, build):
        self._build = build

    @classmethod
    def of(cls, o, description=None):
        if isinstance(o, Objective):
            if description is None:
                return o
            return cls(lambda pr: (o._build(pr)[0], description))
        if callable(o):
            _form(o, (1,), "the objective", "(e), e giving e.initial_state(phase), e.final_time(phase), ...")
            default = getattr(o, "__name__", "")
            default = "endpoint function" if not default or default == "<lambda>" else default

            def build(pr):
                with tracing("objective"):
                    value = _one(o(Endpoints(pr)), "objective")
                return value, description or default

            return cls(build)
        raise InputError("the objective must be lobatto.final_time(...), final_value(...), total_time(), "
                         "integral_costs_only() or a function f(e); got %r" % (o,))


def final_time(phase):
    """The final time of a phase (by name or index)."""
    def build(pr):
        k = pr._phase_index(phase, "final_time()")
        return Endpoints(pr).final_time(k), "final time of " + pr.phases[k].name
    return Objective(build)


def final_value(phase, state):
    """A state's final value in a phase."""
    def build(pr):
        k = pr._phase_index(phase, "final_value()")
        ph = pr.phases[k]
        xf = Endpoints(pr).final_state(k)
        if isinstance(state, str) and state not in ph.state_names:
            raise InputError("final_value('%s', '%s'): unknown state; valid: %s" % (ph.name, state, _names(ph._states)))
        with tracing("objective"):
            return xf[state], "%s(tf) of %s" % (state if isinstance(state, str) else ph.state_names[state], ph.name)
    return Objective(build)


def total_time():
    """The final time of the last phase minus the initial time of the first."""
    def build(pr):
        if not pr.phases:
            raise InputError("total_time(): the problem has no phases")
        e = Endpoints(pr)
        return e.final_time(len(pr.phases) - 1) - e.initial_time(0), "total time"
    return Objective(build)


def integral_costs_only():
    """No Mayer term: the objective is the phases' integral costs."""
    return Objective(lambda pr: (None, "integral cost"))


# ---- the problem ----


class Problem:
    """An optimal-control problem built in Python (see docs/python.md)."""

    def __init__(self, name, description=""):
        if not isinstance(name, str) or not name:
            raise InputError("a problem needs a non-empty name, got %r" % (name,))
        self.name = name
        self.description = description
        self.phases = []
        self._settings = []  # (name, default text, description)
        self._cases = []
        self._parameters = []  # (name, lower, upper, guess, scale)
        self._links = []
        self._control_links = []
        self._continuity = []
        self._objective = integral_costs_only()
        self._sense = "minimize"
        self._published = None
        self._checks = []  # (message, value, lower, upper)
        self._default_transcription = None
        self._default_segments = {}

    def __repr__(self):
        return "<lobatto.Problem %r: phases %s>" % (self.name, _names(self.phases))

    # -- settings and cases --
    def setting(self, name, default, description=""):
        """Declares a setting (changed by settings={...} or --set NAME=VALUE) and returns it as an
        expression, usable in any function or number of the problem."""
        if any(s[0] == name for s in self._settings):
            raise InputError("problem '%s': setting '%s' is declared twice" % (self.name, name))
        self._settings.append((name, setting_text(default), description))
        return Sym("s", (name,), label=name)

    def case(self, name, description="", settings=None, reference=None, reference_source=""):
        """A named preset of settings (--case NAME), with published values of summary fields."""
        self._cases.append((name, description, dict(settings or {}), dict(reference or {}), reference_source))
        return self

    def default_transcription(self, name):
        self._default_transcription = name
        return self

    def default_segments(self, transcription, segments):
        """Segments per phase for a transcription when none are given."""
        self._default_segments[transcription] = [segments] if isinstance(segments, int) else list(segments)
        return self

    # -- structure --
    def phase(self, name):
        """Creates, adds and returns a new phase."""
        if any(p.name == name for p in self.phases):
            raise InputError("problem '%s' already has a phase '%s'" % (self.name, name))
        ph = Phase(self, name)
        self.phases.append(ph)
        return ph

    def _phase_index(self, phase, what):
        names = [p.name for p in self.phases]
        if isinstance(phase, str):
            if phase in names:
                return names.index(phase)
        elif isinstance(phase, (int, np.integer)) and not isinstance(phase, bool) and -len(names) <= phase < len(names):
            return int(phase) % len(names)
        raise InputError("%s: unknown phase %r; phases: %s" % (what, phase, ", ".join(names) or "none"))

    def parameter(self, name, lower, upper, guess=None, scale=0.0):
        """A static parameter, read as p[i] or p["name"] by the functions; returns its index."""
        if any(p[0] == name for p in self._parameters):
            raise InputError("problem '%s': parameter '%s' is declared twice" % (self.name, name))
        self._parameters.append((name, lower, upper, guess, scale))
        return len(self._parameters) - 1

    def _parameter_vector(self):
        syms = [Sym("p", (i,), label=p[0]) for i, p in enumerate(self._parameters)]
        return Vector(syms, [p[0] for p in self._parameters], "parameter", "the problem")

    def link(self, from_phase, to_phase, name, f, lower, upper):
        """lower <= f(xa, ta, xb, tb[, p]) <= upper, xa, ta the final point of `from_phase` and
        xb, tb the initial point of `to_phase`; one bound per returned value."""
        what = "link '%s'" % name
        n = _form(f, (4, 5), what, "(xa, ta, xb, tb) or (xa, ta, xb, tb, p)")
        self._links.append((from_phase, to_phase, name, f, n, lower, upper))
        return self

    def link_controls(self, from_phase, to_phase, controls=None):
        """Equal controls across the junction (from's last point, to's first): the controls both
        phases have by name, or the named ones."""
        if controls is not None:
            names = [controls] if isinstance(controls, str) else list(controls)
            if not names or not all(isinstance(n, str) for n in names):
                raise InputError("link_controls(): controls are a list of control names, got %r" % (controls,))
            controls = names
        self._control_links.append((from_phase, to_phase, controls))
        return self

    def link_continuity(self, from_phase, to_phase, states=None):
        """Equal states and times across the junction: the states both phases have by name (each
        state without a namesake is left unlinked, with a warning), or the named states alone."""
        if states is not None:
            names = [states] if isinstance(states, str) else list(states)
            if not names or not all(isinstance(n, str) for n in names):
                raise InputError("link_continuity(): states are a list of state names, got %r" % (states,))
            states = names
        self._continuity.append((from_phase, to_phase, states))
        return self

    # -- objective --
    def minimize(self, objective, description=None):
        """lobatto.final_time(phase), final_value(phase, state), total_time(),
        integral_costs_only(), or f(e) of the endpoints; the integral costs are always added."""
        self._objective, self._sense = Objective.of(objective, description), "minimize"
        return self

    def maximize(self, objective, description=None):
        self._objective, self._sense = Objective.of(objective, description), "maximize"
        return self

    def check(self, message, value, lower=None, upper=None):
        """A condition on the settings, checked before any solve: lower <= value <= upper, value an
        expression of settings; otherwise the solve is refused (exit 2, lobatto.InputError) with
        `message` and the value, e.g. check("setting 'g' must be positive", g, lower=1e-300)."""
        self._checks.append((message, value, lower, upper))
        return self

    def published_optimum(self, value, source):
        """The published optimal objective (a number or an expression of settings)."""
        self._published = (value, source)
        return self

    # -- writing --
    def to_json(self):
        """The problem as a dict in the form of docs/problem-format.md (traces every function)."""
        names = [p.name for p in self.phases]
        if not self.phases:
            raise InputError("problem '%s' has no phases: add one with problem.phase(name)" % self.name)
        for n in names:
            if names.count(n) > 1:
                raise InputError("problem '%s' has two phases named '%s'" % (self.name, n))
        setting_names = [s[0] for s in self._settings]
        params = self._parameter_vector()
        j = {
            "format": FORMAT,
            "name": self.name,
            "description": self.description,
            "settings": [{"name": n, "default": d, "description": t} for n, d, t in self._settings],
            "cases": [],
            "default_transcription": self._default_transcription or "hermite-simpson",
            "phases": [ph._to_json(k, params) for k, ph in enumerate(self.phases)],
            "parameters": [],
            "links": [],
            "continuity": [],
        }
        for name, description, settings, reference, source in self._cases:
            for key in settings:
                if key not in setting_names:
                    raise InputError("case '%s': unknown setting '%s'; valid settings: %s"
                                     % (name, key, ", ".join(setting_names) or "(none)"))
            j["cases"].append({
                "name": name, "description": description,
                "settings": {k: setting_text(v) for k, v in settings.items()},
                "reference": {k: _graph.number(v, "case '%s' reference '%s'" % (name, k)) for k, v in reference.items()},
                "reference_source": source or "",
            })
        if self._default_segments:
            j["default_segments"] = {t: [int(n) for n in s] for t, s in self._default_segments.items()}
        for name, lower, upper, guess, scale in self._parameters:
            what = "parameter '%s'" % name
            j["parameters"].append({
                "name": name,
                "lower": _graph.number(lower, what + " lower bound", "lower"),
                "upper": _graph.number(upper, what + " upper bound", "upper"),
                "guess": _graph.number(guess, what + " guess"),
                "scale": _graph.number(scale, what + " scale"),
            })
        for a, b, name, f, n, lower, upper in self._links:
            what = "link '%s'" % name
            ka, kb = self._phase_index(a, what), self._phase_index(b, what)
            xa, ta = self.phases[ka]._endpoint("final", ka)
            xb, tb = self.phases[kb]._endpoint("initial", kb)
            with tracing(what):
                values = _values(f(xa, ta, xb, tb, params) if n == 5 else f(xa, ta, xb, tb), what)
                fn = _graph.graph(values, _graph.endpoint_leaves([kb], [ka]))
            lower = lower.tolist() if isinstance(lower, np.ndarray) else list(lower)
            upper = upper.tolist() if isinstance(upper, np.ndarray) else list(upper)
            if len(lower) != len(values) or len(upper) != len(values):
                raise InputError("%s returned %d values but has %d lower and %d upper bounds; give one of each per value"
                                 % (what, len(values), len(lower), len(upper)))
            j["links"].append({
                "name": name, "from": self.phases[ka].name, "to": self.phases[kb].name, "function": fn,
                "lower": [_graph.number(v, what + " lower bound", "lower") for v in lower],
                "upper": [_graph.number(v, what + " upper bound", "upper") for v in upper],
            })
        if self._control_links:
            j["control_links"] = []
        for a, b, controls in self._control_links:
            ka = self._phase_index(a, "link_controls()")
            kb = self._phase_index(b, "link_controls()")
            entry = {"from": self.phases[ka].name, "to": self.phases[kb].name}
            if controls is not None:
                entry["controls"] = list(controls)
            j["control_links"].append(entry)
        for a, b, states in self._continuity:
            ka = self._phase_index(a, "link_continuity()")
            kb = self._phase_index(b, "link_continuity()")
            entry = {"from": self.phases[ka].name, "to": self.phases[kb].name}
            if states is not None:
                entry["states"] = list(states)
            j["continuity"].append(entry)
        value, description = self._objective._build(self)
        if value is None:
            mayer = None
        else:
            every = range(len(self.phases))
            with tracing("objective"):
                mayer = _graph.graph([value], _graph.endpoint_leaves(every, every, controls=True))
        j["objective"] = {"sense": self._sense, "mayer": mayer, "description": description}
        if self._checks:
            j["checks"] = [{"message": m,
                            "value": _graph.number(v, "check '%s'" % m),
                            "lower": _graph.number(lo, "check '%s' lower bound" % m, "lower"),
                            "upper": _graph.number(up, "check '%s' upper bound" % m, "upper")}
                           for m, v, lo, up in self._checks]
        if self._published is not None:
            value, source = self._published
            j["published_optimum"] = {"value": _graph.number(value, "published optimum"), "source": source}
        return j

    def json_text(self):
        """The problem file's text: deterministic (sorted keys, one-space indent, floats by repr)."""
        return dumps(self.to_json())

    def save(self, path):
        """Writes the problem file (e.g. "x.lobatto.json"), which `lobatto solve PATH` solves."""
        _write_text(path, self.json_text())
        return os.fspath(path)


def dumps(j):
    return json.dumps(j, sort_keys=True, indent=1, allow_nan=False, ensure_ascii=False) + "\n"


def _write_text(path, text):
    path = os.fspath(path)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


# ---- problem files ----


class ProblemFile:
    """A problem file read by load_problem(): solve() and the commands accept it like a Problem."""

    def __init__(self, text, path=None):
        self.path = path
        self._text = text
        self._json = json.loads(text)
        self.name = self._json.get("name", "")

    def __repr__(self):
        return "<lobatto.ProblemFile %r from %s>" % (self.name, self.path)

    def to_json(self):
        return json.loads(self._text)

    def json_text(self):
        return self._text

    def save(self, path):
        _write_text(path, self._text)
        return os.fspath(path)


def load_problem(path):
    """Reads a problem file (lobatto-problem/1). The engine validates it when it is solved."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as error:
        raise InputError("cannot read problem file %s: %s" % (path, error.strerror or error)) from None
    try:
        j = json.loads(text)
    except ValueError as error:
        raise InputError("%s is not JSON: %s" % (path, error)) from None
    fmt = j.get("format") if isinstance(j, dict) else None
    if not isinstance(fmt, str) or not fmt.startswith("lobatto-problem/"):
        hint = "; it is a solution file, read by lobatto.load" if isinstance(fmt, str) and fmt.startswith("lobatto-solution/") else ""
        raise InputError("%s is not a lobatto problem file (format %r, expected %r)%s" % (path, fmt, FORMAT, hint))
    return ProblemFile(text, path)
