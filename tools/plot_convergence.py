#!/usr/bin/env python3
"""Draws the convergence profile (paper, Fig. "Convergence Profile - Use Case 2") from the CSV that
`gnep-bench --convergence FILE` writes: per iteration, the global best J_hat, the swarm mean J_hat
and the smallest exact J known, for gnep's PSO and the paper's plain PSO on the same axes; and
the same global bests against the pair evaluations used."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402
from figure_stamp import stamp  # noqa: E402  (tools/ is on sys.path: the scripts run by path)

FLOOR = 1e-6  # where 0 is drawn on the log axis


def column(rows, key, xkey="iteration"):
    xs, ys = [], []
    for r in rows:
        v, x = r.get(key, ""), r.get(xkey, "")
        if v not in ("", "inf", "nan") and x != "":
            xs.append(float(x))
            ys.append(max(float(v), FLOOR))
    return xs, ys


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5.6))
    for who, name, color in (("pso", "gnep PSO", "tab:red"), ("pso_paper", "paper PSO", "tab:blue")):
        for key, label, ls, marker in (
            ("best_j_hat", "global best $\\hat J$", "-", "o"),
            ("mean_j_hat", "swarm mean $\\bar J$", ":", None),
            ("best_exact_j", "best exact $J$ (certificate)", "--", "s"),
        ):
            xs, ys = column(rows, f"{who}_{key}")
            if xs:
                # gnep's PSO often certifies in its first iteration: one point per curve, drawn as a marker.
                big = who == "pso"
                ax.plot(xs, ys, ls, color=color, marker=(marker or "^") if big else None, markersize=9 if big else 4,
                        label=f"{name}: {label}" + (f" ({len(xs)} iteration{'s' if len(xs) > 1 else ''})" if big else ""))
        for key, ls, label in (("best_j_hat", "-", "global best $\\hat J$"), ("best_exact_j", "--", "best exact $J$")):
            xs, ys = column(rows, f"{who}_{key}", f"{who}_evaluations")
            if xs:
                bx.plot(xs, ys, ls, color=color, marker="o", markersize=8 if who == "pso" else 3, label=f"{name}: {label}")
    # Where gnep's PSO stopped: certified (exact J = 0) after so many iterations and evaluations.
    xs, ys = column(rows, "pso_best_exact_j", "pso_evaluations")
    its, _ = column(rows, "pso_best_exact_j")
    if xs and ys[-1] <= FLOOR:
        note = f"gnep PSO: certified (exact J = 0)\nat iteration {int(its[-1])}, {int(xs[-1])} pair evaluations"
        ax.annotate(note, xy=(its[-1], FLOOR), xytext=(0.3, 0.45), textcoords="axes fraction", fontsize=8,
                    color="tab:red", arrowprops=dict(arrowstyle="->", color="tab:red"))
        bx.annotate(note, xy=(xs[-1], FLOOR), xytext=(0.15, 0.45), textcoords="axes fraction", fontsize=8,
                    color="tab:red", arrowprops=dict(arrowstyle="->", color="tab:red"))
    for a in (ax, bx):
        a.set_yscale("log")
        a.set_ylabel("criterion (log; 0 drawn at $10^{-6}$)")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False)
    ax.set_xlabel("iteration")
    ax.set_title("Convergence profile, use case 2 (160 x 160)")
    bx.set_xscale("log")
    bx.xaxis.set_minor_formatter(NullFormatter())  # only decades labelled: no overlapping tick labels
    bx.set_xlim(left=80)
    bx.set_xlabel("unique pair evaluations used (of 25,600)")
    bx.set_title("The same, against the evaluations used")
    fig.tight_layout()
    fig.text(0.995, 0.003, stamp(), ha="right", va="bottom", fontsize=6, color="#777777")
    fig.savefig(dst, dpi=120)
    print(f"wrote {dst}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_convergence.py convergence.csv out.png")
    main(sys.argv[1], sys.argv[2])
