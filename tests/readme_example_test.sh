#!/usr/bin/env bash
# The README's C++ example is docs/examples/quickstart.cpp (between README-BEGIN/END, one indent
# less), and that program certifies on both cycles. Usage: readme_example_test.sh SOURCE_DIR EXE
set -euo pipefail
src=$1 exe=$2
python3 - "$src" <<'PY'
import sys
root = sys.argv[1]
readme = open(f"{root}/README.md").read()
block = readme[readme.index("```cpp\n") + 7:]
block = block[:block.index("```\n")]
code = open(f"{root}/docs/examples/quickstart.cpp").read()
body = code[code.index("// README-BEGIN\n") + 16:code.index("  // README-END")]
expected = "#include <gnep/gnep.hpp>\n\n" + "\n".join(l[2:] if l.startswith("  ") else l for l in body.splitlines()) + "\n"
if block != expected:
    sys.exit("README's example differs from docs/examples/quickstart.cpp: copy the file's body into README.md")
PY
"$exe"
