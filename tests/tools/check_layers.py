#!/usr/bin/env python3
"""Fails when a source file includes a header from a layer above its own (docs/architecture.md).

Layers, bottom to top: the model (framework/); transcriptions/, solvers/ and problems/, each on
the model alone (never on each other); the driver (driver/); the commands (apps/, bench/) and the
Python extension (python/, which may also run the command line of apps/). A file may include
headers of its own folder and of the layers below. The compatibility headers (compat/: old paths
that forward to a header's new place, kept for code written out of tree, installed beside the
model's headers) are not to be included by the library's own files.

Usage: check_layers.py SOURCE_DIR      exit 0 when clean, 1 listing each violation.
"""
import os
import re
import sys

RANK = {"framework": 0, "transcriptions": 1, "solvers": 1, "problems": 1, "driver": 2,
        "apps": 3, "bench": 3, "python": 3}
# Beyond the rule of ranks: what a top-level folder may also use of its siblings.
EXTRA = {"python": {"apps"}}
# Old paths that forward to the new ones (docs/architecture.md, "Migration").
COMPATIBILITY = {"framework/registry.h", "framework/solve.h", "framework/refine.h",
                 "framework/solution_io.h", "framework/output_folder.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def violations(root):
    found = []
    for folder in RANK:
        for dirpath, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if not name.endswith((".h", ".cpp")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                with open(path, encoding="utf-8") as f:
                    text = f.read()
                for header in INCLUDE.findall(text):
                    target = header.split("/")[0]
                    if target not in RANK:
                        continue  # a system or third-party header
                    if header in COMPATIBILITY:
                        found.append("%s includes %s, a compatibility header; include its new path" % (rel, header))
                    elif target == folder or target in EXTRA.get(folder, set()):
                        continue
                    elif RANK[target] >= RANK[folder]:
                        found.append("%s (%s, layer %d) includes %s (%s, layer %d)"
                                     % (rel, folder, RANK[folder], header, target, RANK[target]))
    return found


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    found = violations(argv[1])
    for v in found:
        print(v)
    if not found:
        print("layers: no file includes a header from above its own layer")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
