"""Textbook systems the engine must accept (issue #8, part 2). Each model file of
``tests/fixtures/systems/`` derives by both routes, the routes agree, the third route
(sympy.physics.mechanics, ``mechanics_route``) agrees, and the result is the textbook one
stated in each test's docstring."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from mdof.model import ModelError, model_from_text, t
from mdof.numeric import evaluate, numeric_points
from conftest import derived as shared_derivation
from mechanics_route import lagranges_method

FIXTURES = Path(__file__).parent / "fixtures" / "systems"
STEMS = ["support_motion", "rolling_disk", "simple_pendulum", "block_pendulum", "double_pendulum",
         "pulley_cable"]


@pytest.fixture(scope="module")
def derived():
    """Each model's derivation, the process's (tests/conftest.py): the tests only read them."""
    return {stem: shared_derivation(FIXTURES / f"{stem}.yaml") for stem in STEMS}


def S(name):
    return sp.Symbol(name, positive=True)


def Q(name):
    return sp.Symbol(name, real=True)


def zero(X):
    return X.applyfunc(lambda e: sp.simplify(sp.expand(e))) == sp.zeros(*X.shape)


@pytest.mark.parametrize("stem", STEMS)
def test_both_routes_and_mechanics_agree(derived, stem):
    d = derived[stem]
    assert d.agreement.holds, d.agreement.message
    M, f = lagranges_method(d.model)
    # Same accelerations as sympy.physics.mechanics at random points (rows may be scaled).
    for p in numeric_points(d.model, 2):
        a = np.linalg.solve(*(np.array([[evaluate(e, p) for e in X.row(i)] for i in range(X.shape[0])])
                              for X in (M, f)))
        b = np.linalg.solve(*(np.array([[evaluate(e, p) for e in X.row(i)] for i in range(X.shape[0])])
                              for X in (d.lagrange.mass_matrix, d.lagrange.forcing)))
        assert np.allclose(a, b, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("stem", STEMS)
def test_cli_says_the_methods_agree(derived, cli_derives_shared, stem):
    from mdof import cli
    assert cli.main(["derive", str(FIXTURES / f"{stem}.yaml"), "--json"]) == 0


def test_support_motion_through_a_damper(derived):
    """Seismic (support-excitation) model, e.g. Rao, *Mechanical Vibrations*, §3.6.2:
    m ẍ + c ẋ + k x = c u̇ + k u. The ground point moves with u(t); the rate u̇ is zero at rest,
    so q = 0 is an equilibrium, and the force vector carries c u̇(t)."""
    d = derived["support_motion"]
    m, c, k = S("m"), S("c"), S("k")
    u = sp.Function("u", real=True)(t)
    assert d.linear.M == sp.Matrix([[m]]) and d.linear.C == sp.Matrix([[c]]) and d.linear.K == sp.Matrix([[k]])
    assert sp.expand(d.linear.F[0] - (c * u.diff(t) + k * u)) == 0
    assert d.model.at_rest(u.diff(t) + u.diff(t, 2)) == 0


def test_rolling_disk(derived):
    """A uniform disk (I = m R²/2) rolling without slipping, spring k at its centre
    (Rao, Example 2.x; Meriam & Kraige): (3/2) m ẍ + k x = 0, ω = sqrt(2k/3m). By hand: the
    friction F and the normal force N act at the contact C; m ẍ = −k x + F and
    (m R²/2)(−ẍ/R) = R F (moments about G), so F = −m ẍ/2 and (3/2) m ẍ = −k x; N = m g, and on
    the motion F = k x/3."""
    d = derived["rolling_disk"]
    m, k, g = S("m"), S("k"), S("g")
    x, xdd = Q("x"), Q("x_ddot")
    assert d.linear.M == sp.Matrix([[3 * m / 2]]) and d.linear.K == sp.Matrix([[k]])
    R = {str(s): v for s, v in d.fbd.reactions.items()}
    assert sp.simplify(R["N_C"] - m * g) == 0
    assert sp.simplify(R["F_C"].subs(xdd, -2 * k * x / (3 * m)) - k * x / 3) == 0
    contact = d.model.joints[0].contact(d.model)
    assert contact == sp.Matrix([x, 0])  # a geometric point on the floor, under the centre
    ω, _ = d.linear.modes({"m": 3, "k": 2, "R": 0.5, "g": 9.81})
    assert abs(ω[0] - (2 * 2 / (3 * 3)) ** 0.5) < 1e-12


def test_simple_pendulum(derived):
    """A bob on a massless link: m L² θ̈ + m g L sin θ = 0 (any dynamics text). The tension of
    the link is the reaction, along the moving line to the pivot: on the motion
    T = m g cos θ + m L θ̇²."""
    d = derived["simple_pendulum"]
    m, L, g = S("m"), S("L"), S("g")
    θ, θd, θdd = Q("theta"), Q("theta_dot"), Q("theta_ddot")
    assert sp.expand(d.lagrange.rows[0] - (m * L ** 2 * θdd + m * g * L * sp.sin(θ))) == 0
    T = d.fbd.reactions[Q("T")].subs(θdd, -g / L * sp.sin(θ))
    assert sp.simplify(T - (m * g * sp.cos(θ) + m * L * θd ** 2)) == 0
    assert d.linear.K == sp.Matrix([[m * g * L]]) and d.linear.M == sp.Matrix([[m * L ** 2]])


def test_pendulum_hanging_from_a_sprung_block(derived):
    """Cart m1 on a spring k carrying a bob m2 on a string L (e.g. Thomson, *Theory of
    Vibration*, the pendulum on a moving support), by Lagrange:
    (m1 + m2) ẍ + m2 L (θ̈ cos θ − θ̇² sin θ) + k x = 0 and m2 L² θ̈ + m2 L ẍ cos θ + m2 g L sin θ = 0."""
    d = derived["block_pendulum"]
    m1, m2, k, L, g = (S(n) for n in ("m1", "m2", "k", "L", "g"))
    x, θ, θd = Q("x"), Q("theta"), Q("theta_dot")
    xdd, θdd = Q("x_ddot"), Q("theta_ddot")
    rows = d.lagrange.rows
    assert sp.expand(rows[0] - ((m1 + m2) * xdd + m2 * L * (θdd * sp.cos(θ) - θd ** 2 * sp.sin(θ)) + k * x)) == 0
    assert sp.expand(rows[1] - (m2 * L ** 2 * θdd + m2 * L * xdd * sp.cos(θ) + m2 * g * L * sp.sin(θ))) == 0


def test_double_pendulum_of_bobs(derived):
    """Two bobs on massless links (Goldstein; Meirovitch): linearised
    M = [[(m1+m2) L1², m2 L1 L2], [m2 L1 L2, m2 L2²]], K = diag((m1+m2) g L1, m2 g L2)."""
    d = derived["double_pendulum"]
    m1, m2, L1, L2, g = (S(n) for n in ("m1", "m2", "L1", "L2", "g"))
    assert zero(d.linear.M - sp.Matrix([[(m1 + m2) * L1 ** 2, m2 * L1 * L2], [m2 * L1 * L2, m2 * L2 ** 2]]))
    assert zero(d.linear.K - sp.diag((m1 + m2) * g * L1, m2 * g * L2))


def test_massive_pulley_and_cable(derived):
    """Block m on an inextensible cable over a pulley (I_p, r) pinned at O, a spring k below the
    block (Rao, Example 2.x, energy method): (m + I_p/r²) ẍ + k x = 0. By hand: m ẍ = −k x − T
    for the block (x down) and I_p ẍ/r = r T for the pulley, so T = I_p ẍ/r²; the pin carries
    O_y = T."""
    d = derived["pulley_cable"]
    m, Ip, r, k = S("m"), S("Ip"), S("r"), S("k")
    xdd = Q("x_ddot")
    assert zero(d.linear.M - sp.Matrix([[m + Ip / r ** 2]])) and d.linear.K == sp.Matrix([[k]])
    R = {str(s): v for s, v in d.fbd.reactions.items()}
    assert sp.simplify(R["T"] - Ip * xdd / r ** 2) == 0 and sp.simplify(R["O_y"] - R["T"]) == 0


# -- what the engine refuses, and says why ------------------------------------------------------

BASE = """
parameters: [m, R, k]
coordinates: [x]
bodies:
  disk: {mass: m, inertia: m*R**2/2, position: [x, R], angle: ANGLE}
