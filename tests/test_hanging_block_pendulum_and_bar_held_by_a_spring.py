"""Gravity with preloaded springs (issue #18, 3): a block hung from a spring carrying a pendulum,
and a horizontal bar held up by a spring.

Coordinates are measured from static equilibrium and gravity stays in the file: each spring's
static force (its preload) comes from the balance at q = 0 (:mod:`mdof.statics`). Each fixture
derives by both routes, they agree, sympy.physics.mechanics (``mechanics_route``: the real
spring, mechanics' ``LinearSpring`` of natural length ℓ − P/k on a ``LinearPathway``) agrees to
first order and is in equilibrium at q = 0, and the result is the hand derivation in each
test's docstring. A spring whose line turns keeps its preload's sideways stiffness (a bob hung
from a spring is a pendulum; a bar whose spring leans); a preload given wrong is refused by the
equilibrium check; an indeterminate file whose linear equations depend on the split is refused
naming its springs, and derives once one preload is written.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import mdof
from conftest import derived, run_cli
from mdof.influence import stiffness_influence
from mdof.model import ModelError, model_from_text
from mechanics_route import lagranges_method

FIXTURES = __import__("pathlib").Path(__file__).parent / "fixtures" / "systems"
HANGING = FIXTURES / "hanging_block_pendulum.yaml"
BAR = FIXTURES / "bar_held_by_a_spring.yaml"


def S(name):
    return sp.Symbol(name, positive=True)


def Q(name):
    return sp.Symbol(name, real=True)


def mechanics_linearised(model):
    """sympy.physics.mechanics' equations about q = 0: (its forcing at rest, M, K)."""
    M, f = lagranges_method(model)
    rest = {**model.rest(), **{s: 0 for s in model.qd}}
    n = len(model.q)
    f0 = f.applyfunc(lambda e: sp.simplify(e.xreplace(rest)))
    K = sp.Matrix(n, n, lambda i, j: sp.simplify(-sp.diff(f[i], model.q[j]).xreplace(rest)))
    return f0, M.applyfunc(lambda e: sp.simplify(e.xreplace(rest))), K


def vanishes(e) -> bool:
    """``e`` is identically 0: ``cancel`` proves it for a rational function of the parameters
    and their radicals (the linear matrices here; milliseconds, where ``simplify`` of the leaning
    bar's K took 0.6 s), ``simplify`` for the rest. Either is exact: neither calls a non-zero 0."""
    return sp.cancel(e) == 0 or sp.simplify(e) == 0


def same(A, B) -> bool:
    return all(vanishes(e) for e in A - B)


@pytest.fixture(scope="module")
def hanging():
    return derived(HANGING)


@pytest.fixture(scope="module")
def bar():
    return derived(BAR)


def test_the_block_hung_from_a_spring_carrying_a_pendulum_by_hand(hanging):
    """By hand, y up from the static equilibrium, θ the pendulum's angle, the bob at
    (L sin θ, y − L cos θ − 0.4). At equilibrium the spring carries both weights:

        k δ_st = (m₁ + m₂) g

    Block (ΣF_y):  k (δ_st − y) − m₁ g − S cos θ = m₁ ÿ, and the static parts cancel:
    k δ_st − m₁ g − m₂ g = 0 leaves −k y. Lagrange: V = k δ_st (−y) + k y²/2 + m₁ g y
    + m₂ g (y + L (1 − cos θ)), whose linear terms cancel. Linearised:

        M = diag(m₁ + m₂, m₂ L²),   K = diag(k, m₂ g L),   F = 0."""
    d = hanging
    m1, m2, k, L, g = (S(n) for n in ("m1", "m2", "k", "L", "g"))
    y = Q("y")
    assert d.agreement.holds, d.agreement.message
    spring = d.model.elements[0]
    assert sp.expand(spring.preload - (m1 + m2) * g) == 0 and not spring.given
    assert d.linear.M == sp.diag(m1 + m2, m2 * L ** 2)
    assert d.linear.K == sp.diag(k, m2 * g * L)
    assert d.linear.F == sp.zeros(2, 1)
    # The free-body route's spring force on the block: its static part with it, k (δ_st − y) up.
    (f,) = [f for f in d.fbd.forces["block"] if f.source == "k"]
    assert sp.expand(f.magnitude - ((m1 + m2) * g - k * y)) == 0 and list(f.direction) == [0, 1]
    # The static balance the page states: one coordinate, −k·P/k = −(m₁ + m₂) g.
    (balance,) = d.model.statics.balances
    assert balance.coordinate.name == "y" and d.model.statics.determined
    assert [(e.name, r) for e, r in balance.terms] == [("k", -1)]
    assert sp.expand(balance.rhs + (m1 + m2) * g) == 0
    # Nothing of the preload is left in V beyond the changes from equilibrium.
    V = d.lagrange.potential_energy
    assert sp.expand(sp.diff(V, y).subs({y: 0, Q("theta"): 0})) == 0


