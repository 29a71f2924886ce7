"""lobatto: optimal control by direct collocation, with problems written in Python.

A problem's functions are plain Python functions, called once on symbolic arguments; the
expression graphs they build are written as a problem file (docs/problem-format.md) and
evaluated by the C++ engine, with exact derivatives and no Python during the solve.
See docs/python.md.
"""

from ._extension import InputError, available as extension_available
from .commands import CommandResult, bench, compare, problems, register, solve, sweep
from .problem import (
    Endpoints,
    Objective,
    Phase,
    Problem,
    ProblemFile,
    Var,
    final_time,
    final_value,
    integral_costs_only,
    load_problem,
    total_time,
)
from .solution import Solution, SolutionPhase, load
from .symbolic import (
    Sym,
    Vector,
    abs,
    acos,
    asin,
    atan,
    atan2,
    cos,
    cosh,
    exp,
    fmax,
    fmin,
    hypot,
    if_else,
    log,
    sin,
    sinh,
    sqrt,
    tan,
    tanh,
)

__all__ = [
    "InputError", "extension_available",
    "Problem", "Phase", "Var", "Sym", "Vector", "Endpoints", "Objective", "ProblemFile",
    "final_time", "final_value", "total_time", "integral_costs_only", "load_problem",
    "Solution", "SolutionPhase", "load",
    "problems", "register", "solve", "compare", "bench", "sweep", "CommandResult",
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp", "log",
    "sqrt", "abs", "fmin", "fmax", "hypot", "if_else",
]
