#!/usr/bin/env bash
# Are two gnep-solve builds' answers identical? gnep-solve --json without its time keys (status,
# profile, costs and j_exact to 17 digits, equilibria, evaluations) and --describe without its time
# line, over both paper cases x grids x solvers x 1/2 threads. Exit 1 on any difference.
#   tools/compare-solve-json.sh BASELINE/gnep-solve CANDIDATE/gnep-solve
set -uo pipefail
a=${1:?baseline gnep-solve} b=${2:?candidate gnep-solve}
n=0 bad=0
strip() {
  python3 -c '
import json, sys
def s(x):
    if isinstance(x, dict): return {k: s(v) for k, v in x.items() if "time" not in k and not k.endswith("_ms")}
    if isinstance(x, list): return [s(v) for v in x]
    return x
print(json.dumps(s(json.load(sys.stdin)), sort_keys=True))'
}
for sc in paper-case1 paper-case2; do
  for g in 25 50 72x100 160 240; do
    for so in pso ibr exhaustive pso-paper; do
      [[ $so == exhaustive && $g == 240 ]] && continue
      for t in 1 2; do
        n=$((n + 1))
        x=$("$a" --scenario $sc --grid $g --solver $so --threads $t --seed 3 --json | strip)
        y=$("$b" --scenario $sc --grid $g --solver $so --threads $t --seed 3 --json | strip)
        [[ "$x" == "$y" ]] || { bad=$((bad + 1)); echo "differs: --scenario $sc --grid $g --solver $so --threads $t"; }
      done
    done
    n=$((n + 1))
    cmp -s <("$a" --scenario $sc --grid $g --describe | grep -v ' ms$') <("$b" --scenario $sc --grid $g --describe | grep -v ' ms$') ||
      { bad=$((bad + 1)); echo "differs: --scenario $sc --grid $g --describe"; }
  done
done
echo "compare-solve-json: $n comparisons, $bad differ"
[[ $bad -eq 0 ]]
