"""Linear results on every shipped system: the mode shapes' normalisation (largest entry +1, sign
included) and the potential energy's zero (V = 0 at the equilibrium q = 0)."""
from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp


def values(model) -> dict[str, float]:
    """Distinct positive values for every parameter (1, 1.25, 1.5, …)."""
    return {p.name: 1 + 0.25 * i for i, p in enumerate(model.parameters)}


def test_every_mode_shape_has_largest_entry_plus_one(derivations, system):
    d = derivations[system]
    ω, Φ = d.linear.modes(values(d.model))
    M, _, K = d.linear.numeric(values(d.model))
    n = M.shape[0]
    assert Φ.shape == (n, n) and list(ω) == sorted(ω) and ω[0] > 0
    for j in range(n):
        φ = Φ[:, j]
        # The entry of largest size is +1, not −1: the sign is part of the normalisation.
        assert φ[int(np.argmax(np.abs(φ)))] == pytest.approx(1.0, abs=1e-12)
        assert np.max(φ) == pytest.approx(1.0, abs=1e-12) and np.min(φ) >= -1 - 1e-12
        # And it is still a mode: (K − ω² M) φ = 0.
        assert np.allclose((K - ω[j] ** 2 * M) @ φ, 0, atol=1e-9 * np.abs(K).max())


def test_three_mass_chain_modes_by_hand(derivations):
    """Sistema 1, m = 1, k = 100: with ω² = λ k/m, (K/k − λ I) φ = 0 and λ a root of
    λ³ − 8λ² + 16λ − 7 = 0. Row 3 gives φ2 = (2 − λ) φ3 and row 1 φ1 = 2 φ2 / (3 − λ); each
    shape is then scaled so that its largest entry is +1."""
    ω, Φ = derivations["sistema_1"].linear.modes({"m": 1, "k": 100})
    λ = sp.Symbol("λ")
    Kk = sp.Matrix([[3, -2, 0], [-2, 3, -1], [0, -1, 2]])
    # The hand computation starts from the derived matrices: K = k Kk and M = m I.
    k, m = sp.symbols("k m", positive=True)
    assert derivations["sistema_1"].linear.K == k * Kk and derivations["sistema_1"].linear.M == m * sp.eye(3)
    for j, r in enumerate(sorted(float(r) for r in sp.Poly(λ ** 3 - 8 * λ ** 2 + 16 * λ - 7).nroots())):
        # Row 3: −φ2 + (2 − λ) φ3 = 0; row 1: (3 − λ) φ1 − 2 φ2 = 0. Take φ3 = 1.
        φ3 = 1.0
        φ2 = (2 - r) * φ3
        φ1 = 2 * φ2 / (3 - r)
        v = np.array([φ1, φ2, φ3])
        v = v / v[np.argmax(np.abs(v))]
        assert np.allclose(np.array(Kk, dtype=float) @ v, r * v, atol=1e-9)  # a root and its shape
        assert ω[j] == pytest.approx((100 * r) ** 0.5, rel=1e-10)
        assert Φ[:, j] == pytest.approx(v, abs=1e-10)
    # The lowest mode moves all three blocks the same way; the highest is not all one sign.
    assert np.all(Φ[:, 0] > 0) and not np.all(Φ[:, 2] > 0)


def test_potential_energy_is_zero_at_rest(derivations, system):
    d = derivations[system]
    rest = {c.q: 0 for c in d.model.coordinates}
    rest.update({i.expr: 0 for i in d.model.inputs})
    V = d.lagrange.potential_energy
    assert sp.simplify(V.xreplace(rest)) == 0
    # The kinetic energy and the dissipation vanish with the rates.
    still = {c.qd: 0 for c in d.model.coordinates}
    assert sp.expand(d.lagrange.kinetic_energy.xreplace(still)) == 0
    assert sp.expand(d.lagrange.dissipation.xreplace(still)) == 0


# -- what the modal analysis refuses ---------------------------------------------------------------

