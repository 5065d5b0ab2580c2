from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "derivations" / "systems"


@pytest.fixture(scope="session")
def derivations():
    """Every shipped model, derived once per test session."""
    import mdof
    return {p.stem: mdof.derive(p) for p in sorted(SYSTEMS.glob("*.yaml"))}


@pytest.fixture(scope="session")
def real_build(tmp_path_factory):
    """The real report (every source of derivations/, the real docs and mkdocs.yml), built once
    per session into a temporary folder; returns that folder (site/, figures/, build/)."""
    from test_site import run_builder
    tmp = tmp_path_factory.mktemp("real")
    result = run_builder(tmp, ROOT / "derivations", "--config", str(ROOT / "mkdocs.yml"), docs=ROOT / "docs")
    assert result.returncode == 0, result.stdout + result.stderr
    return tmp
