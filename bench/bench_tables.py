"""What the bench scripts share: the rotated order of alternating runs, one solve's record and the
table's output."""
import json
import os
import subprocess
import sys
import time


# The cases the speed studies share: the flagship, the larger GL7 problem, and a hard lunar
# point (refined, so large frontal matrices and many factorisations).
LUNAR_A = ("lunar case A (GL7, default mesh)", ["lunar-transfer", "--case", "A"])
ORBIT_RAISING_GL7_100 = ("orbit raising (GL7, 100 segments)",
                         ["orbit-raising", "--transcription", "gauss-lobatto-7", "--segments", "100"])
HARD_LUNAR_POINT = ("lunar Isp 2000 s, 1.5 R_M, Gamma0 5e-5, refined to 1e-6 (2 passes)",
                    ["lunar-transfer", "--case", "A", "--set", "isp=2000", "--set", "final_radius=1.5", "--set",
                     "gamma0=5e-5", "--refine", "1e-6", "--refine-passes", "2"])


def rotated(variants, r):
    """The variants in the order of run r: each starts one place later than in the run before, so
    that the machine's drift falls on all of them alike."""
    k = r % len(variants)
    return variants[k:] + variants[:k]


def alternating(variants, repeat, run):
    """{label: [result of each round]}: run(variant) for every variant (a tuple, its label first),
    in the rotated order of each of the `repeat` rounds."""
    results = {v[0]: [] for v in variants}
    for r in range(repeat):
        for v in rotated(variants, r):
            results[v[0]].append(run(v))
    return results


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
    seconds (of the last solve; "all_iterations" and "wall": of every refinement pass, of the whole
    command) and Ipopt's own split, objective,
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
            "status": s["status"], "nlp": s["nlp"], "max_violation": s["max_violation"], "wall": wall,
            "all_iterations": sum(p["iterations"] for p in s["refinement"]["passes"]) if "refinement" in s
            else s["iterations"]}
