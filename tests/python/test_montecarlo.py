"""python -m gnep.montecarlo on a Dask LocalCluster: run for run the same as gnep-sim --runs N --seed S."""
import json
import subprocess
import sys

import pytest

pytest.importorskip("dask.distributed")


def without_timing(d):
    return {k: v for k, v in d.items() if k != "solver_ms"}  # planning times differ run to run


def test_dask_study_equals_gnep_sim(tmp_path, gnep_sim):
    out = tmp_path / "dask"
    cmd = [sys.executable, "-m", "gnep.montecarlo", "--scenario", "paper-case1", "--planner", "gnep", "--runs", "5",
           "--seed", "21", "--workers", "2", "--shard", "2", "--no-progress", "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    cli = gnep_sim("--scenario", "paper-case1", "--planner", "gnep", "--runs", "5", "--seed", "21")[0]
    mc = json.loads((out / "mc.json").read_text())
    assert [without_timing(s) for s in mc["summaries"]] == [without_timing(s) for s in cli["summaries"]]
    assert [s["seed"] for s in mc["summaries"]] == list(range(21, 26))
    table = json.loads((out / "mc_table.json").read_text())
    assert len(table) == 1 and without_timing(table[0]) == without_timing(cli["table"])
    assert (out / "mc_table.md").read_text().startswith("| scenario | planner | runs |")
    assert len((out / "summaries.csv").read_text().strip().splitlines()) == 1 + 5


def test_bad_arguments_fail_before_the_cluster(tmp_path):
    r = subprocess.run([sys.executable, "-m", "gnep.montecarlo", "--planner", "nope", "--out", str(tmp_path / "x")],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2 and "unknown planner 'nope'" in r.stderr
