#!/bin/bash
# gnep-sim end to end: one JSON object per run, trace files, a scenario file, a small Monte Carlo
# aggregate, and refusal of bad input.
set -euo pipefail
SIM=$1
OUT=$2
SCENARIOS=${3:-}
rm -rf "$OUT" && mkdir -p "$OUT"
fail() { echo "FAIL: $*" >&2; exit 1; }

json=$("$SIM" --scenario paper-case2 --planner constant-speed --json)
[ "$(printf '%s\n' "$json" | wc -l)" -eq 1 ] || fail "one run must print one JSON line"
for key in collision min_clearance_m ego_enter_conflict_s ego_exit_conflict_s opp_enter_conflict_s \
           opp_exit_conflict_s ego_completion_s ego_max_jerk_long ego_max_jerk_lat ego_min_speed solver_ms \
           status_counts; do
  printf '%s' "$json" | grep -q "\"$key\"" || fail "summary lacks $key"
done

"$SIM" --scenario paper-case1 --planner always-yield --out "$OUT/run" > /dev/null
for f in paper-case1_always-yield_trace.csv paper-case1_always-yield_plans.csv \
         paper-case1_always-yield_summary.json paper-case1_scenario.json; do
  [ -s "$OUT/run/$f" ] || fail "missing $f"
done
head -1 "$OUT/run/paper-case1_always-yield_trace.csv" | grep -q '^t,ego_x,ego_y' || fail "trace header"

printf '{"base": "paper-case2", "grid": "monte-carlo", "opp": {"s": 40}}\n' > "$OUT/scn.json"
"$SIM" --scenario "$OUT/scn.json" --planner gap-acceptance --json | grep -q '"scenario":"paper-case2"' \
  || fail "scenario file"
printf '{"base": "paper-case2", "opp": {"speed": 4}}\n' > "$OUT/bad.json"
if "$SIM" --scenario "$OUT/bad.json" --planner gnep 2> "$OUT/err.txt"; then fail "unknown key accepted"; fi
grep -q "bad.json: opp.speed: unknown key" "$OUT/err.txt" || fail "error must name the file and the key"
if "$SIM" --planner nope 2> /dev/null; then fail "unknown planner accepted"; fi

# N cars: the built-in names, right-before-left, every car in the trace, a bad cars list refused.
crowd=$("$SIM" --scenario three-cars,four-cars --planner right-before-left --json)
[ "$(printf '%s\n' "$crowd" | wc -l)" -eq 2 ] || fail "two crowded scenarios must print two JSON lines"
printf '%s' "$crowd" | grep -q '"scenario":"four-cars"' || fail "four-cars"
printf '%s' "$crowd" | grep -q '"deadlocks"' || fail "summary lacks deadlocks"
printf '%s' "$crowd" | grep -q '"completion_s":\[' || fail "summary lacks completion_s"
"$SIM" --scenario four-cars --planner constant-speed --out "$OUT/crowd" > /dev/null
head -1 "$OUT/crowd/four-cars_constant-speed_trace.csv" | grep -q 'car3_x' || fail "trace lacks car3"
grep -q '^car2_path,' "$OUT/crowd/four-cars_constant-speed_map.csv" || fail "map lacks car2_path"
printf '{"base": "three-cars", "cars": [{}, {}]}\n' > "$OUT/bad-cars.json"
if "$SIM" --scenario "$OUT/bad-cars.json" --planner gnep 2> "$OUT/err.txt"; then fail "two extra cars on three-cars accepted"; fi
grep -q "bad-cars.json: cars: has 2 entries" "$OUT/err.txt" || fail "error must name cars"
"$SIM" --scenario three-cars --planner gap-acceptance --runs 2 --out "$OUT/crowd-mc" > /dev/null
grep -q '"order_flips"' "$OUT/crowd-mc/mc_table.json" || fail "mc_table.json lacks order_flips"
grep -q '"deadlocks"' "$OUT/crowd-mc/mc_table.json" || fail "mc_table.json lacks deadlocks"

agg=$("$SIM" --scenario paper-case2 --planner constant-speed --runs 3 --seed 5 --json --out "$OUT/mc")
printf '%s' "$agg" | grep -q '"table"' || fail "aggregate lacks the table"
printf '%s' "$agg" | grep -q '"summaries"' || fail "aggregate lacks the summaries"
[ -s "$OUT/mc/mc_table.md" ] || fail "missing mc_table.md"
printf '%s' "$agg" | grep -q '"planner_seeding":"car"' || fail "the Monte Carlo is not seeded as the car by default"
"$SIM" --scenario paper-case2 --planner constant-speed --runs 2 --planner-seeding run --json | grep -q '"planner_seeding":"run"' \
  || fail "--planner-seeding run not reported"
if "$SIM" --planner-seeding daemon 2> /dev/null; then fail "unknown --planner-seeding accepted"; fi
if [ -n "$SCENARIOS" ]; then  # the committed scenario files load and run
  for f in "$SCENARIOS"/*.json; do
    "$SIM" --scenario "$f" --planner constant-speed --json | grep -q '"collision"' || fail "scenario $f"
  done
fi
echo "sim cli ok"
