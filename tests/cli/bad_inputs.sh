#!/usr/bin/env bash
# Careless input to every app (docs/cli.md): each case must exit with its documented code (1 I/O,
# 2 usage or bad input file) and print one line on stderr naming the file, field or option.
#   bad_inputs.sh WORK_DIR   (binaries from $GNEP_SOLVE, $GNEP_SIM, $GNEP_BENCH, $GNEP_MICROBENCH,
#                             and, when built with LCM, $GNEP_LCMD, $GNEP_SIM_CAR)
set -uo pipefail
work=${1:?work dir}
rm -rf "$work" && mkdir -p "$work"
solve=${GNEP_SOLVE:?} sim=${GNEP_SIM:?} bench=${GNEP_BENCH:-} micro=${GNEP_MICROBENCH:-}
lcmd=${GNEP_LCMD:-} car=${GNEP_SIM_CAR:-}
cases=0 failures=0

# bad CODE NEEDLE CMD...: CMD exits with CODE and its stderr is one line containing NEEDLE.
bad() {
  local want=$1 needle=$2
  shift 2
  cases=$((cases + 1))
  "$@" > "$work/out.txt" 2> "$work/err.txt" < /dev/null
  local code=$? lines
  lines=$(wc -l < "$work/err.txt")
  if [[ $code -ne $want ]] || [[ $lines -ne 1 ]] || ! grep -qF -- "$needle" "$work/err.txt"; then
    failures=$((failures + 1))
    echo "FAIL: $* -> exit $code (want $want), $lines stderr line(s) (want 1 with '$needle'):"
    head -c 600 "$work/err.txt"
    echo
  fi
}
file() { printf '%s\n' "$2" > "$work/$1"; echo "$work/$1"; }

# --- scenario files of gnep-solve (docs/scenario-schema.md) ---
for doc in \
  'agents[0].initial.v|{"base": "paper-case1", "agents": [{"initial": {"v": -7}}]}' \
  'agents[0].initial.v|{"base": "paper-case1", "agents": [{"initial": {"v": "fast"}}]}' \
  'agents[1].initial.s|{"base": "paper-case1", "agents": [{}, {"initial": {"s": 5000}}]}' \
  'agents[0].initial.d|{"base": "paper-case1", "agents": [{"initial": {"d": 9}}]}' \
  'agents[0].initial.a|{"base": "paper-case1", "agents": [{"initial": {"a": 99}}]}' \
  'not valid JSON|{"base": "paper-case1", "horizon": {"dt": 1e999}}' \
  'not valid JSON|{"base": ' \
  'not valid JSON|' \
  'expected an object|[1, 2, 3]' \
  'expected an object|"paper-case1"' \
  'wat: unknown key|{"base": "paper-case1", "wat": 1}' \
  'agents[0].bogus: unknown key|{"base": "paper-case1", "agents": [{"bogus": 1}]}' \
  'agents[0].grid.size|{"base": "paper-case1", "agents": [{"grid": {"size": 0}}]}' \
  'agents[0].grid.size|{"base": "paper-case1", "agents": [{"grid": {"size": 2000}}]}' \
  'agents[0].grid.size|{"base": "paper-case1", "agents": [{"grid": {"size": 99999999999}}]}' \
  'agents[0].grid.size|{"base": "paper-case1", "agents": [{"grid": {"size": 2.5}}]}' \
  'agents[0].grid.size|{"base": "paper-case1", "agents": [{"grid": {"size": 50, "target_speeds": [1, 2]}}]}' \
  'agents[0].grid.speed_shape|{"base": "paper-case1", "agents": [{"grid": {"speed_shape": "cubic"}}]}' \
  'agents[0].grid.target_speeds[1]|{"base": "paper-case1", "agents": [{"grid": {"target_speeds": [1, "x"]}}]}' \
  'agents[0].route.manoeuvre|{"base": "paper-case1", "agents": [{"route": {"manoeuvre": "u-turn"}}]}' \
  'agents[0].route.from_arm|{"base": "paper-case1", "agents": [{"route": {"from_arm": 7}}]}' \
  'agents[0].vehicle|{"base": "paper-case1", "agents": [{"vehicle": {"length": -1}}]}' \
  'agents[0].weights|{"base": "paper-case1", "agents": [{"weights": {"time": -1}}]}' \
  'agents[0].knot_s|{"base": "paper-case1", "agents": [{"knot_s": [1, 2]}]}' \
  'horizon|{"base": "paper-case1", "horizon": {"dt": 0}}' \
  'horizon.dt|{"base": "paper-case1", "horizon": {"dt": null}}' \
  'base|{"base": "paper-case3"}' \
  'agents|{"base": "paper-case1", "agents": []}' \
  'agents|{"agents": [{"name": "alone"}]}' \
  'agents|{"base": "paper-case1", "agents": [{}, {}, {}, {}, {}, {}, {}, {}, {}]}' \
  'intersection.arms|{"base": "paper-case1", "intersection": {"arms": [1]}}' \
  'name|{"base": "paper-case1", "name": 5}'; do
  f=$(file "s$cases.json" "${doc#*|}")
  bad 2 "${doc%%|*}" "$solve" --scenario "$f"
  bad 2 "$f: " "$solve" --scenario "$f"
