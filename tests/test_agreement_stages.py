"""Each stage of the agreement check on its own: the numeric stage (accelerations at random
points, ``compare(..., exact=False)``) and the exact symbolic stage (``compare(..., points=0)``:
no numeric point, straight to ``expand`` and the row-space determinant test). A correct pair of
routes passes each stage alone; a broken free-body diagram (a flipped spring, a wrong inertia, a
missing force) fails each stage alone, so that neither stage can silently stop working while
the other one hides it."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import yaml

import mdof
from mdof import FreeBodyMethod, LagrangeMethod
from mdof.compare import compare
from mdof.model import load_model, model_from_dict

from conftest import SYSTEMS, broken_diagram


BrokenDiagram = broken_diagram  # the free-body route with one mistake (tests/conftest.py)


def flip(body, source):
    """The force of ``source`` on ``body`` drawn the wrong way round."""
    def mistake(forces):
        forces[body] = [dataclasses.replace(f, direction=-f.direction) if f.source == source else f
                        for f in forces[body]]
    return mistake


def drop(body, source):
    """The force of ``source`` on ``body`` forgotten."""
    def mistake(forces):
        assert any(f.source == source for f in forces[body]), (body, source)
        forces[body] = [f for f in forces[body] if f.source != source]
    return mistake


def rod_with_end_inertia(stem, rod, inertia):
    """The model with the rod's centroidal inertia replaced (I_G = mL²/3, the inertia about the
    end, is the classic slip), read through ``model_from_dict``."""
    data = yaml.safe_load((SYSTEMS / f"{stem}.yaml").read_text())
    data["bodies"][rod]["inertia"] = inertia
    return model_from_dict(data, source=f"{stem}-wrong-inertia.yaml")


def numeric_only(fbd, lag):
    return compare(fbd, lag, exact=False)


def exact_only(fbd, lag):
    return compare(fbd, lag, points=0)


STAGES = {"numeric stage": numeric_only, "exact stage": exact_only}

# (system, broken free-body route, the coordinate whose equation is wrong)
BROKEN = {
    "three-mass chain, spring k2 flipped on block 2": ("sistema_1", lambda m: BrokenDiagram(m, flip("b2", "k2")), "x2"),
    "three-mass chain, wall spring k4 missing on block 3": ("sistema_1", lambda m: BrokenDiagram(m, drop("b3", "k4")), "x3"),
    "pinned rod, spring k1 flipped on the rod": ("sistema_2", lambda m: BrokenDiagram(m, flip("rod", "k1")), "theta"),
    "pinned rod, rod inertia mL²/3 about G": ("sistema_2", lambda m: FreeBodyMethod(rod_with_end_inertia("sistema_2", "rod", "m*L**2/3")), "theta"),
    "three blocks, force F missing": ("example_7_1", lambda m: BrokenDiagram(m, drop("b3", "F")), "x3"),
    "vehicle, rear spring k2 flipped on the body": ("example_7_2", lambda m: BrokenDiagram(m, flip("car", "k2")), None),
    # Example 7.3 relates the routes by a non-trivial T, so its exact stage is the determinant
    # test. (A missing weight or a wrong inertia there costs the exact stage ~10 s to refute: the
    # flipped spring, ~1 s, keeps the suite fast.)
    "cart with double pendulum, wall spring flipped on the cart": ("example_7_3", lambda m: BrokenDiagram(m, flip("cart", "k1")), None),
}


@pytest.fixture(scope="module")
def models():
    return {}


def broken_pair(models, case):
    stem, make, where = BROKEN[case]
    if stem not in models:
        models[stem] = load_model(SYSTEMS / f"{stem}.yaml")
    model = models[stem]
    return make(model), LagrangeMethod(model), where


@pytest.mark.parametrize("stage", sorted(STAGES))
@pytest.mark.parametrize("case", list(BROKEN))
def test_broken_free_body_diagram_fails_each_stage_alone(models, case, stage):
    fbd, lag, where = broken_pair(models, case)
    result = STAGES[stage](fbd, lag)
    assert not result.holds
    assert result.relation is None
    assert "disagree" in result.message
    if where is not None:
        assert f"equation of {where}" in result.message, result.message
    assert result.checks and result.checks[-1][1] is False
    if stage == "numeric stage":
        assert all("numeric point" in name for name, _, _ in result.checks)
    else:
        assert not any("numeric point" in name for name, _, _ in result.checks)


@pytest.fixture(scope="module")
def exact_results(derivations):
    """The exact stage alone on each shipped system, run once for the module."""
    cache = {}

    def get(stem):
        if stem not in cache:
            d = derivations[stem]
            cache[stem] = exact_only(d.fbd, d.lagrange)
        return cache[stem]
    return get


def test_every_shipped_system_passes_each_stage_alone(derivations, exact_results, system):
    d = derivations[system]
    numeric = numeric_only(d.fbd, d.lagrange)
    assert numeric.holds and numeric.relation is None
    assert [name for name, _, _ in numeric.checks] == [f"accelerations at numeric point {k}" for k in (1, 2, 3)]
    assert all(ok for _, ok, _ in numeric.checks)
    exact = exact_results(system)
    assert exact.holds and len(exact.checks) == 1 and exact.checks[0][1]
    assert exact.relation == d.agreement.relation
    # derive() runs both stages, numeric first.
    assert [name for name, _, _ in d.agreement.checks] == [name for name, _, _ in numeric.checks + exact.checks]


def test_cart_with_double_pendulum_exact_stage_uses_the_determinant_test(exact_results):
    """T ≠ I for example 7.3 (moments about the bars' mass centres): the cheap ``expand`` check
    cannot settle it, the row-space test must."""
    exact = exact_results("example_7_3")
    assert exact.holds and not exact.identity
    assert "determinant" in exact.checks[0][0]


def test_three_mass_chain_more_numeric_points_still_catch_a_flipped_spring(models):
    fbd, lag, _ = broken_pair(models, "three-mass chain, spring k2 flipped on block 2")
    result = compare(fbd, lag, points=5, exact=False)
    # The first point already fails, and the check stops there.
    assert not result.holds and len(result.checks) == 1
    assert "equation of x2" in result.message


@pytest.mark.parametrize("mistake", [drop("bob2", "g"), flip("bob1", "T2")], ids=["bob 2 weightless",
                                                                                  "link 2 pushing bob 1"])
def test_double_pendulum_of_bobs_fails_the_exact_stage_alone(mistake):
    """The bobs' free-body route solves each link's tension from a row with a cos θ coefficient,
    so its equations carry cos θ in denominators: the determinant test then works on the
    numerator. A correct pair passes it; a weightless bob or a link pushing the wrong way fails."""
    model = load_model(Path(__file__).parent / "fixtures" / "systems" / "double_pendulum.yaml")
    good = compare(FreeBodyMethod(model), LagrangeMethod(model), points=0)
    assert good.holds and not good.identity
    bad = compare(BrokenDiagram(model, mistake), LagrangeMethod(model), points=0)
    assert not bad.holds and "disagree" in bad.message
