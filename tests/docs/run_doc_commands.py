#!/usr/bin/env python3
"""Runs every command of the command blocks of README.md, docs/*.md and bench/README.md against
the build, and fails if one exits non-zero. A command line is one that starts with an app
(gnep-solve, ...), a build path (build*/...), scripts/, tools/, bash, cmake or ctest; other lines
of a block (sample output) are not commands.

Convention (docs/cli.md, "Commands in the docs"): an HTML comment just before a block changes it:
  <!-- doc-test: skip REASON -->         the block is not run; listed as skipped with REASON
  <!-- doc-test: replace 'OLD' 'NEW' -->  run with OLD replaced by NEW (a reduced form of a long
                                          command, e.g. --runs 1000 -> --runs 3)
Usage: run_doc_commands.py SOURCE_DIR BUILD_DIR WORK_DIR
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys

APPS = {
    "gnep-solve": "apps/solve/gnep-solve",
    "gnep-sim": "apps/sim/gnep-sim",
    "gnep-bench": "bench/gnep-bench",
    "gnep-microbench": "bench/gnep-microbench",
    "gnep-lcmd": "apps/lcmd/gnep-lcmd",
    "gnep-sim-car": "apps/lcmd/gnep-sim-car",
}
MARKER = re.compile(r"<!--\s*doc-test:\s*(skip|replace)\s*(.*?)\s*-->")


def blocks(path):
    """Yields (line number, [command lines], markers) for each code block of a markdown file."""
    lines = open(path, encoding="utf-8").read().split("\n")
    markers, i = [], 0
    while i < len(lines):
        line = lines[i]
        m = MARKER.search(line)
        if m:
            markers.append((m.group(1), m.group(2)))
            i += 1
            continue
        if line.startswith("```"):
            lang = line[3:].strip()
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            if lang in ("", "bash", "sh", "console"):
                yield i + 1, lines[i + 1:j], markers
            markers, i = [], j + 1
            continue
        if line.startswith("    ") and (i == 0 or lines[i - 1].strip() == "") and not line.strip().startswith(("*", "-", "|")):
            j = i
            while j < len(lines) and (lines[j].startswith("    ") or lines[j].strip() == ""):
                j += 1
            yield i + 1, [l[4:] for l in lines[i:j]], markers
            markers, i = [], j
            continue
        if line.strip():
            markers = [] if not line.strip().startswith("<!--") else markers
        i += 1


def commands(block_lines):
    """Joins continuation lines, strips trailing comments, keeps command lines only."""
    joined, cur = [], ""
    for line in block_lines:
        cur += line.rstrip()
        if cur.endswith("\\"):
            cur = cur[:-1] + " "
            continue
        joined.append(cur)
        cur = ""
    out = []
    for line in joined:
        text = re.sub(r"\s+#\s.*$", "", line).strip()
        if not text:
            continue
        first = text.split()[0]
        if first in APPS or re.match(r"^(build[^/ ]*/|scripts/|tools/)", first) or first in ("bash", "cmake", "ctest"):
            out.append(text)
    return out


def resolve(cmd, src, build):
    """Points app names and build paths at BUILD_DIR and scripts at SOURCE_DIR."""
    def word(w):
        if w in APPS:
            return shlex.quote(os.path.join(build, APPS[w]))
        if re.match(r"^build[^/ ]*(/release)?/?$", w):
            return shlex.quote(build)
        m = re.match(r"^build[^/ ]*/(?:release/)?(.*)$", w)
        if m:
            return shlex.quote(os.path.join(build, m.group(1)))
        if w.startswith(("scripts/", "tools/")):
            return shlex.quote(os.path.join(src, w))
        return w
    # Word by word outside quotes is enough for the docs' commands.
    return " ".join(word(w) for w in cmd.split(" "))


def main():
    src, build, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(os.path.join(work, "my.json"), "w") as f:  # README's `--scenario my.json`
        f.write('{"base": "paper-case1", "agents": [{"grid": {"size": 8}}, {"grid": {"size": 8}}]}\n')
    venv = os.path.join(build, "sim-venv", "bin", "python")
    has_plots = os.path.exists(venv) and subprocess.run([venv, "-c", "import matplotlib"]).returncode == 0
    files = [os.path.join(src, "README.md")] + sorted(glob.glob(os.path.join(src, "docs", "*.md"))) + \
        [os.path.join(src, "bench", "README.md")]
    ran, skipped, failed = 0, [], []
    for path in files:
        rel = os.path.relpath(path, src)
        for lineno, block_lines, markers in blocks(path):
            cmds = commands(block_lines)
            if not cmds:
                continue
            skip = [arg for kind, arg in markers if kind == "skip"]
            if skip:
                for c in cmds:
                    skipped.append(f"{rel}:{lineno}: {c}  [{skip[0]}]")
                continue
            for c in cmds:
                run = c
                for kind, arg in markers:
                    if kind == "replace":
                        old, new = shlex.split(arg)
                        run = run.replace(old, new)
                if not has_plots and re.search(r"tools/(sim-figures|convergence)\.sh", run):
                    skipped.append(f"{rel}:{lineno}: {c}  [no matplotlib venv in {build}/sim-venv]")
                    continue
                full = resolve(run, src, build)
                env = dict(os.environ, GNEP_SIM_VENV=os.path.join(build, "sim-venv"))
                p = subprocess.run(["bash", "-c", full], cwd=work, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, timeout=300)
                ran += 1
                status = "ok" if p.returncode == 0 else f"FAILED (exit {p.returncode})"
                print(f"{rel}:{lineno}: {run}  -> {status}")
                if p.returncode != 0:
                    failed.append(f"{rel}:{lineno}: {run}")
                    print(p.stdout.decode(errors="replace")[-1500:])
    print(f"\nran {ran} commands, {len(failed)} failed; skipped {len(skipped)}:")
    for s in skipped:
        print("  skipped " + s)
    for f in failed:
        print("  FAILED " + f)
    return 1 if failed or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
