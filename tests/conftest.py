from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "derivations" / "systems"


@pytest.fixture(scope="session")
def derivations():
    """Every shipped model, derived once per test session."""
    import mdof
    return {p.stem: mdof.derive(p) for p in sorted(SYSTEMS.glob("*.yaml"))}
