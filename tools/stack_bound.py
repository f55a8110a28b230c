#!/usr/bin/env python3
"""Worst-case stack [bytes] of a call into the library, from GCC's call graph with frame sizes
(-fcallgraph-info=su: one .ci file per translation unit). Walks the call graph from each entry
(matched by a substring of its demangled name), adds the frames along the deepest path, and reports
it with the path. Indirect calls (the worker's task pointers) go to every function whose name ends
in '_task' (PSO's evaluate_task, the certificate's exact_task). Functions outside the library
(libstdc++, libm, libc) have no frame size in the graph: each counts --external bytes (default
4096: glibc 2.36's atan2, sin, hypot and fmod together touched 3384 bytes on x86-64, measured by
tests/embedded/probe), and they are listed. Recursion or an unbounded dynamic frame is an error.
Usage: stack_bound.py BUILD_DIR ENTRY... [--external BYTES] [--json FILE]"""
import argparse
import json
import pathlib
import re
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "((?:[^"\\]|\\.)*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
BYTES = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')


def load(build):
    frames, names, edges = {}, {}, {}
    files = list(pathlib.Path(build).rglob("*.ci"))
    for f in files:
        text = f.read_text(errors="replace")
        for title, label in NODE.findall(text):
            names.setdefault(title, label.split("\\n")[0])
            m = BYTES.search(label)
            if m:
                if "dynamic" in m.group(2) and "bounded" not in m.group(2):
                    raise SystemExit(f"unbounded dynamic frame: {label.split(chr(92))[0]}")
                frames[title] = max(frames.get(title, 0), int(m.group(1)))
        for src, dst in EDGE.findall(text):
            edges.setdefault(src, set()).add(dst)
    # A call to an external-linkage function names it without the file prefix of its definition.
    by_symbol = {}
    for t in frames:
        by_symbol.setdefault(t.split(":")[-1], t)
    tasks = [t for t in frames if re.search(r"_task\(", names.get(t, ""))]
    return files, frames, names, edges, by_symbol, tasks


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("entries", nargs="+")
    ap.add_argument("--external", type=int, default=4096)
    ap.add_argument("--json")
    a = ap.parse_args()
    files, frames, names, edges, by_symbol, tasks = load(a.build)
    if not files:
        raise SystemExit(f"no .ci files under {a.build} (build with -fcallgraph-info=su)")
    memo, external = {}, set()

    def resolve(t):
        return t if t in frames else by_symbol.get(t.split(":")[-1], t)

    def depth(t, stack):
        t = resolve(t)
        if t in memo:
            return memo[t]
        if t in stack:
            raise SystemExit("recursion: " + " -> ".join(names.get(s, s) for s in stack + [t]))
        if t == "__indirect_call":
            callees = tasks
            own = 0
        elif t in frames:
            callees = edges.get(t, ())
            own = frames[t]
        else:
            external.add(names.get(t, t))
            memo[t] = (a.external, [names.get(t, t) + " (external)"])
            return memo[t]
        best, path = 0, []
        for c in callees:
            d, p = depth(c, stack + [t])
            if d > best:
                best, path = d, p
        memo[t] = (own + best, [f"{names.get(t, t)} ({own} B)"] + path)
        return memo[t]

    results = []
    for e in a.entries:
        cands = [t for t in frames if e in names.get(t, "")]
        if not cands:
            raise SystemExit(f"no function matches '{e}'")
        t = max(cands, key=lambda c: depth(c, [])[0])
        d, path = depth(t, [])
        results.append({"entry": e, "function": names[t], "bytes": d, "path": path})
        print(f"{e}: worst-case stack {d} bytes ({len(files)} call graphs; externals counted {a.external} B each)")
        for p in path:
            print("   ", p)
    if a.json:
        json.dump({"results": results, "external_bytes": a.external, "externals": sorted(external)},
                  open(a.json, "w"), indent=1)
    print(f"externals reached ({len(external)}): " + ", ".join(sorted(external)[:12]) + (" ..." if len(external) > 12 else ""))


if __name__ == "__main__":
    main()
