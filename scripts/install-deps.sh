#!/usr/bin/env bash
# Installs gnep's build and test dependencies from Debian's packages. Idempotent.
# Usage: scripts/install-deps.sh [--lcm]   (--lcm adds LCM for the daemon)
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config
      libeigen3-dev libfcl-dev libccd-dev catch2
      libcli11-dev nlohmann-json3-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all of ${#pkgs[@]} packages present"
