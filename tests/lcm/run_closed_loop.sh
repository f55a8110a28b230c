#!/usr/bin/env bash
# Integration: gnep-lcmd (no arguments) and gnep-sim-car as separate processes over real udpm on
# loopback, inside a network namespace of their own; lcm-logger records the run.
#   run_closed_loop.sh BIN_DIR WORK_DIR SCENARIO LISTS [EXPECT [CAR_OPTION...]]
# EXPECT: "no-collision" (default), or "known-collision" for a footprint overlap that is a known,
# tracked defect of the daemon's policy (docs/lcm.md): then the run must still answer every list,
# must report the collision, and the test FAILS once the collision is gone (update it then).
# CAR_OPTIONs go to gnep-sim-car (e.g. --inattentive-human).
set -euo pipefail
wait_listening() {  # the daemon prints "listening" once its games and solver are set up
  for _ in $(seq 600); do grep -q "listening on" "$1" 2> /dev/null && return 0; sleep 0.2; done
  echo "FAILED: gnep-lcmd did not start"; cat "$1"; exit 1
}
BIN=$1 WORK=$2 SCENARIO=$3 LISTS=$4 EXPECT=${5:-no-collision}
CAR_OPTIONS=("${@:6}")
mkdir -p "$WORK"
LOG="$WORK/closed-loop-$SCENARIO.lcm"
rm -f "$LOG"
"$BIN/gnep-lcmd" > "$WORK/lcmd-$SCENARIO.out" 2>&1 &
DAEMON=$!
if command -v lcm-logger > /dev/null; then lcm-logger -q -f "$LOG" > /dev/null 2>&1 & LOGGER=$!; else LOGGER=; fi
wait_listening "$WORK/lcmd-$SCENARIO.out"
set +e
"$BIN/gnep-sim-car" --scenario "$SCENARIO" --lists "$LISTS" --rate-hz 20 --json "$WORK/closed-loop-$SCENARIO.json" \
  "${CAR_OPTIONS[@]}"
CAR=$?
set -e
kill -TERM "$DAEMON"
set +e; wait "$DAEMON"; DRC=$?; set -e
[[ -n "$LOGGER" ]] && { kill -INT "$LOGGER"; wait "$LOGGER" || true; }
cat "$WORK/lcmd-$SCENARIO.out"
echo "gnep-sim-car exit $CAR, gnep-lcmd exit $DRC after SIGTERM"
JSON="$WORK/closed-loop-$SCENARIO.json"
verdict() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$JSON" "$1"; }
COMPLETE=$(verdict 'd["lists"] > 0 and d["missing_trajectory"] == d["missing_status"] == d["duplicate_trajectory"] == d["duplicate_status"] == d["plans_out_of_order"] == 0')
COLLISION=$(verdict 'd["collision"]')
[[ $COMPLETE == True ]] || { echo "FAILED: not every list was answered by exactly one trajectory and one status"; exit 1; }
if [[ $EXPECT == known-collision ]]; then
  [[ $COLLISION == True && $CAR -eq 5 ]] || { echo "FAILED: the known collision of $SCENARIO is gone (exit $CAR): make this test expect none"; exit 1; }
  echo "KNOWN DEFECT: the daemon's plans and the scripted car's footprints overlap in $SCENARIO ($(verdict 'd["collision_steps"]') steps; docs/lcm.md)"
else
  [[ $COLLISION == False ]] || { echo "FAILED: the cars' footprints overlapped ($(verdict 'd["collision_steps"]') steps)"; exit 1; }
  [[ $CAR -eq 0 ]] || { echo "FAILED: gnep-sim-car exit $CAR"; exit 1; }
fi
[[ $DRC -eq 0 ]] || { echo "FAILED: gnep-lcmd did not stop cleanly on SIGTERM"; exit 1; }
grep -q "stopped:" "$WORK/lcmd-$SCENARIO.out" || { echo "FAILED: no clean-stop summary"; exit 1; }
if [[ -n "$LOGGER" ]]; then
  [[ -s "$LOG" ]] || { echo "FAILED: lcm-logger recorded nothing"; exit 1; }
  for ch in GNEP_OBJECT_LIST GNEP_TRAJECTORY GNEP_PREDICTION GNEP_STATUS; do
    grep -aq "$ch" "$LOG" || { echo "FAILED: $ch missing from the log"; exit 1; }
  done
  echo "lcm-logger: $(stat -c %s "$LOG") bytes in $LOG"
fi
echo "PASSED"