points: {W: {at: [-3, R]}}
springs: {k1: {between: [W, disk], stiffness: k}}
joints:
  C: JOINT
"""


def model(angle="-x/R", joint="{type: rolling, body: disk, normal: [0, 1], radius: R}"):
    return model_from_text(BASE.replace("ANGLE", angle).replace("JOINT", joint), "disk.yaml")


def test_angles_may_hold_parameters_not_t():
    assert model("-x/R").body("disk").angle == -Q("x") / S("R")
    with pytest.raises(ModelError, match=r"disk.yaml: bodies.disk: field 'angle': .*coordinates, parameters and inputs only.*t"):
        model("-x/R + t")


def test_a_disk_that_slips_is_refused():
    with pytest.raises(ModelError, match=r"joints.C: field 'radius': the kinematics of 'disk' slip at the contact"):
        model("x/R")


@pytest.mark.parametrize("joint, field, message", [
    ("{type: rolling, body: disk, normal: [0, 1]}", "radius", "needs its radius"),
    ("{type: rolling, body: disk, radius: R, normal: [0, 1], axis: [1, 0]}", "axis", "unknown key"),
    ("{type: rolling, body: disk, radius: R, normal: [0, 1], at: W}", "at", "computed contact point"),
    ("{type: link, body: disk}", "at", "needs the point"),
    ("{type: link, body: disk, at: W}", "at", "change the length"),
    ("{type: cable, body: disk, leaves: [1, 0], direction: [0, -1]}", "pulley", "needs its pulley"),
    ("{type: wheel, body: disk}", "type", "unknown joint type 'wheel'"),
])
def test_a_joint_entry_names_what_is_missing(joint, field, message):
    with pytest.raises(ModelError, match=rf"disk.yaml: joints.C: field '{field}': .*{message}"):
        model(joint=joint)


@pytest.mark.parametrize("angle, rate", [("x/r", "2*x_dot"), ("-2*x/r", "-x_dot"), ("-x/(2*r)", "x_dot/2")],
                         ids=["pulley turning the wrong way", "pulley turning twice too fast",
                              "pulley turning half as fast"])
def test_massive_pulley_whose_kinematics_stretch_the_cable_is_refused(angle, rate):
    """The block descends at ẋ, and the cable leaves the rim at P = O + (r, 0), which moves down
    at −r·(dφ/dt) for the pulley angle φ: the cable keeps its length only for φ = −x/r. With
    φ = x/r the rim winds the cable up while the block pays it out (stretch rate 2ẋ); with
    −2x/r the rim pays out twice the block's motion (−ẋ), with −x/(2r) half of it (ẋ/2)."""
    text = (FIXTURES / "pulley_cable.yaml").read_text().replace("angle: -x/r", f"angle: {angle}")
    with pytest.raises(ModelError) as info:
        model_from_text(text, "pulley_cable.yaml")
    message = str(info.value)
    assert message.startswith("pulley_cable.yaml: joints.T: field 'pulley': the kinematics stretch the cable")
    assert f"(rate {rate}:" in message and "\n" not in message
