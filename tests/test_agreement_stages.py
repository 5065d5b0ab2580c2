"""Each stage of the agreement check on its own: the numeric stage (accelerations at random
points, ``compare(..., exact=False)``) and the exact symbolic stage (``compare(..., points=0)``:
no numeric point, straight to ``expand`` and the row-space determinant test). A correct pair of
routes passes each stage alone; a broken free-body diagram (a flipped spring, a wrong inertia, a
missing force) fails each stage alone, so that neither stage can silently stop working while
the other one hides it."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
import yaml

from mdof import FreeBodyMethod, LagrangeMethod
from mdof.compare import compare
from mdof.model import load_model, model_from_dict, model_from_text
from mdof.numeric import Evaluator, numeric_points

from conftest import SYSTEMS, broken_diagram, derived

FIXTURES = Path(__file__).parent / "fixtures" / "systems"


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
    """The broken free-body route of ``case``, its system's Lagrange route and the coordinate
    whose equation is wrong, derived once for the module (``models``): the tests of each stage
    only compare them."""
    stem, make, where = BROKEN[case]
    if stem not in models:
        model = load_model(SYSTEMS / f"{stem}.yaml")
        models[stem] = model, LagrangeMethod(model)
    model, lag = models[stem]
    if case not in models:
        models[case] = make(model)
    return models[case], lag, where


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


@pytest.fixture(scope="module")
def bobs():
    """The double pendulum of bobs and the exact stage alone on its correct pair (a few seconds:
    once for the module, not once per mistake); the routes are those of the run's derivation of
    the file (conftest ``derived``: the CLI's and the drawings' tests read it too), not a pair
    of the module's own."""
    d = derived(FIXTURES / "double_pendulum.yaml")
    return d.model, d.lagrange, compare(d.fbd, d.lagrange, points=0)


@pytest.mark.parametrize("mistake", [drop("bob2", "g"), flip("bob1", "T2")], ids=["bob 2 weightless",
                                                                                  "link 2 pushing bob 1"])
def test_double_pendulum_of_bobs_fails_the_exact_stage_alone(bobs, mistake):
    """The bobs' free-body route solves each link's tension from a row with a cos θ coefficient,
    so its equations carry cos θ in denominators: the determinant test then works on the
    numerator. A correct pair passes it; a weightless bob or a link pushing the wrong way fails."""
    model, lag, good = bobs
    assert good.holds and not good.identity
    bad = compare(BrokenDiagram(model, mistake), lag, points=0)
    assert not bad.holds and "disagree" in bad.message


# -- the numeric stage alone: small mistakes, and mistakes that need rates ---------------------

def stronger(body, source, by):
    """The force of ``source`` on ``body`` a relative ``by`` too strong (a rounded coefficient)."""
    def mistake(forces):
        assert any(f.source == source for f in forces[body]), (body, source)
        forces[body] = [dataclasses.replace(f, magnitude=f.magnitude * (1 + by)) if f.source == source else f
                        for f in forces[body]]
    return mistake


RELATIVE = sp.Rational(1, 10000)


def test_three_mass_chain_spring_a_relative_1e_4_too_stiff_fails_the_numeric_stage():
    """Sistema 1 with the force of k2 on block 2 written 1.0001 k2 (x2 − x1): the accelerations
    differ by about 1e-4 of the spring's share, far above the stage's tolerance; a stage that
    compared loosely (to 1e-4, or only some coordinates) would call the methods agreed."""
    model = load_model(SYSTEMS / "sistema_1.yaml")
    fbd, lag = BrokenDiagram(model, stronger("b2", "k2", RELATIVE)), LagrangeMethod(model)
    result = numeric_only(fbd, lag)
    assert not result.holds and "disagree" in result.message
    assert "equation of x2" in result.message, result.message


