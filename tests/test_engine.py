"""Both routes on every shipped system, against the chapter's printed results, against each
other and against sympy.physics.mechanics; deliberately broken free-body diagrams."""
from __future__ import annotations

import copy

import pytest
import sympy as sp

import mdof
from mdof import FreeBodyMethod, LagrangeMethod, compare
from mdof.compare import MethodsDisagree, agree
from mdof.fbd import Force
from mdof.model import load_model

from conftest import SYSTEMS, broken_diagram, derived
from mechanics_route import lagranges_method

m, k, L, g = sp.symbols("m k L g", positive=True)
m1, m2, I, k1, k2, k3, a, b, c = sp.symbols("m1 m2 I k1 k2 k3 a b c", positive=True)
t = sp.Symbol("t", real=True)
F, y1, y2 = (sp.Function(n, real=True)(t) for n in ("F", "y1", "y2"))


def zero(X: sp.Matrix) -> bool:
    return sp.simplify(X) == sp.zeros(*X.shape)


# -- the assignment's systems -------------------------------------------------------------

def test_sistema_1_three_mass_chain(derivations):
    d = derivations["sistema_1"]
    assert zero(d.linear.M - m * sp.eye(3))
    assert zero(d.linear.K - sp.Matrix([[3 * k, -2 * k, 0], [-2 * k, 3 * k, -k], [0, -k, 2 * k]]))
    assert zero(d.linear.F) and zero(d.linear.C)
    assert d.agreement.holds and d.agreement.identity
    # The floor carries each block's weight.
    assert {str(R): v for R, v in d.fbd.reactions.items()} == {f"N_b{i}": m * g for i in (1, 2, 3)}


def test_sistema_2_pinned_rod_with_two_blocks(derivations):
    d = derivations["sistema_2"]
    assert zero(d.linear.M - sp.diag(m * L ** 2 / 3, m, 2 * m))
    K = sp.Matrix([[4 * k * L ** 2 / 9 + m * g * L / 2, -2 * k * L / 3, 0],
                   [-2 * k * L / 3, 3 * k, -2 * k],
                   [0, -2 * k, 2 * k]])
    assert zero(d.linear.K - K)
    assert d.agreement.holds and d.agreement.identity
    # Moments about the fixed pin: the pin reactions stay out of the rod's equation.
    rod_moment = d.fbd.balances[d.fbd.equations[0].balance]
    assert (rod_moment.body, rod_moment.axis, rod_moment.about) == ("rod", "M", "O")
    theta, thd, thdd, x1 = sp.symbols("theta theta_dot theta_ddot x1", real=True)
    O_x = d.fbd.reactions[sp.Symbol("O_x", real=True)]
    expected = m * L / 2 * (thdd * sp.cos(theta) - thd ** 2 * sp.sin(theta)) - k * (x1 - 2 * L / 3 * sp.sin(theta))
    assert sp.expand(O_x - expected) == 0


def test_sistema_2_other_reading_is_one_edit(tmp_path):
    # The spring at L/3 below O, the blocks at that height: the point and the blocks' level.
    text = (SYSTEMS / "sistema_2.yaml").read_text().replace("along: 2*L/3", "along: L/3")
    text = text.replace("-2*L/3]", "-L/3]")
    (tmp_path / "s.yaml").write_text(text)
    d = mdof.derive(tmp_path / "s.yaml")
    assert d.agreement.holds
    assert sp.simplify(d.linear.K[0, 0] - (k * L ** 2 / 9 + m * g * L / 2)) == 0


# -- the chapter's examples -------------------------------------------------------------------

def test_example_7_1_three_blocks_with_force(derivations):
    d = derivations["example_7_1"]
    # Chapter, example 7.1 (d) and example 7.4 (the same matrices).
    assert zero(d.linear.M - sp.diag(m, 2 * m, m))
    assert zero(d.linear.K - sp.Matrix([[3 * k, -2 * k, 0], [-2 * k, 3 * k, -k], [0, -k, 4 * k]]))
    assert zero(d.linear.F - sp.Matrix([0, 0, F]))
    assert d.agreement.holds and d.agreement.identity


