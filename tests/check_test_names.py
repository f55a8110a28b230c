#!/usr/bin/env python3
"""Fails when a Catch2 TEST_CASE name holds a ';': catch_discover_tests would split it into two
ctest entries whose filters match nothing, so the test would pass without running."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
bad = []
for path in sorted(root.rglob("*.cpp")):
    text = path.read_text(encoding="utf-8")
    for m in re.finditer(r'TEST_CASE\(((?:\s*"(?:[^"\\]|\\.)*")+)', text):
        name = "".join(re.findall(r'"((?:[^"\\]|\\.)*)"', m.group(1)))
        if ";" in name:
            line = text.count("\n", 0, m.start()) + 1
            bad.append(f"{path.relative_to(root)}:{line}: {name}")
for b in bad:
    print(f"a ';' in a test name (ctest would split it and run nothing): {b}")
print(f"{len(bad)} bad test names")
sys.exit(1 if bad else 0)