def test_pinned_rod_inertia_a_relative_1e_4_off_fails_the_numeric_stage():
    """Sistema 2 with the rod's I_G = (mL²/12)(1 + 10⁻⁴): about the pin I_O = mL²/3 + mL²/12·10⁻⁴,
    so θ̈ is off by a relative 2.5·10⁻⁵ only, and the stage must still see it."""
    wrong = rod_with_end_inertia("sistema_2", "rod", "m*L**2/12*(1 + 1/10000)")
    result = numeric_only(FreeBodyMethod(wrong), LagrangeMethod(load_model(SYSTEMS / "sistema_2.yaml")))
    assert not result.holds and "equation of theta" in result.message, result.message


def at_rest_rates(point, model):
    """The same numeric point with every coordinate rate at zero."""
    return {**point, **{s: sp.S.Zero for s in model.qd}}


def accelerations(route, point):
    at = Evaluator(point)
    return np.linalg.solve(at.matrix(route.mass_matrix), at.matrix(route.forcing)[:, 0])


def assert_wrong_only_with_rates(fbd, lag):
    """The mistake's premise: at the numeric points with the rates set to zero both routes give
    the same accelerations (so only points that carry rates can catch it)."""
    for p in numeric_points(fbd.model, 3):
        p0 = at_rest_rates(p, fbd.model)
        assert np.allclose(accelerations(fbd, p0), accelerations(lag, p0), rtol=1e-12, atol=1e-12)


class WithoutCentripetal(FreeBodyMethod):
    """The free-body route with the bodies' accelerations taken with every rate at zero: a_G of
    the bob is L θ̈ (cos θ, sin θ) + ẍ x̂ without the centripetal L θ̇² (−sin θ, cos θ), the
    classic slip of a pendulum on a cart."""

    @property
    def balances(self):
        if "_slipped" not in self.__dict__:
            rates = {s: 0 for s in self.model.qd}
            self.__dict__["_slipped"] = [dataclasses.replace(b, effective=sp.expand(b.effective.xreplace(rates)))
                                         for b in super().balances]
        return self.__dict__["_slipped"]


def test_pendulum_on_a_sprung_block_without_the_centripetal_term_fails_the_numeric_stage():
    """A bob (m2, string L) hanging from a block m1 on a spring: a free-body route that forgets
    the bob's centripetal acceleration L θ̇² is right whenever θ̇ = 0, so the numeric points must
    carry rates for the stage to see it."""
    model = load_model(FIXTURES / "block_pendulum.yaml")
    fbd, lag = WithoutCentripetal(model), LagrangeMethod(model)
    assert_wrong_only_with_rates(fbd, lag)
    result = numeric_only(fbd, lag)
    assert not result.holds and "disagree" in result.message, result.message
    assert compare(FreeBodyMethod(model), lag, exact=False).holds


DAMPED_CHAIN = """
name: damped_chain
parameters: [m, k, c]
coordinates: [x1, x2]
bodies:
  b1: {mass: m, block: {coordinate: x1, at: [2, 0]}}
  b2: {mass: 2*m, block: {coordinate: x2, at: [4, 0]}}
points: {W: {at: [0, 0]}, E: {at: [6, 0]}}
springs:
  k1: {between: [W, b1], stiffness: k}
  k2: {between: [b1, b2], stiffness: k}
dampers:
  c1: {between: [b2, E], coefficient: c}
"""


def test_damped_two_mass_chain_with_its_damper_flipped_fails_the_numeric_stage():
    """Two blocks (m, 2m) on springs, block 2 tied to a wall by a damper c: the damper force
    −c ẋ2 drawn as +c ẋ2 is right at rest (ẋ = 0), wrong at every moving state."""
    model = model_from_text(DAMPED_CHAIN, source="damped_chain.yaml")
    fbd, lag = BrokenDiagram(model, flip("b2", "c1")), LagrangeMethod(model)
    assert_wrong_only_with_rates(fbd, lag)
    result = numeric_only(fbd, lag)
    assert not result.holds and "equation of x2" in result.message, result.message
    assert compare(FreeBodyMethod(model), lag, exact=False).holds