def test_the_horizontal_bar_held_by_a_spring_by_hand(bar):
    """By hand, the bar pinned at O, horizontal at equilibrium, θ counter-clockwise; the spring
    hangs from the ceiling at S, a distance a from the pin (its elongation −a sin θ). Moments
    about O at equilibrium: the spring carries its share of the weight,

        a k δ_st = m g L/2,   δ_st = m g L/(2 a k).

    (m L²/3) θ̈ = k (δ_st − a sin θ) a cos θ − m g (L/2) cos θ, whose static parts cancel at
    θ = 0, so M = m L²/3, K = k a² and ω² = 3 k a²/(m L²)."""
    d = bar
    m, L, a, k, g = (S(n) for n in ("m", "L", "a", "k", "g"))
    θ, θdd = Q("theta"), Q("theta_ddot")
    assert d.agreement.holds, d.agreement.message
    spring = d.model.elements[0]
    assert sp.simplify(spring.preload - m * g * L / (2 * a)) == 0
    assert d.linear.M == sp.Matrix([[m * L ** 2 / 3]])
    assert sp.expand(d.linear.K[0] - k * a ** 2) == 0
    row = next(b for b in d.fbd.balances if b.axis == "M")
    assert row.about == "O"
    hand = (m * L ** 2 / 3 * θdd - (m * g * L / (2 * a) - k * a * sp.sin(θ)) * a * sp.cos(θ)
            + m * g * L / 2 * sp.cos(θ))
    assert sp.simplify(row.residual - hand) == 0
    ω = derived(BAR).linear.natural_frequencies({"m": 3, "L": 1.2, "a": 0.9, "k": 2000, "g": 9.81})
    assert np.isclose(ω[0], np.sqrt(3 * 2000 * 0.9 ** 2 / (3 * 1.2 ** 2)), rtol=1e-12)


@pytest.mark.parametrize("path", [HANGING, BAR], ids=lambda p: p.stem)
def test_both_routes_agree_with_sympy_mechanics_linear_spring(path):
    """The real spring (true length, natural length ℓ − P/k) is in equilibrium at q = 0 with the
    engine's preload, and its linearised M and K are the engine's, by both routes."""
    d = mdof.derive(path)
    assert d.agreement.holds
    f0, M, K = mechanics_linearised(d.model)
    assert f0 == sp.zeros(*f0.shape)
    assert same(M, d.linear.M) and same(K, d.linear.K)
    # The free-body rows may be combinations of Lagrange's (a bob's divided by L): the same
    # accelerations, M⁻¹ K.
    assert same(M.inv() * K, d.linear_fbd.M.inv() * d.linear_fbd.K)
    assert same(stiffness_influence(d.model), d.linear.K)


BOB = """
parameters: {m: {}, k: {}, l: {}, g: {}}
coordinates: {x: {}, y: {}}
gravity: g
bodies: {bob: {mass: m, position: [x, y], shape: {type: bob}}}
points: {C: {at: [0, l]}}
springs: {k: {between: [C, bob], stiffness: k}}
"""

LEANING = """
parameters: {m: {}, L: {}, k: {}, g: {}, h: {}}
coordinates: {theta: {}}
gravity: g
bodies: {bar: {mass: m, rod: {length: L, pin: O, angle: pi/2 + theta}}}
points: {O: {at: [0, 0]}, T: {body: bar, along: L}, C: {at: [0, h]}}
springs: {k: {between: [C, T], stiffness: k}}
"""