INVERTED_PENDULUM = """
name: inverted_pendulum
parameters: {m: {}, L: {}, g: {}, k: {}}
coordinates: {theta: {}}
gravity: g
bodies:
  rod: {mass: m, rod: {length: L, pin: O, angle: theta + pi}}
points:
  O: {at: [0, 0]}
  tip: {body: rod, along: L}
  W: {at: [-1, L]}
springs:
  k1: {between: [W, tip], stiffness: k}
"""


@pytest.fixture(scope="module")
def inverted_pendulum(tmp_path_factory):
    """A uniform rod (m, L) pinned at its lower end O and pointing up (angle θ + π), held by a
    horizontal spring k at its tip; the model file and its derivation."""
    import mdof
    path = tmp_path_factory.mktemp("inverted") / "inverted_pendulum.yaml"
    path.write_text(INVERTED_PENDULUM)
    return path, mdof.derive(path)


def test_inverted_pendulum_on_a_stiff_spring_has_the_hand_frequency(inverted_pendulum):
    """The tip moves by −Lθ across the spring and G rises by (L/2)(cos θ − 1): V = ½kL²θ² +
    mg(L/2)(cos θ − 1) ≈ ½(kL² − mgL/2)θ², T = ½(mL²/3)θ̇², so ω² = 3(k/m − g/(2L)): stable only
    for k > mg/(2L)."""
    _, d = inverted_pendulum
    ω, Φ = d.linear.modes({"m": 1, "L": 1, "g": 9.81, "k": 6})
    assert ω[0] == pytest.approx((3 * (6 - 9.81 / 2)) ** 0.5, rel=1e-12) and Φ[0, 0] == 1


@pytest.mark.parametrize("k", [4, 0.5], ids=["spring a little too weak", "spring far too weak"])
def test_inverted_pendulum_on_a_weak_spring_is_refused_by_the_modes(inverted_pendulum, k):
    """With k < mg/(2L) = 4.905 the upright rod falls: K − ω²M has a negative ω², whose square
    root is no frequency; the modes say so instead of returning nan or 0."""
    from mdof.errors import ModelError
    path, d = inverted_pendulum
    with pytest.raises(ModelError) as info:
        d.linear.modes({"m": 1, "L": 1, "g": 9.81, "k": k})
    message = str(info.value)
    assert "\n" not in message and "unstable" in message and "--params" in message
    # The negative ω² itself (to the 4 digits shown), by hand.
    shown = float(re.search(r"ω² = (-[0-9.e+-]+)", message).group(1))
    assert shown == pytest.approx(3 * (k - 9.81 / 2), rel=1e-3)


def test_inverted_pendulum_on_a_weak_spring_exits_2_from_the_command_line(inverted_pendulum):
    from conftest import run_cli
    path, _ = inverted_pendulum
    good = run_cli("derive", path, "--json", "--params", "m=1,L=1,g=9.81,k=6")
    assert good.returncode == 0 and "natural_frequencies" in good.stdout
    bad = run_cli("derive", path, "--json", "--params", "m=1,L=1,g=9.81,k=4")
    assert bad.returncode == 2 and bad.stdout == ""
    lines = bad.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"mdof: {path}: --params: ") and "unstable" in lines[0]


def test_inverted_pendulum_on_a_weak_spring_in_its_analysis_names_the_files_values(inverted_pendulum, tmp_path):
    """On a results page the values come from the model file's ``analysis:``, not from the
    command line: the same refusal names ``analysis.values``, where a student changes them."""
    from mdof.errors import ModelError
    from mdof.report import chapter

    path, d = inverted_pendulum
    weak = tmp_path / "inverted_pendulum.yaml"
    weak.write_text(INVERTED_PENDULUM + "analysis: {values: {m: 1 kg, L: 1 m, g: 9.81 m/s^2, k: 4 N/m}, "
                                        "initial: {theta: 0.01}}\n")
    with pytest.raises(ModelError) as info:
        chapter.results_section(d, weak)
    message = str(info.value)
    assert message.startswith(f"{path}: analysis.values: ") and "unstable" in message and "--params" not in message


