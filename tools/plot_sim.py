#!/usr/bin/env python3
"""Figures of gnep-sim runs (the paper's Fig. "interaction_case1/2"): top views at four instants,
Ego and Opp speed over time, and the planner's time per cycle, drawn from the trace files that
`gnep-sim --out DIR` writes (<stem>_trace.csv, <stem>_plans.csv, <stem>_map.csv).

usage: plot_sim.py --traces DIR --out DIR [--stem paper-case1_gnep ...]
"""
import argparse
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Ellipse, Polygon  # noqa: E402

EGO, OPP = "#c0392b", "#2e5fa8"  # the paper's colours: Ego red, Opp blue
LENGTH, WIDTH = 4.09, 1.73  # Renault Zoe footprint [m]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    return float(row[key])


def load(traces, stem):
    trace = read_csv(os.path.join(traces, stem + "_trace.csv"))
    plans = {}
    for r in read_csv(os.path.join(traces, stem + "_plans.csv")):
        plans.setdefault(int(r["cycle"]), {"ego": [], "opp": []})[r["who"]].append((float(r["x"]), float(r["y"])))
    layers = {}
    for r in read_csv(os.path.join(traces, stem + "_map.csv")):
        layers.setdefault(r["layer"], []).append((float(r["x"]), float(r["y"])))
    summary_path = os.path.join(traces, stem + "_summary.json")
    summary = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
    return trace, plans, layers, summary


def footprint(ax, x, y, yaw, color):
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = LENGTH / 2, WIDTH / 2
    pts = [(x + a * c - b * s, y + a * s + b * c) for a, b in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]
    ax.add_patch(Polygon(pts, closed=True, facecolor=color, edgecolor="black", lw=0.8, zorder=5))


def instants(trace, summary):
    """The four instants: initial positions, beginning of the manoeuvre (Ego has slowed down by
    1 m/s), conflict-zone interaction (closest approach while one of them is in the zone) and end
    of the manoeuvre (Ego completes the turn)."""
    t = [num(r, "t") for r in trace]
    v0 = num(trace[0], "ego_v")
    begin = next((num(r, "t") for r in trace if num(r, "ego_v") < v0 - 1.0), t[len(t) // 5])
    lo = min(x for x in (summary.get("ego_enter_conflict_s"), summary.get("opp_enter_conflict_s")) if x is not None) \
        if summary else t[len(t) // 2]
    hi = max(x for x in (summary.get("ego_exit_conflict_s"), summary.get("opp_exit_conflict_s")) if x is not None) \
        if summary else t[-1]
    window = [r for r in trace if lo <= num(r, "t") <= hi] or trace
    conflict = min(window, key=lambda r: num(r, "clearance"))["t"]
    end = summary.get("ego_completion_s") or t[-1]
    picks = [0.0, begin, float(conflict), float(end)]
    return [min(range(len(t)), key=lambda i: abs(t[i] - p)) for p in picks]


def top_views(trace, plans, layers, summary, title, path):
    names = ["(a) initial positions", "(b) beginning of manoeuvre", "(c) conflict-zone interaction",
             "(d) end of manoeuvre"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 10))
    for ax, idx, name in zip(axes.flat, instants(trace, summary), names):
        row = trace[idx]
        ax.add_patch(Polygon(layers["boundary"], closed=True, facecolor="#d9d9d9", edgecolor="#555555", lw=1.0))
        for key, color in (("ego_path", EGO), ("opp_path", OPP)):
            xs, ys = zip(*layers[key])
            ax.plot(xs, ys, ls="--", lw=0.8, color=color, alpha=0.6)
        for key, color in (("ego_zone", EGO), ("opp_zone", OPP)):
            xs, ys = zip(*layers[key])
            ax.plot(xs, ys, "x", color=color, ms=7, mew=2)
        for who, color in (("ego", EGO), ("opp", OPP)):
            past = trace[: idx + 1]
            ax.plot([num(r, who + "_x") for r in past], [num(r, who + "_y") for r in past], color=color, lw=2.0)
            x, y, yaw = num(row, who + "_x"), num(row, who + "_y"), num(row, who + "_yaw")
            a, b = num(row, who + "_zone_a"), num(row, who + "_zone_b")
            ax.add_patch(Ellipse((x, y), 2 * a, 2 * b, angle=math.degrees(yaw), facecolor=color, alpha=0.15,
                                 edgecolor=color, lw=1.0, zorder=4))
            footprint(ax, x, y, yaw, color)
        plan = plans.get(idx, {})
        if plan.get("ego"):
            xs, ys = zip(*plan["ego"])
            ax.plot(xs, ys, ":", color=EGO, lw=2.0, label="Ego plan")
        if plan.get("opp"):
            xs, ys = zip(*plan["opp"])
            ax.plot(xs, ys, ":", color=OPP, lw=2.0, label="Opp as predicted")
        ax.set_xlim(-25, 25)
        ax.set_ylim(-25, 25)
        ax.set_aspect("equal")
        ax.set_title(f"{name}, t = {num(row, 't'):.1f} s  (Ego {num(row, 'ego_v'):.1f} m/s, "
                     f"Opp {num(row, 'opp_v'):.1f} m/s)", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        if plan.get("ego"):
            ax.legend(loc="lower left", fontsize=8)
    fig.suptitle(title + ": top views (Ego red, Opp blue; ellipses: safety zones as Ego sizes them; "
                 "x: conflict-zone ends)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def speeds(trace, summary, title, path):
    t = [num(r, "t") for r in trace]
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    for ax, who, color, label in ((axes[0], "ego", EGO, "(e) Ego"), (axes[1], "opp", OPP, "(f) Opp")):
        ax.plot(t, [num(r, who + "_v") for r in trace], color=color, lw=2)
        enter, leave = summary.get(who + "_enter_conflict_s"), summary.get(who + "_exit_conflict_s")
        if enter is not None:
            ax.axvspan(enter, leave if leave is not None else t[-1], color=color, alpha=0.12, label="in conflict zone")
            ax.legend(loc="upper right", fontsize=8)
        ax.set_title(f"{label} speed over time", fontsize=10)
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("v [m/s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def solver_time(trace, title, path):
    t = [num(r, "t") for r in trace]
    ms = [num(r, "solver_ms") for r in trace]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, ms, ".-", lw=0.8, ms=3, color="#333333")
    srt = sorted(ms)
    p99 = srt[min(len(srt) - 1, int(round(0.99 * (len(srt) - 1))))]
    ax.axhline(p99, color="#c0392b", ls="--", lw=1, label=f"p99 = {p99:.1f} ms")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("planning time per cycle [ms]")
    ax.set_title(title + ": re-sampling + PSO solve + check, every 0.1 s", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--traces", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--stem", action="append", default=None)
    args = ap.parse_args()
    stems = args.stem or ["paper-case1_gnep", "paper-case2_gnep"]
    os.makedirs(args.out, exist_ok=True)
    for stem in stems:
        trace, plans, layers, summary = load(args.traces, stem)
        title = stem.replace("_", " / ")
        top_views(trace, plans, layers, summary, title, os.path.join(args.out, stem + "_topviews.png"))
        speeds(trace, summary, title, os.path.join(args.out, stem + "_speeds.png"))
        solver_time(trace, title, os.path.join(args.out, stem + "_solver.png"))
        print("wrote", os.path.join(args.out, stem + "_{topviews,speeds,solver}.png"))


if __name__ == "__main__":
    main()
