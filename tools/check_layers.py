#!/usr/bin/env python3
"""Checks the library's layering (docs/architecture.md): which folder of include/gnep and src may
include which. Usage: check_layers.py [ROOT]. Exit 0 if every include follows the rules, 1 with
one line per violation otherwise (file:line: what it includes, and what its layer may include)."""
import pathlib
import re
import sys

# Layer -> the layers its files may include (its own always). Order = the architecture's.
ALLOWED = {
    "common": set(),
    "geometry": {"common"},
    "model": {"common", "geometry"},
    "solver": {"common", "geometry", "model"},
    "planner": {"common", "geometry", "model", "solver"},
    "verify": {"common", "geometry", "model"},  # FCL, the reference: tests and tools only
}
# Headers no library file may include (apps' libraries, I/O); FCL only in verify.
FORBIDDEN = [r"<iostream>", r"<fstream>", r"<CLI/", r"<nlohmann/", r'"cli\.hpp"', r'"scenario_json\.hpp"']
FCL = r"<fcl/"
INCLUDE = re.compile(r'^\s*#\s*include\s+([<"])([^>"]+)[>"]')


def layer_of(rel: pathlib.PurePosixPath) -> str:
    parts = rel.parts  # ("include", "gnep", LAYER, ...) or ("src", LAYER, ...)
    if parts[0] == "include":
        return parts[2] if len(parts) > 3 else "common"  # gnep/common.hpp, version.hpp, gnep.hpp
    return parts[1] if len(parts) > 2 else "common"


def included_layer(target: str):
    m = re.match(r"gnep/([a-z_]+)/", target)
    if m:
        return m.group(1)
    if re.match(r"gnep/[a-z_]+\.hpp$", target):
        return "common"
    return None


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    bad = []
    files = sorted(list((root / "include").rglob("*.hpp")) + list((root / "src").rglob("*.[ch]pp")))
    for path in files:
        rel = pathlib.PurePosixPath(path.relative_to(root).as_posix())
        if rel.as_posix() == "include/gnep/gnep.hpp":
            continue  # the umbrella header includes every layer
        layer = layer_of(rel)
        if layer not in ALLOWED:
            bad.append(f"{rel}: folder '{layer}' is not a layer of docs/architecture.md")
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(2)
            spelled = f"{m.group(1)}{target}{'>' if m.group(1) == '<' else chr(34)}"
            if any(re.search(f, spelled) for f in FORBIDDEN):
                bad.append(f"{rel}:{n}: includes {spelled}: not in the library (apps/ and tools only)")
            if re.search(FCL, spelled) and layer != "verify":
                bad.append(f"{rel}:{n}: includes {spelled}: FCL belongs to verify/ only")
            if m.group(1) == '"' and not target.startswith("gnep/"):
                continue  # a private header beside the file (src/<layer>/...)
            dep = included_layer(target)
            if dep is None or dep == layer:
                continue
            if dep not in ALLOWED.get(layer, set()):
                bad.append(f"{rel}:{n}: {layer} includes {target} ({dep}); {layer} may include "
                           f"{', '.join(sorted(ALLOWED[layer])) or 'nothing of gnep'}")
    for b in bad:
        print(b)
    print(f"check_layers: {len(files)} files, {len(bad)} violations")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
