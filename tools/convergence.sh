#!/usr/bin/env bash
# The convergence profile figure: runs gnep-bench --convergence and draws it with matplotlib,
# installed in a virtual environment this script makes ($GNEP_SIM_VENV, default tools/.venv).
#   tools/convergence.sh [build-dir] [out.png]   (relative paths: from the current directory)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "${1:-$root/build/release}")
out=$(realpath -m "${2:-$root/docs/figures/convergence-case2.png}")
venv=${GNEP_SIM_VENV:-$root/tools/.venv}
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q matplotlib
fi
mkdir -p "$(dirname "$out")"
csv="${out%.png}.csv"
"$build/bench/gnep-bench" --convergence-only --convergence "$csv"
"$venv/bin/python" "$root/tools/plot_convergence.py" "$csv" "$out"
