"""One closed-loop run of gnep-sim from Python: the same summary as gnep-sim --json."""
import numpy as np
import pytest

import gnep


def without_timing(summary):
    return {k: v for k, v in summary.items() if k != "solver_ms"}  # planning times differ run to run


@pytest.mark.parametrize("scenario,planner,seed", [("paper-case1", "gnep", 1), ("paper-case2", "gap-acceptance", 4)])
def test_run_equals_gnep_sim(scenario, planner, seed, gnep_sim):
    run = gnep.sim_run(scenario, planner, seed=seed)
    cli = gnep_sim("--scenario", scenario, "--planner", planner, "--seed", str(seed))
    assert len(cli) == 1 and without_timing(run["summary"]) == without_timing(cli[0])
    tr = run["trace"]
    n = run["summary"]["cycles"]
    assert tr["t"].shape == (n,) and len(tr["status"]) == n and run["cycle_ms"].shape == (n,)
    assert np.all(np.diff(tr["t"]) > 0)
    assert tr["clearance"].min() == pytest.approx(run["summary"]["min_clearance_m"], abs=0.05)


def test_monte_carlo_draw_equals_gnep_sim_runs(gnep_sim, tmp_path):
    # run i of gnep-sim --runs N --seed S is the draw of seed S + i on the monte-carlo grid
    cli = gnep_sim("--scenario", "paper-case1", "--planner", "gnep", "--runs", "2", "--seed", "11", "--workers", "1")
    want = [without_timing(s) for s in cli[0]["summaries"]]
    got = [without_timing(gnep.sim_run("paper-case1", "gnep", seed=11 + i, grid="monte-carlo", draw=True,
                                       trace=False)["summary"]) for i in range(2)]
    assert got == want


def test_dict_scenario_and_bad_inputs():
    resolved = gnep.sim_scenario("paper-case1")
    doc = {"base": "paper-case1", "name": "from-a-dict", "ego": {"v": resolved["ego"]["v"] + 0.5}}
    assert gnep.sim_scenario(doc)["ego"]["v"] == resolved["ego"]["v"] + 0.5
    s = gnep.sim_run(doc, "constant-speed", seed=2, trace=False)["summary"]
    assert s["scenario"] == "from-a-dict" and s["planner"] == "constant-speed"
    with pytest.raises(ValueError, match="unknown planner 'gnepp'"):
        gnep.sim_run("paper-case1", "gnepp")
    with pytest.raises(ValueError, match="bogus"):
        gnep.sim_run({"base": "paper-case1", "bogus": 1}, "gnep")
    with pytest.raises(ValueError, match="grid"):
        gnep.sim_run("paper-case1", "gnep", grid="huge")
