#!/usr/bin/env bash
# Installs gnep's build and test dependencies from Debian's packages. Idempotent: installs only
# what is missing. Nothing is vendored or downloaded at build time.
#   scripts/install-deps.sh          the library, apps, tests and the figure scripts' venvs
#   scripts/install-deps.sh --all    also LCM (daemon), Java (lcm-spy types), pip, iproute2
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config git
      libeigen3-dev libfcl-dev libccd-dev catch2
      libcli11-dev nlohmann-json3-dev python3 python3-venv)
if [ "${1:-}" = "--all" ]; then
  pkgs+=(liblcm-dev liblcm-bin liblcm-java default-jdk-headless python3-pip iproute2 util-linux)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "install-deps: all ${#pkgs[@]} packages present"
