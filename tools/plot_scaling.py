#!/usr/bin/env python3
"""Draws how the solve grows (log-log), from the CSV that `gnep-bench --scaling --out DIR` writes:
(a) solve time p50 vs strategies per agent (2 agents), (b) vs the number of agents (40 and 80
strategies each), pso / ibr / exhaustive, both paper cases; set_states + solve dashed in (a).
Prints, and writes beside the figure as JSON, each curve's growth exponent: the least-squares
slope of log(time) against log(size).
    tools/plot_scaling.py DIR/scaling.csv docs/figures/scaling.png [--load "LOAD TEXT"]"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402
from figure_stamp import stamp  # noqa: E402  (tools/ is on sys.path: the scripts run by path)

COLORS = {"pso": "tab:red", "ibr": "tab:green", "exhaustive": "tab:blue"}
MARKERS = {1: "o", 2: "s"}


def slope(xs, ys):
    """Least-squares slope of log y against log x (None with fewer than 2 points)."""
    if len(xs) < 2:
        return None
    lx, ly = [math.log(x) for x in xs], [math.log(max(y, 1e-6)) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    den = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / den if den > 0 else None


def curves(rows, sweep, key, size_of, select=lambda r: True):
    out = {}
    for r in rows:
        if r["sweep"] != sweep or r[key] == "" or not select(r):
            continue
        out.setdefault((int(r["case"]), r["solver"]), []).append((size_of(r), float(r[key])))
    return {k: sorted(v) for k, v in out.items()}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("csv")
    p.add_argument("png")
    p.add_argument("--load", default="", help="the machine's load during the run, for the stamp")
    a = p.parse_args()
    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    fits = []
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.6))
    for (case, solver), pts in curves(rows, "grid", "solve_p50_ms", lambda r: int(r["strategies"])).items():
        xs, ys = zip(*pts)
        k = slope(xs, ys)
        fits.append({"sweep": "grid", "case": case, "solver": solver, "what": "solve p50", "exponent": k, "sizes": list(xs)})
        ax.plot(xs, ys, "-", color=COLORS[solver], marker=MARKERS[case], label=f"{solver}, case {case}: slope {k:.2f}")
    for (case, solver), pts in curves(rows, "grid", "cycle_p50_ms", lambda r: int(r["strategies"]), lambda r: r["solver"] == "pso").items():
        xs, ys = zip(*pts)
        k = slope(xs, ys)
        fits.append({"sweep": "grid", "case": case, "solver": solver, "what": "set_states+solve p50", "exponent": k, "sizes": list(xs)})
        ax.plot(xs, ys, "--", color="k", marker=MARKERS[case], markersize=4, label=f"set_states+pso, case {case}: slope {k:.2f}")
    ax.set_xlabel("strategies per agent (2 agents)")
    ax.set_title("(a) solve time p50 vs grid size")
    for K in sorted({int(r["strategies"]) for r in rows if r["sweep"] == "agents"}):
        for (case, solver), pts in curves(rows, "agents", "solve_p50_ms", lambda r: int(r["agents"]), lambda r: int(r["strategies"]) == K).items():
            xs, ys = zip(*pts)
            k = slope(xs, ys)
            fits.append({"sweep": "agents", "strategies": K, "case": case, "solver": solver, "what": "solve p50", "exponent": k,
                         "sizes": list(xs)})
            bx.plot(xs, ys, "-" if K == 80 else ":", color=COLORS[solver], marker=MARKERS[case],
                    label=f"{solver}, K={K}, case {case}: slope {k:.2f}" if k is not None else f"{solver}, K={K}, case {case}")
    bx.set_xlabel("agents")
    bx.set_title("(b) solve time p50 vs agents (K strategies each)")
    for x in (ax, bx):
        x.set_xscale("log")
        x.set_yscale("log")
        x.set_ylabel("time [ms]")
        x.grid(True, which="both", alpha=0.3)
        x.legend(fontsize=6.5, ncol=1)
    sizes = sorted({int(r["strategies"]) for r in rows if r["sweep"] == "grid"})
    for x, ticks in ((ax, sizes), (bx, list(range(2, 9)))):
        x.xaxis.set_minor_formatter(NullFormatter())
        x.set_xticks(ticks)
        x.set_xticklabels([str(t) for t in ticks])
    fig.text(0.99, 0.005, stamp() + (f"; {a.load}" if a.load else ""), ha="right", va="bottom", fontsize=7, color="0.4")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    os.makedirs(os.path.dirname(os.path.abspath(a.png)), exist_ok=True)
    fig.savefig(a.png, dpi=110)
    with open(os.path.splitext(a.png)[0] + "-fits.json", "w") as f:
        json.dump(fits, f, indent=1)
    for r in fits:
        k = "n/a" if r["exponent"] is None else f"{r['exponent']:.2f}"
        print(f"{r['sweep']:6} {r.get('strategies', ''):>3} case {r['case']} {r['solver']:10} {r['what']:20} exponent {k}  over {r['sizes']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
