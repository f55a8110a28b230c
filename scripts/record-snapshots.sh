#!/usr/bin/env bash
# Regenerates the recorded closed-loop states of gnep-bench --cycle (bench/data/*.jsonl): every
# planning cycle's world snapshot of gnep-sim runs (library planner, PSO, one solver thread).
#   paper-case{1,2}.jsonl : the nominal run of each paper case (paper grid, 240 strategies) and
#                           Monte Carlo draws 0-1 of it (seed 1), so that each file has >= 200 cycles
#   mc-case{1,2}.jsonl    : Monte Carlo draws 0-1 (seed 1000, monte-carlo grid, 72 strategies)
#   mc-three-cars.jsonl, mc-four-cars.jsonl : the same for three-cars and four-cars (the planner plays
#                           up to 3 and 4 agents at once)
# Usage: scripts/record-snapshots.sh [gnep-sim binary]   (default build/release/apps/sim/gnep-sim)
# Re-run after any change of the planner's behaviour: gnep-bench --cycle --check-recorded (ctest
# "bench: cycle replay") compares the replay's plans with the recorded ones.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sim=${1:-$root/build/release/apps/sim/gnep-sim}
out=$root/bench/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for c in 1 2; do
  "$sim" --scenario paper-case$c --record-snapshots "$tmp/nominal.jsonl" > /dev/null
  "$sim" --scenario paper-case$c --grid-preset paper --runs 2 --seed 1 --workers 1 \
    --record-snapshots "$tmp/draws.jsonl" > /dev/null
  cat "$tmp/nominal.jsonl" "$tmp/draws.jsonl" > "$out/paper-case$c.jsonl"
  "$sim" --scenario paper-case$c --runs 2 --seed 1000 --workers 1 --record-snapshots "$out/mc-case$c.jsonl" > /dev/null
done
for sc in three-cars four-cars; do
  "$sim" --scenario $sc --runs 2 --seed 1000 --workers 1 --record-snapshots "$out/mc-$sc.jsonl" > /dev/null
done
for f in "$out"/*.jsonl; do
  echo "$(basename "$f"): $(grep -c '"kind":"gnep-snapshots"' "$f") runs, $(grep -vc '"kind":"gnep-snapshots"' "$f") cycles, $(du -k "$f" | cut -f1) kB"
done
