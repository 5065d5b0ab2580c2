"""The free-body route itself: which balance becomes which coordinate's equation and with what
sign, the moment centre (a fixed pivot, else the mass centre — also when the pin is a moving
ground point), and the reactions (free of one another, and equal to a hand result)."""
from __future__ import annotations

import pytest
import sympy as sp

import mdof
from mdof import FreeBodyMethod, LagrangeMethod
from mdof.compare import compare
from mdof.model import model_from_dict

m, L, g, k = sp.symbols("m L g k", positive=True)
t = sp.Symbol("t", real=True)
theta, theta_dot, theta_ddot = sp.symbols("theta theta_dot theta_ddot", real=True)
th1, th2, th1d, th2d, th1dd, th2dd = sp.symbols("theta1 theta2 theta1_dot theta2_dot theta1_ddot theta2_ddot", real=True)
x, xdd = sp.symbols("x x_ddot", real=True)
u = sp.Function("u", real=True)(t)
u_ddot = sp.Derivative(u, (t, 2))


def same(a, b) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


def assigned(fbd):
    """(body, axis, moment centre) of the balance behind each equation, in coordinate order."""
    return [(b.body, b.axis, b.about) for b in (fbd.balances[eq.balance] for eq in fbd.equations)]


# -- which balance goes to which coordinate, and its sign -----------------------------------------

@pytest.mark.parametrize("stem, expected", [
    ("sistema_1", [("b1", "x", None), ("b2", "x", None), ("b3", "x", None)]),
    ("example_7_1", [("b1", "x", None), ("b2", "x", None), ("b3", "x", None)]),
    # The rod's moment about its fixed pin O goes to θ, each block's x balance to its x.
    ("sistema_2", [("rod", "M", "O"), ("b1", "x", None), ("b2", "x", None)]),
    # The vehicle body heaves (y balance → x1) and pitches about G (→ θ); the seat heaves (→ x2).
    ("example_7_2", [("car", "y", None), ("car", "M", "G"), ("seat", "y", None)]),
])
def test_chains_rod_and_vehicle_each_coordinate_gets_its_own_bodys_balance(derivations, stem, expected):
    assert assigned(derivations[stem].fbd) == expected


def test_cart_with_double_pendulum_balances_go_to_x_theta1_theta2_with_positive_diagonal(derivations):
    """Example 7.3. The cart's A_x is solved from the cart's x balance and B_x from bar 1's, so the
    x balance left for x is bar 2's with both put in: the whole system's horizontal balance,
    exactly the Lagrange equation of x. Bar 1's moment about its mass centre G1 goes to θ1, bar
    2's about G2 to θ2 (their pins A and B move: no fixed pivot).

    Linearised by hand (A_x = −kx − mẍ, B_x ≈ −kx − 2mẍ − (mL/2)θ̈1, A_y ≈ 2mg, B_y ≈ mg):
      bar 1 about G1: (mL²/12)θ̈1 = −(L/2)θ1(A_y + B_y) − (L/2)(A_x + B_x)
          → (3mL/2)ẍ + (mL²/6)θ̈1 + kLx − (3mgL/2)θ1 = 0
      bar 2 about G2: (mL²/12)θ̈2 = −(L/2)θ2 B_y − (L/2)B_x
          → −mLẍ − (mL²/4)θ̈1 + (mL²/12)θ̈2 − (kL/2)x + (mgL/2)θ2 = 0
    each oriented so that its own acceleration has a positive coefficient."""
    d = derivations["example_7_3"]
    rows = assigned(d.fbd)
    assert rows[0][1] == "x"
    assert rows[1:] == [("bar1", "M", "G"), ("bar2", "M", "G")]
    assert same(d.fbd.equations[0].lhs, d.lagrange.equations[0])
    M = sp.Matrix([[3 * m, 3 * m * L / 2, m * L / 2],
                   [3 * m * L / 2, m * L ** 2 / 6, 0],
                   [-m * L, -m * L ** 2 / 4, m * L ** 2 / 12]])
    K = sp.Matrix([[k, 0, 0], [k * L, -3 * m * g * L / 2, 0], [-k * L / 2, 0, m * g * L / 2]])
    assert (d.linear_fbd.M - M).applyfunc(sp.expand) == sp.zeros(3, 3)
    assert (d.linear_fbd.K - K).applyfunc(sp.expand) == sp.zeros(3, 3)
    # The signs of the accelerations in each free-body equation, exactly as they stand.
    qdd = d.model.qdd
    at_rest = {th1: 0, th2: 0}
    signs = [[sp.sign(sp.expand(eq.lhs).coeff(a).xreplace(at_rest)) for a in qdd] for eq in d.fbd.equations]
    assert signs == [[1, 1, 1], [1, 1, 0], [-1, -1, 1]]


