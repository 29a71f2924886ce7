"""Expression graphs as JSON: `{"nodes": [...], "outputs": [...]}` of docs/problem-format.md.

`graph(outputs)` lists the nodes that the outputs depend on in evaluation order (every
argument before its user), merging equal subexpressions: two nodes with the same operation and
the same argument nodes (or the same leaf) are one node, whether or not they were the same
Python object. `number(v)` writes a NUMBER field: null, a JSON number, or a one-output graph over
constants and settings.
"""

import math

from .symbolic import LEAVES, InputError, Sym, as_sym, is_number, tracing, where

# What each kind of function may read, for the check before writing: leaf op -> None (any) or
# the set of phase indices it may name.
NUMBER_LEAVES = {"c": None, "s": None}


def point_leaves():
    """Dynamics, path constraints and integral costs: x, u, t at a point, and the parameters."""
    return {"c": None, "s": None, "x": None, "u": None, "t": None, "p": None}


def endpoint_leaves(initial=(), final=(), controls=False):
    """Boundary functions, links and the objective: the named phases' initial and final values
    (with `controls`, their end controls too: the objective's)."""
    r = {"c": None, "s": None, "p": None}
    if initial:
        r["x0"] = r["t0"] = set(initial)
        if controls:
            r["u0"] = set(initial)
    if final:
        r["xf"] = r["tf"] = set(final)
        if controls:
            r["uf"] = set(final)
    return r


def _leaf_phase(s):
    """The phase index a leaf names (x0/xf: third field, t0/tf: second), or None."""
    if s.op in ("x0", "xf", "u0", "uf"):
        return s.args[1]
    if s.op in ("t0", "tf"):
        return s.args[0]
    return None


def _describe(allowed):
    names = []
    for op in ("c", "s", "x", "u", "t", "p", "x0", "t0", "xf", "tf", "u0", "uf"):
        if op not in allowed:
            continue
        label = {"c": "constants", "s": "settings", "x": "states x", "u": "controls u", "t": "time t",
                 "p": "parameters p"}.get(op)
        if label is None:
            label = op + " of phase " + ", ".join(str(i) for i in sorted(allowed[op]))
        names.append(label)
    return ", ".join(names)


def graph(outputs, allowed=None, what=None):
    """The JSON graph of a list of outputs (Sym or plain numbers).

    `allowed` (leaf op -> None or allowed phase indices) restricts the leaves; a leaf outside it
    is an InputError naming `what` (default: the function being traced) and what it may read.
    """
    index = {}  # id(Sym) -> node number
    keys = {}  # (op, arguments) -> node number: equal subexpressions become one node
    nodes = []
    keep = []  # the Syms whose ids are in `index`, alive until the end

    def node(key, data):
        k = keys.get(key)
        if k is None:
            k = keys[key] = len(nodes)
            nodes.append(data)
        return k

    def check(s):
        if allowed is None:
            return
        ok = s.op in allowed and (allowed[s.op] is None or _leaf_phase(s) in allowed[s.op])
        if not ok:
            prefix = (what + ": ") if what else where()
            raise InputError(
                "%sreads %s, which it cannot read here; it may read %s" % (prefix, s._text(0), _describe(allowed))
            )

    out = []
    for value in outputs:
        root = as_sym(value)
        stack = [(root, False)]
        while stack:
            s, expanded = stack.pop()
            if id(s) in index:
                continue
            if s.op in LEAVES:
                check(s)
                if s.op == "c":
                    v = s.args[0]
                    k = node(("c", repr(v)), ["c", v])  # repr: 0.0 and -0.0 stay apart
                else:
                    k = node((s.op,) + s.args, [s.op, *s.args])
            elif not expanded:
                stack.append((s, True))
                for a in reversed(s.args):
                    if id(a) not in index:
                        stack.append((a, False))
                continue
            else:
                args = tuple(index[id(a)] for a in s.args)
                k = node((s.op,) + args, [s.op, *args])
            index[id(s)] = k
            keep.append(s)
        out.append(index[id(root)])
    return {"nodes": nodes, "outputs": out}


def number(v, what, bound=None):
    """A NUMBER field: None -> null, a plain number -> a float, a Sym -> a one-output graph.

    `bound` is "lower" or "upper" for a bound (an infinite bound on its own side is missing,
    null); NaN means free/missing (null), as lobatto::kFree does in C++. A Sym may read only
    constants and settings.
    """
    if v is None:
        return None
    if isinstance(v, Sym):
        with tracing(what):
            return graph([v], NUMBER_LEAVES, what)
    if is_number(v):
        try:
            f = float(v)
        except OverflowError:
            raise InputError("%s: %r does not fit in a double" % (what, v)) from None
        if math.isnan(f):
            return None
        if math.isinf(f):
            if (bound == "lower" and f < 0) or (bound == "upper" and f > 0):
                return None
            raise InputError("%s: %r is not a finite number (a missing value is None)" % (what, f))
        return f
    raise InputError(
        "%s: expected a number, None or an expression of settings, got a %s (%r)" % (what, type(v).__name__, v)
    )
