#!/usr/bin/env python3
"""Curvature over arc length of every manoeuvre of the map (docs/model.md), from the CSV that
`gnep-solve --scenario S --export-paths FILE` writes: one panel per manoeuvre kind (left, straight,
right), one line per arm, curvature kappa [1/m] and its rate dkappa/ds [1/m^2] on a second axis.
   tools/plot_curvature.py PATHS.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_stamp import stamp  # noqa: E402  (tools/ is on sys.path: the scripts run by path)


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    kinds = ["left", "straight", "right"]
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for col, kind in enumerate(kinds):
        for arm in sorted({r["arm"] for r in rows}):
            sel = [r for r in rows if r["manoeuvre"] == kind and r["arm"] == arm]
            s = [float(r["s"]) for r in sel]
            axes[0][col].plot(s, [float(r["kappa"]) for r in sel], label=f"from arm {arm}", lw=1.2)
            axes[1][col].plot(s, [float(r["dkappa"]) for r in sel], lw=1.2)
        axes[0][col].set_title(kind)
        axes[0][col].grid(alpha=0.3)
        axes[1][col].grid(alpha=0.3)
        axes[1][col].set_xlabel("arc length s [m]")
    axes[0][0].set_ylabel("curvature kappa [1/m]")
    axes[1][0].set_ylabel("curvature rate dkappa/ds [1/m^2]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Reference paths of every manoeuvre: curvature over arc length")
    fig.text(0.99, 0.005, stamp(), ha="right", va="bottom", fontsize=7, color="0.4")
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
