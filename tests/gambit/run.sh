#!/usr/bin/env bash
# The Gambit oracle: exports >= 10 games, solves them exhaustively, and compares with pygambit
# (PyPI, in a venv this test makes; skipped with exit 77 only if that venv cannot be made).
# Usage: run.sh MAKE_CASES_EXE WORK_DIR
set -euo pipefail
exe=$1 work=$2
here=$(cd "$(dirname "$0")" && pwd)
venv=$work/venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import pygambit" 2>/dev/null; then
  rm -rf "$venv"
  if ! python3 -m venv "$venv" || ! "$venv/bin/pip" install -q "pygambit==16.7.0"; then
    echo "gambit oracle: SKIPPED (no venv with pygambit 16.7.0 could be made here)"
    exit 77
  fi
fi
rm -rf "$work/cases"
mkdir -p "$work/cases"
"$exe" "$work/cases"
"$venv/bin/python" "$here/check.py" "$work/cases"
