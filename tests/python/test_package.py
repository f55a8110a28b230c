"""The installed package ships its type stubs, and they cover its public names; its version is
project()'s in CMakeLists.txt, the one place it is written."""
import importlib.metadata
import os
import re

import gnep


def test_stubs_are_shipped():
    here = os.path.dirname(gnep.__file__)
    assert os.path.exists(os.path.join(here, "py.typed"))
    stub = open(os.path.join(here, "_gnep.pyi"), encoding="utf-8").read()
    for name in gnep.__all__:
        if name != "scenario":  # defined in __init__.py
            assert f"class {name}" in stub or f"def {name}(" in stub, name
    assert "std::" not in stub  # every C++ type has its Python name


def test_version_is_the_projects():
    root = os.path.join(os.path.dirname(__file__), "..", "..")
    text = open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8").read()
    project = re.search(r"project\(gnep VERSION ([0-9.]+)", text).group(1)
    assert gnep.__version__ == project
    assert importlib.metadata.version("gnep") == project
