"""Compares pygambit's pure Nash equilibria of each exported .nfg with the library's exhaustive set
of pure GNE: by the rule of docs/nfg.md, those of Gambit's equilibria whose payoffs are all above
the penalty are exactly the GNE. Usage: check.py DIR (the output of make_cases)."""
import glob
import json
import sys

import pygambit as gbt


def grid_index(label: str) -> int:
    return int(label.split(":")[0].split(" ")[0])


def main(folder: str) -> int:
    cases = sorted(glob.glob(f"{folder}/case_*.json"), key=lambda p: int(p.rsplit("_", 1)[1][:-5]))
    failures = 0
    for path in cases:
        want = json.load(open(path))
        game = gbt.read_nfg(path[:-5] + ".nfg")
        players = list(game.players)
        found = gbt.nash.enumpure_solve(game).equilibria
        kept = set()
        for eq in found:
            chosen = [next(s for s in p.strategies if eq[s] == 1) for p in players]
            payoffs = [float(game[chosen][p]) for p in players]
            if all(v > want["penalty"] for v in payoffs):
                kept.add(tuple(grid_index(s.label) for s in chosen))
        gnep = {tuple(p) for p in want["equilibria"]}
        same = kept == gnep and want["complete"]
        failures += not same
        print(f"{'ok  ' if same else 'FAIL'} {want['name']:34s} gambit pure NE {len(found):6d}, above the penalty "
              f"{len(kept):4d}, gnep GNE {len(gnep):4d}" + ("" if same else f"  gambit-only {sorted(kept - gnep)[:5]} "
              f"gnep-only {sorted(gnep - kept)[:5]}"))
    print(f"gambit oracle: {len(cases) - failures} passed, {failures} failed")
    return 1 if failures or len(cases) < 10 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
