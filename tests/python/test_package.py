"""The installed package ships its type stubs, and they cover its public names."""
import os

import gnep


def test_stubs_are_shipped():
    here = os.path.dirname(gnep.__file__)
    assert os.path.exists(os.path.join(here, "py.typed"))
    stub = open(os.path.join(here, "_gnep.pyi"), encoding="utf-8").read()
    for name in gnep.__all__:
        if name != "scenario":  # defined in __init__.py
            assert f"class {name}" in stub or f"def {name}(" in stub, name
    assert "std::" not in stub  # every C++ type has its Python name
