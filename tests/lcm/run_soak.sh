#!/usr/bin/env bash
# Soak: gnep-lcmd and gnep-sim-car over udpm (in the caller's network namespace) at RATE Hz with
# OBJECTS objects per list for LISTS lists. Every list must be answered (a plan, or a status saying
# it was superseded by a newer list), plans in list order, no silence; the daemon's anonymous resident
# memory (RssAnon: heap and stacks, sampled every 10 s) must not grow after warm-up (the first 2
# samples) by more than one page; the daemon runs with --lock-memory (mlockall, stacks prefaulted), as
# a real-time deployment would, because without it a path that runs for the first time after hours
# faults in pages of stack or reserved capacity (seen: +8 to +16 kB steps, with no allocation at all).
# VmRSS is reported too.
#   run_soak.sh BIN_DIR WORK_DIR LISTS [RATE_HZ] [OBJECTS] [RSS_CHECK (1; 0: report only)]
set -euo pipefail
BIN=$1 WORK=$2 LISTS=$3 RATE=${4:-100} OBJECTS=${5:-8} RSS_CHECK=${6:-1}
mkdir -p "$WORK"
OUT="$WORK/soak-$LISTS.out" RSS="$WORK/soak-$LISTS.rss" JSON="$WORK/soak-$LISTS.json"
LOCK=()
[[ $RSS_CHECK == 1 ]] && LOCK=(--lock-memory)  # no page faulted in after start (not under sanitizers)
"$BIN/gnep-lcmd" "${LOCK[@]}" > "$OUT" 2>&1 &
DAEMON=$!
for _ in $(seq 600); do grep -q "listening on\|mlockall failed" "$OUT" 2> /dev/null && break; sleep 0.2; done
if grep -q "mlockall failed" "$OUT"; then echo "skipped: $(cat "$OUT")"; exit 77; fi
grep -q "listening on" "$OUT" || { echo "FAILED: gnep-lcmd did not start"; cat "$OUT"; exit 1; }
"$BIN/gnep-sim-car" --scenario paper-case1 --rate-hz "$RATE" --objects "$OBJECTS" --lists "$LISTS" --json "$JSON" &
CAR=$!
: > "$RSS"
t=0
while kill -0 "$CAR" 2> /dev/null; do
  for _ in $(seq 100); do kill -0 "$CAR" 2> /dev/null || break; sleep 0.1; done
  kill -0 "$CAR" 2> /dev/null || break
  t=$((t + 10))
  echo "$t $(awk '/^RssAnon/ {a = $2} /^VmRSS/ {v = $2} END {print a, v}' /proc/$DAEMON/status)" >> "$RSS"
done
set +e; wait "$CAR"; CRC=$?; set -e
kill -TERM "$DAEMON"
set +e; wait "$DAEMON"; DRC=$?; set -e
cat "$OUT"
echo "gnep-lcmd RssAnon [kB] every 10 s: $(awk '{printf "%s ", $2}' "$RSS")"
echo "gnep-lcmd VmRSS [kB] every 10 s: $(awk '{printf "%s ", $3}' "$RSS")"
[[ $CRC -eq 0 ]] || { echo "FAILED: gnep-sim-car exit $CRC (a list unanswered, answered twice, or plans out of order)"; exit 1; }
[[ $DRC -eq 0 ]] || { echo "FAILED: gnep-lcmd exit $DRC after SIGTERM"; exit 1; }
grep -q '"silences": \[\]' "$JSON" || { echo "FAILED: the car noticed a silence of the daemon"; exit 1; }
n=$(wc -l < "$RSS")
if [[ $n -ge 3 ]]; then
  # Page granularity: 4 kB.
  awk -v check="$RSS_CHECK" 'NR == 2 {base = $2; vbase = $3} NR > 2 {g = $2 - base; if (g > max) max = g;
         v = $3 - vbase; if (v > vmax) vmax = v} END {
         printf "after warm-up (sample 2 -> max of later samples): RssAnon growth %d kB%s, VmRSS growth %d kB\n",
                max, check ? "" : " (not judged in this build)", vmax;
         exit (check && max > 4) }' "$RSS" || { echo "FAILED: anonymous resident memory grew after warm-up"; exit 1; }
else
  echo "VmRSS: fewer than 3 samples (run shorter than 30 s): growth not judged"
fi
echo "PASSED"
