#!/usr/bin/env bash
# One fault against a running gnep-lcmd over udpm (in the caller's network namespace): the fault
# client checks the answers (tests/lcm/fault_client.cpp); the daemon must survive and stop cleanly.
#   run_fault.sh BIN_DIR CLIENT WORK_DIR MODE [TIMING_CHECKS]
#   MODE: overload | stall | clock | two-publishers; TIMING_CHECKS 1 (default), 0 in sanitizer builds
set -euo pipefail
BIN=$1 CLIENT=$2 WORK=$3 MODE=$4 TIMING=${5:-1}
mkdir -p "$WORK"
RMEM=$(cat /proc/sys/net/core/rmem_max)
if [[ $MODE == overload && $RMEM -lt 4194304 ]]; then
  echo "skipped: net.core.rmem_max is $RMEM bytes; a 1000-list burst needs 4 MB socket buffers (sysctl -w net.core.rmem_max=4194304)"
  exit 77
fi
OUT="$WORK/lcmd-fault-$MODE.out"
"$BIN/gnep-lcmd" > "$OUT" 2>&1 &
DAEMON=$!
for _ in $(seq 600); do grep -q "listening on" "$OUT" 2> /dev/null && break; sleep 0.2; done
grep -q "listening on" "$OUT" || { echo "FAILED: gnep-lcmd did not start"; cat "$OUT"; exit 1; }
set +e
if [[ $MODE == stall ]]; then
  # SIGSTOP for 0.5 s, then for 2 s, while lists come at 100 Hz.
  "$CLIENT" stall --seconds 7 --gaps 2 --timing-checks "$TIMING" &
  C=$!
  sleep 2; kill -STOP "$DAEMON"; sleep 0.5; kill -CONT "$DAEMON"
  sleep 2; kill -STOP "$DAEMON"; sleep 2; kill -CONT "$DAEMON"
  wait "$C"; RC=$?
else
  "$CLIENT" "$MODE" --timing-checks "$TIMING"; RC=$?
fi
kill -0 "$DAEMON" 2> /dev/null; ALIVE=$?
kill -TERM "$DAEMON"; wait "$DAEMON"; DRC=$?
set -e
cat "$OUT"
[[ $ALIVE -eq 0 ]] || { echo "FAILED: gnep-lcmd died"; exit 1; }
[[ $RC -eq 0 ]] || { echo "FAILED: fault client ($MODE)"; exit 1; }
[[ $DRC -eq 0 ]] || { echo "FAILED: gnep-lcmd exit $DRC after SIGTERM"; exit 1; }
echo "PASSED"
