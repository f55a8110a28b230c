#!/usr/bin/env bash
# Integration: lcm-logplayer replays the object lists of a recorded closed loop into a fresh
# gnep-lcmd at the recorded rate (stale age and watchdog opened wide: the lists are old), lcm-logger records the
# answers, and the Java types check one status and one trajectory per replayed list.
#   run_log_replay.sh BIN_DIR WORK_DIR JAVA CLASSPATH
set -euo pipefail
wait_listening() {  # the daemon prints "listening" once its games and solver are set up
  for _ in $(seq 600); do grep -q "listening on" "$1" 2> /dev/null && return 0; sleep 0.2; done
  echo "FAILED: gnep-lcmd did not start"; cat "$1"; exit 1
}
BIN=$1 WORK=$2 JAVA=$3 CP=$4
SRC="$WORK/closed-loop-paper-case2.lcm" OUT="$WORK/replayed-answers.lcm"
rm -f "$OUT"
LISTS=$("$JAVA" -cp "$CP" DecodeLog "$SRC" | sed -n 's/.*GNEP_OBJECT_LIST=\([0-9]*\).*/\1/p')
echo "replaying $LISTS object lists from $SRC"
"$BIN/gnep-lcmd" --stale-ms 1e12 --seq-reset-ms 1e12 --watchdog-ms 1e6 --ego-strategies 30 --opp-strategies 30 \
  > "$WORK/lcmd-replay.out" 2>&1 &
DAEMON=$!
lcm-logger -q -f -c 'GNEP_STATUS|GNEP_TRAJECTORY' "$OUT" > /dev/null 2>&1 &
LOGGER=$!
wait_listening "$WORK/lcmd-replay.out"
lcm-logplayer -s 1 -e GNEP_OBJECT_LIST "$SRC"  # real time: 20 Hz, as recorded
sleep 1
kill -INT "$LOGGER"; wait "$LOGGER" || true
kill -TERM "$DAEMON"; wait "$DAEMON"
cat "$WORK/lcmd-replay.out"
"$JAVA" -cp "$CP" DecodeLog "$OUT" "GNEP_STATUS=$LISTS" "GNEP_TRAJECTORY=$LISTS"
echo "PASSED"
