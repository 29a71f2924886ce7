"""docs/python.md: every block marked `<!-- python: run -->` runs, in order, in one namespace (in
a scratch folder), and prints what the page shows in the block after it (numbers to 1e-6)."""
import contextlib
import io
import os
import re

import pytest

from conftest import HERE

REPO = os.path.dirname(os.path.dirname(HERE))
PAGE = os.path.join(REPO, "docs", "python.md")


def listings():
    """[(code, expected output or None)] of the runnable blocks, in page order."""
    text = open(PAGE, encoding="utf-8").read()
    blocks = re.findall(r"<!-- python: run -->\n```python\n(.*?)```\n(?:\n```\n(.*?)```\n)?", text, re.S)
    return [(code, out if out else None) for code, out in blocks]


def same(expected, got):
    a, b = expected.split(), got.split()
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if x == y:
            continue
        fx, fy = re.sub(r"[^\d.eE+-]", "", x), re.sub(r"[^\d.eE+-]", "", y)
        try:
            if re.sub(r"[\d.eE+-]", "", x) != re.sub(r"[\d.eE+-]", "", y):
                return False
            if abs(float(fx) - float(fy)) > 1e-6 * max(1.0, abs(float(fx))):
                return False
        except ValueError:
            return False
    return True


def test_the_page_has_listings():
    assert len(listings()) >= 5


def test_the_listings_run_and_print_what_the_page_shows(engine, tmp_path, monkeypatch):
    os.symlink(os.path.join(REPO, "python"), tmp_path / "python")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "docs_python_md"}
    for k, (code, expected) in enumerate(listings()):
        if "matplotlib" in code:
            pytest.importorskip("matplotlib")
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(code, "docs/python.md listing %d" % (k + 1), "exec"), namespace)
        if expected is not None:
            lines = [l for l in out.getvalue().splitlines() if l.strip()]
            want = [l for l in expected.splitlines() if l.strip()]
            assert len(lines) == len(want) and all(same(w, g) for w, g in zip(want, lines)), (
                "listing %d printed:\n%s" % (k + 1, out.getvalue()))
