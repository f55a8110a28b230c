"""Scenarios and the game: dicts and files through the apps' reader, arrays of the game."""
import json

import numpy as np
import pytest

import gnep


def test_paper_case_game_arrays():
    game = gnep.Game(gnep.Scenario.paper_case(1, 20, 30))
    assert game.num_agents == 2 and game.strategy_counts == [20, 30]
    t = game.times
    assert t.shape == (game.num_steps,) and t[0] == 0.0
    assert np.allclose(np.diff(t), game.dt)
    for i, n in enumerate(game.strategy_counts):
        tr = game.trajectories(i)
        assert tr["x"].shape == (n, game.num_steps) and np.array_equal(tr["t"], t)
        # every strategy starts at the agent's state: one start pose, the state's speed
        assert np.allclose(tr["x"][:, 0], tr["x"][0, 0]) and np.allclose(tr["y"][:, 0], tr["y"][0, 0])
        assert np.allclose(tr["v"][:, 0], game.states()[i, 2])
        # the speed is the rate of the driven distance
        assert np.allclose(np.gradient(tr["progress"][0], t), tr["v"][0], atol=0.2)
        u = game.unary_terms(i)
        assert u["cost"].shape == (n,) and u["feasible"].dtype == bool
        assert np.all(np.isfinite(u["cost"][u["feasible"]]))
        assert np.all(u["jerk_lon"] >= 0) and np.all(u["time"] > 0)


def test_evaluate_matches_its_parts():
    game = gnep.Game(gnep.Scenario.paper_case(2, 50, 50))
    u0, u1 = game.unary_terms(0), game.unary_terms(1)
    k0, k1 = int(np.flatnonzero(u0["feasible"])[0]), int(np.flatnonzero(u1["feasible"])[0])
    ok, p0, p1 = game.pair_costs(0, 1, k0, k1)
    rep = game.evaluate([k0, k1])
    assert rep["feasible"] == ok
    if ok:
        assert rep["cost"][0] == pytest.approx(u0["cost"][k0] + p0)
        assert rep["cost"][1] == pytest.approx(u1["cost"][k1] + p1)


def test_dict_round_trip_and_file(tmp_path):
    sc = gnep.Scenario.paper_case(1, 12, 14)
    doc = sc.to_dict()
    again = gnep.Scenario.from_dict(doc)
    assert again.to_dict() == doc
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    assert gnep.scenario(str(path)).to_dict() == doc
    assert gnep.Game(again).strategy_counts == [12, 14]


def test_bad_scenario_fields_are_named(tmp_path):
    with pytest.raises(ValueError, match=r"agents\[1\]\.initial\.v"):
        gnep.Scenario.from_dict({"base": "paper-case1", "agents": [{}, {"initial": {"v": "fast"}}]})
    with pytest.raises(ValueError, match="bogus"):
        gnep.Scenario.from_dict({"base": "paper-case1", "bogus": 1})
    with pytest.raises(ValueError, match="base"):
        gnep.Scenario.from_dict({"base": "paper-case9"})
    path = tmp_path / "broken.json"
    path.write_text("{not json")
    with pytest.raises(ValueError, match="broken.json"):
        gnep.Scenario.from_file(str(path))
    with pytest.raises(ValueError):
        gnep.Scenario.paper_case(3)


def test_bad_states_and_indices():
    game = gnep.Game(gnep.Scenario.paper_case(1, 8, 8))
    st = game.states()
    bad = st.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"states\[1\]"):
        game.set_states(bad)
    np.testing.assert_array_equal(game.states(), st)  # unchanged
    with pytest.raises(ValueError, match="agent"):
        game.trajectories(2)
    with pytest.raises(ValueError, match="strategy"):
        game.strategy_label(0, 8)
    moved = st.copy()
    moved[0, 0] += 1.0
    game.set_states(moved)
    assert game.states()[0, 0] == pytest.approx(st[0, 0] + 1.0)
