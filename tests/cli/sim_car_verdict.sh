#!/usr/bin/env bash
# gnep-sim-car's collision verdict from the cars' footprints, without a daemon (memq://, nobody
# answers): in paper case 1 (gnep-sim's: the human arrives first and claims the zone) an ego that
# keeps its speed hits the other car -> exit 5 with the collision and its pair named; with a
# cautious human (scenarios/case1-cautious-human.json) it yields -> no collision; in paper case 2
# the ego passes first -> no collision, exit 5 for the unanswered lists. four-cars: every other car
# in every list, every pair checked. Bad inputs: an unknown scenario, a bad scenario file, --objects
# that would hide a car or put standing cars in a crowded scenario's lanes -> exit 2, named.
#   sim_car_verdict.sh GNEP_SIM_CAR WORK_DIR
set -uo pipefail
car=${1:?gnep-sim-car} work=${2:?work dir}
root=$(cd "$(dirname "$0")/../.." && pwd)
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

[[ $(field "$work/case1.json" collision_pairs) == "['0-1']" ]] || fail "case 1: the colliding pair must be 0-1"

"$car" --lcm-url memq:// --scenario "$root/scenarios/case1-cautious-human.json" --rate-hz 100 --scenario-max-s 6 \
  --answer-timeout-ms 0 --json "$work/case1-cautious.json" > "$work/case1-cautious.out" 2> "$work/case1-cautious.err"
code=$?
[[ $code -eq 5 ]] || fail "case 1, cautious human: exit $code, want 5 (lists unanswered)"
[[ $(field "$work/case1-cautious.json" collision) == False ]] || fail "case 1: the cautious human must yield (no collision)"
[[ $(field "$work/case1-cautious.json" scenario) == case1-cautious-human ]] || fail "the scenario file's name"

"$car" --lcm-url memq:// --scenario paper-case2 --rate-hz 100 --scenario-max-s 6 --answer-timeout-ms 0 \
  --json "$work/case2.json" > "$work/case2.out" 2> "$work/case2.err"
code=$?
cat "$work/case2.out" "$work/case2.err"
[[ $code -eq 5 ]] || fail "case 2: exit $code, want 5 (lists unanswered)"
grep -q "collision: no" "$work/case2.out" || fail "case 2: the report must say no collision"
grep -q "not every object list was answered" "$work/case2.err" || fail "case 2: the missing answers must be named"
[[ $(field "$work/case2.json" collision) == False ]] || fail "case 2: JSON collision must be false"
# four-cars: a scenario of 4 cars runs (the udpm test drives it through the daemon).
"$car" --lcm-url memq:// --scenario four-cars --rate-hz 100 --scenario-max-s 2 --answer-timeout-ms 0 \
  --json "$work/four.json" > "$work/four.out" 2> "$work/four.err"
code=$?
cat "$work/four.out"
[[ $code -eq 5 ]] || fail "four-cars: exit $code, want 5 (lists unanswered)"
[[ $(field "$work/four.json" cars) == 4 ]] || fail "four-cars: 4 cars"
grep -q "gnep-sim-car four-cars (4 cars)" "$work/four.out" || fail "four-cars: the report names the scenario"

bad() {  # bad NAME EXPECTED-MESSAGE ARGS...: exit 2 and the message on stderr
  local name=$1 want=$2; shift 2
  "$car" --lcm-url memq:// --answer-timeout-ms 0 "$@" > "$work/$name.out" 2> "$work/$name.err"
  local rc=$?
  [[ $rc -eq 2 ]] || fail "$name: exit $rc, want 2"
  grep -q -- "$want" "$work/$name.err" || { cat "$work/$name.err"; fail "$name: message must name: $want"; }
}
bad unknown "'five-cars' is neither a built-in scenario" --scenario five-cars
echo '{"base": "four-cars", "cars": [{"speed": 3}]}' > "$work/bad-key.json"
bad bad-key "speed" --scenario "$work/bad-key.json"
bad hidden-car "four-cars has 3 other cars" --scenario four-cars --objects 2
bad queued "two-car scenarios only" --scenario three-cars --objects 5
echo "sim-car verdict ok"
