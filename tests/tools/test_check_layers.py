"""check_layers.py: the layer rule holds in a clean tree and each kind of violation is named."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_layers  # noqa: E402


def tree(tmp_path, files):
    for rel, text in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return str(tmp_path)


def test_downward_and_own_folder_includes_pass(tmp_path):
    root = tree(tmp_path, {
        "framework/a.h": '#include <vector>\n#include "framework/b.h"\n',
        "solvers/s.cpp": '#include "solvers/s.h"\n#include "framework/a.h"\n',
        "driver/d.cpp": '#include "solvers/s.h"\n#include "transcriptions/t.h"\n',
        "apps/c.cpp": '#include "driver/d.h"\n',
        "python/e.cpp": '#include "apps/cli.h"\n',
    })
    assert check_layers.violations(root) == []


def test_upward_sibling_and_compatibility_includes_fail(tmp_path):
    root = tree(tmp_path, {
        "framework/a.cpp": '#include "solvers/solver.h"\n',
        "transcriptions/t.cpp": '#include "solvers/solver.h"\n',
        "bench/b.cpp": '#include "apps/arguments.h"\n',
        "driver/d.cpp": '#include "framework/registry.h"\n',
        "compat/framework/registry.h": '#include "solvers/solver_registry.h"\n',  # not a layer
    })
    found = check_layers.violations(root)
    assert len(found) == 4, found
    assert any(v.startswith("framework/a.cpp (framework, layer 0) includes solvers/solver.h") for v in found)
    assert any(v.startswith("transcriptions/t.cpp") for v in found)
    assert any(v.startswith("bench/b.cpp") for v in found)
    assert any("a compatibility header" in v for v in found)


def test_this_repository_is_clean():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    assert check_layers.violations(root) == []
