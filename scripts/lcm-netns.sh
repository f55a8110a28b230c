#!/usr/bin/env bash
# Runs a command inside a fresh network namespace where LCM's udpm works on loopback only:
# lo up, a multicast route 224.0.0.0/4 on lo, and LCM_DEFAULT_URL with ttl=0 (nothing leaves
# the host). Needs root (or CAP_SYS_ADMIN) for `unshare -n`.
#   scripts/lcm-netns.sh CMD [ARGS...]
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 2
fi
if [[ "${GNEP_IN_LCM_NETNS:-}" != 1 ]]; then
  exec unshare -n env GNEP_IN_LCM_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL="${GNEP_LCM_URL:-udpm://239.255.76.67:7667?ttl=0}"
exec "$@"
