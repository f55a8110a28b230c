"""gnep: generalized Nash equilibria of intersection trajectory games, solved in real time.

    import gnep
    game = gnep.Game(gnep.Scenario.paper_case(1, 50, 50))
    result = gnep.Solver(game, "pso", threads=2).solve(seed=1, deadline_ms=100)
    result.status, result.profile, result.j_exact

Scenarios come from dicts or JSON files (the apps' strict reader, docs/scenario-schema.md), the
game gives its strategies, trajectories and cost terms as numpy arrays, every library solver runs
with its options and a deadline (the GIL released), Planner runs the library's planner on a
snapshot, sim_run one closed loop of gnep-sim. Bad input raises ValueError with the library's
message (it names the field).
"""
from ._gnep import Game, Planner, Scenario, SolveResult, Solver, TableGame, __version__, sim_run, sim_scenario, sim_table

__all__ = ["Game", "Planner", "Scenario", "SolveResult", "Solver", "TableGame", "sim_run", "sim_scenario", "sim_table",
           "scenario"]


def scenario(source, n_ego=50, n_opp=50):
    """A Scenario from a dict, a JSON file path, or a paper case name ('paper-case1', 'paper-case2')."""
    if isinstance(source, Scenario):
        return source
    if isinstance(source, dict):
        return Scenario.from_dict(source)
    text = str(source)
    if text in ("paper-case1", "paper-case2"):
        return Scenario.paper_case(int(text[-1]), n_ego, n_opp)
    return Scenario.from_file(text)
