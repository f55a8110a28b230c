#!/usr/bin/env bash
# The main job, from a fresh clone: dependencies, a release build, then the paper's case 1 solved
# by gnep's PSO (with every strategy's cost terms), and both paper cases in closed loop when the
# simulator is built.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j "${GNEP_JOBS:-2}" --target gnep-solve
echo
echo "=== the paper's case 1 on a 10 x 10 grid: every strategy and its cost terms ==="
build/release/apps/solve/gnep-solve --scenario paper-case1 --grid 10 --describe
echo
echo "=== gnep-solve, paper case 1, 160 x 160 strategies ==="
build/release/apps/solve/gnep-solve --scenario paper-case1 --grid 160
echo
echo "=== gnep-solve, paper case 2, 160 x 160, with the paper's plain PSO for comparison ==="
build/release/apps/solve/gnep-solve --scenario paper-case2 --grid 160
build/release/apps/solve/gnep-solve --scenario paper-case2 --grid 160 --solver pso-paper
