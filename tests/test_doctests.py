"""The examples in the engine's docstrings run, from the project root (they open
``derivations/systems/*.yaml``), so that what a module says about itself stays true."""
from __future__ import annotations

import doctest
import importlib
import os

import pytest

from conftest import ROOT

ENGINE = ["mdof", "mdof.errors", "mdof.expression", "mdof.kinematics", "mdof.model", "mdof.reader",
          "mdof.forces", "mdof.elements", "mdof.loads", "mdof.joints", "mdof.joints.base",
          "mdof.joints.pin", "mdof.joints.surface", "mdof.joints.rolling", "mdof.joints.link",
          "mdof.joints.cable", "mdof.routes", "mdof.fbd", "mdof.lagrange",
          "mdof.numeric", "mdof.zero", "mdof.compare", "mdof.printed", "mdof.linear",
          "mdof.simulate", "mdof.influence"]


@pytest.mark.parametrize("name", ENGINE)
def test_doctests_run(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"
    assert result.attempted > 0 or name == "mdof.cli", f"{name} has no example that runs"
