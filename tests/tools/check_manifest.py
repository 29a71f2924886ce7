#!/usr/bin/env python3
"""Checks a command's file set against its manifest (lobatto-files/1, docs/cli.md).

Usage: check_manifest.py DIR/NAME.files.json [EXPECTED_FILE ...]
Exit 0 when every listed file exists with the listed size and FNV-1a checksum (and every
EXPECTED_FILE is listed), 1 otherwise, with one line per defect.
"""
import json
import os
import sys


def fnv1a64(data):
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def problems(manifest_path, expected):
    try:
        with open(manifest_path) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        return ["cannot read %s: %s" % (manifest_path, e)]
    if not isinstance(m, dict) or m.get("format") != "lobatto-files/1":
        return ["%s is not a lobatto-files/1 manifest" % manifest_path]
    files = m.get("files")
    if not isinstance(files, dict) or not isinstance(m.get("written_by"), str):
        return ["%s lacks files or written_by" % manifest_path]
    out = ["%s%s" % (name, why) for name, why in mismatches(os.path.dirname(manifest_path), files)]
    out += ["%s is not in the manifest" % n for n in expected if n not in files]
    return out


def mismatches(folder, files):
    """(name, why) for each file of a manifest's `files` that is missing or differs in size or
    checksum (also solution.json's own `files`, tests/tools/check_solution.py)."""
    out = []
    for name, entry in files.items():
        try:
            with open(os.path.join(folder, name), "rb") as f:
                data = f.read()
        except OSError as e:
            out.append((name, ": %s" % e))
            continue
        if not isinstance(entry, dict) or len(data) != entry.get("bytes") or fnv1a64(data) != entry.get("fnv1a64"):
            out.append((name, " does not match the manifest (another run's file, or cut short)"))
    return out


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    found = problems(argv[1], argv[2:])
    for p in found:
        print(p)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
