#!/usr/bin/env python3
"""Draws the convergence profile (paper, Fig. "Convergence Profile - Use Case 2") from the CSV that
`gnep-bench --convergence FILE` writes: global best J_hat and swarm mean J_hat per iteration, for
gnep's PSO and the paper's plain PSO on the same axes."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, key):
    xs, ys = [], []
    for r in rows:
        v = r.get(key, "")
        if v not in ("", "inf", "nan"):
            xs.append(int(r["iteration"]))
            ys.append(float(v))
    return xs, ys


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    fig, ax = plt.subplots(figsize=(7, 4))
    styles = [
        ("pso_best_j_hat", "gnep PSO: global best $\\hat J$", "tab:red", "-", "o"),
        ("pso_mean_j_hat", "gnep PSO: swarm mean $\\bar J$", "tab:red", "--", None),
        ("pso_paper_best_j_hat", "paper PSO: global best $\\hat J$", "tab:blue", "-", None),
        ("pso_paper_mean_j_hat", "paper PSO: swarm mean $\\bar J$", "tab:blue", "--", None),
    ]
    for key, label, color, ls, marker in styles:
        xs, ys = column(rows, key)
        if xs:
            ax.plot(xs, [max(y, 1e-6) for y in ys], ls, color=color, marker=marker, label=label)
    ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("$\\hat J$ (log; 0 drawn at $10^{-6}$)")
    ax.set_title("Convergence profile, use case 2 (160 x 160)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(dst, dpi=130)
    print(f"wrote {dst}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_convergence.py convergence.csv out.png")
    main(sys.argv[1], sys.argv[2])
