"""The SUMO co-simulation study: for each junction type, scenario and seed, one run with gnep-lcmd
driving the ego and one with SUMO's own driver (the baseline, same seed, same traffic); one
gnep-lcmd per run (started and stopped here, so no state carries over). Writes runs.jsonl,
summary.json and summary.md into --out. Run it inside scripts/lcm-netns.sh (udpm), with the venv of
scripts/sumo-venv.sh on PATH (sumo, netconvert):

    scripts/lcm-netns.sh env PATH=build/sumo-venv/bin:$PATH build/sumo-venv/bin/python \
        tools/sumo/study.py --build build/release --seeds 100 --out build/sumo-study

--check asserts what the harness must guarantee (the ctest): lanes within 0.02 m of gnep's paths,
every list answered, the ego where it was put, each collision SUMO reports for the ego seen by the
footprint check at its first contact, objects' centres near their paths. gnep's own results (collisions, stops, FALLBACKs) are reported, not asserted.
"""
import argparse
import json
import math
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cosim  # noqa: E402
import network  # noqa: E402
import scenarios  # noqa: E402

JERK_LIMIT = 2.5  # [m/s^3] the Zoe's j_lon_max and j_lat_max; counted with the library's 1 % drivability slack
LANE_TOLERANCE = 0.02  # [m] SUMO lane shape vs gnep path
# [m] SUMO's footprint on a curve is not the rigid rectangle of its front pose: at its first contact
# the rectangles must touch within this (seen: 0.0 m at first contact, up to 1.15 m on later steps)
FIRST_CONTACT_TOLERANCE = 0.3


def pct(values, q):
    v = sorted(values)
    if not v:
        return None
    return v[min(len(v) - 1, int(math.ceil(q * len(v))) - 1)]


def summarise(runs):
    """Per junction type and ego driver: the table's figures."""
    out = {}
    for r in runs:
        out.setdefault(r["junction"], {}).setdefault(r["ego"], []).append(r)
    table = {}
    for jt, by_ego in out.items():
        table[jt] = {}
        base_time = {(r["scenario"], r["seed"]): r["time"] for r in by_ego.get("sumo", []) if r["completed"]}
        for ego, rs in by_ego.items():
            n = len(rs)
            done = [r for r in rs if r["completed"]]
            lists = sum(r["lists"] for r in rs)
            lat = [x for r in rs for x in r.get("latency_sorted", r.get("latency_ms", []))]
            ratio = [r["time"] / base_time[(r["scenario"], r["seed"])] for r in done
                     if (r["scenario"], r["seed"]) in base_time]
            crossing = [r for r in rs if r["stop_line_compliant"] is not None]
            jerk = [max(r["max_jerk_lon"], r["max_jerk_lat"]) for r in rs]
            row = dict(
                runs=n,
                collisions_sumo=sum(1 for r in rs if r["sumo_collisions"] > 0),
                collisions_footprint=sum(1 for r in rs if r["footprint_collision_steps"] > 0),
                min_gap_p5=pct([r["min_gap"] for r in rs if r["min_gap"] is not None], 0.05),
                min_gap_ahead_min=min([r["min_gap_ahead"] for r in rs if r["min_gap_ahead"] is not None], default=None),
                completed=len(done),
                stuck=n - len(done),
                completion_median_s=pct([r["time"] for r in done], 0.5),
                completion_ratio_median=pct(ratio, 0.5),
                stops_per_run=sum(len(r["stops"]) for r in rs) / n if n else None,
                stops_inside_junction=sum(1 for r in rs for s in r["stops"] if s["to_line"] < -0.3),
                stop_line_compliance=(sum(1 for r in crossing if r["stop_line_compliant"]) / len(crossing)
                                      if crossing and jt.startswith("allway_stop") else None),
                jerk_le_2_5_share=sum(1 for j in jerk if j <= JERK_LIMIT * 1.01) / n if n else None,
                jerk_max_median=pct(jerk, 0.5),
            )
            if ego == "gnep":
                row.update(
                    lists=lists,
                    unanswered=lists - sum(r["answered"] for r in rs),
                    fallback_share=sum(r["fallbacks"] for r in rs) / lists if lists else None,
                    err_share=sum(r["err_answers"] for r in rs) / lists if lists else None,
                    runs_with_fallback=sum(1 for r in rs if r["fallbacks"] > 0),
                    latency_p50_ms=pct(lat, 0.5), latency_p99_ms=pct(lat, 0.99), latency_max_ms=max(lat) if lat else None)
            table[jt][ego] = row
    return table