def test_example_7_2_vehicle_driven_by_the_wheels(derivations):
    d = derivations["example_7_2"]
    # Chapter, example 7.2 (d). Example 7.5 (g) prints k1a - k2b + k3b in row 2, column 1;
    # it is k1a - k2b + k3c: the seat spring acts at distance c from G, and the matrix of
    # 7.5 must equal that of 7.2 (and be symmetric, as its own row 1 shows).
    K = sp.Matrix([[k1 + k2 + k3, k1 * a - k2 * b + k3 * c, -k3],
                   [k1 * a - k2 * b + k3 * c, k1 * a ** 2 + k2 * b ** 2 + k3 * c ** 2, -k3 * c],
                   [-k3, -k3 * c, k3]])
    assert zero(d.linear.M - sp.diag(m1, I, m2))
    assert zero(d.linear.K - K)
    assert zero(d.linear.F - sp.Matrix([k1 * y1 + k2 * y2, k1 * a * y1 - k2 * b * y2, 0]))
    assert d.agreement.holds and d.agreement.identity


def test_example_7_3_cart_with_double_pendulum_nonlinear(derivations):
    d = derivations["example_7_3"]
    x, th1, th2 = sp.symbols("x theta1 theta2", real=True)
    xd, th1d, th2d = sp.symbols("x_dot theta1_dot theta2_dot", real=True)
    xdd, th1dd, th2dd = sp.symbols("x_ddot theta1_ddot theta2_ddot", real=True)
    assert d.nonlinear
    # Chapter, example 7.3 (k) = example 7.6 (h): the equation of x.
    eq_x = (3 * m * xdd + sp.Rational(3, 2) * m * L * (th1dd * sp.cos(th1) - th1d ** 2 * sp.sin(th1))
            + m * L / 2 * (th2dd * sp.cos(th2) - th2d ** 2 * sp.sin(th2)) + k * x)
    assert sp.expand(d.lagrange.equations[0] - eq_x) == 0
    # Example 7.6 (j): the θ1 equation. The chapter's print is garbled; the derivation gives
    # (3/2) mL cosθ1 ẍ + (4/3) mL² θ̈1 + (1/2) mL² cos(θ1−θ2) θ̈2 + (1/2) mL² θ̇2² sin(θ1−θ2)
    # + (3/2) mgL sinθ1 = 0. (7.6 (e) prints V with +mg(L/2)cosθ1, which would make the hanging
    # pendulum unstable; its own equation (j) ends in +(3/2) mgL sinθ1, a restoring moment, so
    # the bars hang below the cart and V = −mg(L/2)cosθ1 − mg(L cosθ1 + (L/2)cosθ2).)
    eq_1 = (sp.Rational(3, 2) * m * L * sp.cos(th1) * xdd + sp.Rational(4, 3) * m * L ** 2 * th1dd
            + m * L ** 2 / 2 * sp.cos(th1 - th2) * th2dd + m * L ** 2 / 2 * th2d ** 2 * sp.sin(th1 - th2)
            + sp.Rational(3, 2) * m * g * L * sp.sin(th1))
    assert sp.simplify(d.lagrange.equations[1] - eq_1) == 0
    # Linearised: chapter (n) for x; (o) and (p) as derived (the free-body versions printed in
    # 7.3 are combinations of these rows, as 7.6 says).
    M = sp.Matrix([[3 * m, 3 * m * L / 2, m * L / 2],
                   [3 * m * L / 2, 4 * m * L ** 2 / 3, m * L ** 2 / 2],
                   [m * L / 2, m * L ** 2 / 2, m * L ** 2 / 3]])
    assert zero(d.linear.M - M)
    assert zero(d.linear.K - sp.diag(k, 3 * m * g * L / 2, m * g * L / 2))
    # Both routes agree on the nonlinear equations, through a non-trivial row combination.
    assert d.agreement.holds and not d.agreement.identity
    T0 = d.agreement.relation_at_rest
    assert zero(d.linear_fbd.M - T0 * d.linear.M) and zero(d.linear_fbd.K - T0 * d.linear.K)
    assert T0.det() != 0


def test_third_route_sympy_mechanics(derivations, system):
    d = derivations[system]
    M, f = lagranges_method(d.model)
    assert zero(M - d.lagrange.mass_matrix)
    assert (f - d.lagrange.forcing).applyfunc(lambda e: sp.simplify(sp.expand(e))) == sp.zeros(*f.shape)


def test_lagrange_matrices_symmetric_and_equilibrium(derivations, system):
    lin = derivations[system].linear
    assert zero(lin.M - lin.M.T) and zero(lin.K - lin.K.T) and zero(lin.C - lin.C.T)


@pytest.mark.parametrize("stem, nonlinear", [("sistema_1", False), ("sistema_2", True), ("example_7_1", False),
                                             ("example_7_2", True), ("example_7_3", True)])
