"""Shared fixtures: the apps to compare with (GNEP_APPS_DIR: a CMake build dir holding
apps/solve/gnep-solve and apps/sim/gnep-sim; tests that need them are skipped without it)."""
import json
import os
import subprocess

import pytest


def _app(rel):
    root = os.environ.get("GNEP_APPS_DIR")
    if not root:
        pytest.skip("GNEP_APPS_DIR not set: no app build to compare with")
    path = os.path.join(root, rel)
    assert os.access(path, os.X_OK), f"GNEP_APPS_DIR is set but {path} is missing"
    return path


@pytest.fixture
def gnep_solve():
    exe = _app("apps/solve/gnep-solve")
    def run(*args):
        out = subprocess.run([exe, *args, "--json"], capture_output=True, text=True, check=False)
        assert out.returncode in (0, 4, 5), out.stderr
        return json.loads(out.stdout)
    return run


@pytest.fixture
def gnep_sim():
    exe = _app("apps/sim/gnep-sim")
    def run(*args):
        out = subprocess.run([exe, *args, "--json"], capture_output=True, text=True, check=True)
        return [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    return run
