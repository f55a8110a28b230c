#!/usr/bin/env bash
# gnep-solve end to end: JSON output, every solver, exports, bad input with exit code 2.
set -euo pipefail
solve=${GNEP_SOLVE:?}
work=${1:?work dir}
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
field() { python3 -c "import json,sys; d=json.load(sys.stdin); print(eval(sys.argv[1]))" "$1"; }

out=$("$solve" --scenario paper-case1 --grid 50 --json)
[ "$(field 'd["status"]' <<<"$out")" = certified ] || fail "paper-case1 not certified: $out"
[ "$(field 'd["grid"]' <<<"$out")" = "[50, 50]" ] || fail "grid: $out"
[ "$(field 'd["j_exact"]' <<<"$out")" = "0.0" ] || fail "j_exact: $out"
for key in solver profile j_hat costs evaluations iterations time_ms equilibria; do
  field "d['$key']" <<<"$out" >/dev/null || fail "missing $key"
done
for s in pso pso-paper ibr exhaustive; do
  out=$("$solve" --scenario paper-case2 --grid 30x40 --solver "$s" --seed 3 --threads 1 --json)
  [ "$(field 'd["solver"]' <<<"$out")" = "$s" ] || fail "solver $s"
  [ "$(field 'd["grid"]' <<<"$out")" = "[30, 40]" ] || fail "grid 30x40"
done
# Every pure GNE of the grid, from exhaustive enumeration (paper-case1 12x12 has three); the PSO's
# collected equilibria are all among them, and collecting does not change the PSO's answer.
ex=$("$solve" --scenario paper-case1 --grid 12 --solver exhaustive --all-equilibria --json)
[ "$(field 'len(d["equilibria"])' <<<"$ex")" -ge 2 ] || fail "exhaustive: fewer than 2 equilibria listed: $ex"
plain=$("$solve" --scenario paper-case1 --grid 12 --json)
all=$("$solve" --scenario paper-case1 --grid 12 --all-equilibria --json)
[ "$(field 'd["profile"]' <<<"$plain")" = "$(field 'd["profile"]' <<<"$all")" ] || fail "--all-equilibria changed the profile"
python3 - "$ex" "$all" <<'PY' || fail "a PSO-listed equilibrium is not an exhaustive GNE"
import json, sys
ex, ps = (json.loads(a) for a in sys.argv[1:3])
gne = {tuple(p) for p in ex["equilibria"]}
assert ps["equilibria"] and all(tuple(p) in gne for p in ps["equilibria"]), (ps["equilibria"], gne)
PY
# Text mode lists the equilibria, marks the returned one, and matches the JSON listing.
txt=$("$solve" --scenario paper-case1 --grid 12 --solver exhaustive --all-equilibria)
[ "$(grep -cE '^  [* ] \[' <<<"$txt")" -eq "$(field 'len(d["equilibria"])' <<<"$("$solve" --scenario paper-case1 --grid 12 --solver exhaustive --all-equilibria --json)")" ] \
  || fail "text listing differs from the JSON one: $txt"
[ "$(grep -c '^  \* \[' <<<"$txt")" -eq 1 ] || fail "exactly one listed equilibrium is the returned one: $txt"
# Any number of agents in text mode: the grid as n1xn2xn3 and the profile count as their product.
cat >"$work/three.json" <<'JSON'
{"base": "paper-case1", "agents": [{"grid": {"size": 6}}, {"grid": {"size": 5}},
 {"name": "third", "route": {"from_arm": 2, "manoeuvre": "straight"}, "grid": {"size": 4}, "initial": {"s": 10, "v": 3}}]}
