"""Symbolic values: what a problem's functions compute on when they are traced.

Every function of a problem (dynamics, path constraints, costs, boundary conditions, links, the
objective) is called once, on `Sym` arguments; arithmetic and the functions below build an
expression graph instead of a number, and the graph is what the engine evaluates (for values and
exact derivatives) during the solve. The functions accept plain numbers too, and then return a
float computed with `math`.

Anything that needs the value of a symbolic number while tracing (`if x > 0:`, `float(x)`,
`math.sin(x)`, `min(x, y)`) cannot work, and raises `InputError` naming the function being traced
and what to write instead.
"""

import contextlib
import math
import numbers

import numpy as np

from ._extension import InputError

# Leaves (their JSON arguments follow the op) and operations with their argument counts, as in
# docs/problem-format.md.
LEAVES = ("c", "s", "x", "u", "t", "p", "x0", "t0", "xf", "tf", "u0", "uf")
BINARY = ("add", "sub", "mul", "div", "pow", "atan2", "fmin", "fmax", "hypot", "lt", "le", "gt", "ge")
UNARY = ("neg", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp", "log", "sqrt", "abs")
OPERATIONS = BINARY + UNARY + ("if_else",)

# ---- the tracing context: which function is being traced, for error messages ----

_tracing = []


@contextlib.contextmanager
def tracing(label):
    """Marks `label` (e.g. "phase 'descent' dynamics") as the function being traced."""
    _tracing.append(label)
    try:
        yield
    except Exception as error:
        if not isinstance(error, InputError) and hasattr(error, "add_note"):
            error.add_note("(raised while tracing " + label + ")")
        raise
    finally:
        _tracing.pop()


def where():
    """The prefix of error messages: the function being traced, if any."""
    return _tracing[-1] + ": " if _tracing else ""


def _misuse(text):
    return InputError(where() + text)


# ---- constants ----


def is_number(v):
    """A plain real number: int, float, bool, a numpy real scalar or a 0-d numeric array."""
    if isinstance(v, Sym):
        return False
    if isinstance(v, (numbers.Real, np.bool_)):
        return True
    return isinstance(v, np.ndarray) and v.ndim == 0 and v.dtype.kind in "biuf"


def to_float(v):
    """A plain number as a finite float (InputError otherwise; JSON holds no NaN or infinity)."""
    try:
        f = float(v)
    except OverflowError:
        raise _misuse("the constant %r does not fit in a double" % (v,)) from None
    if not math.isfinite(f):
        raise _misuse(
            "the constant %r is not finite; a problem file cannot hold it (a missing bound is None)" % (f,)
        )
    return f


def as_sym(v):
    """A Sym, or a plain number as a constant leaf."""
    if isinstance(v, Sym):
        return v
    if is_number(v):
        return Sym("c", (to_float(v),))
    if isinstance(v, np.ndarray):
        raise _misuse(
            "a numpy array of shape %s was used where one value is expected" % (v.shape,)
        )
    raise _misuse(
        "a %s (%r) was used in an expression; only numbers and lobatto expressions can be"
        % (type(v).__name__, v)
    )


# ---- the node ----


class Sym:
    """One node of an expression graph: an operation and its arguments, or a leaf.

    Immutable and hashed by identity; the graph is serialised by lobatto.graph, which merges
    equal subexpressions. `label` only serves repr().
    """

    __slots__ = ("op", "args", "label")
    __hash__ = object.__hash__

    def __init__(self, op, args, label=None):
        object.__setattr__(self, "op", op)
        object.__setattr__(self, "args", tuple(args))
        object.__setattr__(self, "label", label)

    def __setattr__(self, name, value):
        raise AttributeError("a lobatto.Sym is immutable")

    def is_leaf(self):
        return self.op in LEAVES

    # -- repr: the expression, abbreviated when deep --
    def __repr__(self):
        return "Sym(" + self._text(8) + ")"

    def _text(self, depth):
        if self.op in LEAVES:
            if self.label is not None:
                return self.label
            if self.op == "c":
                return repr(self.args[0])
            if self.op == "s":
                return self.args[0]
            return self.op + ("[%s]" % ", ".join(map(str, self.args)) if self.args else "")
        if depth <= 0:
            return self.op + "(...)"
        return self.op + "(" + ", ".join(a._text(depth - 1) for a in self.args) + ")"

    # -- arithmetic --
    def __add__(self, o):
        return _binary("add", self, o)

    def __radd__(self, o):
        return _binary("add", o, self)

    def __sub__(self, o):
        return _binary("sub", self, o)

    def __rsub__(self, o):
        return _binary("sub", o, self)

    def __mul__(self, o):
        return _binary("mul", self, o)

    def __rmul__(self, o):
        return _binary("mul", o, self)

    def __truediv__(self, o):
        return _binary("div", self, o)

    def __rtruediv__(self, o):
        return _binary("div", o, self)

    def __pow__(self, o, modulo=None):
        if modulo is not None:
            raise _misuse("pow() with a modulus is not supported on symbolic values")
        return _binary("pow", self, o)

    def __rpow__(self, o):
        return _binary("pow", o, self)

    def __neg__(self):
        return Sym("neg", (self,))

    def __pos__(self):
        return self

    def __abs__(self):
        return Sym("abs", (self,))

    # -- comparisons: condition values (1 or 0) for if_else --
    def __lt__(self, o):
        return _binary("lt", self, o)

    def __le__(self, o):
        return _binary("le", self, o)

    def __gt__(self, o):
        return _binary("gt", self, o)

    def __ge__(self, o):
        return _binary("ge", self, o)

    def __eq__(self, o):
        raise _misuse(
            "== on a symbolic value is not an expression (a problem file has no equality "
            "operation); write a condition with <, <=, > or >= (e.g. lobatto.if_else(abs(x - a) <= 1e-9, ...))"
        )

    def __ne__(self, o):
        raise _misuse(
            "!= on a symbolic value is not an expression; write a condition with <, <=, > or >="
        )

    # -- what needs a value, refused with the fix --
    def __bool__(self):
        raise _misuse(
            "a symbolic value was used as a truth value (as in 'if x > 0:', 'and'/'or', or "
            "min()/max()); use lobatto.if_else(x > 0, a, b) (both branches are evaluated), or "
            "lobatto.fmin/fmax"
        )

    def __float__(self):
        raise _misuse(
            "a symbolic value was converted to a float (as float(x) and math.sin(x) do); use "
            "lobatto.sin(x), lobatto.sqrt(x), ... (or numpy.sin(x), ...), which build the expression"
        )

    def __complex__(self):
        raise _misuse("a symbolic value was converted to a complex number; only real expressions exist")

    def __int__(self):
        raise _misuse(
            "a symbolic value was converted to an integer (int(x), or an index or count "
            "computed from a state); indices and counts must be plain Python integers"
        )

    __index__ = __int__

    def _not_smooth(self, *args):
        raise _misuse(
            "round/floor/ceil/trunc, // and % are not supported on symbolic values (not "
            "differentiable); use lobatto.if_else or a smooth formula"
        )

    __round__ = __trunc__ = __floor__ = __ceil__ = _not_smooth
    __floordiv__ = __rfloordiv__ = __mod__ = __rmod__ = __divmod__ = __rdivmod__ = _not_smooth

    # -- numpy: ufuncs on Sym map to graph operations --
    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        if method != "__call__":
            raise _misuse("numpy.%s.%s is not supported on symbolic values" % (ufunc.__name__, method))
        if kwargs:
            raise _misuse(
                "numpy.%s with keyword arguments (%s) is not supported on symbolic values"
                % (ufunc.__name__, ", ".join(sorted(kwargs)))
            )
        if any(isinstance(a, np.ndarray) and a.ndim > 0 for a in inputs):
            # Element by element on object arrays: numpy applies the Python operators (or the
            # methods below) to each element.
            wrapped = []
            for a in inputs:
                if isinstance(a, Sym):
                    box = np.empty((), dtype=object)
                    box[()] = a
                    wrapped.append(box)
                else:
                    wrapped.append(np.asarray(a, dtype=object) if isinstance(a, np.ndarray) else a)
            return ufunc(*wrapped)
        name = _UFUNCS.get(ufunc.__name__)
        if name is None:
            raise _misuse(
                "numpy.%s is not supported on symbolic values; supported: %s"
                % (ufunc.__name__, ", ".join(sorted(_UFUNCS)))
            )
        if name == "pos":
            return as_sym(inputs[0])
        if name == "square":
            a = as_sym(inputs[0])
            return Sym("mul", (a, a))
        if name == "reciprocal":
            return _binary("div", 1.0, inputs[0])
        return Sym(name, tuple(as_sym(a) for a in inputs))

    # methods that numpy's object-array loops call (np.sin(array of Sym) calls element.sin())
    def sin(self):
        return Sym("sin", (self,))

    def cos(self):
        return Sym("cos", (self,))

    def tan(self):
        return Sym("tan", (self,))

    def arcsin(self):
        return Sym("asin", (self,))

    def arccos(self):
        return Sym("acos", (self,))

    def arctan(self):
        return Sym("atan", (self,))

    def sinh(self):
        return Sym("sinh", (self,))

    def cosh(self):
        return Sym("cosh", (self,))

    def tanh(self):
        return Sym("tanh", (self,))

    def exp(self):
        return Sym("exp", (self,))

    def log(self):
        return Sym("log", (self,))

    def sqrt(self):
        return Sym("sqrt", (self,))


_UFUNCS = {
    "add": "add", "subtract": "sub", "multiply": "mul", "divide": "div", "true_divide": "div",
    "power": "pow", "float_power": "pow", "arctan2": "atan2", "fmin": "fmin", "fmax": "fmax",
    "minimum": "fmin", "maximum": "fmax", "hypot": "hypot", "negative": "neg", "positive": "pos",
    "sin": "sin", "cos": "cos", "tan": "tan", "arcsin": "asin", "arccos": "acos", "arctan": "atan",
    "sinh": "sinh", "cosh": "cosh", "tanh": "tanh", "exp": "exp", "log": "log", "sqrt": "sqrt",
    "absolute": "abs", "fabs": "abs", "less": "lt", "less_equal": "le", "greater": "gt",
    "greater_equal": "ge", "square": "square", "reciprocal": "reciprocal",
}


def _binary(op, a, b):
    if not (isinstance(a, Sym) or is_number(a)) or not (isinstance(b, Sym) or is_number(b)):
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            return NotImplemented  # numpy takes over, element by element
        other = b if isinstance(a, Sym) else a
        raise _misuse(
            "a %s (%r) was used in an expression; only numbers and lobatto expressions can be"
            % (type(other).__name__, other)
        )
    return Sym(op, (as_sym(a), as_sym(b)))


# ---- the functions, for Sym or plain numbers ----


def _unary(op, fn):
    def f(x):
        if isinstance(x, Sym):
            return Sym(op, (x,))
        if is_number(x):
            return float(fn(float(x)))
        return as_sym(x)  # raises, naming the type

    return f


sin = _unary("sin", math.sin)
cos = _unary("cos", math.cos)
tan = _unary("tan", math.tan)
asin = _unary("asin", math.asin)
acos = _unary("acos", math.acos)
atan = _unary("atan", math.atan)
sinh = _unary("sinh", math.sinh)
cosh = _unary("cosh", math.cosh)
tanh = _unary("tanh", math.tanh)
exp = _unary("exp", math.exp)
log = _unary("log", math.log)
sqrt = _unary("sqrt", math.sqrt)
abs = _unary("abs", math.fabs)  # noqa: A001 (lobatto.abs, as in the problem format)
for _f, _n in ((sin, "sin"), (cos, "cos"), (tan, "tan"), (asin, "asin"), (acos, "acos"), (atan, "atan"),
               (sinh, "sinh"), (cosh, "cosh"), (tanh, "tanh"), (exp, "exp"), (log, "log"), (sqrt, "sqrt"),
               (abs, "abs")):
    _f.__name__ = _f.__qualname__ = _n
    _f.__doc__ = "%s(x): a Sym for a symbolic x, else math's float." % _n


def _fmin(a, b):
    if math.isnan(a):
        return b
    if math.isnan(b):
        return a
    return a if a <= b else b


def _fmax(a, b):
    if math.isnan(a):
        return b
    if math.isnan(b):
        return a
    return a if a >= b else b


def _two(op, fn):
    def f(a, b):
        if isinstance(a, Sym) or isinstance(b, Sym):
            return Sym(op, (as_sym(a), as_sym(b)))
        for v in (a, b):
            if not is_number(v):
                as_sym(v)  # raises, naming the type
        return float(fn(float(a), float(b)))

    f.__name__ = f.__qualname__ = op
    f.__doc__ = "%s(a, b): a Sym when either is symbolic, else a float." % op
    return f


atan2 = _two("atan2", math.atan2)
fmin = _two("fmin", _fmin)
fmax = _two("fmax", _fmax)
hypot = _two("hypot", math.hypot)


def if_else(condition, a, b):
    """a where condition is non-zero, else b (a comparison such as x > 0 makes a condition).

    Both branches are evaluated, and the result is not differentiable where the condition
    switches: use it for branches the solution stays on one side of (docs/problem-format.md).
    With a plain-number condition the branch is chosen now.
    """
    if isinstance(condition, Sym):
        return Sym("if_else", (condition, as_sym(a), as_sym(b)))
    if not is_number(condition):
        as_sym(condition)  # raises, naming the type
    return a if condition else b


# ---- the arguments a traced function receives ----


class Vector:
    """The states, controls or parameters a function reads: x[i] or x["name"], len, iteration.

    `kind` is "state", "control" or "parameter"; `owner` names where they belong (for messages).
    """

    __slots__ = ("_syms", "_names", "_kind", "_owner")

    def __init__(self, syms, names, kind, owner):
        self._syms = tuple(syms)
        self._names = tuple(names)
        self._kind = kind
        self._owner = owner

    @property
    def names(self):
        return self._names

    def __len__(self):
        return len(self._syms)

    def __iter__(self):
        return iter(self._syms)

    def _listing(self):
        return "%d %s%s (%s)" % (
            len(self._names), self._kind, "" if len(self._names) == 1 else "s", ", ".join(self._names) or "none")

    def __getitem__(self, key):
        if isinstance(key, str):
            try:
                return self._syms[self._names.index(key)]
            except ValueError:
                raise _misuse(
                    "unknown %s '%s' of %s; valid: %s" % (self._kind, key, self._owner, ", ".join(self._names) or "none")
                ) from None
        if isinstance(key, slice):
            return list(self._syms[key])
        if isinstance(key, Sym):
            raise _misuse("a symbolic value cannot index the %ss; use an integer or a name" % self._kind)
        try:
            i = key.__index__()
        except (AttributeError, TypeError):
            raise _misuse("%ss are indexed by an integer or a name, not a %s" % (self._kind, type(key).__name__)) from None
        if not -len(self._syms) <= i < len(self._syms):
            raise _misuse("%s index %d is out of range: %s has %s" % (self._kind, i, self._owner, self._listing()))
        return self._syms[i]

    def __repr__(self):
        return "<%ss of %s: %s>" % (self._kind, self._owner, ", ".join(self._names))