@pytest.mark.parametrize("name, value", [("m", 0), ("m", -1), ("k", -100), ("L", -0.5)])
def test_inverted_pendulum_zero_or_negative_parameter_is_refused_by_the_modes(inverted_pendulum, name, value):
    """A zero mass makes M singular (eigh fails), a negative one indefinite: the value is refused
    naming the parameter, before any eigenvalue is computed."""
    from mdof.errors import ModelError
    _, d = inverted_pendulum
    values = {"m": 1, "L": 1, "g": 9.81, "k": 100, name: value}
    with pytest.raises(ModelError, match=rf"--params: field '{name}': parameter {name} must be positive"):
        d.linear.modes(values)


@pytest.mark.parametrize("params, name", [("m=0,L=1,g=9.81,k=100", "m"), ("m=-1,L=1,g=9.81,k=100", "m"),
                                          ("m=1,L=1,g=9.81,k=-100", "k"), ("m=1,L=1,g=-9.81,k=100", "g")])
def test_inverted_pendulum_zero_or_negative_parameter_exits_2_from_the_command_line(inverted_pendulum, params, name):
    from conftest import run_cli
    path, _ = inverted_pendulum
    out = run_cli("derive", path, "--json", "--params", params)
    assert out.returncode == 2 and out.stdout == ""
    lines = out.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"mdof: {path}: --params: field '{name}': parameter {name} must be positive")


# -- the modal free response against the integration, for mass matrices that are not m·I ----------

TWO_MASS_CHAIN = """
name: two_mass_chain
parameters: [m1, m2, k1, k2]
coordinates: [x1, x2]
bodies:
  b1: {mass: m1, block: {coordinate: x1, at: [2, 0]}}
  b2: {mass: m2, block: {coordinate: x2, at: [4, 0]}}
points: {W: {at: [0, 0]}}
springs:
  s1: {between: [W, b1], stiffness: k1}
  s2: {between: [b1, b2], stiffness: k2}
"""

CART_WITH_A_ROD = """
name: cart_with_a_rod
parameters: [m1, m2, k, L, g]
coordinates: [x, theta]
gravity: g
bodies:
  cart: {mass: m1, block: {coordinate: x, at: [0, 0]}}
  rod: {mass: m2, rod: {length: L, pin: A, angle: theta}}
points:
  W: {at: [-3, 0]}
  A: {body: cart, at: [0, 0]}
springs:
  k1: {between: [W, cart], stiffness: k}
"""


@pytest.mark.parametrize("text, values, off_diagonal", [
    # M = diag(m1, m2) with m1 ≠ m2: the modes are M-orthogonal, not orthogonal.
    (TWO_MASS_CHAIN, {"m1": 1, "m2": 3, "k1": 400, "k2": 150}, False),
    # M = [[m1 + m2, m2 L/2], [m2 L/2, m2 L²/3]]: the rod's swing pushes the cart.
    (CART_WITH_A_ROD, {"m1": 2, "m2": 1, "k": 300, "L": 0.8, "g": 9.81}, True),
], ids=["two-mass chain m1 ≠ m2", "cart carrying a pinned rod"])
def test_modal_free_response_matches_the_integration_for_a_non_identity_mass_matrix(text, values, off_diagonal):
    """q(t) = Σ φ_r (a_r cos ω_r t + b_r/ω_r sin ω_r t) with a = Φᵀ M q0, b = Φᵀ M v0 needs the
    mass matrix in both projections: with M = I a slip that leaves it out goes unseen. The
    superposition and the integration of M q̈ + K q = 0 must give the same motion from a
    displacement and a velocity in both coordinates."""
    import mdof
    from mdof.linear import integrate_free_response, modal_free_response
    from mdof.model import model_from_text
    d = mdof.derive(model_from_text(text, source="free_response.yaml"))
    M, C, K = d.linear.numeric(values)
    assert (M[0, 1] != 0) == off_diagonal and not np.allclose(M, M[0, 0] * np.eye(2))
    q0, v0 = np.array([0.01, -0.02]), np.array([0.3, 0.1])
    time = np.linspace(0, 1.5, 301)
    modal = modal_free_response(M, K, q0, v0, time)
    ivp = integrate_free_response(M, np.zeros_like(C), K, q0, v0, time)
    assert modal[:, 0] == pytest.approx(q0, abs=1e-15)
    assert np.max(np.abs(modal - ivp)) <= 1e-7 * np.max(np.abs(ivp))