def test_every_free_body_equation_has_a_positive_own_acceleration_at_rest(derivations, system):
    d = derivations[system]
    M = d.linear_fbd.M
    assert all(M[i, i].is_positive for i in range(M.shape[0])), M
    for i, eq in enumerate(d.fbd.equations):
        assert sp.expand(eq.lhs).coeff(d.model.qdd[i]) != 0


# -- a pin at a moving ground point ---------------------------------------------------------------

def rod_on_a_moving_pin(moves=("u(t)", 0)):
    """A uniform rod (m, L) hanging from a ground point O that is driven along x by u(t)."""
    O = {"at": [0, 0]} if moves is None else {"at": [0, 0], "moves": list(moves)}
    return {"name": "rod_on_a_moving_pin",
            "parameters": {"m": {}, "L": {}, "g": {}}, "coordinates": {"theta": {}},
            "inputs": {"u": {}}, "gravity": "g",
            "bodies": {"rod": {"mass": "m", "rod": {"length": "L", "pin": "O", "angle": "theta"}}},
            "points": {"O": O}}


def test_rod_on_a_moving_pin_takes_moments_about_G_and_both_routes_agree():
    """Hand derivation. G = (u + (L/2) sin θ, −(L/2) cos θ), so
    a_G = (ü + (L/2)(cos θ θ̈ − sin θ θ̇²), (L/2)(sin θ θ̈ + cos θ θ̇²)).
    Lagrange: T = ½m(u̇² + L u̇ θ̇ cos θ + L²θ̇²/4) + ½(mL²/12)θ̇², V = −mg(L/2)cos θ:
        (mL²/3) θ̈ + (mL/2) cos θ ü + (mgL/2) sin θ = 0.
    Free body: O_x = m a_Gx, O_y − mg = m a_Gy; about G (O accelerates, so I_O α = ΣM_O would
    miss the term m r_GO × a_O):
        (mL²/12) θ̈ = −(L/2) cos θ O_x − (L/2) sin θ O_y,
    which with O_x, O_y put in is the same equation."""
    model = model_from_dict(rod_on_a_moving_pin(), source="rod_on_a_moving_pin.yaml")
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)
    assert assigned(fbd) == [("rod", "M", "G")]
    hand = m * L ** 2 / 3 * theta_ddot + m * L / 2 * sp.cos(theta) * u_ddot + m * g * L / 2 * sp.sin(theta)
    assert same(lag.equations[0], hand)
    assert same(fbd.equations[0].lhs, hand)
    agreement = compare(fbd, lag)
    assert agreement.holds and agreement.identity
    R = {str(s): v for s, v in fbd.reactions.items()}
    assert same(R["O_x"], m * (u_ddot + L / 2 * (sp.cos(theta) * theta_ddot - sp.sin(theta) * theta_dot ** 2)))
    assert same(R["O_y"], m * g + m * L / 2 * (sp.sin(theta) * theta_ddot + sp.cos(theta) * theta_dot ** 2))


def test_rod_on_a_fixed_pin_takes_moments_about_the_pin():
    """The same rod with O at rest: the pivot is O, I_O = mL²/3, and the reactions stay out."""
    model = model_from_dict(rod_on_a_moving_pin(moves=None), source="rod_on_a_fixed_pin.yaml")
    fbd = FreeBodyMethod(model)
    balance = fbd.balances[fbd.equations[0].balance]
    assert (balance.body, balance.axis, balance.about) == ("rod", "M", "O")
    assert all(f.kind != "reaction" for f, _ in balance.terms)
    assert same(fbd.equations[0].lhs, m * L ** 2 / 3 * theta_ddot + m * g * L / 2 * sp.sin(theta))


