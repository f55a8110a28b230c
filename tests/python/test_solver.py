"""Every solver, its options, deadline and the GIL; the same answer as gnep-solve --json."""
import threading
import time

import numpy as np
import pytest

import gnep


@pytest.mark.parametrize("case", [1, 2])
def test_paper_case_certified_as_gnep_solve(case, gnep_solve):
    game = gnep.Game(gnep.Scenario.paper_case(case, 50, 50))
    r = gnep.Solver(game, "pso", threads=1).solve(seed=3)
    cli = gnep_solve("--scenario", f"paper-case{case}", "--grid", "50", "--seed", "3", "--threads", "1")
    assert r.status == "certified" and r.j_exact == 0.0
    assert cli["status"] == r.status and cli["profile"] == r.profile
    assert game.evaluate(r.profile)["exact_j"] == 0.0


def test_exhaustive_lists_every_equilibrium():
    game = gnep.Game(gnep.Scenario.paper_case(1, 20, 20))
    r = gnep.Solver(game, "exhaustive", max_equilibria=400).solve()
    assert r.status == "certified" and r.num_equilibria == len(r.equilibria) >= 1
    assert r.profile in r.equilibria
    for eq in r.equilibria:
        assert game.evaluate(eq)["exact_j"] <= 1e-9
    # a profile off the list is not an equilibrium
    listed = {tuple(e) for e in r.equilibria}
    others = [(a, b) for a in range(20) for b in range(20) if (a, b) not in listed][:40]
    assert all(game.evaluate(list(p))["exact_j"] > 1e-9 or not game.evaluate(list(p))["feasible"] for p in others)


@pytest.mark.parametrize("name", ["pso", "pso-paper", "ibr", "exhaustive"])
def test_every_solver_runs(name):
    game = gnep.Game(gnep.Scenario.paper_case(1, 16, 16))
    r = gnep.Solver(game, name, threads=1).solve(seed=2)
    assert r.solver == name and len(r.profile) == 2 and len(r.cost) == 2
    assert r.status in ("certified", "approximate", "deadline", "infeasible")
    if r.status == "certified":
        assert r.j_exact <= 1e-9


def test_bad_solver_and_options():
    game = gnep.Game(gnep.Scenario.paper_case(1, 8, 8))
    with pytest.raises(ValueError, match="unknown solver 'psoo'"):
        gnep.Solver(game, "psoo")
    with pytest.raises(ValueError, match="particle"):
        gnep.Solver(game, "pso", particle=3)
    with pytest.raises(ValueError, match="threads"):
        gnep.Solver(game, "pso", threads=3)
    with pytest.raises(ValueError, match="deadline_ms"):
        gnep.Solver(game).solve(deadline_ms=-1)
    with pytest.raises(ValueError, match="warm_start"):
        gnep.Solver(game).solve(warm_start=[1])


def test_deadline_cuts_a_long_solve():
    game = gnep.Game(gnep.Scenario.paper_case(1, 400, 400))
    r = gnep.Solver(game, "exhaustive", threads=1).solve(deadline_ms=5)
    assert r.cut_short and r.status in ("deadline", "certified", "approximate")
    full = gnep.Solver(game, "exhaustive", threads=1).solve(work_budget=1000)
    assert full.cut_short


def test_gil_is_released_during_solve():
    game = gnep.Game(gnep.Scenario.paper_case(1, 400, 400))
    solver = gnep.Solver(game, "exhaustive", threads=1)
    done, ticks = threading.Event(), [0]
    def solve():
        for _ in range(5):  # ~1 s here
            solver.solve()
        done.set()
    th = threading.Thread(target=solve)
    t0 = time.perf_counter()
    th.start()
    while not done.is_set():
        ticks[0] += 1
        time.sleep(0.001)
    th.join()
    elapsed = time.perf_counter() - t0
    # the main thread kept running while C++ solved (with the GIL held it would tick about once)
    assert ticks[0] >= min(20, elapsed / 0.002)


def test_table_game_against_pygambit():
    gbt = pytest.importorskip("pygambit")
    rng = np.random.default_rng(7)
    for sizes in ([3, 4], [5, 5], [3, 3, 2], [2, 3, 2, 2]):
        n = len(sizes)
        table = gnep.TableGame(sizes)
        U = [rng.uniform(0, 1, s) for s in sizes]
        P = {}
        for i in range(n):
            for k in range(sizes[i]):
                table.set_unary(i, k, float(U[i][k]))
            for j in range(i + 1, n):
                P[i, j] = rng.uniform(0, 1, (sizes[i], sizes[j]))
                P[j, i] = rng.uniform(0, 1, (sizes[j], sizes[i]))
                for ki in range(sizes[i]):
                    for kj in range(sizes[j]):
                        table.set_pair(i, j, ki, kj, float(P[i, j][ki, kj]), float(P[j, i][kj, ki]))
        cost = [np.zeros(sizes) for _ in range(n)]
        for idx in np.ndindex(*sizes):
            for i in range(n):
                cost[i][idx] = U[i][idx[i]] + sum(P[i, j][idx[i], idx[j]] for j in range(n) if j != i)
        g = gbt.Game.from_arrays(*[-c for c in cost])
        players = list(g.players)
        want = set()
        for eq in gbt.nash.enumpure_solve(g).equilibria:
            want.add(tuple(next(q for q, s in enumerate(p.strategies) if eq[s] == 1) for p in players))
        r = gnep.Solver(table, "exhaustive", max_equilibria=1000).solve()
        got = {tuple(e) for e in r.equilibria}
        assert got == want, sizes
        if want:
            assert r.status == "certified" and tuple(r.profile) in want
            pso = gnep.Solver(table, "pso", threads=1).solve(seed=5)
            assert pso.status != "certified" or tuple(pso.profile) in want
