"""Tracing: every operation, numpy scalars and ufuncs, merged subexpressions, misuse errors."""
import math

import numpy as np
import pytest

import lobatto as lo
from lobatto.graph import graph, point_leaves
from lobatto.symbolic import Sym, Vector, tracing


def leaves():
    x = Vector([Sym("x", (i,), label=n) for i, n in enumerate("abc")], "abc", "state", "phase 'p'")
    u = Vector([Sym("u", (0,), label="w")], ["w"], "control", "phase 'p'")
    return x, u, Sym("t", (), label="t")


def nodes_of(*outputs):
    return graph(list(outputs), point_leaves())


def test_every_binary_operator_and_its_reflection():
    x, u, t = leaves()
    a = x[0]
    # (expression, operation, position of the constant among its arguments)
    cases = [(a + 2, "add", 1), (2 + a, "add", 0), (a - 2, "sub", 1), (2 - a, "sub", 0), (a * 2, "mul", 1),
             (2 * a, "mul", 0), (a / 2, "div", 1), (2 / a, "div", 0), (a ** 2, "pow", 1), (2 ** a, "pow", 0),
             (a < 2, "lt", 1), (a <= 2, "le", 1), (a > 2, "gt", 1), (a >= 2, "ge", 1),
             (2 < a, "gt", 1), (2 >= a, "le", 1)]
    for expr, op, constant_position in cases:
        g = nodes_of(expr)
        top = g["nodes"][g["outputs"][0]]
        assert top[0] == op, expr
        args = [g["nodes"][k] for k in top[1:]]
        assert args[constant_position] == ["c", 2.0], expr
        assert args[1 - constant_position] == ["x", 0], expr


def test_every_function_and_plain_numbers():
    x, u, t = leaves()
    for name in ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "exp", "log", "sqrt", "abs"):
        f = getattr(lo, name)
        g = nodes_of(f(x[1]))
        assert g["nodes"] == [["x", 1], [name, 0]]
        plain = f(0.5)
        assert isinstance(plain, float)
        assert plain == (math.fabs(0.5) if name == "abs" else getattr(math, name)(0.5))
    for name, plain in (("atan2", math.atan2(1.0, 2.0)), ("fmin", 1.0), ("fmax", 2.0), ("hypot", math.hypot(1, 2))):
        f = getattr(lo, name)
        assert f(1, 2) == plain and isinstance(f(1, 2), float)
        assert nodes_of(f(x[0], u[0]))["nodes"] == [["x", 0], ["u", 0], [name, 0, 1]]
        assert nodes_of(f(3, t))["nodes"] == [["c", 3.0], ["t"], [name, 0, 1]]
    assert lo.fmin(float("nan"), 1.0) == 1.0 and lo.fmax(2.0, float("nan")) == 2.0
    assert nodes_of(-x[0], abs(x[1]), +x[2])["nodes"] == [["x", 0], ["neg", 0], ["x", 1], ["abs", 2], ["x", 2]]


def test_if_else():
    x, u, t = leaves()
    g = nodes_of(lo.if_else(x[0] > 0, u[0], 1))
    assert g["nodes"] == [["x", 0], ["c", 0.0], ["gt", 0, 1], ["u", 0], ["c", 1.0], ["if_else", 2, 3, 4]]
    assert lo.if_else(True, 1, 2) == 1 and lo.if_else(0.0, 1, 2) == 2