def test_rod_on_a_moving_pin_linearises_with_the_base_acceleration_as_force():
    """Linearised: (mL²/3) θ̈ + (mgL/2) θ = −(mL/2) ü."""
    d = mdof.derive(model_from_dict(rod_on_a_moving_pin(), source="rod_on_a_moving_pin.yaml"))
    assert same(d.linear.M[0, 0], m * L ** 2 / 3) and same(d.linear.K[0, 0], m * g * L / 2)
    assert same(d.linear.F[0], -m * L / 2 * u_ddot)


# -- reactions ------------------------------------------------------------------------------------

def test_every_reaction_is_free_of_the_other_reactions(derivations, system):
    # The documented property. On the shipped models every elimination step is taken from a
    # balance with one reaction left, so this holds even without the final back-substitution;
    # the bar on two inclined guides below is the model that tests that step.
    reactions = derivations[system].fbd.reactions
    symbols = set(reactions)
    for R, value in reactions.items():
        assert not (value.free_symbols & symbols), (R, value)


BAR_ON_TWO_GUIDES = {
    "name": "bar_on_two_guides",
    "parameters": {"m": {}, "L": {}, "g": {}},
    "coordinates": {"theta": {}},
    "gravity": "g",
    "bodies": {"bar": {"mass": "m", "inertia": "m*L**2/12", "angle": "-theta",
                       "position": ["L/2*sin(theta)", "-L/2*cos(theta)"]}},
    "points": {"A": {"body": "bar", "at": ["L/2", 0]}, "B": {"body": "bar", "at": ["-L/2", 0]}},
    # The normals as written by hand, not unit vectors: the reader makes them so.
    "joints": {"N_A": {"type": "guide", "body": "bar", "at": "A", "normal": [1, 1]},
               "N_B": {"type": "guide", "body": "bar", "at": "B", "normal": [-1, 1]}},
}


def test_bar_on_two_inclined_guides_reactions_match_the_hand_result():
    """A uniform bar (m, L) whose ends A and B slide on two smooth guides through O, inclined at
    ±45° (an upside-down V, the bar hanging below O). A runs on the line y = −x, so its guide
    pushes along n_A = (1, 1)/√2; B runs on y = x, pushed along n_B = (−1, 1)/√2. Since OA ⊥ OB
    and |AB| = L, the mass centre stays at L/2 from O: G = (L/2)(sin θ, −cos θ), and the bar
    turns by −θ (horizontal at θ = 0). Every balance holds both reactions:
        x:  (N_A − N_B)/√2      = m a_Gx,   a_Gx = (L/2)(cos θ θ̈ − sin θ θ̇²)
        y:  (N_A + N_B)/√2 − mg = m a_Gy,   a_Gy = (L/2)(sin θ θ̈ + cos θ θ̇²)
        M about G:  (r_A − G) × N_A n_A + (r_B − G) × N_B n_B = (mL²/12)(−θ̈)
    so the first reaction the elimination solves still holds the other one, and only the
    back-substitution frees it. From x and y:
        N_A = (m/√2)(a_Gx + a_Gy + g),   N_B = (m/√2)(a_Gy − a_Gx + g),
    and the moment balance is the equation of motion; by energy, T = ½(mL²/4 + mL²/12)θ̇² and
    V = −mg(L/2)cos θ give (mL²/3) θ̈ + (mgL/2) sin θ = 0."""
    d = mdof.derive(model_from_dict(BAR_ON_TWO_GUIDES, source="bar_on_two_guides.yaml"))
    fbd = d.fbd
    N_A, N_B = sp.symbols("N_A N_B", real=True)
    a_x = L / 2 * (sp.cos(theta) * theta_ddot - sp.sin(theta) * theta_dot ** 2)
    a_y = L / 2 * (sp.sin(theta) * theta_ddot + sp.cos(theta) * theta_dot ** 2)
    hand = {N_A: m / sp.sqrt(2) * (a_x + a_y + g), N_B: m / sp.sqrt(2) * (a_y - a_x + g)}
    # The model does what it is here for: every balance holds both reactions, and the first
    # step's value holds the reaction solved after it.
    assert all({N_A, N_B} <= b.residual.free_symbols for b in fbd.balances)
    assert fbd.steps[0].value.free_symbols & {N_A, N_B}
    assert set(fbd.reactions) == set(hand)
    for R, value in hand.items():
        assert not (fbd.reactions[R].free_symbols & {N_A, N_B}), (R, fbd.reactions[R])
        assert same(fbd.reactions[R], value), (R, fbd.reactions[R])
    assert assigned(fbd) == [("bar", "M", "G")]
    assert d.agreement.holds, d.agreement.message
    assert same(d.linear.M[0, 0], m * L ** 2 / 3) and same(d.linear.K[0, 0], m * g * L / 2)