done

# --- gnep-solve options and paths ---
ok=$(file ok.json '{"base": "paper-case1", "agents": [{"grid": {"size": 8}}, {"grid": {"size": 8}}]}')
bad 2 "is a directory" "$solve" --scenario "$work"
bad 2 "nonexistent.json" "$solve" --scenario "$work/nonexistent.json"
bad 2 "paper-case9" "$solve" --scenario paper-case9
bad 2 "--grid" "$solve" --grid 0
bad 2 "--grid" "$solve" --grid 1025
bad 2 "--grid" "$solve" --grid 12y3
bad 2 "--grid" "$solve" --grid x
bad 2 "--grid" "$solve" --grid -5
bad 2 "--grid" "$solve" --grid 20 --scenario "$ok"
bad 2 "--solver" "$solve" --solver magic
bad 2 "--threads" "$solve" --threads 3
bad 2 "--threads" "$solve" --threads 0
bad 2 "--threads" "$solve" --threads two
bad 2 "--seed" "$solve" --seed -1
bad 2 "--seed" "$solve" --seed 1.5
bad 2 "--seed" "$solve" --seed 99999999999999999999999
bad 2 "--deadline-ms" "$solve" --deadline-ms nan
bad 2 "--deadline-ms" "$solve" --deadline-ms -1
bad 2 "--deadline-ms" "$solve" --deadline-ms inf
bad 2 "--deadline-ms" "$solve" --deadline-ms 1e999
bad 2 "--history-csv" "$solve" --solver exhaustive --history-csv "$work/h.csv"
bad 1 "/proc/gnep.csv" "$solve" --history-csv /proc/gnep.csv
bad 1 "$work/no/dir/h.csv" "$solve" --history-csv "$work/no/dir/h.csv"
bad 1 "is a directory" "$solve" --export-nfg "$work"
bad 1 "/proc/gnep.nfg" "$solve" --export-nfg /proc/gnep.nfg
bad 1 "/proc/gnep.json" "$solve" --json /proc/gnep.json
bad 2 "--bogus" "$solve" --bogus
bad 2 "--scenario" "$solve" --scenario

# --- gnep-sim: its scenario files (docs/sim.md) and options ---
for doc in \
  'opp.s|{"base": "paper-case2", "opp": {"s": 5000}}' \
  'ego.v|{"base": "paper-case2", "ego": {"v": -7}}' \
  'opp.speed: unknown key|{"base": "paper-case2", "opp": {"speed": 4}}' \
  'opp: expected an object, got number|{"base": "paper-case2", "opp": 4}' \
  'bogus: unknown key|{"base": "paper-case2", "bogus": 1}' \
  'a gnep-solve scenario|{"base": "paper-case2", "agents": []}' \
  'human.reaction_time|{"base": "paper-case2", "human": {"reaction_time": -1}}' \
  'human.assertiveness|{"base": "paper-case2", "human": {"assertiveness": 3}}' \
  'human.attentive|{"base": "paper-case2", "human": {"attentive": 1}}' \
  'sim.deadline_ms|{"base": "paper-case2", "sim": {"deadline_ms": -5}}' \
  'sim.deadline_ms|{"base": "paper-case2", "sim": {"deadline_ms": "x"}}' \
  'sim.sim_dt|{"base": "paper-case2", "sim": {"sim_dt": 0}}' \
  'sim.duration|{"base": "paper-case2", "sim": {"duration": 1e9}}' \
  'ranges.ego_s|{"base": "paper-case2", "ranges": {"ego_s": -1}}' \
  "grid: 'paper' or 'monte-carlo'|{\"base\": \"paper-case2\", \"grid\": \"huge\"}" \
  "base: 'paper-case1', 'paper-case2', 'three-cars'|{\"base\": \"paper-case7\"}" \
  'not valid JSON|{"base": "paper-case2", "opp": {"s": 1e999}}' \
  'not valid JSON|{nope' \
  'ego_weights.time|{"base": "paper-case2", "ego_weights": {"time": "slow"}}' \
  'horizon|{"base": "paper-case2", "horizon": {"dt": -1}}'; do
  f=$(file "m$cases.json" "${doc#*|}")
  bad 2 "${doc%%|*}" "$sim" --scenario "$f" --planner constant-speed
  bad 2 "$f: " "$sim" --scenario "$f" --planner gnep