def test_a_bob_hung_from_a_preloaded_spring_is_a_pendulum():
    """A bob free in the plane (x, y) on a spring of length l at equilibrium, hung from C: the
    spring carries the weight, P = m g, and as the bob moves sideways its line turns by x/l, so
    the preload's sideways component P x/l restores it: K = diag(m g/l, k), the pendulum of
    length l and the spring's bounce. Without the second-order part of the length K_xx would be 0."""
    d = mdof.derive(model_from_text(BOB, "bob.yaml"))
    m, k, l, g = (S(n) for n in ("m", "k", "l", "g"))
    assert d.agreement.holds, d.agreement.message
    assert d.model.elements[0].preload == m * g and d.model.elements[0].turning(d.model)
    assert d.linear.K == sp.diag(m * g / l, k)
    f0, M, K = mechanics_linearised(d.model)
    assert f0 == sp.zeros(2, 1) and same(K, d.linear.K) and same(M, d.linear.M)
    assert same(stiffness_influence(d.model), d.linear.K)


@pytest.fixture(scope="module")
def leaning():
    """The leaning bar, derived once for its two tests (conftest groups them on one worker): the
    test of its moment read a free-body route of its own, another second of CPU."""
    return mdof.derive(model_from_text(LEANING, "leaning.yaml"))


def test_a_bar_whose_spring_leans_gets_the_preloads_stiffness(leaning):
    """The bar of length L pinned at O, horizontal, its tip T tied to C = (0, h) above the pin:
    ℓ² = L² + h² − 2 L h sin θ, so ℓ ≈ ℓ₀ − (L h/ℓ₀) θ − (L² h²/(2 ℓ₀³)) θ². Equilibrium:
    P L h/ℓ₀ = m g L/2, P = m g ℓ₀/(2 h); K = k (L h/ℓ₀)² − P L² h²/ℓ₀³ = (L h/ℓ₀)² (k − m g/(2 h))."""
    d = leaning
    m, L, k, g, h = (S(n) for n in ("m", "L", "k", "g", "h"))
    ℓ0 = sp.sqrt(L ** 2 + h ** 2)
    assert d.agreement.holds
    assert vanishes(d.model.elements[0].preload - m * g * ℓ0 / (2 * h))
    assert vanishes(d.linear.K[0] - (L * h / ℓ0) ** 2 * (k - m * g / (2 * h)))
    f0, M, K = mechanics_linearised(d.model)
    assert f0 == sp.zeros(1, 1) and same(K, d.linear.K)


def test_the_leaning_bars_spring_moment_is_its_force_times_its_arm(leaning):
    """The leaning bar's spring force holds its second-order elongation over powers of ℓ₀ (its
    moment about the pin has 66 terms expanded): the moment is the force's magnitude times its
    arm, the arm tidied, in the arm's angles θ and 2θ (trigsimp of the whole product wrote sin 3θ,
    sin 4θ and took seconds), and it is the moment (r_T − r_O) × F at every point tried."""
    from mdof.model import cross

    fbd = leaning.fbd
    moment = next(b for b in fbd.balances if b.axis == "M")
    f, c = next((f, c) for f, c in moment.terms if f.kind == "spring")
    assert len(sp.Add.make_args(c)) > 24
    assert c == sp.expand(f.magnitude * moment.arm(f))
    assert {a.args[0] for a in c.atoms(sp.sin, sp.cos)} <= {Q("theta"), 2 * Q("theta")}
    raw = cross(f.position - moment.centre, f.vector)
    for θ in (0.3, -1.1, 2.0):
        point = {Q("theta"): θ, S("m"): 1.3, S("L"): 0.7, S("k"): 2.1, S("g"): 9.8, S("h"): 0.4}
        assert abs(float((c - raw).xreplace(point))) < 1e-9 * (1 + abs(float(raw.xreplace(point))))


