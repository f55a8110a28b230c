#!/usr/bin/env bash
# Installs the built tree into a scratch prefix, then builds and runs the consumer against it
# (find_package) and against the sources (add_subdirectory).
set -euo pipefail
build=${1:?} src=${2:?} work=${3:?}
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$work/pkg" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/pkg" >/dev/null
"$work/pkg/consumer"
cmake -S "$src/tests/consumer" -B "$work/sub" -G Ninja -DCONSUMER_VIA_SUBDIRECTORY=ON -DGNEP_SOURCE_DIR="$src" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/sub" --target consumer >/dev/null
"$work/sub/consumer"
# The subproject must not build gnep's tests or apps (options default to "is top-level").
if [ -d "$work/sub/gnep/tests" ] && ls "$work/sub/gnep/tests" | grep -q test_; then
  echo "subproject built gnep's tests" >&2
  exit 1
fi
echo "consumer: find_package and add_subdirectory both work"
