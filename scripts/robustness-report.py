#!/usr/bin/env python3
"""Success rate, failures and figures of a lunar-transfer robustness sweep (docs/sweeps.md).

usage: robustness-report.py SWEEP_DIR OUT_DIR

A point succeeds when its solve converged (status optimal) AND re-integration of its controls
reproduces each phase's final semimajor axis to a relative TOL_A (1e-4, the criterion of the
lunar-transfer issue), read from the point's solution.json. Writes OUT_DIR/report.md (rate,
failures with their reasons, the TOF / mass table) and OUT_DIR/tof.{png,svg,gp},
OUT_DIR/mass.{png,svg,gp} with gnuplot: the converged and verified points as curves, the others
marked. Exit code 0; 2 when SWEEP_DIR has no sweep.csv.
"""
import csv
import json
import os
import subprocess
import sys

TOL_A = 1e-4


def verification(point_dir):
    """(worst relative final-a error over the phases, phase name) or (None, reason)."""
    path = os.path.join(point_dir, "solution.json")
    try:
        with open(path) as f:
            sol = json.load(f)
    except (OSError, ValueError) as e:
        return None, f"no readable solution.json ({e})"
    ver = sol.get("verification") or {}
    if not ver:
        return None, "not verified"
    worst, where = 0.0, ""
    for phase in sol["phases"]:
        name = phase["name"]
        fe = ver.get(name, {}).get("final_abs_error")
        if fe is None:
            return None, f"no verification of {name}"
        err = fe.get("a")
        if err is None:  # JSON null: the re-integration's error was not finite
            return None, f"re-integration of {name} diverged (non-finite final error)"
        a_final = abs(phase["states"][-1][0]) if phase.get("states") else 1.0
        rel = err / max(a_final, 1e-12)
        if rel > worst or where == "":
            worst, where = rel, name
    return worst, where


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    sweep, out = sys.argv[1], sys.argv[2]
    csv_path = os.path.join(sweep, "sweep.csv")
    if not os.path.exists(csv_path):
        print(f"robustness-report: {csv_path} does not exist (run the sweep first)", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    rows = list(csv.DictReader(open(csv_path)))
    keys = ["isp", "final_radius", "initial_inclination", "gamma0"]
    # Interrupted and crashed points are redone by a rerun of the sweep: not finished, not counted.
    unfinished = [r for r in rows if r["status"] in ("interrupted", "crashed")]
    rows = [r for r in rows if r["status"] not in ("interrupted", "crashed")]
    ok, failures = [], []
    for r in rows:
        rel, where = verification(os.path.join(sweep, "points", r["id"]))
        r["rel_a"] = rel
        if r["status"] != "optimal":
            failures.append((r, f"status {r['status']}: {r['message']}"))
        elif rel is None:
            failures.append((r, where))
        elif not rel <= TOL_A:
            failures.append((r, f"converged, but re-integration misses the final a of {where} by {rel:.1e} (relative)"))
        else:
            ok.append(r)
    n = len(rows)
    lines = [f"# Robustness sweep: {n} points finished", ""]
    if unfinished:
        lines.append(f"Not finished (interrupted or crashed; a rerun of the sweep redoes them, not counted below): "
                     f"{len(unfinished)}.")
    lines.append(f"Success: **{len(ok)} of {n} ({100.0 * len(ok) / max(n, 1):.1f}%)** converged and verified "
                 f"(final a re-integrated to a relative {TOL_A:g} in every phase).")
    conv = sum(1 for r in rows if r["status"] == "optimal")
    lines.append(f"Converged (status optimal): {conv} of {n}.")
    secs = sorted(float(r["wall_seconds"] or 0) for r in rows)
    if secs:
        lines.append(f"Solve time per point: median {secs[len(secs) // 2]:.1f} s, max {secs[-1]:.1f} s; "
                     f"warm-started from a neighbour: {sum(1 for r in rows if r['start'].startswith('neighbour'))}, "
                     f"retried from the default guess: {sum(1 for r in rows if r['start'] == 'default-after-neighbour')}.")
    lines += ["", "## Failures", ""]
    if not failures:
        lines.append("None.")
    else:
        lines += ["| point | reason |", "|---|---|"]
        for r, why in failures:
            lines.append(f"| {r['id']} | {why} |")
    lines += ["", "## Every point", "",
              "| Isp s | final radius R_M | initial incl. deg | Γ0 | status | TOF days | mass ratio | iterations | rel. a error |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        rel = r["rel_a"]
        rel_s = f"{rel:.1e}" if isinstance(rel, float) else "—"
        lines.append(f"| {r['isp']} | {r['final_radius']} | {r['initial_inclination']} | {r['gamma0']} | {r['status']} | "
                     f"{float(r['tof_days'] or 'nan'):.4f} | {float(r['mass_ratio'] or 'nan'):.4f} | {r['iterations']} | {rel_s} |")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    # Figures: TOF and mass ratio against Isp, one curve per final radius (converged and verified
    # points), one panel per (gamma0, initial inclination). The other finished points are marked,
    # never dropped: converged but not verified at their value, failed at their last iterate's
    # value or, without one, on the panel's bottom edge.
    gammas = sorted({r["gamma0"] for r in rows}, key=float)
    incs = sorted({r["initial_inclination"] for r in rows}, key=float)
    radii = sorted({r["final_radius"] for r in rows}, key=float)
    good = {r["id"] for r in ok}

    def value(r, key):
        try:
            v = float(r[key])
        except (KeyError, TypeError, ValueError):
            return None
        return v if v == v and abs(v) != float("inf") else None

    data = os.path.join(out, "points.dat")
    curves = {}  # (gamma0, inclination, radius) -> gnuplot index, only for non-empty curves
    marked = {}  # (gamma0, inclination, "unverified" | "failed", column) -> gnuplot index
    with open(data, "w") as f:
        def write(target, key, sel):
            target[key] = len(curves) + len(marked)
            for r in sel:
                f.write(f"{r['isp']} {r['tof_days'] or 'NaN'} {r['mass_ratio'] or 'NaN'}\n")
            f.write("\n\n")  # one gnuplot index per curve
        for g in gammas:
            for i in incs:
                for rf in radii:
                    sel = sorted((r for r in rows if r["gamma0"] == g and r["initial_inclination"] == i
                                  and r["final_radius"] == rf and r["id"] in good), key=lambda r: float(r["isp"]))
                    if sel:
                        write(curves, (g, i, rf), sel)
                for kind in ("unverified", "failed"):
                    for col, key in ((2, "tof_days"), (3, "mass_ratio")):
                        sel = [r for r in rows if r["gamma0"] == g and r["initial_inclination"] == i
                               and r["id"] not in good and (r["status"] == "optimal") == (kind == "unverified")
                               and value(r, key) is not None]
                        if sel:
                            write(marked, (g, i, kind, col), sel)
    isps = [float(r["isp"]) for r in rows] or [1.0]
    xr = f"[{min(isps) * 0.9:g}:{max(isps) * 1.05:g}]"
    for what, col, key, label in (("tof", 2, "tof_days", "time of flight, days"),
                                  ("mass", 3, "mass_ratio", "final / initial mass")):
        for term, ext in (("pngcairo size 1500,1100", "png"), ("svg size 1500,1100", "svg")):
            script = [f"set terminal {term}", f"set output '{os.path.join(out, what + '.' + ext)}'",
                      f"set multiplot layout {max(len(gammas), 1)},{max(len(incs), 1)} title '{label} across the grid "
                      f"(lines: converged and verified; marked: the other finished points)'",
                      "set xlabel 'Isp, s'", f"set ylabel '{label}'", "set key below box", "set grid",
                      f"set xrange {xr}"]
            for g in gammas:
                for i in incs:
                    script.append(f"set title 'gamma0 {g}, initial inclination {i} deg'")
                    plots = [f"'{data}' index {curves[(g, i, rf)]} using 1:{col} with linespoints title 'r_f {rf} R_M'"
                             for rf in radii if (g, i, rf) in curves]
                    if (g, i, "unverified", col) in marked:
                        plots.append(f"'{data}' index {marked[(g, i, 'unverified', col)]} using 1:{col} with points "
                                     f"pt 6 ps 2 lc rgb '#ff7f0e' title 'converged, not verified'")
                    if (g, i, "failed", col) in marked:
                        plots.append(f"'{data}' index {marked[(g, i, 'failed', col)]} using 1:{col} with points "
                                     f"pt 2 ps 2 lc rgb '#d62728' title 'failed (last iterate)'")
                    # Failed or unverified points without a value: a cross on the bottom edge.
                    blank = [r for r in rows if r["gamma0"] == g and r["initial_inclination"] == i
                             and r["id"] not in good and value(r, key) is None]
                    for k, r in enumerate(blank):
                        script.append(f"set label {100 + k} '' at first {r['isp']}, graph 0.02 point pt 2 ps 2 "
                                      f"lc rgb '#d62728' front")
                    if blank and not plots:  # nothing to autoscale on
                        script.append("set yrange [0:1]")
                    if blank:
                        plots.append("NaN with points pt 2 ps 2 lc rgb '#d62728' "
                                     f"title 'failed, no value ({len(blank)}; on the bottom edge)'")
                    if plots:
                        script.append("plot " + ", ".join(plots))
                    else:  # an empty panel, labelled
                        script += ["set yrange [0:1]", "set label 1 'no finished point' at graph 0.3, 0.5",
                                   "plot 2 notitle", "unset label 1", "set autoscale y"]
                    script += [f"unset label {100 + k}" for k in range(len(blank))] + ["set autoscale y"]
            script.append("unset multiplot")
            with open(os.path.join(out, what + ".gp"), "w") as f:
                f.write("\n".join(script) + "\n")
            subprocess.run(["gnuplot"], input="\n".join(script) + "\n", text=True, check=True)
    print(f"robustness-report: {len(ok)}/{n} succeeded; wrote {out}/report.md, tof.png/svg/gp, mass.png/svg/gp")
    return 0


if __name__ == "__main__":
    sys.exit(main())
