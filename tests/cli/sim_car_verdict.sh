#!/usr/bin/env bash
# gnep-sim-car's collision verdict from the cars' footprints, without a daemon (memq://, nobody
# answers): in paper case 1 an ego that keeps its speed hits the other car when its human driver
# ignores the ego (--inattentive-human) -> exit 5 with the collision named; with the default
# (attentive) human it yields -> no collision; in paper case 2 it passes first -> no collision,
# exit 5 for the unanswered lists.
#   sim_car_verdict.sh GNEP_SIM_CAR WORK_DIR
set -uo pipefail
car=${1:?gnep-sim-car} work=${2:?work dir}
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

"$car" --lcm-url memq:// --scenario paper-case1 --rate-hz 100 --scenario-max-s 6 --answer-timeout-ms 0 \
  --inattentive-human --json "$work/case1.json" > "$work/case1.out" 2> "$work/case1.err"
code=$?
cat "$work/case1.out" "$work/case1.err"
[[ $code -eq 5 ]] || fail "case 1: exit $code, want 5 (collision)"
grep -q "collision: the cars' footprints overlapped" "$work/case1.err" || fail "case 1: no collision message"
grep -q "collision: YES" "$work/case1.out" || fail "case 1: the report lacks the verdict"
[[ $(field "$work/case1.json" collision) == True ]] || fail "case 1: JSON collision must be true"
[[ $(field "$work/case1.json" min_clearance_m) == 0.0 ]] || fail "case 1: min_clearance_m must be 0"

"$car" --lcm-url memq:// --scenario paper-case1 --rate-hz 100 --scenario-max-s 6 --answer-timeout-ms 0 \
  --json "$work/case1-attentive.json" > "$work/case1-attentive.out" 2> "$work/case1-attentive.err"
code=$?
[[ $code -eq 5 ]] || fail "case 1, attentive human: exit $code, want 5 (lists unanswered)"
[[ $(field "$work/case1-attentive.json" collision) == False ]] || fail "case 1: the attentive human must yield (no collision)"

"$car" --lcm-url memq:// --scenario paper-case2 --rate-hz 100 --scenario-max-s 6 --answer-timeout-ms 0 \
  --json "$work/case2.json" > "$work/case2.out" 2> "$work/case2.err"
code=$?
cat "$work/case2.out" "$work/case2.err"
[[ $code -eq 5 ]] || fail "case 2: exit $code, want 5 (lists unanswered)"
grep -q "collision: no" "$work/case2.out" || fail "case 2: the report must say no collision"
grep -q "not every object list was answered" "$work/case2.err" || fail "case 2: the missing answers must be named"
[[ $(field "$work/case2.json" collision) == False ]] || fail "case 2: JSON collision must be false"
echo "sim-car verdict ok"
