#!/usr/bin/env bash
# The layer rules of docs/architecture.md hold in the tree (tools/check_layers.py exits 0), and the
# checker does catch a violation (a synthetic tree where geometry includes the solver, a model file
# includes FCL and a solver file iostream). Usage: check_layers_test.sh SOURCE_DIR
set -euo pipefail
src=$1
python3 "$src/tools/check_layers.py" "$src"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/include/gnep/geometry" "$tmp/src/model" "$tmp/include/gnep/solver"
printf '#include "gnep/solver/solver.hpp"\n' > "$tmp/include/gnep/geometry/bad.hpp"
printf '#include <fcl/fcl.h>\n#include "gnep/geometry/ellipse.hpp"\n' > "$tmp/src/model/bad.cpp"
printf '#include <iostream>\n#include "gnep/model/game.hpp"\n' > "$tmp/include/gnep/solver/bad.hpp"
if out=$(python3 "$src/tools/check_layers.py" "$tmp"); then
  echo "check_layers accepted a tree with violations:"; echo "$out"; exit 1
fi
for want in "geometry includes gnep/solver/solver.hpp" "FCL belongs to verify/ only" "includes <iostream>"; do
  grep -qF "$want" <<<"$out" || { echo "missing: $want"; echo "$out"; exit 1; }
done
grep -q "3 violations" <<<"$out" || { echo "expected exactly 3 violations:"; echo "$out"; exit 1; }
echo "check_layers: the tree follows the rules; the checker caught the 3 planted violations"
