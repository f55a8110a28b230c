#!/usr/bin/env bash
# Integration: the PyPI `lcm` package (in a venv this test makes) talks to gnep-lcmd over udpm.
#   run_python_client.sh BIN_DIR PYTHON GENERATED_PY_DIR CLIENT_PY WORK_DIR
set -euo pipefail
BIN=$1 PY=$2 GEN=$3 CLIENT=$4 WORK=$5
VENV="$WORK/lcm-venv"
if ! "$VENV/bin/python" -c "import lcm" 2> /dev/null; then
  # Outside the namespace: pip needs the network (the registry), the test itself does not.
  echo "creating $VENV with lcm==1.5.3 from PyPI"
  "$PY" -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --disable-pip-version-check "lcm==1.5.3"
fi
exec "$(dirname "$0")/../../scripts/lcm-netns.sh" bash -c '
  set -euo pipefail
  "$1/gnep-lcmd" --ego-strategies 30 --opp-strategies 30 --deadline-ms 400 > "$5/lcmd-python.out" 2>&1 &
  DAEMON=$!
  for _ in $(seq 600); do grep -q "listening on" "$5/lcmd-python.out" && break; sleep 0.2; done
  set +e; "$2/bin/python" "$4" "$3" 50; RC=$?; set -e
  kill -TERM $DAEMON; wait $DAEMON; DRC=$?
  cat "$5/lcmd-python.out"
  [[ $RC -eq 0 && $DRC -eq 0 ]]' _ "$BIN" "$VENV" "$GEN" "$CLIENT" "$WORK"
