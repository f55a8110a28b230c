#!/usr/bin/env bash
# ctest "sumo: co-simulation, 5 seeds per junction type": gnep-lcmd (over udpm, in a network
# namespace) drives the ego among SUMO's drivers on gnep's map, and SUMO's own ego on the same
# seeds; fails when a harness guarantee breaks (tools/sumo/study.py --check), prints the table.
# Exit 77 (skipped) only when the venv (scripts/sumo-venv.sh) or the namespace cannot be made.
#   run_sumo_cosim.sh SOURCE_DIR BUILD_DIR WORK_DIR [SEEDS]
set -euo pipefail
SRC=$1 BUILD=$2 WORK=$3 SEEDS=${4:-5}
rm -rf "$WORK" && mkdir -p "$WORK"
python3 "$SRC/tools/sumo/test_geometry2d.py"  # the pose conventions and the footprint check, first
exec bash "$SRC/tools/sumo/run-study.sh" --build "$BUILD" --out "$WORK" --seeds "$SEEDS" --scenarios mixed --check
