"""Torsional systems (issue #18): two disks on a shaft and a pinned bar with a torsional spring.

A twist is a path of an element (:mod:`mdof.elements`): the relative angle of two bodies, or of
a body and the ground. Each fixture derives by both routes, they agree, sympy.physics.mechanics
(``mechanics_route``, with ``TorqueActuator``) agrees, and the result is the hand derivation in
each test's docstring. A twist whose couple has the wrong sign on one body breaks the agreement.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import mdof
from conftest import derived, run_cli
from mdof import elements
from mdof.draw.tex import element_term
from mdof.influence import stiffness_influence
from mdof.model import ModelError, model_from_text, t
from mdof.numeric import evaluate, numeric_points
from mechanics_route import lagranges_method

FIXTURES = Path(__file__).parent / "fixtures" / "systems"
DISKS = FIXTURES / "two_disks_on_a_shaft.yaml"
BAR = FIXTURES / "pinned_bar_torsional_spring.yaml"


def S(name):
    return sp.Symbol(name, positive=True)


def Q(name):
    return sp.Symbol(name, real=True)


def same_rows(M, f, M2, f2, model) -> bool:
    """The accelerations of M q̈ = f and M2 q̈ = f2 agree at random points."""
    for p in numeric_points(model, 3):
        a, b = (np.linalg.solve(*(np.array([[evaluate(e, p) for e in X.row(i)] for i in range(X.shape[0])])
                                  for X in pair)) for pair in ((M, f), (M2, f2)))
        if not np.allclose(a, b, rtol=1e-10, atol=1e-12):
            return False
    return True


@pytest.fixture(scope="module")
def disks():
    return derived(DISKS)


@pytest.fixture(scope="module")
def bar():
    return derived(BAR)


def test_two_disks_on_a_shaft_by_hand(disks):
    """By hand, moments about each disk's axle (counter-clockwise positive):

        disk 1:  J₁ φ̈₁ = −k_t1 φ₁ + k_t2 (φ₂ − φ₁)
        disk 2:  J₂ φ̈₂ = −k_t2 (φ₂ − φ₁) − c_t φ̇₂ + T(t)

    so M = diag(J₁, J₂), C = [[0, 0], [0, c_t]], K = [[k_t1 + k_t2, −k_t2], [−k_t2, k_t2]],
    F = [0, T(t)]; V = k_t1 φ₁²/2 + k_t2 (φ₂ − φ₁)²/2, D = c_t φ̇₂²/2."""
    d = disks
    J1, J2, kt1, kt2, ct = (S(n) for n in ("J1", "J2", "kt1", "kt2", "ct"))
    φ1, φ2, φ1d, φ2d = Q("phi1"), Q("phi2"), Q("phi1_dot"), Q("phi2_dot")
    T = sp.Function("T", real=True)(t)
    assert d.agreement.holds, d.agreement.message
    assert d.linear.M == sp.diag(J1, J2)
    assert d.linear.C == sp.Matrix([[0, 0], [0, ct]])
    assert d.linear.K == sp.Matrix([[kt1 + kt2, -kt2], [-kt2, kt2]])
    assert sp.expand(d.linear.F - sp.Matrix([0, T])) == sp.zeros(2, 1)
    assert sp.expand(d.lagrange.potential_energy - (kt1 * φ1 ** 2 / 2 + kt2 * (φ2 - φ1) ** 2 / 2)) == 0
    assert sp.expand(d.lagrange.dissipation - ct * φ2d ** 2 / 2) == 0
    # The free-body route's couples, one per element and body, with the hand's signs.
    couples = {b: {f.source: sp.expand(f.magnitude) for f in d.fbd.forces[b] if f.direction is None}
               for b in ("disk1", "disk2")}
    assert couples["disk1"] == {"kt1": -kt1 * φ1, "kt2": sp.expand(kt2 * (φ2 - φ1))}
    assert couples["disk2"] == {"kt2": sp.expand(-kt2 * (φ2 - φ1)), "ct": -ct * φ2d, "T": T}
    # The moment balances are the hand's rows.
    rows = {b.body: sp.expand(b.residual) for b in d.fbd.balances if b.axis == "M"}
    assert rows["disk1"] == sp.expand(J1 * Q("phi1_ddot") + kt1 * φ1 - kt2 * (φ2 - φ1))
    assert rows["disk2"] == sp.expand(J2 * Q("phi2_ddot") + kt2 * (φ2 - φ1) + ct * φ2d - T)
    del φ1d


def test_the_pinned_bar_by_hand(bar):
    """By hand, moments about the pin O of the bar at angle θ from the vertical (the tip at
    (L sin θ, −L cos θ), the tip spring's elongation L sin θ along x, its force −k L sin θ):

        (m L²/3) θ̈ = −k_t θ − k L² sin θ cos θ − m g (L/2) sin θ

    so, linearised, M = m L²/3 and K = k_t + k L² + m g L/2."""
    d = bar
    m, L, kt, k, g = (S(n) for n in ("m", "L", "kt", "k", "g"))
    θ, θdd = Q("theta"), Q("theta_ddot")
    assert d.agreement.holds, d.agreement.message
    assert d.linear.M == sp.Matrix([[m * L ** 2 / 3]])
    assert sp.expand(d.linear.K[0] - (kt + k * L ** 2 + m * g * L / 2)) == 0
    row = next(b for b in d.fbd.balances if b.axis == "M")
    assert row.about == "O"
    hand = m * L ** 2 / 3 * θdd + kt * θ + k * L ** 2 * sp.sin(θ) * sp.cos(θ) + m * g * L / 2 * sp.sin(θ)
    assert sp.simplify(row.residual - hand) == 0
    # The twist's couple on the bar, the only one.
    assert [(f.source, sp.expand(f.magnitude)) for f in d.fbd.forces["bar"] if f.direction is None] == [("kt", -kt * θ)]


@pytest.mark.parametrize("path", [DISKS, BAR], ids=lambda p: p.stem)
def test_both_routes_agree_with_sympy_mechanics_torque_actuator(path):
    d = mdof.derive(path)
    assert d.agreement.holds
    M, f = lagranges_method(d.model)
    assert same_rows(M, f, d.lagrange.mass_matrix, d.lagrange.forcing, d.model)
    assert same_rows(M, f, d.fbd.mass_matrix, d.fbd.forcing, d.model)


@pytest.mark.parametrize("path", [DISKS, BAR], ids=lambda p: p.stem)
def test_the_influence_coefficients_count_the_torsional_springs(path):
    """K from unit displacements (Σ k_e ∂δ_e/∂q_i ∂δ_e/∂q_j, the twist's δ an angle) is the
    linearised K: a torsional spring is not left out."""
    d = mdof.derive(path)
    assert sp.expand(stiffness_influence(d.model) - d.linear.K) == sp.zeros(*d.linear.K.shape)


def test_the_cli_json_of_the_disks(tmp_path):
    """Exit 0, the matrices as strings, and ω from K − ω² M at the given values."""
    r = run_cli("derive", DISKS, "--json", "--params", "J1=0.02,J2=0.01,m=2,kt1=400,kt2=200,ct=0.5,R=0.1,L=0.5")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["methods_agree"] is True
    assert data["stiffness_matrix"] == [["kt1 + kt2", "-kt2"], ["-kt2", "kt2"]]
    assert data["damping_matrix"] == [["0", "0"], ["0", "ct"]]
    K = np.array([[600.0, -200.0], [-200.0, 200.0]])
    M = np.diag([0.02, 0.01])
    ω = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert np.allclose(data["natural_frequencies"], ω, rtol=1e-9)


def test_a_twists_figure_label_is_its_coefficient_times_the_twist(disks):
    """On disk 2 the shaft's couple is drawn clockwise (against a positive twist) and labelled
    k_t2 (φ₂ − φ₁), as a line's force is drawn as a tension labelled k δ."""
    m = disks.model
    f = next(f for f in disks.fbd.forces["disk2"] if f.source == "kt2")
    assert f.element is not None and f.element.path.kind == "twist"
    assert sp.expand(f.magnitude + f.element.size(m)) == 0  # resists: clockwise on disk 2
    negative, body = element_term(f, m)
    assert not negative and body == r"k_{t2}\left(\varphi_2 - \varphi_1\right)"


def test_a_twist_whose_couple_has_the_wrong_sign_on_one_body_fails_the_agreement(monkeypatch):
    """Mutation: the shaft's couple on disk 1 given the sign of disk 2's (both −k_t2 (φ₂ − φ₁))
    is no longer the derivative of V; the agreement check must catch it."""
    loads = elements.Twist.loads

    def wrong(self, model, element, size):
        out = loads(self, model, element, size)
        return [dataclasses.replace(f, magnitude=-f.magnitude) if (f.body == self.a and self.b is not None) else f
                for f in out]

    monkeypatch.setattr(elements.Twist, "loads", wrong)
    d = mdof.derive(DISKS)
    assert not d.agreement.holds
    assert run_cli("derive", DISKS).returncode == 1


DISK = """
parameters: [J, m, kt]
coordinates: [phi]
bodies:
  BODY: {mass: m, position: [0, 0], angle: phi, inertia: J}
points: {O: {at: [0, 0]}, W: {at: [-1, 0]}}
joints: {P: {type: pin, body: BODY, at: O}}
springs:
  kt: ENTRY
"""


@pytest.mark.parametrize("body, entry, field, message", [
    ("ground", "{twist: [ground, ground], stiffness: kt}", None, "the name 'ground' is reserved for the fixed frame"),
    ("disk", "{twist: [ground, disk], between: [W, disk], stiffness: kt}", "twist", "give 'between' or 'twist', not both"),
    ("disk", "{twist: [ground, wheel], stiffness: kt}", "twist", "unknown body 'wheel' (a body name, or ground for the fixed frame)"),
    ("disk", "{twist: [disk, disk], stiffness: kt}", "twist", "a twist joins two different bodies"),
    ("disk", "{twist: [ground], stiffness: kt}", "twist", "expected two body names [a, b]"),
    ("disk", "{twist: [ground, disk], axis: [1, 0], stiffness: kt}", "axis", "unknown key 'axis'"),
    ("disk", "{twist: [ground, disk]}", None, "stiffness"),
], ids=["body named ground", "twist and between", "unknown body", "same body", "one body", "axis", "no stiffness"])
def test_a_wrong_twist_is_one_line_naming_entry_and_field(tmp_path, body, entry, field, message):
    text = DISK.replace("BODY", body).replace("ENTRY", entry)
    with pytest.raises(ModelError) as err:
        model_from_text(text, "t.yaml")
    where = f"bodies.{body}" if body == "ground" else "springs.kt"
    assert str(err.value).startswith(f"t.yaml: {where}: " + (f"field '{field}': " if field else "")), str(err.value)
    assert message in str(err.value)
    path = tmp_path / "t.yaml"
    path.write_text(text, encoding="utf-8")
    r = run_cli("derive", path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and message in r.stderr


def test_a_twist_on_a_particle_is_refused():
    text = """
parameters: [m, kt]
coordinates: [x]
bodies: {b: {mass: m, block: {coordinate: x}}}
springs: {kt: {twist: [ground, b], stiffness: kt}}
"""
    with pytest.raises(ModelError, match=r"springs.kt: field 'twist': body 'b' does not turn"):
        model_from_text(text, "p.yaml")


def test_a_torsional_coefficient_has_its_unit_on_the_parameters_table():
    """Without analysis: values, the page's units of a coefficient come from its law on its path:
    N·m/rad for a torsional spring, N·m·s/rad for a torsional damper (N/m, N·s/m on a line)."""
    import yaml

    from mdof.model import model_from_dict
    from mdof.report.narration import parameter_units

    data = yaml.safe_load(DISKS.read_text(encoding="utf-8"))
    del data["analysis"]
    data["points"]["W"] = {"at": [-1, 0]}
    data["parameters"]["c"] = {"latex": "c"}
    data["dampers"]["c"] = {"between": ["W", "disk1"], "coefficient": "c"}

    class D:  # what parameter_units reads of a derivation
        model = model_from_dict(data)

    units = parameter_units(D)
    assert (units["kt1"], units["kt2"], units["ct"], units["c"]) == ("N·m/rad", "N·m/rad", "N·m·s/rad", "N·s/m")
    assert units["J1"] == "kg·m²" and units["m"] == "kg"
