"""The examples in the engine's docstrings run, from the project root (they open
``derivations/systems/*.yaml``), so that what a module says about itself stays true."""
from __future__ import annotations

import doctest
import importlib

import pytest

from conftest import ROOT

def _modules() -> list[str]:
    """Every module of the package, found on disk: a new module is tested without editing a list."""
    import pkgutil

    import mdof
    return sorted(["mdof"] + [m.name for m in pkgutil.walk_packages(mdof.__path__, "mdof.")
                              if not m.name.endswith("__main__")])


MODULES = _modules()
#: Modules whose docstrings need not hold an example (command lines, glue run by the builder).
WITHOUT_EXAMPLE = {"mdof.cli", "mdof.new", "mdof.analysis"} | {m for m in MODULES if m.startswith(("mdof.report", "mdof.draw."))}


@pytest.mark.parametrize("name", MODULES)
def test_doctests_run(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"
    assert result.attempted > 0 or name in WITHOUT_EXAMPLE, f"{name} has no example that runs"
