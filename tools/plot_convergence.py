#!/usr/bin/env python3
"""Draws the convergence profile (paper, Fig. "Convergence Profile - Use Case 2") from the CSV that
`gnep-bench --convergence FILE` writes: per iteration, the global best J_hat, the swarm mean J_hat
and the smallest exact J known, for gnep's PSO and the paper's plain PSO on the same axes; and
the same global bests against the pair evaluations used."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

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
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.2))
    for who, name, color in (("pso", "gnep PSO", "tab:red"), ("pso_paper", "paper PSO", "tab:blue")):
        for key, label, ls, marker in (
            ("best_j_hat", "global best $\\hat J$", "-", "o"),
            ("mean_j_hat", "swarm mean $\\bar J$", ":", None),
            ("best_exact_j", "best exact $J$ (certificate)", "--", "s"),
        ):
            xs, ys = column(rows, f"{who}_{key}")
            if xs:
                big = who == "pso"  # gnep's PSO often certifies in its first iteration: make it visible
                ax.plot(xs, ys, ls, color=color, marker=marker if big else None, markersize=8 if big else 4,
                        label=f"{name}: {label}")
        for key, ls, label in (("best_j_hat", "-", "global best $\\hat J$"), ("best_exact_j", "--", "best exact $J$")):
            xs, ys = column(rows, f"{who}_{key}", f"{who}_evaluations")
            if xs:
                bx.plot(xs, ys, ls, color=color, marker="o", markersize=8 if who == "pso" else 3, label=f"{name}: {label}")
    for a in (ax, bx):
        a.set_yscale("log")
        a.set_ylabel("criterion (log; 0 drawn at $10^{-6}$)")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    ax.set_xlabel("iteration")
    ax.set_title("Convergence profile, use case 2 (160 x 160)")
    bx.set_xscale("log")
    bx.set_xlabel("unique pair evaluations used (of 25,600)")
    bx.set_title("The same, against the evaluations used")
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    print(f"wrote {dst}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_convergence.py convergence.csv out.png")
    main(sys.argv[1], sys.argv[2])
