#!/usr/bin/env bash
# gnep-sim's Monte Carlo through a running gnep-lcmd over udpm (inside scripts/lcm-netns.sh): the
# daemon on gnep-sim's map (100 m arms), the client drives every draw (tests/lcm/mc_client.cpp).
#   run_mc_closed_loop.sh BIN_DIR CLIENT WORK_DIR DRAWS [SEED] [CASES] [CLIENT_OPTION]   (CASES: "1 2" by
#   default, or gnep-sim built-ins such as "three-cars four-cars": every car in the list; CLIENT_OPTION:
#   --compare, each draw also in gnep-sim's own loop with the planner seeded as the daemon's)
set -euo pipefail
BIN=$1 CLIENT=$2 WORK=$3 DRAWS=$4 SEED=${5:-1} CASES=${6:-1 2} OPTION=${7:-}
mkdir -p "$WORK"
MAP="$WORK/map-100m.json"
python3 -c "import json; print(json.dumps({'lane_width': 3.15, 'path_ds': 0.05, 'arms': [{'heading_deg': 45.0 + 90.0 * k, 'length': 100.0, 'turn_start': 0.0} for k in range(4)]}))" > "$MAP"
# Lists carry the sim's clock (lock-step, faster than real time): the time gate open, as for a log replay.
"$BIN/gnep-lcmd" --map "$MAP" --stale-ms 1e12 --seq-reset-ms 1e12 --watchdog-ms 1e6 > "$WORK/lcmd-mc.out" 2>&1 &
DAEMON=$!
for _ in $(seq 600); do grep -q "listening on" "$WORK/lcmd-mc.out" 2> /dev/null && break; sleep 0.2; done
grep -q "listening on" "$WORK/lcmd-mc.out" || { echo "FAILED: gnep-lcmd did not start"; cat "$WORK/lcmd-mc.out"; kill "$DAEMON"; exit 1; }
RC=0
for CASE in $CASES; do "$CLIENT" "$CASE" "$DRAWS" "$SEED" $OPTION || RC=1; done
kill -TERM "$DAEMON"; wait "$DAEMON" || true
cat "$WORK/lcmd-mc.out"
exit $RC
