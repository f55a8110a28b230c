#!/usr/bin/env bash
# The main job, from a fresh clone: dependencies, a release build, the paper's case 1 solved by
# gnep's PSO and explained, then both paper experiments replayed in closed loop (summaries printed,
# figures written to out/figures, traces to build/release/sim-traces).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "${GNEP_JOBS:-2}" --target gnep-solve gnep-sim
solve=build/release/apps/solve/gnep-solve
echo
echo "=== the paper's case 1 on a 12 x 12 grid: every strategy, its cost terms, and every equilibrium ==="
echo "    (exhaustive enumeration lists every pure GNE; * marks the returned one, the smallest total cost)"
"$solve" --scenario paper-case1 --grid 12 --describe --solver exhaustive --all-equilibria
echo
echo "=== case 1, 160 x 160: gnep's PSO, then the paper's plain PSO ==="
"$solve" --scenario paper-case1 --grid 160
"$solve" --scenario paper-case1 --grid 160 --solver pso-paper
echo
echo "=== both paper experiments in closed loop (gnep planner vs a human driver model) ==="
tools/sim-figures.sh "$PWD/build/release" "$PWD/out/figures"
echo
echo "figures: out/figures/*.png"
