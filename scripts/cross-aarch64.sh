#!/usr/bin/env bash
# The aarch64 cross build and its emulated tests (docs/embedded.md): installs the cross packages,
# builds the embedded profile and tests/embedded for aarch64 (and the full library with the
# geometry's FCL oracle), runs them under qemu-aarch64, computes the aarch64 stack bound and checks
# it with the painted-stack probe, prints the footprint, and compares the [fingerprint] numbers
# with the x86-64 build's (NATIVE_TEST_EMBEDDED, the native test_embedded). Usage: scripts/cross-aarch64.sh NATIVE_TEST_EMBEDDED [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
native=${1:?usage: cross-aarch64.sh NATIVE_TEST_EMBEDDED [BUILD_DIR]}
build=${2:-build/aarch64}
jobs=${GNEP_JOBS:-2}
scripts/install-cross-aarch64.sh
toolchain="$PWD/cmake/toolchains/aarch64-linux-gnu.cmake"
sysroot="$PWD/build/sysroot-arm64"  # the toolchain's default GNEP_ARM64_SYSROOT (install-cross-aarch64.sh)
cmake -S tests/embedded/cross -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
      -DCMAKE_CXX_FLAGS="-fcallgraph-info=su" >/dev/null
cmake --build "$build" -j "$jobs"
# The full library (with FCL) and the geometry's FCL oracle, dynamically linked (tests/embedded/cross-fcl).
cmake -S tests/embedded/cross-fcl -B "$build-fcl" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
      >/dev/null
cmake --build "$build-fcl" -j "$jobs"
aarch64-linux-gnu-readelf -h "$build/test_embedded" | grep -q "AArch64" || { echo "not an aarch64 binary"; exit 1; }
start=$(date +%s)
ctest --test-dir "$build" --output-on-failure
ctest --test-dir "$build-fcl" --output-on-failure
qemu="qemu-aarch64 -L /usr/aarch64-linux-gnu"
# The worst-case stack from the aarch64 call graph, and the painted-stack probe under qemu.
python3 tools/stack_bound.py "$build/gnep" \
  "BasicSolver<Model>::solve(const Model&, const Data&, const gnep::SolveRequest&) [with Model = gnep::GameModel]" \
  "gnep::set_states(const GameModel&" "gnep::detail::Worker::loop()" "gnep::plan(const PlannerModel&" \
  --json "$build/stack.json" | grep "worst-case" | cut -c1-160
bounds=$(python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['results']; print(max(x['bytes'] for x in r[:2]), r[3]['bytes'])" \
         "$build/stack.json")
# shellcheck disable=SC2086  # two numbers; qemu and its options
$qemu "$build/stack_probe" $bounds
echo "{\"kind\": \"library\", \"profile\": \"embedded\", \"arch\": \"aarch64\", \"libgnep_a_bytes\": $(stat -c %s "$build/gnep/src/libgnep.a")}"
$qemu "$build/footprint"
GNEP_FINGERPRINT="$build/fingerprint-aarch64.txt" qemu-aarch64 -L /usr/aarch64-linux-gnu "$build/test_embedded" \
  "[fingerprint]" >/dev/null
GNEP_FINGERPRINT="$build/fingerprint-x86_64.txt" "$native" "[fingerprint]" >/dev/null
echo "aarch64 tests under qemu: $(( $(date +%s) - start )) s"
if diff "$build/fingerprint-x86_64.txt" "$build/fingerprint-aarch64.txt"; then
  echo "aarch64 = x86-64: every fingerprint number identical to 17 digits ($(wc -l < "$build/fingerprint-aarch64.txt") lines)"
else
  echo "aarch64 and x86-64 differ (above): see docs/embedded.md"
  exit 1
fi
# gnep-solve on both targets: the same answers (every JSON field but time_ms, doubles to 17 digits).
native_solve=$(dirname "$(dirname "$native")")/apps/solve/gnep-solve
solve_cfgs=("paper-case1 160 pso" "paper-case2 160 pso" "paper-case1 160 exhaustive" "paper-case2 160 exhaustive"
            "four-cars 40 pso" "three-cars-case2 40 ibr")
for cfg in "${solve_cfgs[@]}"; do
  read -r sc grid solver <<< "$cfg"
  args=(--scenario "$sc" --grid "$grid" --solver "$solver" --threads 1)
  "$native_solve" "${args[@]}" --json "$build-fcl/solve-x86_64.json" > /dev/null
  $qemu -E "LD_LIBRARY_PATH=$sysroot/usr/lib/aarch64-linux-gnu" "$build-fcl/solve/gnep-solve" "${args[@]}" \
    --json "$build-fcl/solve-aarch64.json" > /dev/null
  python3 - "$build-fcl/solve-x86_64.json" "$build-fcl/solve-aarch64.json" "$cfg" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for d in (a, b):
    d.pop("time_ms", None)
if a != b:
    print(f"gnep-solve {sys.argv[3]}: aarch64 and x86-64 answers differ:", {k: (a.get(k), b.get(k)) for k in a if a.get(k) != b.get(k)})
    sys.exit(1)
print(f"gnep-solve {sys.argv[3]}: aarch64 = x86-64 ({a['status']}, profile {a['profile']}, costs {a['costs']})")
PY
done