def test_numpy_scalars_and_ufuncs():
    x, u, t = leaves()
    a = x[0]
    for expr in (np.float64(2) * a, a * np.float64(2), np.int32(2) * a, a * np.float32(2), np.multiply(2, a)):
        g = nodes_of(expr)
        assert sorted(map(tuple, g["nodes"][:2])) == [("c", 2.0), ("x", 0)]
        assert g["nodes"][2][0] == "mul"
    assert nodes_of(np.sin(a))["nodes"] == [["x", 0], ["sin", 0]]
    assert nodes_of(np.sqrt(a))["nodes"] == [["x", 0], ["sqrt", 0]]
    assert nodes_of(np.arctan2(a, t))["nodes"] == [["x", 0], ["t"], ["atan2", 0, 1]]
    assert nodes_of(np.abs(a))["nodes"] == [["x", 0], ["abs", 0]]
    assert nodes_of(np.maximum(a, 0.0))["nodes"] == [["x", 0], ["c", 0.0], ["fmax", 0, 1]]
    assert nodes_of(np.square(a))["nodes"] == [["x", 0], ["mul", 0, 0]]
    assert nodes_of(np.float64(1) < a)["nodes"] == [["c", 1.0], ["x", 0], ["lt", 0, 1]]
    assert nodes_of(lo.sqrt(np.float64(4.0)) * a)["nodes"][0] == ["c", 2.0]
    # arrays of Syms, element by element
    v = np.array([x[0], x[1]]) * 2.0 + np.sin(np.array([x[2], t]))
    assert v.dtype == object and v.shape == (2,)
    assert nodes_of(*v)["nodes"][-1][0] == "add"
    w = np.array([1.0, 2.0]) * x[0]
    assert [nodes_of(e)["nodes"][-1][0] for e in w] == ["mul", "mul"]
    with pytest.raises(lo.InputError, match="numpy.cbrt is not supported on symbolic values"):
        np.cbrt(a)
    with pytest.raises(lo.InputError, match="numpy.add.reduce is not supported"):
        np.add.reduce(a)


def test_a_subexpression_used_twice_is_one_node():
    x, u, t = leaves()
    s = lo.sin(u[0])
    g = nodes_of(x[0] * s, x[1] * s)
    assert [n[0] for n in g["nodes"]].count("sin") == 1
    # equal but separately built subexpressions merge as well, and so do constants
    g = nodes_of(lo.cos(u[0]) * 2, lo.cos(u[0]) * 2.0 + 2)
    assert g["nodes"] == [["u", 0], ["cos", 0], ["c", 2.0], ["mul", 1, 2], ["add", 3, 2]]
    assert g["outputs"] == [3, 4]
    # 0.0 and -0.0 are different constants
    assert len(nodes_of(x[0] * 0.0, x[0] * -0.0)["nodes"]) == 5
    # plain-number outputs are constants
    assert nodes_of(x[0], 3)["nodes"] == [["x", 0], ["c", 3.0]]


def test_deep_graphs_do_not_recurse():
    x, u, t = leaves()
    s = x[0]
    for k in range(20000):
        s = s + k
    g = nodes_of(s)
    assert g["nodes"][-1][0] == "add" and len(g["nodes"]) == 1 + 20000 + 20000  # x, the constants, the sums


def test_misuse_names_the_function_and_the_fix():
    x, u, t = leaves()
    with tracing("phase 'descent' dynamics"):
        with pytest.raises(lo.InputError) as e:
            if x[0] > 0:
                pass
        assert str(e.value).startswith("phase 'descent' dynamics: a symbolic value was used as a truth value")
        assert "lobatto.if_else(x > 0, a, b)" in str(e.value)
        with pytest.raises(lo.InputError, match=r"^phase 'descent' dynamics: .*converted to a float.*lobatto.sin"):
            math.sin(x[0])
        with pytest.raises(lo.InputError, match="converted to a float"):
            float(x[0])
        with pytest.raises(lo.InputError, match="converted to an integer"):
            int(x[0])
        with pytest.raises(lo.InputError, match="converted to an integer"):
            [1, 2][x[0]]
        with pytest.raises(lo.InputError, match="truth value"):
            max(x[0], x[1])
        with pytest.raises(lo.InputError, match="== on a symbolic value"):
            x[0] == 1
        with pytest.raises(lo.InputError, match="not supported on symbolic values"):
            x[0] % 2
        with pytest.raises(lo.InputError, match="not supported on symbolic values"):
            round(x[0])
        with pytest.raises(lo.InputError, match="a str .* was used in an expression"):
            x[0] + "1"
        with pytest.raises(lo.InputError, match="not finite"):
            x[0] * math.inf
        with pytest.raises(lo.InputError, match="unknown state 'z' of phase 'p'; valid: a, b, c"):
            x["z"]
        with pytest.raises(lo.InputError, match="state index 3 is out of range: phase 'p' has 3 states"):
            x[3]
    assert issubclass(lo.InputError, ValueError)


def test_sym_is_immutable_and_hashed_by_identity():
    x, u, t = leaves()
    s = x[0] + 1
    with pytest.raises(AttributeError):
        s.op = "sub"
    assert len({s, x[0] + 1, s}) == 2
    assert "add(a, 1.0)" in repr(s)