def fmt(v, nd=2):
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def markdown(table, stamp, keys=network.JUNCTION_TYPES):
    cols = [("runs", "runs"), ("collisions_sumo", "collided (SUMO)"), ("collisions_footprint", "collided (footprints)"),
            ("min_gap_p5", "min gap p5 [m]"), ("min_gap_ahead_min", "min gap to a car ahead [m]"), ("stuck", "stuck"), ("completion_median_s", "completion median [s]"),
            ("completion_ratio_median", "÷ SUMO ego, median"), ("stops_per_run", "stops/run"),
            ("stops_inside_junction", "stops past the line"), ("stop_line_compliance", "stop-line compliance"),
            ("fallback_share", "FALLBACK lists"), ("err_share", "ERR answers"), ("jerk_le_2_5_share", "jerk ≤ 2.5"),
            ("latency_p99_ms", "latency p99 [ms]")]
    lines = [f"<!-- {stamp} -->", "", "| junction | ego | " + " | ".join(c[1] for c in cols) + " |",
             "|---|---|" + "---|" * len(cols)]
    for jt in keys:
        for ego in ("gnep", "sumo"):
            row = table.get(jt, {}).get(ego)
            if row:
                cells = []
                for k, _ in cols:
                    v = row.get(k)
                    if k in ("fallback_share", "err_share", "jerk_le_2_5_share", "stop_line_compliance") and v is not None:
                        cells.append(f"{100 * v:.1f} %")
                    else:
                        cells.append(fmt(v))
                lines.append(f"| {jt} | {'gnep-lcmd' if ego == 'gnep' else 'SUMO'} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def check(runs, agreement):
    """The harness's own guarantees; returns a list of failures."""
    bad = []
    worst = max(v[0] for per in agreement.values() for v in per.values())
    if worst > LANE_TOLERANCE:
        bad.append(f"lane shapes {worst:.4f} m from gnep's paths (> {LANE_TOLERANCE})")
    for r in runs:
        tag = f"{r['junction']}/{r['scenario']}/seed {r['seed']}/{r['ego']}"
        if r["ego"] == "gnep":
            if r["lists"] == 0 or r["answered"] != r["lists"]:
                bad.append(f"{tag}: {r['lists'] - r['answered']} of {r['lists']} lists unanswered")
            if r["pose_error_max"] > 0.01:
                bad.append(f"{tag}: SUMO holds the ego {r['pose_error_max']:.3f} m from where it was put")
        for c in r["collision_partners"]:  # SUMO's first contact: the rigid footprints touch too
            if c["footprint_gap"] is None or c["footprint_gap"] > FIRST_CONTACT_TOLERANCE:
                bad.append(f"{tag}: SUMO's collision with {c['other']} at t = {c['t']} s, footprints "
                           f"{c['footprint_gap']} m apart")
        if r["object_lateral_max"] > 1.0:
            bad.append(f"{tag}: an object's centre {r['object_lateral_max']:.2f} m off its path (conversion?)")
    return bad


def write_summary(runs, out, what, lane_dev):
    """summary.json and summary.md (the table) into out, stamped with date, machine and load."""
    table = summarise(runs)
    stamp = (f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.uname().nodename}, {os.cpu_count()} cpus, "
             f"load {os.getloadavg()[0]:.2f}, {what}")
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(dict(stamp=stamp, lane_deviation_max_m=lane_dev, table=table), f, indent=2)
    md = markdown(table, stamp)
    by_scenario = [dict(r, junction=f"{r['junction']} / {r['scenario']}") for r in runs]
    keys = [f"{jt} / {sc}" for jt in network.JUNCTION_TYPES for sc in scenarios.SCENARIOS]
    md += "\nBy scenario:\n\n" + markdown(summarise(by_scenario), stamp, keys).split("\n", 2)[2]
    if lane_dev:
        md += "\nSUMO lane shapes vs gnep's paths, max distance: " + ", ".join(
            f"{jt} {d * 100:.2f} cm" for jt, d in lane_dev.items()) + "\n"
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write(md)
    print(md)