DOUBLE_PENDULUM = {
    "name": "double_pendulum",
    "parameters": {"m": {}, "L": {}, "g": {}},
    "coordinates": {"theta1": {}, "theta2": {}},
    "gravity": "g",
    "bodies": {"bar1": {"mass": "m", "rod": {"length": "L", "pin": "O", "angle": "theta1"}},
               "bar2": {"mass": "m", "rod": {"length": "L", "pin": "B", "angle": "theta2"}}},
    "points": {"O": {"at": [0, 0]}, "B": {"body": "bar1", "along": "L"}},
}


def test_double_pendulum_pin_reactions_match_the_hand_result():
    """Two uniform bars (m, L), bar 1 pinned to the ground at O, bar 2 to bar 1's end B. The pin
    force (B_x, B_y) acts on bar 2, its opposite on bar 1; (O_x, O_y) acts on bar 1. With
    G1 = (L/2)(sin θ1, −cos θ1) and G2 = L(sin θ1, −cos θ1) + (L/2)(sin θ2, −cos θ2):
        bar 2:  B_x = m a_G2x,            B_y = m a_G2y + mg
        bar 1:  O_x = m a_G1x + B_x,      O_y = m a_G1y + mg + B_y
    where a_x of a point at ℓ along an angle φ is ℓ(cos φ φ̈ − sin φ φ̇²) and a_y is
    ℓ(sin φ φ̈ + cos φ φ̇²). Bar 1 takes moments about its fixed pin O, bar 2 about G2."""
    model = model_from_dict(DOUBLE_PENDULUM, source="double_pendulum.yaml")
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)

    def ax(l, φ, φd, φdd):
        return l * (sp.cos(φ) * φdd - sp.sin(φ) * φd ** 2)

    def ay(l, φ, φd, φdd):
        return l * (sp.sin(φ) * φdd + sp.cos(φ) * φd ** 2)

    a1x, a1y = ax(L / 2, th1, th1d, th1dd), ay(L / 2, th1, th1d, th1dd)
    a2x = ax(L, th1, th1d, th1dd) + ax(L / 2, th2, th2d, th2dd)
    a2y = ay(L, th1, th1d, th1dd) + ay(L / 2, th2, th2d, th2dd)
    B_x, B_y = m * a2x, m * a2y + m * g
    hand = {"B_x": B_x, "B_y": B_y, "O_x": m * a1x + B_x, "O_y": m * a1y + m * g + B_y}
    R = {str(s): v for s, v in fbd.reactions.items()}
    assert set(R) == set(hand)
    for name, value in hand.items():
        assert same(R[name], value), name
    assert assigned(fbd) == [("bar1", "M", "O"), ("bar2", "M", "G")]
    assert compare(fbd, lag).holds


def test_pinned_rod_with_two_blocks_floor_carries_the_blocks_and_the_pin_the_rod(derivations):
    """Sistema 2: each smooth floor pushes a block up with its weight (N_b1 = mg, N_b2 = 2mg),
    and the pin's vertical force is the rod's weight plus m a_Gy:
    O_y = mg + (mL/2)(sin θ θ̈ + cos θ θ̇²)."""
    R = {str(s): v for s, v in derivations["sistema_2"].fbd.reactions.items()}
    assert R["N_b1"] == m * g and R["N_b2"] == 2 * m * g
    assert same(R["O_y"], m * g + m * L / 2 * (sp.sin(theta) * theta_ddot + sp.cos(theta) * theta_dot ** 2))