def refused(path, read, words: str) -> str:
    """The message of the ModelError ``read(path)`` raises; ``mdof derive`` refuses the same file
    with exit 2 and one line holding ``words``."""
    with pytest.raises(ModelError) as err:
        read(path)
    r = run_cli("derive", path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and words in r.stderr
    return str(err.value)


def test_a_preload_given_off_by_a_factor_two_fails_the_equilibrium_check(tmp_path):
    """The hanging block's spring written with preload: 2 (m1 + m2) g: q = 0 is no longer an
    equilibrium, said in one line naming the coordinate and the preload given; exit 2."""
    text = HANGING.read_text(encoding="utf-8").replace("{between: [C, block], stiffness: k}",
                                                         "{between: [C, block], stiffness: k, preload: 2*(m1 + m2)*g}")
    assert "preload: 2*(m1 + m2)*g" in text
    path = tmp_path / "wrong.yaml"
    path.write_text(text, encoding="utf-8")
    message = refused(path, mdof.derive, "preloads given")
    assert message.startswith(f"{path}: coordinates.y: q = 0 is not an equilibrium"), message
    assert "the preloads given, k: g*(2*m1 + 2*m2), do not balance the weights" in message
    # The right one, written, derives to the same equations as the one found.
    path.write_text(text.replace("2*(m1 + m2)*g", "(m1 + m2)*g"), encoding="utf-8")
    d = mdof.derive(path)
    assert d.model.elements[0].given and d.linear.K == derived(HANGING).linear.K


TWO = """
parameters: {m: {}, k1: {}, k2: {}, l: {}, g: {}}
coordinates: {x: {}, y: {}}
gravity: g
bodies: {bob: {mass: m, position: [x, y], shape: {type: bob}}}
points: {C: {at: [0, l]}, D: {at: [0, -l]}}
springs:
  k1: {between: [C, bob], stiffness: k1}
  k2: {between: [D, bob], stiffness: k2}
"""


def test_a_bob_between_two_springs_is_statically_indeterminate_and_refused_naming_them(tmp_path):
    """A bob between a spring above and one below: one balance, P₁ − P₂ = m g, two preloads, and
    the sideways stiffness (P₁ + P₂)/l depends on the split: refused in one line naming the file,
    the first spring's entry and the field preload, and both springs; exit 2. With P₁ = m g
    written, P₂ = 0 follows and K_xx = m g/l."""
    path = tmp_path / "two.yaml"
    path.write_text(TWO, encoding="utf-8")
    message = refused(path, mdof.load_model, "statically indeterminate")
    assert message.startswith(f"{path}: springs.k1: field 'preload': statically indeterminate"), message
    assert "k1, k2" in message and "\n" not in message
    d = mdof.derive(model_from_text(TWO.replace("stiffness: k1}", "stiffness: k1, preload: m*g}"), "two.yaml"))
    m, k1, k2, l, g = (S(n) for n in ("m", "k1", "k2", "l", "g"))
    assert d.agreement.holds
    assert [e.preload for e in d.model.elements] == [m * g, 0]
    assert d.linear.K == sp.diag(m * g / l, k1 + k2)


def test_a_block_on_two_parallel_springs_derives_without_asking():
    """Two vertical springs side by side carry one guided block: P₁ + P₂ = m g leaves the split
    free, but neither line turns, so K = k₁ + k₂ whatever it is: derived, the page told that
    the balance does not determine each one."""
    text = """
parameters: {m: {}, k1: {}, k2: {}, g: {}}
coordinates: {y: {}}
gravity: g
bodies: {block: {mass: m, block: {coordinate: y, axis: [0, 1]}}}
points: {C: {at: [-0.3, 2]}, D: {at: [0.3, 2]}, A: {body: block, at: [-0.3, 0]}, B: {body: block, at: [0.3, 0]}}
springs:
  k1: {between: [C, A], stiffness: k1}
  k2: {between: [D, B], stiffness: k2}
"""
    d = mdof.derive(model_from_text(text, "parallel.yaml"))
    m, k1, k2, g = (S(n) for n in ("m", "k1", "k2", "g"))
    assert d.agreement.holds and not d.model.statics.determined
    assert sp.expand(sum(e.preload for e in d.model.elements) - m * g) == 0
    assert d.linear.K == sp.Matrix([[k1 + k2]])


def test_a_vertical_chain_of_blocks_on_springs_has_its_preloads_cancel_the_weights():
    """Two blocks hung in a chain, y up: k₁ carries both (P₁ = (m₁ + m₂) g), k₂ the lower one
    (P₂ = m₂ g); the static parts cancel the weights exactly, K = [[k₁ + k₂, −k₂], [−k₂, k₂]]."""
    text = """
parameters: {m1: {}, m2: {}, k1: {}, k2: {}, g: {}}
coordinates: {y1: {}, y2: {}}
gravity: g
bodies:
  b1: {mass: m1, block: {coordinate: y1, axis: [0, 1], at: [0, 0]}}
  b2: {mass: m2, block: {coordinate: y2, axis: [0, 1], at: [0, -2]}}
points: {C: {at: [0, 2]}}
springs:
  k1: {between: [C, b1], stiffness: k1}
  k2: {between: [b1, b2], stiffness: k2}
"""
    d = mdof.derive(model_from_text(text, "chain.yaml"))
    m1, m2, k1, k2, g = (S(n) for n in ("m1", "m2", "k1", "k2", "g"))
    assert d.agreement.holds and d.model.statics.determined
    assert [sp.expand(e.preload) for e in d.model.elements] == [sp.expand((m1 + m2) * g), m2 * g]
    assert d.linear.K == sp.Matrix([[k1 + k2, -k2], [-k2, k2]]) and d.linear.F == sp.zeros(2, 1)


@pytest.mark.parametrize("entry, message", [
    ("{between: [C, bob], stiffness: k, preload: x}", "an expression of the parameters only (it holds x)"),
    ("{between: [C, bob], stiffness: k, preload: q}", "unknown symbol 'q'"),
], ids=["a coordinate", "unknown"])
def test_a_preload_is_an_expression_of_the_parameters(entry, message):
    with pytest.raises(ModelError) as err:
        model_from_text(BOB.replace("{between: [C, bob], stiffness: k}", entry), "p.yaml")
    assert str(err.value).startswith("p.yaml: springs.k: field 'preload': ") and message in str(err.value)


def test_a_damper_takes_no_preload():
    text = BOB + "dampers: {c: {between: [C, bob], coefficient: k, preload: m}}\n"
    with pytest.raises(ModelError, match=r"dampers.c: .*unknown key 'preload'"):
        model_from_text(text, "p.yaml")


def test_the_page_states_the_static_balance_and_the_deflection(hanging, bar, monkeypatch):
    """The free-body page opens with the static equilibrium as a student writes it: k δ_st =
    g (m₁ + m₂), δ_st = g (m₁ + m₂)/k; k a δ_st = m g L/2 for the bar; in both
    languages, and the force table writes the spring's force k (δ_st − y)."""
    from mdof.report import narration as R

    for d, balance, deflection in (
            (hanging, r"y:\quad & k \delta_{\mathrm{st}} = g \left(m_1 + m_2\right)",
             r"\delta_{\mathrm{st}} &= \frac{g \left(m_1 + m_2\right)}{k}"),
            (bar, r"\theta:\quad & k a \delta_{\mathrm{st}} = \frac{1}{2} m g L", r"\delta_{\mathrm{st}} &= \frac{m g L}{2 k a}")):
        shown = []
        monkeypatch.setattr(R, "say", lambda **kw: shown.append(kw))
        monkeypatch.setattr(R, "md", lambda text: shown.append(text))
        R.statics_step(d)
        texts = [s for s in shown if isinstance(s, dict)]
        formulas = [s for s in shown if isinstance(s, str)]
        assert "Equilibrio estático" in texts[0]["es"] and "Static equilibrium" in texts[0]["en"]
        assert any(balance in f for f in formulas), formulas
        assert any(deflection in f for f in formulas), formulas
        assert "cancela los pesos" in texts[-1]["es"] and "cancels the weights" in texts[-1]["en"]
    f = next(f for f in hanging.fbd.forces["block"] if f.source == "k")
    assert R.term(hanging, f, f.magnitude) == (False, r"k \left(\delta_{\mathrm{st}} - y\right)")


def test_a_system_without_weights_to_carry_states_no_static_step():
    d = derived(FIXTURES / "block_pendulum.yaml")
    assert d.model.statics is None and all(e.preload == 0 for e in d.model.elements)


def test_a_bar_held_horizontal_by_a_torsional_spring_at_its_pin():
    """A twist carries a weight too: the bar pinned at O, horizontal, its torsional spring k_t
    holding it up. Its static moment on the bar, −P = m g L/2 counter-clockwise (P = −m g L/2 in
    the twist's sense), cancels the weight's moment; K = k_t, M = m L²/3; mechanics'
    TorqueActuator with the same static moment is in equilibrium and agrees."""
    text = """
parameters: {m: {}, L: {}, kt: {}, g: {}}
coordinates: {theta: {}}
gravity: g
bodies: {bar: {mass: m, rod: {length: L, pin: O, angle: pi/2 + theta}}}
points: {O: {at: [0, 0]}}
springs: {kt: {twist: [ground, bar], stiffness: kt}}
"""
    d = mdof.derive(model_from_text(text, "twist.yaml"))
    m, L, kt, g = (S(n) for n in ("m", "L", "kt", "g"))
    assert d.agreement.holds
    assert d.model.elements[0].preload == -m * g * L / 2
    assert d.linear.K == sp.Matrix([[kt]]) and d.linear.M == sp.Matrix([[m * L ** 2 / 3]])
    f0, M, K = mechanics_linearised(d.model)
    assert f0 == sp.zeros(1, 1) and same(K, d.linear.K)
