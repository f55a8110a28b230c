#!/usr/bin/env bash
# The Python package, end to end: a venv, `pip install .` (the pinned build requirements of
# pyproject.toml from PyPI, the extension built against the project's CMake targets), then pytest
# over tests/python. The tests that compare with gnep-solve / gnep-sim use the apps of APPS_DIR.
# Usage: scripts/test-python.sh [WORK_DIR [APPS_DIR]]   (defaults: build/python-test, build/release)
# Exit 77 (skipped) only if no venv can be made here. GNEP_JOBS: build parallelism (default 2).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mkdir -p "${1:-$root/build/python-test}" && cd "${1:-$root/build/python-test}" && pwd)
apps=$(cd "${2:-$root/build/release}" && pwd)
venv=$work/venv
if [ ! -x "$venv/bin/python" ]; then
  if ! python3 -m venv "$venv"; then
    echo "python package: SKIPPED (python3 -m venv failed)"
    exit 77
  fi
fi
"$venv/bin/pip" install -q "pytest==9.2.0" "matplotlib==3.11.2" "pygambit==16.7.0" "dask[distributed]==2026.11.0"
start=$(date +%s)
CMAKE_BUILD_PARALLEL_LEVEL=${GNEP_JOBS:-2} "$venv/bin/pip" install -q "$root"
echo "python package: pip install . took $(( $(date +%s) - start )) s"
cd "$work"  # not the source tree: `import gnep` must find the installed package
GNEP_APPS_DIR=$apps MPLBACKEND=Agg "$venv/bin/python" -m pytest -q -p no:cacheprovider "$root/tests/python"
