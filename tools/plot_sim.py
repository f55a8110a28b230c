#!/usr/bin/env python3
"""Figures of gnep-sim runs (the paper's Fig. "interaction_case1/2"): top views at four instants,
every car's speed over time, and the planner's time per cycle, drawn from the trace files that
`gnep-sim --out DIR` writes (<stem>_trace.csv, <stem>_plans.csv, <stem>_map.csv); with more than
two cars (three-cars, four-cars) every car is drawn (trace columns car<i>_*).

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
from figure_stamp import stamp  # noqa: E402  (tools/ is on sys.path: the scripts run by path)

EGO, OPP = "#c0392b", "#2e5fa8"  # the paper's colours: Ego red, Opp blue
OTHERS = ["#27ae60", "#8e44ad", "#d68910", "#16a085", "#7f8c8d", "#a04000"]  # agents 2, 3, ...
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


def cars(trace):
    """(column prefix, colour, name) of every car in the trace: Ego, Opp, then car2, car3, ..."""
    out = [("ego", EGO, "Ego"), ("opp", OPP, "Opp")]
    i = 2
    while trace and f"car{i}_x" in trace[0]:
        out.append((f"car{i}", OTHERS[(i - 2) % len(OTHERS)], f"car {i}"))
        i += 1
    return out


def footprint(ax, x, y, yaw, color):
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = LENGTH / 2, WIDTH / 2
    pts = [(x + a * c - b * s, y + a * s + b * c) for a, b in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]
    ax.add_patch(Polygon(pts, closed=True, facecolor=color, edgecolor="black", lw=0.8, zorder=5))


def instants(trace, summary):
    """The four instants, distinct (at least MIN_GAP_S apart): initial positions; beginning of the
    manoeuvre (Ego has slowed down by 1 m/s, else the first car reaching the zone, else a fifth of
    the run); the conflict-zone interaction (closest footprint approach while a car is in the zone);
    end of the manoeuvre (both cars have left the zone and Ego has completed the turn)."""
    t = [num(r, "t") for r in trace]
    t_end = t[-1]
    v0 = num(trace[0], "ego_v")
    enters = [x for x in (summary.get("ego_enter_conflict_s"), summary.get("opp_enter_conflict_s")) if x is not None]
    exits = [x for x in (summary.get("ego_exit_conflict_s"), summary.get("opp_exit_conflict_s")) if x is not None]
    lo, hi = (min(enters), max(exits)) if enters and exits else (t[len(t) // 3], t_end)
    slowed = next((num(r, "t") for r in trace if num(r, "ego_v") < v0 - 1.0), None)
    begin = slowed if slowed is not None and slowed < lo else max(0.0, lo - 2.0)
    window = [r for r in trace if lo <= num(r, "t") <= hi] or trace
    conflict = float(min(window, key=lambda r: num(r, "clearance"))["t"])
    done = [x for x in [summary.get("ego_completion_s")] + exits if x is not None]
    end = min(t_end, max(done) + 0.5) if done else t_end
    picks = [0.0, begin, conflict, end]
    # Spread them: each at least MIN_GAP_S after the previous one, and the last within the run.
    gap = min(MIN_GAP_S, t_end / 4.0)
    for k in range(1, 4):
        picks[k] = max(picks[k], picks[k - 1] + gap)
    for k in range(3, 0, -1):
        picks[k] = min(picks[k], t_end - (3 - k) * gap)
        picks[k - 1] = min(picks[k - 1], picks[k] - gap)
    return [min(range(len(t)), key=lambda i: abs(t[i] - p)) for p in picks]


MIN_GAP_S = 1.0      # the four top views are at least this far apart [s]
HALF_VIEW_M = 22.0   # smallest half width of a top view [m]


def view_window(trace, idx, layers):
    """A square window holding both cars (with margin) and the conflict zone."""
    row = trace[idx]
    near = [w for w, _, _ in cars(trace) if math.hypot(num(row, w + "_x"), num(row, w + "_y")) < 45.0 or w in ("ego", "opp")]
    xs = [num(row, w + "_x") for w in near] + [p[0] for p in layers["ego_zone"] + layers["opp_zone"]]
    ys = [num(row, w + "_y") for w in near] + [p[1] for p in layers["ego_zone"] + layers["opp_zone"]]
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    half = max(HALF_VIEW_M, (max(xs) - min(xs)) / 2 + 7.0, (max(ys) - min(ys)) / 2 + 7.0)
    return cx - half, cx + half, cy - half, cy + half


def arrow(ax, x, y, yaw, color):
    """Direction of travel: an arrow ahead of the car."""
    c, s = math.cos(yaw), math.sin(yaw)
    x0, y0 = x + 0.5 * LENGTH * c, y + 0.5 * LENGTH * s
    ax.annotate("", xy=(x0 + 3.5 * c, y0 + 3.5 * s), xytext=(x0, y0), zorder=6,
                arrowprops=dict(arrowstyle="-|>", color=color, lw=1.8, mutation_scale=14))


def legend_handles(others=()):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    h = []
    for _, color, name in others:  # the cars beyond Ego and Opp (human drivers)
        h += [Patch(facecolor=color, edgecolor="black", label=f"{name} (a human): footprint, path, ellipse")]
    for who, color in (("Ego", EGO), ("Opp", OPP)):
        h += [Patch(facecolor=color, edgecolor="black", label=f"{who}: footprint (arrow: direction of travel)"),
              Line2D([], [], color=color, lw=2.0, label=f"{who}: path driven so far"),
              Line2D([], [], color=color, lw=0.8, ls="--", alpha=0.6, label=f"{who}: reference path (lane centre)"),
              Patch(facecolor=color, alpha=0.15, edgecolor=color, label=f"{who}: safety ellipse (as Ego sizes it)")]
    h += [Line2D([], [], color=EGO, lw=2.0, ls=":", label="Ego: plan of this cycle"),
          Line2D([], [], color=OPP, lw=2.0, ls=":", label="Opp: Ego's prediction of it"),
          Line2D([], [], color="black", marker="x", ls="", ms=7, mew=2, label="conflict-zone entry / exit (per path)"),
          Patch(facecolor="#d9d9d9", edgecolor="#555555", label="road")]
    return h


def top_views(trace, plans, layers, summary, title, path):
    names = ["(a) initial positions", "(b) beginning of manoeuvre", "(c) conflict-zone interaction",
             "(d) end of manoeuvre"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 11.2))
    for ax, idx, name in zip(axes.flat, instants(trace, summary), names):
        row = trace[idx]
        ax.add_patch(Polygon(layers["boundary"], closed=True, facecolor="#d9d9d9", edgecolor="#555555", lw=1.0))
        for who, color, _ in cars(trace):
            if who + "_path" not in layers:
                continue
            xs, ys = zip(*layers[who + "_path"])
            ax.plot(xs, ys, ls="--", lw=0.8, color=color, alpha=0.6)
        for key, color in (("ego_zone", EGO), ("opp_zone", OPP)):
            xs, ys = zip(*layers[key])
            ax.plot(xs, ys, "x", color=color, ms=7, mew=2)
        for who, color, _ in cars(trace):
            past = trace[: idx + 1]
            ax.plot([num(r, who + "_x") for r in past], [num(r, who + "_y") for r in past], color=color, lw=2.0)
            x, y, yaw = num(row, who + "_x"), num(row, who + "_y"), num(row, who + "_yaw")
            a, b = num(row, who + "_zone_a"), num(row, who + "_zone_b")
            ax.add_patch(Ellipse((x, y), 2 * a, 2 * b, angle=math.degrees(yaw), facecolor=color, alpha=0.15,
                                 edgecolor=color, lw=1.0, zorder=4))
            footprint(ax, x, y, yaw, color)
            arrow(ax, x, y, yaw, color)
        plan = plans.get(idx, {})
        if plan.get("ego"):
            xs, ys = zip(*plan["ego"])
            ax.plot(xs, ys, ":", color=EGO, lw=2.0)
        if plan.get("opp"):
            xs, ys = zip(*plan["opp"])
            ax.plot(xs, ys, ":", color=OPP, lw=2.0)
        x0, x1, y0, y1 = view_window(trace, idx, layers)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        speeds_text = ", ".join(f"{n} {num(row, w + '_v'):.1f}" for w, _, n in cars(trace))
        ax.set_title(f"{name}, t = {num(row, 't'):.1f} s\n{speeds_text} m/s, "
                     f"Ego's footprint gap {num(row, 'clearance'):.1f} m", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    verdict = ""
    if "collision" in summary:
        verdict = (" - collision (footprints overlapped)" if summary["collision"] else
                   f" - no collision (min footprint gap {summary.get('min_clearance_m', float('nan')):.2f} m)")
    fig.suptitle(f"{title}: top views{verdict}", fontsize=11)
    fig.legend(handles=legend_handles(cars(trace)[2:]), loc="lower center", bbox_to_anchor=(0.5, 0.012), ncol=3, fontsize=7.5, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 0.97), h_pad=3.0)
    fig.text(0.995, 0.003, stamp(), ha="right", va="bottom", fontsize=6, color="#777777")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def speeds(trace, summary, title, path):
    """Every car's speed on one axis (from 0), Ego's and Opp's conflict-zone occupancy shaded in their colours."""
    t = [num(r, "t") for r in trace]
    fig, ax = plt.subplots(figsize=(11, 4.2))
    top = 0.0
    for who, color, name in cars(trace):
        v = [num(r, who + "_v") for r in trace]
        top = max(top, max(v))
        ax.plot(t, v, color=color, lw=2, label=f"{name} speed")
        if who not in ("ego", "opp"):
            continue
        enter, leave = summary.get(who + "_enter_conflict_s"), summary.get(who + "_exit_conflict_s")
        if enter is not None:
            end = leave if leave is not None else t[-1]
            ax.axvspan(enter, end, color=color, alpha=0.13,
                       label=f"{name} in the conflict zone ({enter:.1f}-{end:.1f} s)")
    done = summary.get("ego_completion_s")
    if done is not None:
        ax.axvline(done, color=EGO, ls="--", lw=1, label=f"Ego completes the turn ({done:.1f} s)")
    ax.set_ylim(0, top * 1.15 + 0.5)
    ax.set_xlim(0, t[-1])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("v [m/s]")
    order = summary.get("order")
    ax.set_title(f"{title}: speeds and conflict-zone occupancy" + (f" (order: {order})" if order else ""), fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    fig.text(0.995, 0.003, stamp(), ha="right", va="bottom", fontsize=6, color="#777777")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def steering(trace, title, path, steer_max=0.59, rate_max=0.4):
    """Ego's executed road-wheel angle and its rate, with the vehicle limits (issue 13)."""
    t = [num(r, "t") for r in trace]
    st = [num(r, "ego_steer") for r in trace]
    rate = [0.0] + [(st[q] - st[q - 1]) / (t[q] - t[q - 1]) if t[q] > t[q - 1] else 0.0 for q in range(1, len(t))]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(11, 5.0), sharex=True)
    a1.plot(t, st, color=EGO, lw=2, label="Ego road-wheel angle")
    for y in (steer_max, -steer_max):
        a1.axhline(y, color="#aa0000", ls="--", lw=1)
    a1.set_ylabel("steer [rad]")
    a1.grid(alpha=0.3)
    a1.legend(loc="upper left", fontsize=8)
    a2.plot(t, rate, color=EGO, lw=1.5, label="its rate (executed, 0.1 s samples)")
    for y in (rate_max, -rate_max):
        a2.axhline(y, color="#aa0000", ls="--", lw=1, label="limit" if y > 0 else None)
    a2.set_ylabel("steer rate [rad/s]")
    a2.set_xlabel("t [s]")
    a2.set_xlim(0, t[-1])
    a2.grid(alpha=0.3)
    a2.legend(loc="upper left", fontsize=8)
    a1.set_title(f"{title}: Ego's steering (kinematic single-track, wheelbase 2.59 m)", fontsize=10)
    fig.tight_layout()
    fig.text(0.995, 0.003, stamp(), ha="right", va="bottom", fontsize=6, color="#777777")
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
    fig.text(0.995, 0.003, stamp(), ha="right", va="bottom", fontsize=6, color="#777777")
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
        steering(trace, title, os.path.join(args.out, stem + "_steering.png"))
        print("wrote", os.path.join(args.out, stem + "_{topviews,speeds,solver,steering}.png"))


if __name__ == "__main__":
    main()
