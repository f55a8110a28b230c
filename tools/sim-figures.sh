#!/bin/bash
# Runs both paper cases and four-cars in closed loop with the gnep planner, prints their JSON
# summaries and draws the figures (top views, speeds, solver time) with matplotlib in a venv this
# script makes.
#   tools/sim-figures.sh [BUILD_DIR] [OUT_DIR]
# BUILD_DIR (default: build) is configured and gnep-sim built there if missing; OUT_DIR
# (default: docs/figures) receives the PNG files; traces go to BUILD_DIR/sim-traces.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
OUT=${2:-$ROOT/docs/figures}
VENV=${GNEP_SIM_VENV:-$BUILD/sim-venv}
SIM=$BUILD/apps/sim/gnep-sim

if [ ! -x "$SIM" ]; then
  [ -f "$BUILD/build.ninja" ] || [ -f "$BUILD/Makefile" ] || cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD" --target gnep-sim -j 2
fi
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import matplotlib" 2> /dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet matplotlib
fi

TRACES=$BUILD/sim-traces
mkdir -p "$TRACES" "$OUT"
"$SIM" --scenario paper-case1,paper-case2,four-cars --planner gnep --seed 1 --json --out "$TRACES"
"$VENV/bin/python" "$ROOT/tools/plot_sim.py" --traces "$TRACES" --out "$OUT" \
  --stem paper-case1_gnep --stem paper-case2_gnep --stem four-cars_gnep
