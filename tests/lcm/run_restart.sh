#!/usr/bin/env bash
# Crash and restart: gnep-lcmd is SIGKILLed 4 s into a run under gnep-sim-car (20 Hz) and restarted
# 1 s later; the car drives 3 s more once the new daemon is ready. The car must notice the silence by its GNEP_STATUS heartbeat (--status-timeout-ms) and
# stop by itself; the new daemon must answer within 1 s of being ready, accept the car's running
# seq at once (no ERR_OUT_OF_ORDER / REPEATED / SECOND_PUBLISHER), and nothing from before the
# crash may be answered again (no duplicate answer; the first answer is for a list sent after it).
#   run_restart.sh BIN_DIR WORK_DIR
set -euo pipefail
BIN=$1 WORK=$2
command -v python3 > /dev/null || { echo "skipped: python3 is needed to read the report"; exit 77; }
mkdir -p "$WORK"
JSON="$WORK/restart.json"
start_daemon() {  # log file; prints the wall clock [us] when it is ready
  "$BIN/gnep-lcmd" > "$1" 2>&1 &
  DAEMON=$!
  for _ in $(seq 3000); do grep -q "listening on" "$1" 2> /dev/null && break; sleep 0.01; done
  grep -q "listening on" "$1" || { echo "FAILED: gnep-lcmd did not start"; cat "$1"; exit 1; }
  READY_US=$(date +%s%6N)
}
start_daemon "$WORK/lcmd-restart-1.out"
"$BIN/gnep-sim-car" --scenario paper-case1 --rate-hz 20 --lists 1000000 --status-timeout-ms 500 --json "$JSON" &
CAR=$!
sleep 4
kill -KILL "$DAEMON"
set +e; wait "$DAEMON"; set -e
KILLED_US=$(date +%s%6N)
sleep 1
start_daemon "$WORK/lcmd-restart-2.out"
sleep 3  # the car drives on with the new daemon, then stops (SIGINT: it reports and exits)
kill -INT "$CAR"
set +e; wait "$CAR"; CRC=$?; set -e
kill -TERM "$DAEMON"
set +e; wait "$DAEMON"; DRC=$?; set -e
cat "$WORK/lcmd-restart-2.out"
echo "gnep-sim-car exit $CRC; killed at $KILLED_US us, restarted daemon ready at $READY_US us"
[[ $DRC -eq 0 ]] || { echo "FAILED: the restarted gnep-lcmd exit $DRC after SIGTERM"; exit 1; }
[[ $CRC -eq 0 ]] || { echo "FAILED: gnep-sim-car: a list outside the silence unanswered or answered twice"; exit 1; }
python3 - "$JSON" "$KILLED_US" "$READY_US" << 'PY'
import json, sys
r = json.load(open(sys.argv[1])); killed = int(sys.argv[2]); ready = int(sys.argv[3])
fails = []
s = r["silences"]
if len(s) != 1:
    sys.exit(f"FAILED: {len(s)} silences noticed by the car, expected 1: {s}")
s = s[0]
notice_ms = (s["detected_utime"] - s["last_status_utime"]) / 1e3
answer_ms = (s["resumed_utime"] - ready) / 1e3
print(f"silence: last status {(s['last_status_utime'] - killed) / 1e3:.0f} ms from the kill, noticed after "
      f"{notice_ms:.0f} ms (timeout 500), car {s['v_detected']:.2f} -> {s['v_resumed']:.2f} m/s by its own stop; "
      f"first answer {answer_ms:.0f} ms after the new daemon was ready: code {s['first_code']} for list "
      f"{s['first_source_seq']} (last list sent before the silence was noticed: {s['last_seq_before']}); "
      f"lists lost in the silence {r['lost_in_silence']}; status codes {r['status_codes']}")
if not 500 <= notice_ms <= 700: fails.append("the car noticed the silence within [500, 700] ms")
if not (s["v_resumed"] < s["v_detected"] or s["v_detected"] == 0): fails.append("the car braked by itself")
if not (s["resumed_utime"] > 0 and answer_ms < 1000): fails.append("an answer within 1 s of the restart")
if s["first_code"] in (109, 110, 111, 112, 117): fails.append("the first list after the restart is accepted")
if not s["first_source_seq"] > s["last_seq_before"]: fails.append("the first answer is for a list sent after the crash")
for code in ("111", "112", "117"):
    if code in r["status_codes"]: fails.append(f"no seq refusal ({code}) after the restart")
for f in fails: print("FAILED:", f)
sys.exit(1 if fails else 0)
PY
echo "PASSED"
