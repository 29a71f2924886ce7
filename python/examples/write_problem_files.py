"""Writes each example's problem file, <module>.lobatto.json, into DIR (default: this folder).

    PYTHONPATH=build/python python3 python/examples/write_problem_files.py [DIR]

The committed files are loaded by the C++ tests (tests/test_problem_files.cpp);
python/tests/test_examples.py checks that they equal what the examples write now.
"""
import importlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = ("brachistochrone", "orbit_raising", "orbit_raising_two_phase", "bryson_denham", "double_integrator")


def texts():
    """{file name: the problem file's text} for every example."""
    if HERE not in sys.path:
        sys.path.insert(0, HERE)
    return {m + ".lobatto.json": importlib.import_module(m).problem().json_text() for m in EXAMPLES}


def main(argv):
    out = argv[1] if len(argv) > 1 else HERE
    os.makedirs(out, exist_ok=True)
    for name, text in texts().items():
        path = os.path.join(out, name)
        with open(path + ".tmp", "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
        print("written", path)


if __name__ == "__main__":
    main(sys.argv)
