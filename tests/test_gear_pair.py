"""A gear pair on elastic shafts (issue #18, 2): ``tests/fixtures/systems/gear_pair.yaml``.

Two gears (J₁, r₁ and J₂, r₂), each pinned at its centre on a shaft of torsional stiffness k₁,
k₂ (each shaft a torsional spring from the ground to its gear, −k φ on it), a torque τ(t) on gear 1, the
coordinate θ the angle of gear 1 and gear 2 turning by φ₂ = −(r₁/r₂) θ. By hand (e.g. Rao,
*Mechanical Vibrations*, the equivalent shaft of a geared system; Thomson, §geared systems),
with F the tangential mesh force at the pitch point, taken on gear 1 against its positive turn:

    gear 1, moments about O₁:  J₁ θ̈ = τ − k₁ θ − r₁ F
    gear 2, moments about O₂:  J₂ φ̈₂ = −k₂ φ₂ − r₂ F   ⇒   F = (r₁/r₂²) (J₂ θ̈ + k₂ θ)

and putting F into gear 1's balance: (J₁ + J₂ (r₁/r₂)²) θ̈ + (k₁ + k₂ (r₁/r₂)²) θ = τ, the
equivalent inertia and stiffness referred to shaft 1."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import mdof
from mdof import cli, draw, i18n
from mdof.model import ModelError, model_from_text, t
from mdof.numeric import evaluate, numeric_points
from conftest import derived
from mechanics_route import lagranges_method

FIXTURE = Path(__file__).parent / "fixtures" / "systems" / "gear_pair.yaml"
TEXT = FIXTURE.read_text(encoding="utf-8")


def S(name):
    return sp.Symbol(name, positive=True)


def Q(name):
    return sp.Symbol(name, real=True)


J1, J2, r1, r2, k1, k2 = (S(n) for n in ("J1", "J2", "r1", "r2", "k1", "k2"))
θ, θdd = Q("th"), Q("th_ddot")
τ = sp.Function("tau", real=True)(t)
ρ = r1 / r2
J_EQ, K_EQ = J1 + J2 * ρ ** 2, k1 + k2 * ρ ** 2  # the hand derivation above


@pytest.fixture(scope="module")
def d():
    return derived(FIXTURE)  # the process's (tests/conftest.py): read only


def same(a, b) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


def test_gear_pair_is_one_shaft_of_equivalent_inertia_and_stiffness(d):
    """Both routes give J_eq θ̈ + k_eq θ = τ (the free-body route a multiple of it: its row is
    gear 2's balance with F put in), and they agree."""
    assert d.agreement.holds, d.agreement.message
    lin = d.linear
    assert same(lin.M[0, 0], J_EQ) and same(lin.K[0, 0], K_EQ) and lin.C == sp.zeros(1, 1)
    assert same(lin.F[0], τ)
    fbd = d.linear_fbd
    scale = fbd.F[0] / τ
    assert scale.free_symbols <= {r1, r2} and fbd.C == sp.zeros(1, 1)
    assert same(fbd.M[0, 0], scale * J_EQ) and same(fbd.K[0, 0], scale * K_EQ)
    # the exact (not only the linearised) equations: the system is linear
    assert same(d.lagrange.rows[0], J_EQ * θdd + K_EQ * θ - τ)


def test_gear_pair_natural_frequency_is_the_equivalent_shafts(d):
    """ω² = k_eq / J_eq in closed form (the characteristic polynomial is a fraction: J₂ r₁²/r₂²),
    and at the analysis' values ω = √(700/0.04) rad/s."""
    ω2, = d.linear.symbolic_frequencies()
    assert same(ω2, K_EQ / J_EQ)
    values = {"J1": 0.02, "J2": 0.08, "r1": 0.1, "r2": 0.2, "k1": 400, "k2": 1200, "m1": 4, "m2": 8}
    ω, _ = d.linear.modes(values)
    assert np.isclose(ω[0], np.sqrt((400 + 1200 * 0.25) / (0.02 + 0.08 * 0.25)))


def test_gear_pair_matches_sympy_mechanics(d):
    """sympy.physics.mechanics.LagrangesMethod on the same bodies and moments: the same θ̈."""
    M, f = lagranges_method(d.model)
    assert same(f[0] / M[0, 0], (τ - K_EQ * θ) / J_EQ)
    for p in numeric_points(d.model, 2):
        a = evaluate(f[0], p) / evaluate(M[0, 0], p)
        b = evaluate(d.lagrange.forcing[0], p) / evaluate(d.lagrange.mass_matrix[0, 0], p)
        assert np.isclose(a, b, rtol=1e-10, atol=1e-12)


def test_gear_pair_mesh_force_is_the_hand_result_and_an_action_reaction_pair(d):
    """The mesh force the free-body route eliminates is, on the motion, F = (r₁/r₂²)(J₂ θ̈ + k₂ θ)
    from gear 2's balance; it acts at the pitch point P = (r₁, 0) along the common tangent,
    −F ŷ on gear 1 and +F ŷ on gear 2; the pins carry it (O₁_y = F, O₂_y = −F) and no more."""
    R = {str(s): v for s, v in d.fbd.reactions.items()}
    motion = {θdd: (τ - K_EQ * θ) / J_EQ}
    F_hand = r1 / r2 ** 2 * (J2 * θdd + k2 * θ)
    assert same(R["F_P"].subs(motion), F_hand.subs(motion))
    assert same(R["O1_y"].subs(motion), F_hand.subs(motion)) and same(R["O2_y"] + R["F_P"], 0)
    assert R["O1_x"] == 0 and R["O2_x"] == 0
    pair = [f for forces in d.fbd.forces.values() for f in forces if f.source == "P"]
    assert sorted(f.body for f in pair) == ["gear1", "gear2"]
    on = {f.body: f for f in pair}
    assert on["gear1"].magnitude == on["gear2"].magnitude == Q("F_P")
    assert on["gear1"].direction == -on["gear2"].direction == sp.Matrix([0, -1])
    assert on["gear1"].position == on["gear2"].position == sp.Matrix([r1, 0])
    # its moments in the balances: −r₁ F about O₁, −r₂ F about O₂
    for bal in d.fbd.balances:
        if bal.axis == "M":
            arm = {"gear1": r1, "gear2": r2}[bal.body]
            assert [c for f, c in bal.terms if f.source == "P"] == [-arm * Q("F_P")]


# -- what the joint refuses, and says why ----------------------------------------------------------

def gear_pair(old: str, new: str):
    assert old in TEXT
    return model_from_text(TEXT.replace(old, new), "gear_pair.yaml")


@pytest.mark.parametrize("angle, expected", [
    ("r1/r2*th", "-r1*th/r2"), ("-r2/r1*th", "-r1*th/r2"), ("-th", "-r1*th/r2"), ("r1/r2*th + 1", "-r1*th/r2 + 1")],
    ids=["same sense", "inverse ratio", "equal angles", "same sense from a turned rest"])
def test_gear_pair_whose_pitch_circles_slip_is_refused(angle, expected):
    """Gear 2 must turn the other way by r₁/r₂ of gear 1's angle: any other angle makes the
    pitch circles slip at P; the message names the joint's field and the angle gear 2 needs
    (the same rest angle as written)."""
    with pytest.raises(ModelError) as info:
        gear_pair("angle: -r1/r2*th,", f"angle: {angle},")
    message = str(info.value)
    assert message.startswith("gear_pair.yaml: joints.P: field 'radii': the pitch circles of 'gear1' and "
                              "'gear2' slip on each other")
    assert f"the angle of 'gear2' must be {expected} (bodies.gear2.angle)" in message and "\n" not in message


@pytest.mark.parametrize("old, new, field, message", [
    ("radii: [r1, r2]", "radii: [r1, 2*r2]", "radii", "do not touch: their centres are r1 + r2 apart, the radii add up to r1 + 2*r2"),
    ("radii: [r1, r2]", "radii: [r1, -r2]", "radii", "the pitch radius must be positive"),
    ("radii: [r1, r2]", "radii: [r1, r2*th]", "radii", "must be a constant"),
    ("radii: [r1, r2]", "radii: [r1]", "radii", "needs the two pitch radii"),
    ("bodies: [gear1, gear2]", "bodies: [gear1, wheel]", "bodies", "unknown body 'wheel'"),
    ("bodies: [gear1, gear2]", "bodies: [gear1, gear1]", "bodies", "not with itself"),
    ("bodies: [gear1, gear2]", "bodies: gear1", "bodies", "needs its two bodies"),
])
def test_gear_pair_entry_names_what_is_wrong(old, new, field, message):
    with pytest.raises(ModelError) as info:
        gear_pair(old, new)
    assert str(info.value).startswith(f"gear_pair.yaml: joints.P: field '{field}': ")
    assert message in str(info.value), str(info.value)


def test_a_gear_must_be_a_rotating_body():
    text = TEXT.replace("gear2: {mass: m2, inertia: J2, position: [r1 + r2, 0], angle: -r1/r2*th,",
                        "gear2: {mass: m2, position: [r1 + r2, 0],")
    text = text.replace("  shaft2: {twist: [ground, gear2], stiffness: k2}    # −k2·(−r1/r2·θ) on gear2\n", "")
    text = text.replace("  O2: {type: pin, body: gear2, at: O2}\n", "")
    assert text.count("gear2") == TEXT.count("gear2") - 3
    with pytest.raises(ModelError, match=r"joints.P: field 'bodies': 'gear2' must be a rigid body"):
        model_from_text(text, "gear_pair.yaml")


def test_cli_refuses_a_slipping_gear_pair_in_one_line(tmp_path, capsys):
    bad = tmp_path / "gear_pair.yaml"
    bad.write_text(TEXT.replace("angle: -r1/r2*th,", "angle: r1/r2*th,"), encoding="utf-8")
    assert cli.main(["derive", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "joints.P: field 'radii'" in err and "Traceback" not in err
    assert cli.main(["derive", str(FIXTURE), "--json"]) == 0


# -- drawn, and told -------------------------------------------------------------------------------

def _arrows(ax, gid):
    return [a.mdof_ends for a in ax.patches if a.get_gid() == gid and hasattr(a, "mdof_ends")]


@pytest.mark.parametrize("lang", i18n.LANGUAGES)
def test_gear_pair_is_drawn_as_pitch_circles_touching_with_the_mesh_force_pair(d, lang):
    """The schematic draws the two pitch circles (radii r₁, r₂ about the centres) touching at P;
    each free-body diagram has the mesh force at P, along the tangent, opposite on the two."""
    from mdof.draw.frame import Frame, displaced

    ax = draw.plot_schematic(d.model, lang=lang)
    lines = [ln for ln in ax.get_lines() if ln.get_gid() == "joint:P"]
    frame = Frame(d.model)
    circles = [ln.get_xydata() for ln in lines if len(ln.get_xydata()) > 10]
    assert len(circles) == 2
    for pts, body, r in zip(circles, ("gear1", "gear2"), ("r1", "r2")):
        radius = np.hypot(*(pts - frame.pos(body)).T)
        assert np.allclose(radius, frame.num(S(r)))
    P = frame.vec(d.model.joints[-1].pitch_point(d.model))
    assert all(np.min(np.hypot(*(pts - P).T)) < 1e-9 for pts in circles)  # both pass through P
    fig = draw.plot_free_bodies(d.fbd, lang=lang)
    moved = Frame(d.model, displaced(d.model))
    P = moved.vec(d.model.joints[-1].pitch_point(d.model))
    senses = []
    for axis in fig.axes:
        (tail, head), = _arrows(axis, "force:P")
        assert min(np.hypot(*(tail - P)), np.hypot(*(head - P))) < 1e-9  # at the pitch point
        senses.append(np.sign((head - tail)[1]))
        assert abs((head - tail)[0]) < 1e-9  # along the common tangent (vertical here)
    assert senses == [-1, 1]  # down on gear 1, up on gear 2: action and reaction


def test_gear_pair_page_gives_the_equivalent_shaft_in_both_languages(d, monkeypatch):
    """The Lagrange page writes J_eq = M₁₁ and k_eq = K₁₁ with the gear ratio (read from the
    linear model, not typed), and a system without gears says nothing of it."""
    from mdof.report import narration as R

    shown = []
    monkeypatch.setattr(R, "say", lambda **kw: shown.append(kw))
    monkeypatch.setattr(R, "md", lambda text: shown.append(text))
    R.equivalent_shaft(d)
    words, formula = shown
    assert "Eje equivalente" in words["es"] and "Equivalent shaft" in words["en"]
    assert "engranaje 1" in words["es"] and "gear 2" in words["en"]
    assert r"J_{eq} &= M_{11} = J_1 + J_2 \left(\frac{r_1}{r_2}\right)^{2}" in formula
    assert r"k_{eq} &= K_{11} = k_1 + k_2 \left(\frac{r_1}{r_2}\right)^{2}" in formula
    assert R.referred_shaft(d)[:3] == ("gear1", "gear2", ρ)
    shown.clear()
    R.equivalent_shaft(mdof.derive(FIXTURE.with_name("rolling_disk.yaml")))
    assert shown == []


def test_gear_pair_referred_to_the_other_shaft(tmp_path):
    """With the coordinate the angle of gear 2 (gear 1 turning by −r₂/r₁ of it), the same pair is
    referred to shaft 2: J_eq = J₂ + J₁ (r₂/r₁)²."""
    from mdof.report import narration as R

    # only the angles change: each shaft's torsional spring follows its gear's angle
    text = TEXT.replace("angle: th,", "angle: -r2/r1*th,").replace("angle: -r1/r2*th,", "angle: th,")
    path = tmp_path / "gear_pair.yaml"
    path.write_text(text, encoding="utf-8")
    d2 = mdof.derive(path)
    assert d2.agreement.holds
    gear, other, ratio, J_eq, k_eq = R.referred_shaft(d2)
    assert (gear, other, ratio) == ("gear2", "gear1", r2 / r1)
    assert same(J_eq, J2 + J1 * (r2 / r1) ** 2) and same(k_eq, k2 + k1 * (r2 / r1) ** 2)
