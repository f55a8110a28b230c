"""Monte Carlo studies of gnep-sim on a Dask cluster, run for run the same as
`gnep-sim --runs N --seed S` (run i: the draw of seed S + i, the 'monte-carlo' grid).

    python -m gnep.montecarlo --scenario paper-case1 --planner gnep --runs 1000 --seed 1 --out DIR
        [--scheduler tcp://HOST:8786] [--workers 2] [--shard 25]

Without --scheduler a dask.distributed.LocalCluster of --workers single-threaded processes starts
here; with one, the study runs on that cluster (`dask scheduler` on one machine, `dask worker
tcp://HOST:8786 --nthreads 1` on each, every one with this package installed). Seeds are sharded
in ranges of --shard runs. DIR gets summaries.csv (one row per run, in run order), mc_table.md and
mc_table.json (gnep-sim's table, by the same C++ code) and mc.json (the table and every summary,
as gnep-sim's <scenario>_<planner>_mc.json).
"""
import argparse
import csv
import json
import os
import sys
import time

import numpy as np

from . import sim_run, sim_table


def run_shard(scenario, planner, solver, first_seed, count):
    """Runs seeds first_seed .. first_seed + count - 1: (summaries, every cycle's planning time [ms])."""
    summaries, cycles = [], []
    for seed in range(first_seed, first_seed + count):
        r = sim_run(scenario, planner, seed=seed, solver=solver, grid="monte-carlo", draw=True, trace=False)
        summaries.append(r["summary"])
        cycles.append(r["cycle_ms"])
    return summaries, np.concatenate(cycles) if cycles else np.zeros(0)


def shards(seed, runs, size):
    """(first seed, count) of each shard, in run order."""
    return [(seed + a, min(size, runs - a)) for a in range(0, runs, size)]


def flatten(summary):
    row = {}
    for k, v in summary.items():
        if isinstance(v, dict):
            for kk, vv in v.items():
                row[f"{k}.{kk}"] = vv
        else:
            row[k] = v
    return row


def write_outputs(out, scenario_name, planner, runs, seed, summaries, cycle_ms):
    table, markdown = sim_table(summaries, cycle_ms)
    os.makedirs(out, exist_ok=True)
    rows = [flatten(s) for s in summaries]
    keys = sorted({k for r in rows for k in r})
    with open(os.path.join(out, "summaries.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out, "mc_table.md"), "w") as f:
        f.write(markdown)
    with open(os.path.join(out, "mc_table.json"), "w") as f:
        f.write(json.dumps([table], indent=2) + "\n")
    agg = {"scenario": scenario_name, "planner": planner, "runs": runs, "seed": seed, "table": table,
           "summaries": summaries}
    with open(os.path.join(out, "mc.json"), "w") as f:
        f.write(json.dumps(agg, indent=2) + "\n")
    return table, markdown


def study(scenario, planner, runs, seed, solver="pso", scheduler=None, workers=2, shard=25, progress=True):
    """Runs the study on Dask; returns (summaries in run order, every cycle's planning time [ms])."""
    from dask.distributed import Client, LocalCluster
    from dask.distributed import progress as progress_bar

    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        parts = shards(seed, runs, shard)
        futures = [client.submit(run_shard, scenario, planner, solver, a, n, pure=False) for a, n in parts]
        if progress:
            progress_bar(futures)
            print(file=sys.stderr)
        results = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    summaries = [s for part, _ in results for s in part]
    cycle_ms = np.concatenate([c for _, c in results]) if results else np.zeros(0)
    return summaries, cycle_ms


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m gnep.montecarlo", description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="paper-case1", help="paper-case1, paper-case2 or a gnep-sim scenario file")
    p.add_argument("--planner", default="gnep", help="gnep, constant-speed, always-yield or gap-acceptance")
    p.add_argument("--solver", default="pso", choices=["pso", "exhaustive"], help="the gnep planner's game solver")
    p.add_argument("--runs", type=int, default=100, help="Monte Carlo draws (run i: seed S + i)")
    p.add_argument("--seed", type=int, default=1, help="seed of run 0")
    p.add_argument("--out", required=True, help="directory for summaries.csv, mc_table.md/.json, mc.json")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster here)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (without --scheduler)")
    p.add_argument("--shard", type=int, default=25, help="runs per task (a seed range)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    if a.runs < 1 or a.shard < 1 or a.workers < 1 or a.seed < 0:
        p.error("--runs, --shard and --workers must be >= 1, --seed >= 0")
    # Bad scenario or planner names fail here, before any cluster starts.
    first = sim_run(a.scenario, a.planner, seed=a.seed, solver=a.solver, grid="monte-carlo", draw=True, trace=False)
    t0 = time.perf_counter()
    summaries, cycle_ms = study(a.scenario, a.planner, a.runs, a.seed, a.solver, a.scheduler, a.workers, a.shard,
                                not a.no_progress)
    elapsed = time.perf_counter() - t0
    _, markdown = write_outputs(a.out, first["summary"]["scenario"], a.planner, a.runs, a.seed, summaries, cycle_ms)
    sys.stdout.write(markdown)
    print(f"{a.runs} runs in {elapsed:.1f} s ({a.runs / elapsed:.2f} runs/s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    # The tasks must name gnep.montecarlo.run_shard (importable on every worker), not __main__'s.
    from gnep.montecarlo import main as module_main
    try:
        sys.exit(module_main())
    except ValueError as e:
        print(f"gnep.montecarlo: {e}", file=sys.stderr)
        sys.exit(2)
