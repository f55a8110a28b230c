#!/usr/bin/env bash
# Installs what the aarch64 cross build needs (Debian 12; ../shared/NOTES.md "aarch64 cross build"):
# the cross compiler, qemu-user, the arm64 C/C++ runtime, and FCL/ccd/octomap for arm64 unpacked
# into a sysroot (never installed into the system: liboctomap-dev:arm64 would overwrite the amd64
# CMake files that every native find_package(fcl) reads). Idempotent.
# Usage: scripts/install-cross-aarch64.sh [SYSROOT]   (default build/sysroot-arm64)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sysroot=${1:-$root/build/sysroot-arm64}
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
need_install=0
for p in g++-aarch64-linux-gnu qemu-user libc6-dev:arm64 libstdc++-12-dev:arm64; do
  dpkg -s "$p" >/dev/null 2>&1 || need_install=1
done
if [ "$need_install" = 1 ]; then
  dpkg --print-foreign-architectures | grep -qx arm64 || $sudo dpkg --add-architecture arm64
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq g++-aarch64-linux-gnu qemu-user libc6-dev:arm64 \
    libstdc++-12-dev:arm64 >/dev/null
fi
if [ ! -f "$sysroot/.complete" ]; then
  rm -rf "$sysroot" "$sysroot.debs"
  mkdir -p "$sysroot" "$sysroot.debs"
  (cd "$sysroot.debs" && apt-get download -qq libfcl-dev:arm64 libfcl0.7:arm64 libccd-dev:arm64 libccd2:arm64 \
     liboctomap-dev:arm64 liboctomap1.9:arm64)
  for deb in "$sysroot.debs"/*.deb; do dpkg -x "$deb" "$sysroot"; done
  rm -rf "$sysroot.debs"
  touch "$sysroot/.complete"
fi
echo "aarch64 cross build: compiler $(aarch64-linux-gnu-g++ -dumpversion), $(qemu-aarch64 --version | head -1), sysroot $sysroot"