def test_rotating_bodies_make_nonlinear_equations_chains_linear_ones(derivations, stem, nonlinear):
    # sin θ in the rotating bodies makes the exact equations nonlinear; the chains are linear.
    assert derivations[stem].nonlinear is nonlinear

def test_natural_frequencies_sistema_1(derivations):
    ω, Φ = derivations["sistema_1"].linear.modes({"m": 1, "k": 100})
    # det(K − ω² M) = 0 with ω² = λ k/m: λ³ − 8λ² + 16λ − 7 = 0.
    λ = sp.Symbol("λ")
    roots = sorted(float(r) for r in sp.Poly(λ ** 3 - 8 * λ ** 2 + 16 * λ - 7).nroots())
    assert ω == pytest.approx([(100 * r) ** 0.5 for r in roots], rel=1e-10)
    assert list(ω) == sorted(ω)


def test_damper_and_moment_enter_both_routes(tmp_path):
    text = (SYSTEMS / "sistema_2.yaml").read_text() + (
        "dampers:\n  c1: {between: [b2, Wd], coefficient: c}\n"
        "moments:\n  M0: {body: rod, magnitude: M(t)}\n")
    text = text.replace("  P: {body: rod, along: 2*L/3}", "  P: {body: rod, along: 2*L/3}\n  Wd: {at: [3*L, -2*L/3]}")
    text = text.replace("  g: {latex: g,", "  c: {latex: c}\n  g: {latex: g,")
    text = text.replace("gravity: g", "inputs:\n  M: {latex: M}\ngravity: g")
    (tmp_path / "s.yaml").write_text(text)
    d = mdof.derive(tmp_path / "s.yaml")
    cc = sp.Symbol("c", positive=True)
    assert d.agreement.holds
    assert zero(d.linear.C - sp.diag(0, 0, cc))
    assert d.linear.F[0] == sp.Function("M", real=True)(t)
    Mm, f = lagranges_method(d.model)
    assert (f - d.lagrange.forcing).applyfunc(sp.expand) == sp.zeros(3, 1)


# -- broken free-body diagrams must fail the agreement ------------------------------------------

Broken = broken_diagram  # a free-body route with one deliberate mistake (tests/conftest.py)


def flip_spring(body, source):
    def mistake(forces):
        fs = forces[body]
        i = next(i for i, f in enumerate(fs) if f.source == source)
        f = fs[i]
        fs[i] = Force(f.body, f.kind, f.source, f.point, f.position, f.magnitude, -f.direction, f.label)
    return mistake


def drop_force(body, source):
    def mistake(forces):
        forces[body] = [f for f in forces[body] if f.source != source]
    return mistake


@pytest.mark.parametrize("stem, mistake, where", [
    ("sistema_1", flip_spring("b2", "k2"), "x2"),
    ("sistema_1", drop_force("b3", "k4"), "x3"),
    ("sistema_2", flip_spring("rod", "k1"), "theta"),
    ("sistema_2", drop_force("b1", "k1"), "x1"),
    ("example_7_1", drop_force("b3", "F"), "x3"),
    ("example_7_3", drop_force("bar2", "g"), ""),
])
def test_broken_free_body_diagram_fails(stem, mistake, where):
    model = load_model(SYSTEMS / f"{stem}.yaml")
    result = compare(Broken(model, mistake), LagrangeMethod(model))
    assert not result.holds
    assert f"equation of {where}" in result.message
    with pytest.raises(MethodsDisagree, match="disagree"):
        agree(Broken(model, mistake), LagrangeMethod(model))


def test_wrong_inertia_fails():
    model = load_model(SYSTEMS / "sistema_2.yaml")
    rod = model.body("rod")
    # The student uses I_G = mL²/3 (the inertia about the end) as if it were centroidal.
    bodies = [b if b.name != "rod" else type(b)(**{**b.__dict__, "inertia": m * L ** 2 / 3}) for b in model.bodies]
    wrong_model = copy.copy(model)
    wrong_model.bodies = bodies
    wrong_model.__post_init__()
    result = compare(FreeBodyMethod(wrong_model), LagrangeMethod(model))
    assert not result.holds and "equation of theta" in result.message
    assert rod.inertia == m * L ** 2 / 12


def test_sign_of_lagrange_route_matters():
    """The check compares accelerations, so a flipped Lagrange row is caught too."""
    model = load_model(SYSTEMS / "sistema_1.yaml")

    class Flipped(LagrangeMethod):
        @property
        def potential_terms(self):
            terms = list(super().potential_terms)
            name, e = terms[1]
            terms[1] = (name, -e)
            return terms

    assert not compare(FreeBodyMethod(model), Flipped(model)).holds


