"""The library planner: snapshot dict in, status, reason and plans as arrays out."""
import math

import numpy as np
import pytest

import gnep


def start_poses(scenario):
    game = gnep.Game(scenario)
    poses = []
    for i in range(2):
        tr = game.trajectories(i)
        poses.append({k: float(tr[k][0, 0]) for k in ("x", "y", "yaw", "v")})
    return poses


@pytest.fixture(scope="module")
def case1():
    sc = gnep.Scenario.paper_case(1, 40, 40)
    return sc, start_poses(sc)


def test_plan_shape_and_status(case1):
    sc, (ego, opp) = case1
    planner = gnep.Planner(sc, solver="pso", seed=1)
    r = planner.plan({"time": 0.0, "ego": ego, "objects": [dict(opp, id=7, intent="unknown")]})
    assert r["status"] in ("equilibrium", "checked", "ego-alone", "evade", "fallback-stop", "fallback-clear")
    assert r["ego_matched"] and r["has_ego_plan"]
    pts = r["ego"]
    assert pts.ndim == 2 and pts.shape[1] == 8 and pts.shape[0] > 1
    assert pts[0, 0] == 0.0 and np.all(np.diff(pts[:, 0]) > 0)            # t from the snapshot
    assert math.hypot(pts[0, 1] - ego["x"], pts[0, 2] - ego["y"]) < 0.5      # starts at the ego
    assert np.all(np.diff(pts[:, 7]) >= -1e-9)                              # s never decreases
    if r["solved"]:
        assert r["opponent_id"] == 7 and len(r["predictions"]) >= 1
        assert r["predictions"][0]["object_id"] == 7 and r["predictions"][0]["points"].shape[1] == 8
        assert [u["id"] for u in r["players"]] == [7]
        assert r["players"][0]["order"] in ("ego-first", "road-user-first", "undecided")


def test_max_players_bounds_the_game(case1):
    sc, (ego, opp) = case1
    # The same road user twice (two ids, 15 m apart on its lane): both played, or one.
    behind = dict(opp, x=opp["x"] - 15.0 * math.cos(opp["yaw"]), y=opp["y"] - 15.0 * math.sin(opp["yaw"]))
    snap = {"time": 0.0, "ego": dict(ego, v=4.0), "objects": [dict(opp, id=1), dict(behind, id=2)]}
    both = gnep.Planner(sc, max_players=3).plan(snap)
    one = gnep.Planner(sc, max_players=2).plan(snap)
    assert both["solved"] and one["solved"]
    assert [u["id"] for u in both["players"]] == [1, 2] and [u["id"] for u in one["players"]] == [1]
    for bad in (1, 5):
        with pytest.raises(ValueError, match="max_players"):
            gnep.Planner(sc, max_players=bad)


def test_no_ego_state_is_estop(case1):
    sc, (_, opp) = case1
    r = gnep.Planner(sc).plan({"time": 0.0, "ego": None, "objects": [dict(opp, id=1)]})
    assert (r["status"], r["reason"]) == ("estop", "no-ego-state") and not r["has_ego_plan"]
    assert r["ego"].shape == (0, 8)


def test_alone_on_the_road(case1):
    sc, (ego, _) = case1
    # At the paper's 7 m/s, 25 m before the turn, no strategy of this 40-strategy paper grid slows
    # down for the turn within the jerk and steering-rate limits: no plan of its own, a stop.
    r = gnep.Planner(sc).plan({"time": 0.0, "ego": ego})
    assert (r["status"], r["reason"]) == ("fallback-stop", "no-ego-strategy") and r["ego"].shape[0] > 1
    r = gnep.Planner(sc).plan({"time": 0.0, "ego": dict(ego, v=4.0)})
    assert r["status"] == "ego-alone" and r["ego"].shape[0] > 1


def test_bad_snapshots_name_the_field(case1):
    sc, (ego, opp) = case1
    planner = gnep.Planner(sc)
    with pytest.raises(ValueError, match=r"snapshot\.ego\.yaw: missing"):
        planner.plan({"time": 0.0, "ego": {"x": 0, "y": 0, "v": 1}})
    with pytest.raises(ValueError, match=r"snapshot\.objects\[0\]\.speed: unknown key"):
        planner.plan({"time": 0.0, "ego": ego, "objects": [dict(opp, id=1, speed=3)]})
    with pytest.raises(ValueError, match=r"objects\[0\]\.intent"):
        planner.plan({"time": 0.0, "ego": ego, "objects": [dict(opp, id=1, intent="north")]})
    with pytest.raises(ValueError, match=r"snapshot\.ego\.x: expected a number"):
        planner.plan({"time": 0.0, "ego": dict(ego, x="here")})
    with pytest.raises(ValueError, match="unknown solver"):
        gnep.Planner(sc, solver="nope")
    with pytest.raises(ValueError, match="exactly 2 agents"):
        three = sc.to_dict()
        three["agents"].append(three["agents"][1])
        gnep.Planner(gnep.Scenario.from_dict(three))
