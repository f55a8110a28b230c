#!/usr/bin/env bash
# The embedded profile (docs/embedded.md): builds the library with -DGNEP_EMBEDDED=ON
# (-fno-exceptions -fno-rtti, no FCL), installs it, checks that its objects reference no exception
# machinery, no printf family, no iostream and no FCL, builds the consumer against it with
# -fno-exceptions -fno-rtti and runs it (a certified solve); then computes the worst-case stack of
# set_states and solve from GCC's call graph (tools/stack_bound.py) and runs them on a thread with
# a painted stack (tests/embedded/probe): the stack they touch must stay within that bound; plan()
# likewise; and prints the footprint (library size, memory of each configuration after setup).
# Usage: run.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=${1:?} work=${2:?}
rm -rf "$work"
mkdir -p "$work"
cmake -S "$src" -B "$work/lib" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGNEP_EMBEDDED=ON -DGNEP_WARNINGS_AS_ERRORS=ON \
      -DCMAKE_CXX_FLAGS="-fcallgraph-info=su" >"$work/configure.log"
cmake --build "$work/lib" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
cmake --install "$work/lib" --prefix "$work/prefix" >/dev/null
lib=$(find "$work/prefix" -name 'libgnep.a' | head -1)
[ -n "$lib" ] || { echo "no libgnep.a installed"; exit 1; }
# Undefined symbols of the library's own objects that the profile forbids.
forbidden='__cxa_throw|__cxa_begin_catch|__cxa_rethrow|__gxx_personality_v0|__cxa_allocate_exception|'\
'(^| )(printf|fprintf|sprintf|snprintf|vsnprintf|puts|fputs|putchar)($|@)|_ZSt4cout|_ZSt4cerr|_ZNSt8ios_base4Init|fcl|_ZTI'
if nm -u "$lib" | grep -Eq "$forbidden"; then
  echo "the embedded libgnep.a references what the profile forbids:"
  nm -u "$lib" | grep -E "$forbidden" | sort -u | head -20
  exit 1
fi
echo "embedded libgnep.a: $(nm -u "$lib" | sort -u | wc -l) undefined symbols, none of exceptions, printf, iostream, RTTI or FCL"
cmake -S "$src/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_FLAGS="-fno-exceptions -fno-rtti" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
echo "embedded profile: built, checked and consumed with -fno-exceptions -fno-rtti"
python3 "$src/tools/stack_bound.py" "$work/lib" \
  "BasicSolver<Model>::solve(const Model&, const Data&, const gnep::SolveRequest&) [with Model = gnep::GameModel]" \
  "gnep::set_states(const GameModel&" "gnep::detail::Worker::loop()" "gnep::plan(const PlannerModel&" \
  --json "$work/stack.json" | cut -c1-160
# The probe's bounds: a set_states-and-solve cycle (the larger of the two), and one plan() call.
bounds=$(python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['results']; print(max(x['bytes'] for x in r[:2]), r[3]['bytes'])" \
         "$work/stack.json")
cmake -S "$src/tests/embedded/probe" -B "$work/probe" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-fno-exceptions -fno-rtti" >/dev/null
cmake --build "$work/probe" >/dev/null
# shellcheck disable=SC2086  # two numbers
"$work/probe/stack_probe" $bounds
# The footprint (docs/embedded.md): the library's size and each configuration's memory after setup.
echo "{\"kind\": \"library\", \"profile\": \"embedded\", \"arch\": \"$(uname -m)\", \"libgnep_a_bytes\": $(stat -c %s "$lib")}"
"$work/probe/footprint"