INCLINE = """\
name: incline
parameters: {m: {latex: m}, k: {latex: k}, alpha: {latex: \\alpha}}
coordinates: {x: {latex: x}}
bodies:
  b: {mass: m, block: {coordinate: x, at: [2, 1], axis: ["cos(alpha)", "sin(alpha)"]}}
points:
  A: {at: [0, 0]}
springs:
  k1: {between: [A, b], stiffness: k, axis: ["cos(alpha)", "sin(alpha)"]}
"""


def test_block_on_an_incline_spring_along_it_has_stiffness_k():
    """A block sliding along an axis at α on a spring along the same axis: δ = x (cos²α + sin²α) =
    x, so K is k, not k sin⁴α + 2k sin²α cos²α + k cos⁴α, and the potential is k x²/2."""
    from mdof.model import model_from_text

    d = mdof.derive(model_from_text(INCLINE))
    k, x = sp.Symbol("k", positive=True), sp.Symbol("x", real=True)
    assert d.linear.K == sp.Matrix([[k]]) and d.model.elements[0].deformation(d.model) == x
    # The free-body route balances along y, where the normal reaction was solved: its row is
    # the Lagrange row over sin α, written with sines and cosines (no 1/tan α).
    α = sp.Symbol("alpha", positive=True)
    assert d.agreement.holds and d.agreement.relation == sp.Matrix([[1 / sp.sin(α)]])
    assert sp.simplify(d.linear_fbd.K[0] - k / sp.sin(α)) == 0 and not d.fbd.forcing.has(sp.tan)


def test_double_pendulum_with_a_relative_angle_agrees_with_sympy_mechanics():
    """sympy's test_complete_simple_double_pendulum as a model file: link 2 at q1 + q2. The
    free-body route solves the tensions with cos(q1 + q2) in their coefficients; the exact test
    must prove the agreement (it exited 1, "methods disagree", when a tan(q1 + q2) was left),
    and the Lagrange route is sympy.physics.mechanics' own."""
    d = derived(SYSTEMS.parent.parent / "tests" / "fixtures" / "systems" / "double_pendulum_relative.yaml")
    assert d.agreement.holds, d.agreement.message
    assert all(ok for _, ok, _ in d.agreement.checks)
    assert not any(e.has(sp.tan) for e in list(d.fbd.forcing) + list(d.fbd.mass_matrix))
    M, f = lagranges_method(d.model)
    assert zero(M - d.lagrange.mass_matrix)
    assert (f - d.lagrange.forcing).applyfunc(lambda e: sp.simplify(sp.expand(e))) == sp.zeros(*f.shape)
    m, l, g = (sp.Symbol(s, positive=True) for s in ("m", "l", "g"))
    assert d.linear.M == sp.Matrix([[5 * l ** 2 * m, 2 * l ** 2 * m], [2 * l ** 2 * m, l ** 2 * m]])
    assert d.linear.K == sp.Matrix([[3 * g * l * m, g * l * m], [g * l * m, g * l * m]])


@pytest.mark.parametrize("entries", [
    {(0, 0): 2, (1, 2): -3},                                  # whole numbers: ZZ
    {(0, 0): sp.Rational(1, 2), (2, 1): 4},                   # a rational: QQ
    {(0, 1): sp.Symbol("k"), (1, 1): sp.Integer(0), (2, 2): 1},  # a symbol (and a zero set): EXRAW
    {},                                                       # nothing set
])
def test_matrices_built_at_once_are_sympys_zeros_with_their_entries_set(entries):
    """kinematics.filled and kinematics.column build sympy matrices from their inner form
    (Matrix._fromrep, DomainMatrix, Matrix._new): the same matrix and the same inner domain as
    sympy's own way, so that a sympy upgrade that changes that form fails here, not on a page."""
    from mdof.kinematics import column, filled

    built, own = filled(3, 3, entries), sp.zeros(3, 3)
    for (i, j), e in entries.items():
        own[i, j] = e
    assert built == own and built._rep.domain == own._rep.domain and sp.srepr(built) == sp.srepr(own)
    x = sp.Symbol("x")
    c, m = column(x, 0, sp.Rational(1, 3)), sp.Matrix([x, 0, sp.Rational(1, 3)])
    assert c == m and c.shape == (3, 1) and c._rep.domain == m._rep.domain and sp.srepr(c) == sp.srepr(m)

