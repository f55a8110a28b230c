#!/usr/bin/env bash
# The aarch64 cross build and its emulated tests (docs/embedded.md): installs the cross packages,
# builds the embedded profile and tests/embedded for aarch64, runs them under qemu-aarch64, and
# compares the [fingerprint] numbers with the x86-64 build's (NATIVE_TEST_EMBEDDED, the native
# test_embedded). Usage: scripts/cross-aarch64.sh NATIVE_TEST_EMBEDDED [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
native=${1:?usage: cross-aarch64.sh NATIVE_TEST_EMBEDDED [BUILD_DIR]}
build=${2:-build/aarch64}
jobs=${GNEP_JOBS:-2}
scripts/install-cross-aarch64.sh
cmake -S tests/embedded/cross -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/toolchains/aarch64-linux-gnu.cmake" >/dev/null
cmake --build "$build" -j "$jobs"
aarch64-linux-gnu-readelf -h "$build/test_embedded" | grep -q "AArch64" || { echo "not an aarch64 binary"; exit 1; }
start=$(date +%s)
ctest --test-dir "$build" --output-on-failure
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
