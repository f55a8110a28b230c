#!/usr/bin/env bash
# The SUMO co-simulation study in one command: makes the venv (scripts/sumo-venv.sh, once; needs
# PyPI the first time), then runs tools/sumo/study.py inside a network namespace where LCM's udpm
# works (scripts/lcm-netns.sh, root). Arguments go to study.py (--build, --out, --seeds, ...).
#   tools/sumo/run-study.sh --build build/release --out build/sumo-study --seeds 100
# Exit 77 when the venv or the namespace cannot be made.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
VENV=$(bash "$ROOT/scripts/sumo-venv.sh") || exit $?
exec bash "$ROOT/scripts/lcm-netns.sh" env PATH="$VENV/bin:$PATH" "$VENV/bin/python" "$ROOT/tools/sumo/study.py" "$@"
