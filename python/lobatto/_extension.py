"""The one import of the compiled extension, lobatto._lobatto.

Tracing and serialising problems, and reading solution files, are pure Python and work without
it; solving needs it. When the extension is not built, `InputError` is a plain ValueError
subclass of the same name, and `native()` says how to build the extension.
"""

import importlib

try:
    _native = importlib.import_module(__package__ + "._lobatto")
except ModuleNotFoundError as error:  # only "not built": any other failure to load is reported
    if error.name != __package__ + "._lobatto":
        raise
    _native = None

if _native is not None:
    InputError = _native.InputError
else:

    class InputError(ValueError):
        """Bad input: the message says what and how to fix it (the CLI's exit code 2)."""


def available():
    """True when the compiled extension lobatto._lobatto could be imported."""
    return _native is not None


def native():
    """The extension module; ImportError naming the fix when it is not built."""
    if _native is None:
        raise ImportError(
            "lobatto._lobatto (the compiled solver) is not built or not on the path: run "
            "'make build' in the lobatto checkout and use PYTHONPATH=build/python "
            "(tracing, saving problem files and reading solutions work without it)"
        )
    return _native
