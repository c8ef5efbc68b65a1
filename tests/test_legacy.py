"""The public API of ``voltage_asmc`` and the flat module names of 0.1 (``_legacy.py``)."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
import warnings

import pytest

import voltage_asmc as va
from voltage_asmc._legacy import MOVED


@pytest.mark.parametrize("name", va.__all__)
def test_every_public_name_resolves(name):
    assert getattr(va, name) is not None


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'simulat'"):
        va.simulat  # noqa: B018


@pytest.mark.slow  # a fresh interpreter: the first import of each old name warns
def test_old_module_names_are_the_new_modules_with_a_warning():
    # one fresh interpreter, so that each alias is imported (and warns) for the first time
    code = (
        "import importlib, json, warnings\n"
        "from voltage_asmc._legacy import MOVED\n"
        "out = {}\n"
        "for old in MOVED:\n"
        "    with warnings.catch_warnings(record=True) as w:\n"
        "        warnings.simplefilter('always')\n"
        "        m = importlib.import_module('voltage_asmc.' + old)\n"
        "    said = [str(x.message) for x in w if x.category is DeprecationWarning]\n"
        "    out[old] = [m.__name__, m.__spec__.name, said]\n"
        "print(json.dumps(out))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    seen = json.loads(done.stdout)
    for old, new in MOVED.items():
        name = f"voltage_asmc.{new}"
        assert seen[old][:2] == [name, name], old
        assert f"voltage_asmc.{old} is deprecated; import {name} instead" in seen[old][2], old
    assert importlib.import_module("voltage_asmc.sim").build is va.build


def test_old_name_gives_the_same_objects():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from voltage_asmc.sweep import run_sweep
    assert run_sweep is va.run_sweep