done
dump="$work/dump.json"
"$solve" --dump-scenario > "$dump"
bad 2 "a gnep-solve scenario" "$sim" --scenario "$dump"
bad 2 "is a directory" "$sim" --scenario "$work"
bad 2 "nonexistent.json" "$sim" --scenario "$work/nonexistent.json"
bad 2 "--planner" "$sim" --planner nope
bad 2 "--runs" "$sim" --runs 0
bad 2 "--runs" "$sim" --runs abc
bad 2 "--seed" "$sim" --seed -1
bad 2 "--workers" "$sim" --workers 0
bad 2 "--workers" "$sim" --workers 99
bad 2 "--threads" "$sim" --threads 2
bad 2 "--max-traces" "$sim" --max-traces -1
bad 2 "--max-traces" "$sim" --max-traces 3
bad 2 "--grid-preset" "$sim" --grid-preset huge
bad 2 "--grid-preset" "$sim" --grid-preset paper --scenario "$work/m0.json"
bad 2 "--continuity" "$sim" --continuity curvature
bad 2 "--solver" "$sim" --solver ibr
bad 1 "/etc/passwd" "$sim" --out /etc/passwd --planner constant-speed
bad 1 "$work/nonexistent/x/y" "$sim" --out "$work/nonexistent/x/y" --planner constant-speed
bad 1 "/proc/gnep-out" "$sim" --out /proc/gnep-out --planner constant-speed
bad 1 "/proc/gnep-rec.jsonl" "$sim" --record-snapshots /proc/gnep-rec.jsonl --planner constant-speed
bad 1 "is a directory" "$sim" --record-snapshots "$work" --planner constant-speed
bad 1 "/proc/gnep.json" "$sim" --json /proc/gnep.json --planner constant-speed
[[ ! -e "$work/nonexistent" ]] || { echo "FAIL: gnep-sim created $work/nonexistent"; failures=$((failures + 1)); }

