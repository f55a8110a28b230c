#!/usr/bin/env bash
# Integration: every bad input over udpm to a running gnep-lcmd (separate process), which keeps
# answering valid lists afterwards and stops cleanly on SIGINT.
#   run_bad_inputs.sh BIN_DIR CLIENT WORK_DIR
set -euo pipefail
wait_listening() {  # the daemon prints "listening" once its games and solver are set up
  for _ in $(seq 600); do grep -q "listening on" "$1" 2> /dev/null && return 0; sleep 0.2; done
  echo "FAILED: gnep-lcmd did not start"; cat "$1"; exit 1
}
BIN=$1 CLIENT=$2 WORK=$3
mkdir -p "$WORK"
"$BIN/gnep-lcmd" --ego-strategies 30 --opp-strategies 30 --deadline-ms 400 > "$WORK/lcmd-bad-inputs.out" 2>&1 &
DAEMON=$!
wait_listening "$WORK/lcmd-bad-inputs.out"
set +e
"$CLIENT"
RC=$?
set -e
kill -INT "$DAEMON"
set +e; wait "$DAEMON"; DRC=$?; set -e
cat "$WORK/lcmd-bad-inputs.out"
[[ $RC -eq 0 ]] || { echo "FAILED: bad-input client"; exit 1; }
[[ $DRC -eq 0 ]] || { echo "FAILED: gnep-lcmd exit $DRC after SIGINT"; exit 1; }
echo "PASSED"
