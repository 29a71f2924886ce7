"""Shared set-up: the examples folder on the path, and the rule for tests that need the engine.

Tests marked with the `engine` fixture need the compiled extension lobatto._lobatto (and the
CLI, LOBATTO_CLI). They are skipped only when LOBATTO_CLI is unset and the extension is absent,
i.e. a run of the pure-Python tests from the source tree; under ctest (which sets LOBATTO_CLI)
a missing extension is a failure, never a skip.
"""
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(os.path.dirname(HERE), "examples")
if EXAMPLES not in sys.path:
    sys.path.insert(0, EXAMPLES)


@pytest.fixture
def engine():
    """The extension module (skips only outside ctest when it is not built)."""
    import lobatto._extension as ext

    if not ext.available():
        if os.environ.get("LOBATTO_CLI"):
            pytest.fail("LOBATTO_CLI is set but lobatto._lobatto did not import (PYTHONPATH=build/python?)")
        pytest.skip("lobatto._lobatto is not built (make build, then PYTHONPATH=build/python); LOBATTO_CLI unset")
    return ext.native()


@pytest.fixture
def cli(engine):
    """The path of the built `lobatto` executable."""
    path = os.environ.get("LOBATTO_CLI")
    if not path:
        guess = os.path.join(os.path.dirname(os.path.dirname(engine.__file__)), "..", "lobatto")
        path = os.path.normpath(guess)
    if not os.path.isfile(path):
        pytest.fail("the lobatto executable is not at %s (set LOBATTO_CLI)" % path)
    return path
