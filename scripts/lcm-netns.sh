#!/usr/bin/env bash
# Runs a command inside a fresh network namespace where LCM's udpm works on loopback only:
# lo up, a multicast route 224.0.0.0/4 on lo, and LCM_DEFAULT_URL with ttl=0 (nothing leaves
# the host). Needs root for `unshare -n` (else tries `unshare -r -n`); exit code 77 when neither works.
#   scripts/lcm-netns.sh CMD [ARGS...]
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 2
fi
if [[ "${GNEP_IN_LCM_NETNS:-}" != 1 ]]; then
  # As root: a plain network namespace; otherwise try a user namespace that maps us to root.
  flags=(-n)
  [[ $(id -u) -eq 0 ]] || flags=(-r -n)
  if ! unshare "${flags[@]}" true 2> /dev/null; then
    echo "skipped: cannot create a network namespace (unshare ${flags[*]}): run as root" >&2
    exit 77
  fi
  exec unshare "${flags[@]}" env GNEP_IN_LCM_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL="${GNEP_LCM_URL:-udpm://239.255.76.67:7667?ttl=0}"
exec "$@"
