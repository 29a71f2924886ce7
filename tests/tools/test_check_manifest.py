"""check_manifest.py accepts a whole set and names every file that does not belong to it."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_manifest  # noqa: E402


def write_set(folder, files):
    entries = {}
    for name, data in files.items():
        with open(os.path.join(folder, name), "wb") as f:
            f.write(data)
        entries[name] = {"bytes": len(data), "fnv1a64": check_manifest.fnv1a64(data)}
    path = os.path.join(folder, "x.files.json")
    with open(path, "w") as f:
        json.dump({"format": "lobatto-files/1", "written_by": "test", "files": entries}, f)
    return path


def test_fnv1a64_known_values():
    # The published FNV-1a 64 test vectors (and the C++ fnv1a64's output for them).
    assert check_manifest.fnv1a64(b"") == "cbf29ce484222325"
    assert check_manifest.fnv1a64(b"a") == "af63dc4c8601ec8c"


def test_whole_set_passes(tmp_path):
    path = write_set(str(tmp_path), {"a.csv": b"1,2\n", "b.md": b"# b\n"})
    assert check_manifest.problems(path, ["a.csv", "b.md"]) == []


def test_changed_missing_and_unlisted_files_are_named(tmp_path):
    path = write_set(str(tmp_path), {"a.csv": b"1,2\n", "b.md": b"# b\n"})
    (tmp_path / "a.csv").write_bytes(b"1,3\n")  # same size, other content
    os.remove(tmp_path / "b.md")
    found = check_manifest.problems(path, ["c.png"])
    assert any(p.startswith("a.csv does not match") for p in found)
    assert any(p.startswith("b.md:") for p in found)
    assert "c.png is not in the manifest" in found


def test_not_a_manifest(tmp_path):
    p = tmp_path / "m.json"
    p.write_text('{"format": "lobatto-solution/1"}')
    assert check_manifest.problems(str(p), []) == ["%s is not a lobatto-files/1 manifest" % p]
