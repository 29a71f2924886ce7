"""What the bench scripts share: the rotated order of alternating runs, one solve's record and the
table's output."""
import json
import os
import subprocess
import sys
import time


def rotated(variants, r):
    """The variants in the order of run r: each starts one place later than in the run before, so
    that the machine's drift falls on all of them alike."""
    k = r % len(variants)
    return variants[k:] + variants[:k]


def emit(lines, out=None):
    """Prints the table's lines and, with `out`, writes them there as Markdown."""
    text = "\n".join(lines) + "\n"
    print(text)
    if out:
        with open(out, "w") as f:
            f.write(text)


def arguments(doc):
    """The options every bench script takes (--lobatto, --repeat, --out); a script adds its own."""
    import argparse
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lobatto", default="build/lobatto")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", help="also write the tables as Markdown to this file")
    return ap


def solve_record(lobatto, args, options, out, env=None):
    """Runs `lobatto solve ARGS` (no verification) with the solver options (and these environment
    variables added), and returns what its solution.json says of the solve: status, iterations,
    seconds (of the last solve; "wall": the whole command's) and Ipopt's own split, objective,
    the unscaled problem's largest violation and the NLP's sizes. Exits naming the command if it did not end with a solution (exit 0 or 1)."""
    cmd = [lobatto, "solve"] + args + ["--quiet", "--force", "--no-verify", "--out", out]
    for o in options:
        cmd += ["--solver-option", o]
    start = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                       env=dict(os.environ, **(env or {})))
    wall = time.perf_counter() - start
    if p.returncode not in (0, 1):
        sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr[-2000:]))
    with open(os.path.join(out, "solution.json")) as f:
        s = json.load(f)
    t = s["solve_time"]
    return {"iterations": s["iterations"], "seconds": s["solve_seconds"], "factorization": t["factorization_seconds"],
            "backsolve": t["backsolve_seconds"], "evaluation": t["evaluation_seconds"], "objective": s["objective"],
            "status": s["status"], "nlp": s["nlp"], "max_violation": s["max_violation"], "wall": wall}
