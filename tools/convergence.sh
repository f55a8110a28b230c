#!/usr/bin/env bash
# The convergence profile figure: runs gnep-bench --convergence and draws it with matplotlib,
# installed in a virtual environment this script makes (tools/.venv).
#   tools/convergence.sh [build-dir] [out.png]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
out=${2:-docs/figures/convergence-case2.png}
venv=tools/.venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q matplotlib
fi
mkdir -p "$(dirname "$out")"
csv="${out%.png}.csv"
"$build/bench/gnep-bench" --convergence-only --convergence "$csv"
"$venv/bin/python" tools/plot_convergence.py "$csv" "$out"
