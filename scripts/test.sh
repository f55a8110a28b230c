#!/usr/bin/env bash
# The whole test suite, from a fresh clone: dependencies, then three builds and their tests.
#   1. Release, warnings as errors, LCM on: every test (ctest), then the bench's quick run.
#   2. AddressSanitizer + UndefinedBehaviorSanitizer: every test again.
#   3. ThreadSanitizer: the solver tests (the two-thread PSO).
#   Between 1 and 2: the aarch64 cross build of the embedded profile, its tests under qemu, and the
#   comparison of its numbers with x86-64's (scripts/cross-aarch64.sh; GNEP_TEST_SKIP_CROSS=1 skips).
# Build trees go to build/{release,asan,tsan}. GNEP_TEST_SKIP_SANITIZERS=1 runs step 1 only.
# Each step prints its duration. The sanitizer runs set GNEP_TEST_SCALE (0.25 unless given).
set -euo pipefail
cd "$(dirname "$0")/.."
started=$SECONDS
step_started=$SECONDS
step() {  # a step's title, and how long the step before it took
  if [ -n "${step_name:-}" ]; then echo "=== ${step_name}: $((SECONDS - step_started)) s ==="; fi
  step_name=$*; step_started=$SECONDS
  echo; echo "=== $* ==="
}
# The sanitizer runs cover a quarter of each large randomized sample (the same code paths; the
# release run covers all of it): tests/support/test_scale.hpp.
sanitized_scale=${GNEP_TEST_SCALE:-0.25}
# Their debug information is line tables only (-g1): file:line in every report, a third less
# compile time than -g for the Catch2 test files.
sanitized_flags="-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
step "dependencies"
scripts/install-deps.sh --all
jobs=${GNEP_JOBS:-2}
configure() {  # dir, extra cmake args...
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DGNEP_BUILD_LCM=ON -DGNEP_WARNINGS_AS_ERRORS=ON "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
}

step "release build and tests"
configure build/release -DCMAKE_BUILD_TYPE=Release
ctest --test-dir build/release -j "$jobs" --output-on-failure --timeout 900
if [ -x build/release/bench/gnep-bench ]; then
  step "bench, quick (certification must hold; timing is reported, not asserted here)"
  build/release/bench/gnep-bench --quick --no-timing-gate --json build/release/bench-quick.json
fi
if [ "${GNEP_TEST_SKIP_CROSS:-0}" != 1 ]; then
  step "aarch64: embedded profile cross-built, tests under qemu, numbers compared with x86-64"
  scripts/cross-aarch64.sh build/release/tests/test_embedded build/aarch64
fi
if [ "${GNEP_TEST_SKIP_SANITIZERS:-0}" = 1 ]; then step "done"; exit 0; fi

step "AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
configure build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "$sanitized_flags" -DGNEP_SANITIZE=address,undefined -DGNEP_BUILD_BENCH=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  GNEP_TEST_SCALE=$sanitized_scale ctest --test-dir build/asan -j "$jobs" --output-on-failure --timeout 1800 -LE "sumo|python"  # Python harnesses (SUMO, Gambit): the daemon and the .nfg export are covered by the lcm and CLI tests

step "ThreadSanitizer build and tests (the two-thread solver)"
cmake -S . -B build/tsan -G Ninja -DGNEP_WARNINGS_AS_ERRORS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo "$sanitized_flags" \
      -DGNEP_SANITIZE=thread -DGNEP_BUILD_BENCH=OFF >/dev/null
cmake --build build/tsan -j "$jobs" --target test_solver
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" GNEP_TEST_SCALE=$sanitized_scale \
  ctest --test-dir build/tsan -j "$jobs" --output-on-failure --timeout 1800 -R "^test_solver"
step "done"
echo "test.sh: all suites passed in $((SECONDS - started)) s"