JSON
txt=$("$solve" --scenario "$work/three.json" --solver exhaustive)
grep -q "(6x5x4)" <<<"$txt" || fail "3-agent grid: $txt"
grep -q "of 120 profiles" <<<"$txt" || fail "3-agent profile count: $txt"
grep -q "^agent 2 " <<<"$txt" || fail "3-agent text lacks agent 2: $txt"
# --json FILE writes the same object into the file.
"$solve" --scenario paper-case1 --grid 8 --json "$work/r.json" >/dev/null
[ "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["grid"])' "$work/r.json")" = "[8, 8]" ] || fail "--json FILE"
# Gambit export.
out=$("$solve" --scenario paper-case1 --grid 6x5 --export-nfg "$work/g.nfg")
head -c 8 "$work/g.nfg" | grep -q "NFG 1 R" || fail "nfg header"
grep -q "how to read it: the pure Nash equilibria" <<<"$out" || fail "nfg reading rule not printed"
profiles=$(sed -n 's/^wrote .*: \([0-9]*\) profiles.*/\1/p' <<<"$out")
[ "$profiles" -ge 1 ] || fail "nfg profile count"
[ "$(grep -cE '^-?[0-9]' "$work/g.nfg")" -eq "$profiles" ] || fail "nfg payload: one payoff line per exported profile"
# A scenario file, with a base and overrides.
cat >"$work/ok.json" <<'JSON'
{"base": "paper-case2", "name": "custom", "agents": [{"grid": {"size": 24}}, {"initial": {"s": 12.0, "v": 7.0}}]}
JSON
out=$("$solve" --scenario "$work/ok.json" --json)
[ "$(field 'd["scenario"]' <<<"$out")" = custom ] || fail "custom scenario"
[ "$(field 'd["grid"][0]' <<<"$out")" = 24 ] || fail "custom grid"
# The crowded built-ins (3 and 4 cars, both cases) are certified; docs/examples/{three,four}-cars.json
# (gnep-solve --dump-scenario of the built-ins at 80) give the built-ins' answers.
examples=$(cd "$(dirname "$0")/../docs/examples" && pwd)
for sc in three-cars four-cars three-cars-case2 four-cars-case2; do
  out=$("$solve" --scenario "$sc" --grid 24 --json)
  [ "$(field 'd["status"]' <<<"$out")" = certified ] || fail "$sc not certified: $out"
  [ "$(field 'len(d["grid"])' <<<"$out")" = "$([ "${sc#four}" != "$sc" ] && echo 4 || echo 3)" ] || fail "$sc agents: $out"
done
for sc in three-cars four-cars; do
  a=$("$solve" --scenario "$sc" --grid 80 --json | field 'd["profile"]')
  b=$("$solve" --scenario "$examples/$sc.json" --json | field 'd["profile"]')
  [ "$a" = "$b" ] || fail "$sc: built-in $a, docs/examples file $b"
done
# Bad input: exit code 2 and a message naming the field.
expect_bad() {
  local file=$1 needle=$2
  set +e
  msg=$("$solve" --scenario "$file" 2>&1 >/dev/null)
  code=$?
  set -e
  [ "$code" -eq 2 ] || fail "exit $code (want 2) for $file: $msg"
  grep -qF -- "$needle" <<<"$msg" || fail "message for $file lacks '$needle': $msg"
}
echo '{"base": "paper-case1", "agents": [{"initial": {"v": null}}]}' >"$work/b1.json"
expect_bad "$work/b1.json" "agents[0].initial.v"
echo '{"base": "paper-case1", "horizon": {"dt": 0}}' >"$work/b2.json"
expect_bad "$work/b2.json" "horizon"
echo '{"base": "paper-case1", "agents": [{"initial": {"d": 9.0}}]}' >"$work/b3.json"
expect_bad "$work/b3.json" "agents[0].initial"
printf '{"base": ' >"$work/b4.json"
expect_bad "$work/b4.json" "not valid JSON"
expect_bad "$work/missing.json" "cannot open"
echo '{"base": "paper-case1", "wat": 1}' >"$work/b5.json"
expect_bad "$work/b5.json" "wat: unknown key"
set +e
"$solve" --grid 0 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--grid 0"
"$solve" --grid 12y3 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--grid 12y3"
"$solve" --solver magic >/dev/null 2>&1; [ $? -eq 2 ] || fail "--solver magic"
"$solve" --threads 3 >/dev/null 2>&1; [ $? -eq 2 ] || fail "--threads 3"
set -e
"$solve" --help | grep -q -- "--export-nfg" || fail "help"
echo "cli: all checks passed"