def main():
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # the daemon of the current run is stopped too
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", required=True, help="gnep build tree (gnep-solve, gnep-lcmd, lcmtypes/python)")
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--seeds", type=int, default=5, help="seeds per junction type and scenario")
    ap.add_argument("--seed0", type=int, default=1)
    ap.add_argument("--junctions", default=",".join(network.JUNCTION_TYPES))
    ap.add_argument("--scenarios", default=",".join(scenarios.SCENARIOS),
                    help="comma-separated; 'mixed': seed i takes scenario i mod 3")
    ap.add_argument("--lcmd-arg", action="append", default=[], help="an extra gnep-lcmd argument (repeatable)")
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--no-junction-rules", "--no-stop-signs", dest="no_rules", action="store_true",
                    help="gnep-lcmd's map without the junction's rules (no stop signs at the all-way stop, no give-way "
                         "signs on the priority junction's minor road, no right before left): as before the library had them")
    ap.add_argument("--check", action="store_true", help="fail (exit 1) when a harness guarantee breaks")
    ap.add_argument("--summarise", metavar="RUNS_JSONL", help="only write --out/summary.{json,md} from a runs.jsonl "
                    "(e.g. of a study cut short) and exit")
    a = ap.parse_args()
    if a.summarise:
        with open(a.summarise) as f:
            runs = [json.loads(line) for line in f if line.strip()]
        os.makedirs(a.out, exist_ok=True)
        write_summary(runs, a.out, f"from {a.summarise}", None)
        return 0
    for name in a.junctions.split(","):
        if name not in network.JUNCTION_TYPES:
            ap.error(f"--junctions: '{name}' is not one of {', '.join(network.JUNCTION_TYPES)}")
    if a.seeds < 1:
        ap.error("--seeds: at least 1")
    os.makedirs(a.out, exist_ok=True)
    solve = os.path.join(a.build, "apps/solve/gnep-solve")
    lcmd = os.path.join(a.build, "apps/lcmd/gnep-lcmd")
    gen = os.path.join(a.build, "lcmtypes/python")
    for f in (solve, lcmd, gen):
        if not os.path.exists(f):
            ap.error(f"--build: {f} does not exist (build gnep-solve, gnep-lcmd and gnep_lcm_types_gen)")
    paths = network.export_paths(solve, os.path.join(a.out, "paths.csv"))
    link = cosim.Link(gen)
    lcmd_args = list(a.lcmd_arg)
    runs, agreement = [], {}
    t_start = time.time()
    nets = {}
    maps = {}  # gnep-lcmd's map per junction type, with the junction's rules (lines at SUMO's: network.CUT)
    for jt in a.junctions.split(","):  # every network first; then seed by seed, each junction in turn
        nets[jt] = network.write_network(paths, jt, os.path.join(a.out, jt))
        if not a.no_rules:
            maps[jt] = os.path.join(a.out, jt, "gnep-map.json")
            with open(maps[jt], "w") as f:
                json.dump(network.gnep_rules(jt), f)
        agreement[jt] = network.lane_agreement(nets[jt], paths)
        os.makedirs(os.path.join(a.out, jt, "runs"), exist_ok=True)
    with open(os.path.join(a.out, "runs.jsonl"), "w") as log:
        for seed in range(a.seed0, a.seed0 + a.seeds):
            for jt in a.junctions.split(","):
                work = os.path.join(a.out, jt, "runs")
                names = a.scenarios.split(",")
                if names == ["mixed"]:
                    names = [scenarios.SCENARIOS[seed % len(scenarios.SCENARIOS)]]
                for sc in names:
                    drivers = ["gnep"] + ([] if a.no_baseline else ["sumo"])
                    for ego in drivers:
                        args = lcmd_args + (["--map", maps[jt]] if jt in maps else [])
                        daemon = cosim.Daemon(lcmd, os.path.join(work, "lcmd.log"), args) if ego == "gnep" else None
                        try:
                            r = cosim.run(nets[jt], paths, jt, sc, seed, ego, work, link)
                        finally:
                            if daemon:
                                rc, text = daemon.stop()
                        if daemon:
                            r["daemon_rc"] = rc
                            r["daemon_summary"] = [ln for ln in text.splitlines() if "stopped:" in ln][-1:]
                        runs.append(r)
                        rec = {k: v for k, v in r.items() if k != "latency_sorted"}
                        rec["latency_ms"] = [round(x, 3) for x in r["latency_sorted"]]
                        log.write(json.dumps(rec) + "\n")
                        log.flush()
                        print(f"{jt} {sc} seed {seed} {ego}: {'done %.1f s' % r['time'] if r['completed'] else 'STUCK'}"
                              f", collisions {r['sumo_collisions']}, min gap {fmt(r['min_gap'])} m, stops {len(r['stops'])}"
                              + (f", lists {r['lists']}, fallbacks {r['fallbacks']}, ERR {r['err_answers']}"
                                 if ego == "gnep" else ""), flush=True)
    stamp = f"{len(runs)} runs in {time.time() - t_start:.0f} s"
    write_summary(runs, a.out, stamp, {jt: max(v[0] for v in per.values()) for jt, per in agreement.items()})
    if a.check:
        bad = check(runs, agreement)
        for b in bad:
            print("FAILED:", b)
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