# --- gnep-bench, gnep-microbench ---
if [[ -n "$bench" && -n "$micro" ]]; then
bad 2 "--runs" "$bench" --quick --runs 50
bad 2 "--runs" "$bench" --runs 0
bad 2 "--runs" "$bench" --runs abc
bad 2 "--threads" "$bench" --threads 3
bad 2 "--seed" "$bench" --seed -3
bad 2 "--scenario" "$bench" --scenario paper-case3
bad 2 "--cases" "$bench" --cases 1
bad 2 "--convergence-only" "$bench" --convergence-only
bad 1 "/proc/gnep.json" "$bench" --quick --json /proc/gnep.json
bad 1 "/proc/gnep.csv" "$bench" --quick --convergence /proc/gnep.csv
bad 1 "is a directory" "$bench" --convergence-only --convergence "$work"
# --cycle's recordings (gnep-sim --record-snapshots): the file and line named.
rec=$(file rec-bad.jsonl '{"kind": "gnep-snapshots", "version": 1, "scenario": {"base": "paper-case1"}}
{"time": 0.1, "ego": {"x": 1, "y": 2, "yaw": 0, "v": "fast", "a": 0}, "objects": []}')
bad 2 "rec-bad.jsonl:2: \"v\"" "$bench" --cycle --grids 4 --recordings "$rec"
rec=$(file rec-nohead.jsonl '{"time": 0.1, "ego": null, "objects": []}')
bad 2 "rec-nohead.jsonl:1: a cycle before the first header" "$bench" --cycle --grids 4 --recordings "$rec"
rec=$(file rec-json.jsonl '{"kind": "gnep-snapshots", ')
bad 2 "rec-json.jsonl:1:" "$bench" --cycle --grids 4 --recordings "$rec"
rec=$(file rec-scenario.jsonl '{"kind": "gnep-snapshots", "version": 1, "scenario": {"base": "paper-case9"}}
{"time": 0.1, "ego": null, "objects": []}')
bad 2 "base" "$bench" --cycle --grids 4 --recordings "$rec"
bad 2 "--recordings" "$bench" --cycle --recordings "$work/none.jsonl"
bad 2 "--grids" "$bench" --cycle --grids 0
bad 2 "--pin" "$bench" --cycle --pin -1
bad 2 "--grid" "$micro" --grid 1
bad 2 "--grid" "$micro" --grid 5000
bad 2 "--reps" "$micro" --reps 0
bad 2 "--reps" "$micro" --reps nan
bad 1 "is a directory" "$micro" --json "$work"
bad 1 "$work/no/such/dir.json" "$micro" --json "$work/no/such/dir.json"
fi

# --- gnep-lcmd: flags, its config file (keys = long option names) and its map file ---
if [[ -n "$lcmd" ]]; then
  for doc in \
    'deadline_ms: unknown key|{"deadline_ms": 3}' \
    'totally_bogus: unknown key|{"totally_bogus": 1}' \
    '--deadline-ms|{"deadline-ms": 0.5}' \
    '--deadline-ms|{"deadline-ms": "soon"}' \
    '--ego-arm|{"ego-arm": 7}' \
    '--ego-arm|{"ego-arm": 1.5}' \
    '--solver|{"solver": "foo"}' \
    '--ego-manoeuvre|{"ego-manoeuvre": "u-turn"}' \
    '--threads|{"threads": 3}' \
    '--max-players|{"max-players": 1}' \
    '--max-players|{"max-players": 5}' \
    '--queue-slots|{"queue-slots": 0}' \
    '--stale-ms|{"stale-ms": -1}' \
    '--stop-decel|{"stop-decel": 0}' \
    '--watchdog-ms|{"watchdog-ms": 1}' \
    'channels: unknown key|{"channels": ["a"]}' \
    'config: unknown key|{"config": "x.json"}' \
    'deadline-ms: expected a number, a string or true/false, got array|{"deadline-ms": [20]}' \
    'expected a JSON object|[1]' \
    'not valid JSON|{"deadline-ms": 1e999}' \
    'not valid JSON|{oops'; do
    f=$(file "c$cases.json" "${doc#*|}")
    bad 2 "${doc%%|*}" "$lcmd" --config "$f" --print-config
    bad 2 "$f" "$lcmd" --config "$f" --print-config
  done
  for doc in \
    'map.lanes: unknown key|{"lanes": 2}' \
    'map.lane_width: expected a number|{"lane_width": "wide"}' \
    'map.arms|{"arms": [1, 2]}' \
    'map.arms[0].bogus: unknown key|{"arms": [{"bogus": 1}, {}, {}, {}]}' \
    'map.arms[0].heading: unknown key|{"arms": [{"heading": 1.57}, {}, {}, {}]}' \
    'map.arms[1].heading_deg: expected a number, got string|{"arms": [{}, {"heading_deg": "w"}, {}, {}]}'; do
    f=$(file "map$cases.json" "${doc#*|}")
    bad 2 "${doc%%|*}" "$lcmd" --map "$f" --print-config
  done
  bad 2 "is a directory" "$lcmd" --config "$work" --print-config
  bad 2 "nonexistent.json" "$lcmd" --config "$work/nonexistent.json"
  bad 2 "nonexistent.json" "$lcmd" --map "$work/nonexistent.json" --print-config
  bad 2 "--deadline-ms" "$lcmd" --deadline-ms -1
  bad 2 "--deadline-ms" "$lcmd" --deadline-ms nan
  bad 2 "--ego-arm" "$lcmd" --ego-arm 4
  bad 2 "--max-objects" "$lcmd" --max-objects -1
  bad 2 "--bogus" "$lcmd" --bogus
fi
if [[ -n "$car" ]]; then
  bad 2 "--scenario" "$car" --scenario paper-case3
  bad 2 "--rate-hz" "$car" --rate-hz 0
  bad 2 "--rate-hz" "$car" --rate-hz nan
  bad 2 "--lists" "$car" --lists -1
  bad 2 "--scenario-max-s" "$car" --scenario-max-s inf
  bad 2 "--answer-timeout-ms" "$car" --answer-timeout-ms -5
  bad 1 "/proc/gnep.json" "$car" --json /proc/gnep.json
  bad 1 "is a directory" "$car" --json "$work"
fi

echo "bad inputs: $cases cases, $failures failed"
[[ $cases -ge 100 && $failures -eq 0 ]]
