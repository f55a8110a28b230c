#!/usr/bin/env bash
# Makes (once) the Python venv of the SUMO co-simulation (tools/sumo/): SUMO 1.28.0 from PyPI
# (eclipse-sumo brings the sumo and netconvert binaries; libsumo, traci, sumolib) and the PyPI lcm
# package. Idempotent: an existing venv with the pinned versions is kept. Prints the venv's path.
#   scripts/sumo-venv.sh [VENV_DIR]        (default: build/sumo-venv in the source tree)
# Exit 77 when the venv cannot be made (no python3 venv module, no registry): callers skip.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
VENV=${1:-$ROOT/build/sumo-venv}
PINS=(eclipse-sumo==1.28.0 libsumo==1.28.0 traci==1.28.0 sumolib==1.28.0 lcm==1.5.3)
STAMP="$VENV/.gnep-pins"
mkdir -p "$(dirname "$VENV")"
exec 9> "$VENV.lock"  # one maker at a time (two ctest trees may share the venv)
flock 9
if [[ -x "$VENV/bin/python" && -f "$STAMP" && "$(cat "$STAMP")" == "${PINS[*]}" ]] &&
  "$VENV/bin/python" -c "import libsumo, traci, sumolib, lcm" 2> /dev/null; then
  echo "$VENV"
  exit 0
fi
PY=${PYTHON:-python3}
command -v "$PY" > /dev/null || { echo "skipped: no $PY" >&2; exit 77; }
rm -rf "$VENV"
if ! "$PY" -m venv "$VENV" >&2; then
  echo "skipped: '$PY -m venv' failed (Debian: apt-get install python3-venv)" >&2
  rm -rf "$VENV"
  exit 77
fi
echo "installing ${PINS[*]} into $VENV (PyPI)" >&2
if ! "$VENV/bin/pip" install --quiet --disable-pip-version-check "${PINS[@]}" >&2; then
  echo "skipped: pip could not install ${PINS[*]} (no registry?)" >&2
  rm -rf "$VENV"
  exit 77
fi
"$VENV/bin/python" -c "import libsumo, traci, sumolib, lcm" >&2 || { echo "skipped: the venv's imports fail" >&2; exit 77; }
echo "${PINS[*]}" > "$STAMP"
echo "$VENV"
