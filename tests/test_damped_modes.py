"""Damped modes from the state-space form (issue #17, 5): each mode's damping ratio ζ and damped
natural frequency ω_d against hand formulas and numpy's eigenvalues, the free response of the
complex modes against the numerical integration and the closed form, and the results page's
check failing when the modal solution is wrong. The CLI's JSON of a damped fixture (issue #18, 4)
against numpy's state-space eigenvalues, and proportional damping recognised."""
from __future__ import annotations

import json

import numpy as np
import pytest
import sympy as sp

from conftest import ROOT, run_cli

from mdof.linear import (damped_free_response, damped_modes, modal_free_response, state_matrix)
from mdof.simulate import integrate_free_response

TIME = np.linspace(0, 2, 401)


def chain(m1=1.0, m2=1.0, k=100.0, c=2.0):
    """Two blocks: wall –k– block 1 –(k ∥ c)– block 2; the damper acts on the relative motion only
    (not proportional damping)."""
    M = np.diag([m1, m2])
    K = np.array([[2 * k, -k], [-k, k]])
    C = np.array([[c, -c], [-c, c]])
    return M, C, K


@pytest.mark.parametrize("m, k, c", [(2.0, 800.0, 8.0), (1.0, 100.0, 5.0), (3.0, 50.0, 20.0)])
def test_mass_spring_damper_by_hand(m, k, c):
    """m ẍ + c ẋ + k x = 0: ω = √(k/m), ζ = c/(2√(km)), ω_d = ω√(1 − ζ²)."""
    ω, ζ = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    modes = damped_modes([[m]], [[c]], [[k]])
    assert modes.ω[0] == pytest.approx(ω, rel=1e-12)
    assert modes.ζ[0] == pytest.approx(ζ, rel=1e-12)
    assert modes.ω_d[0] == pytest.approx(ω * np.sqrt(1 - ζ ** 2), rel=1e-12)
    assert modes.oscillates[0] and not modes.overdamped[0] and not modes.critical[0]
    # and the free response is the textbook one: x0 e^{−ζωt}(cos ω_d t + ζω/ω_d sin ω_d t)
    ωd = ω * np.sqrt(1 - ζ ** 2)
    x0 = 0.01
    hand = x0 * np.exp(-ζ * ω * TIME) * (np.cos(ωd * TIME) + ζ * ω / ωd * np.sin(ωd * TIME))
    assert damped_free_response([[m]], [[c]], [[k]], [x0], [0.0], TIME)[0] == pytest.approx(hand, abs=1e-13)


def test_overdamped_mass_spring_damper_is_said_so():
    """ζ = 1.5: two real eigenvalues λ = ω(−ζ ± √(ζ² − 1)); no ω_d, and not nan."""
    m, k = 1.0, 100.0
    c = 1.5 * 2 * np.sqrt(k * m)
    modes = damped_modes([[m]], [[c]], [[k]])
    assert modes.overdamped[0] and not modes.oscillates[0] and not modes.critical[0]
    assert modes.ζ[0] == pytest.approx(1.5, rel=1e-12) and modes.ω[0] == pytest.approx(10.0, rel=1e-12)
    assert modes.ω_d[0] == 0 and np.all(np.isfinite(modes.λ))
    roots = 10 * (-1.5 + np.array([1, -1]) * np.sqrt(1.5 ** 2 - 1))
    assert sorted(modes.λ[0].real) == pytest.approx(sorted(roots), rel=1e-12)
    x = damped_free_response([[m]], [[c]], [[k]], [0.01], [0.0], TIME)[0]
    assert np.all(x > 0)  # returns without crossing the equilibrium


def test_critically_damped_mass_spring_damper():
    """c = 2√(km): a double eigenvalue −ω with one eigenvector; ζ = 1 and the free response is
    x0 (1 + ωt) e^{−ωt}, which the eigenvectors alone cannot give."""
    m, k = 1.0, 100.0
    c = 2 * np.sqrt(k * m)
    modes = damped_modes([[m]], [[c]], [[k]])
    assert modes.critical[0] and not modes.overdamped[0] and not modes.oscillates[0]
    assert modes.ζ[0] == pytest.approx(1.0, abs=1e-9)
    x = damped_free_response([[m]], [[c]], [[k]], [0.01], [0.0], TIME)[0]
    assert x == pytest.approx(0.01 * (1 + 10 * TIME) * np.exp(-10 * TIME), abs=1e-12)


def test_two_block_chain_with_a_damper_between_against_numpy_eigenvalues():
    """Each mode's −ζω ± iω_d are two of numpy's eigenvalues of A, built here by hand, and the
    modes come in the order of the undamped frequencies (light damping: ω near the undamped)."""
    M, C, K = chain(m1=1.0, m2=2.0)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    assert state_matrix(M, C, K) == pytest.approx(A)
    λ = np.linalg.eigvals(A)
    modes = damped_modes(M, C, K)
    ours = np.concatenate([-modes.ζ * modes.ω + 1j * modes.ω_d, -modes.ζ * modes.ω - 1j * modes.ω_d])
    assert sorted(ours, key=lambda z: (z.imag, z.real)) == pytest.approx(sorted(λ, key=lambda z: (z.imag, z.real)),
                                                                       rel=1e-10)
    undamped = np.sqrt(np.sort(np.linalg.eigvals(Minv @ K).real))
    assert modes.ω == pytest.approx(undamped, rel=0.02)
    assert np.all(modes.oscillates) and np.all((0 < modes.ζ) & (modes.ζ < 0.2))


def test_proportional_damping_with_an_overdamped_mode_keeps_the_undamped_order():
    """C = αM + βK: the modes are the undamped ones, ζ_r = α/(2ω_r) + βω_r/2; with α = 30 the
    slow mode is overdamped and the fast one not, and each stays in its row."""
    M = np.diag([1.0, 2.0])
    K = np.array([[300.0, -100.0], [-100.0, 100.0]])
    ω = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    for α, β in ((30.0, 0.0), (0.0, 0.5), (3.0, 0.02)):
        modes = damped_modes(M, α * M + β * K, K)
        assert modes.ω == pytest.approx(ω, rel=1e-10)
        assert modes.ζ == pytest.approx(α / (2 * ω) + β * ω / 2, rel=1e-10)
        assert list(modes.overdamped) == list(α / (2 * ω) + β * ω / 2 > 1)


def test_damped_chain_free_response_matches_the_integration():
    """The complex-mode superposition and solve_ivp agree on the non-proportional chain, light and
    heavy (an overdamped mode), from a displacement and from a velocity; with C = 0 it is the
    undamped modal response (a non-identity mass matrix)."""
    for c in (2.0, 20.0):
        M, C, K = chain(m2=2.0, c=c)
        for q0, v0 in (([0.01, 0.0], [0.0, 0.0]), ([0.0, 0.0], [0.0, 0.3])):
            modal = damped_free_response(M, C, K, q0, v0, TIME)
            ivp = integrate_free_response(M, C, K, np.array(q0), np.array(v0), TIME)
            assert np.abs(modal - ivp).max() < 1e-9
    M, _, K = chain(m2=2.0)
    free = damped_free_response(M, np.zeros((2, 2)), K, [0.01, 0.0], [0.0, 0.0], TIME)
    assert free == pytest.approx(modal_free_response(M, K, [0.01, 0.0], [0.0, 0.0], TIME), abs=1e-12)


def test_a_wrong_sign_of_c_in_the_modal_solution_fails_the_results_check():
    """The results page's check (narration.check_free_response) compares the modal solution with
    the integration: the right one passes, the one with −C (growing, not decaying) stops the page
    with a message naming the system, the check and where they differ."""
    from mdof.report.checks import CheckFailed
    from mdof.report.narration import check_free_response

    M, C, K = chain(c=2.0)
    q0, v0 = np.array([0.01, 0.0]), np.zeros(2)
    ivp = integrate_free_response(M, C, K, q0, v0, TIME)
    good = damped_free_response(M, C, K, q0, v0, TIME)
    assert check_free_response("damped_chain", ["x1", "x2"], TIME, good, ivp, q0, damped=True) < 1e-9
    wrong = damped_free_response(M, -C, K, q0, v0, TIME)
    with pytest.raises(CheckFailed) as info:
        check_free_response("damped_chain", ["x1", "x2"], TIME, wrong, ivp, q0, damped=True)
    message = str(info.value)
    assert message.startswith("damped_chain: damped modal free response") and "numerical integration" in message
    assert "largest difference" in message and "t = " in message and ("x1" in message or "x2" in message)
    # and the undamped modal response, which the page used before, fails it too
    with pytest.raises(CheckFailed):
        check_free_response("damped_chain", ["x1", "x2"], TIME, modal_free_response(M, K, q0, v0, TIME), ivp, q0,
                            damped=True)


def test_two_free_blocks_joined_by_a_spring_and_a_damper():
    """No wall: a rigid-body motion (ω = 0, a double eigenvalue 0 with one eigenvector: q = a + b t)
    beside the relative mode, ω² = 2k/m and ζ = c/(2√(k m/2)), those of one block of
    mass m/2. The rigid motion has no damping ratio, and the free response (drifting) still
    matches the integration."""
    m, k, c = 1.0, 100.0, 2.0
    M = np.diag([m, m])
    K = np.array([[k, -k], [-k, k]])
    C = np.array([[c, -c], [-c, c]])
    modes = damped_modes(M, C, K)
    assert modes.ω == pytest.approx([0.0, np.sqrt(2 * k / m)], abs=1e-9)
    assert np.isnan(modes.ζ[0]) and not modes.oscillates[0] and not modes.overdamped[0]
    assert modes.ζ[1] == pytest.approx(c / (2 * np.sqrt(k * m / 2)), rel=1e-10)
    q0, v0 = np.array([0.01, 0.0]), np.array([0.0, 0.2])
    modal = damped_free_response(M, C, K, q0, v0, TIME)
    assert np.abs(modal - integrate_free_response(M, C, K, q0, v0, TIME)).max() < 1e-9
    assert modal.mean(axis=0) == pytest.approx(0.005 + 0.1 * TIME, abs=1e-12)  # the centre of mass drifts


# -- the CLI's JSON (issue #18, 4) ----------------------------------------------------------------

FIXTURES = ROOT / "tests" / "fixtures" / "systems"


def _strict_json(text: str) -> dict:
    """JSON as a strict reader takes it: NaN or Infinity (not JSON) fail."""
    def refuse(name):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def _numeric(data: dict, key: str, params: dict) -> np.ndarray:
    from mdof.cli import locals_for

    names = locals_for(data)
    sub = {names[k]: v for k, v in params.items()}
    return np.array([[float(sp.sympify(e, locals=names).subs(sub)) for e in row] for row in data[key]])


def _eigenvalues_from_json(data: dict) -> list[complex]:
    """The two eigenvalues of each mode the JSON describes, rebuilt from ζ and ω_d (an
    underdamped mode: |λ| = ω_d/√(1 − ζ²), λ = −ζ|λ| ± iω_d)."""
    out = []
    for ζ, ωd, kind in zip(data["damping_ratios"], data["damped_natural_frequencies"], data["mode_kinds"]):
        assert kind == "underdamped" and ωd is not None
        size = ωd / np.sqrt(1 - ζ ** 2)
        out += [complex(-ζ * size, ωd), complex(-ζ * size, -ωd)]
    return out


@pytest.mark.parametrize("params", [{"m": 1, "k": 100, "c": 2}, {"m": 2, "k": 300, "c": 5}])
def test_damped_chain_json_against_numpy_state_space_eigenvalues(params):
    """The damped chain's JSON (a damper between the blocks, not proportional): each mode's ζ and
    ω_d rebuild two of numpy's eigenvalues of A = [[0, I], [−M⁻¹K, −M⁻¹C]], A built here from
    the JSON's own matrices; the modes come in the order of natural_frequencies (light damping:
    each |λ| near its undamped ω), and the damping is said not proportional."""
    text = ",".join(f"{k}={v}" for k, v in params.items())
    r = run_cli("derive", FIXTURES / "damped_chain.yaml", "--json", "--params", text)
    assert r.returncode == 0, r.stderr
    data = _strict_json(r.stdout)
    M, C, K = (_numeric(data, key, params) for key in ("mass_matrix", "damping_matrix", "stiffness_matrix"))
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    λ = np.linalg.eigvals(A)
    ours = _eigenvalues_from_json(data)
    key = lambda z: (round(z.imag, 6), z.real)
    assert sorted(ours, key=key) == pytest.approx(sorted(λ, key=key), rel=1e-9)
    sizes = [abs(z) for z in ours[::2]]
    assert sizes == pytest.approx(data["natural_frequencies"], rel=0.05)
    assert len(data["damping_ratios"]) == len(data["natural_frequencies"]) == 2
    assert data["proportional_damping"] is False


def test_damped_chain_overdamped_mode_is_null_in_the_json_not_nan():
    """c = 20 at the fixture's values: the second mode is overdamped; its ω_d is null (strict JSON
    reads it), its kind says why, and its ζ is the one of its two real eigenvalues λ₁, λ₂ of numpy:
    λ₁ + λ₂ = −2ζω, λ₁λ₂ = ω²."""
    r = run_cli("derive", FIXTURES / "damped_chain.yaml", "--json", "--params", "m=1,k=100,c=20")
    data = _strict_json(r.stdout)
    assert data["mode_kinds"] == ["underdamped", "overdamped"]
    assert data["damped_natural_frequencies"][1] is None and data["damped_natural_frequencies"][0] > 0
    λ = np.linalg.eigvals(state_matrix(np.eye(2), [[20, -20], [-20, 20]], [[200, -100], [-100, 100]]))
    real = np.sort(λ[np.abs(λ.imag) < 1e-9].real)
    assert len(real) == 2
    ω = np.sqrt(real[0] * real[1])
    assert data["damping_ratios"][1] == pytest.approx(-(real[0] + real[1]) / (2 * ω), rel=1e-9)


def test_support_motion_without_its_damper_value_gives_the_undamped_modes_only():
    """--params without c: the undamped results as before, and the note names what to give."""
    data = _strict_json(run_cli("derive", FIXTURES / "support_motion.yaml", "--json", "--params", "m=1,k=100").stdout)
    assert data["natural_frequencies"] == pytest.approx([10.0])
    assert not {"damping_ratios", "damped_natural_frequencies", "mode_kinds", "proportional_damping"} & set(data)
    assert "give c" in data["modes_note"]


PROPORTIONAL_CHAIN = """\
name: proportional_chain
title: {es: "Cadena con amortiguamiento proporcional", en: "Chain with proportional damping"}
parameters: {m: {latex: m}, k: {latex: k}, alpha: {latex: \\alpha}, beta: {latex: \\beta}}
coordinates: {x1: {latex: x_1}, x2: {latex: x_2}}
bodies:
  b1: {mass: m, block: {coordinate: x1, at: [2, 0]}}
  b2: {mass: 2*m, block: {coordinate: x2, at: [4, 0]}}
points: {W: {at: [0, 0]}, E: {at: [6, 0]}}
springs:
  k1: {between: [W, b1], stiffness: 3*k}
  k2: {between: [b1, b2], stiffness: k}
dampers:                      # C = alpha M + beta K
  c1: {between: [W, b1], coefficient: alpha*m + 3*beta*k}
  c2: {between: [b1, b2], coefficient: beta*k}
  c3: {between: [b2, E], coefficient: 2*alpha*m}
"""


@pytest.mark.parametrize("alpha, beta", [(3.0, 0.02), (30.0, 0.0), (0.0, 0.5)])
def test_proportional_chain_is_recognised_and_its_modal_zeta_is_the_state_space_one(tmp_path, alpha, beta):
    """A chain whose dampers make C = αM + βK: the JSON says proportional_damping, and
    ζᵢ = (ΦᵀCΦ)ᵢᵢ/(2ωᵢ) with Φ mass-normalised (numpy here, from the JSON's matrices) equals the
    state-space ζ of the JSON, and α/(2ωᵢ) + βωᵢ/2; with α = 30 the slow mode is overdamped."""
    path = tmp_path / "proportional_chain.yaml"
    path.write_text(PROPORTIONAL_CHAIN, encoding="utf-8")
    params = {"m": 1.0, "k": 100.0, "alpha": alpha, "beta": beta}
    text = ",".join(f"{k}={v:g}" for k, v in params.items())
    r = run_cli("derive", path, "--json", "--params", text)
    assert r.returncode == 0, r.stderr
    data = _strict_json(r.stdout)
    M, C, K = (_numeric(data, key, params) for key in ("mass_matrix", "damping_matrix", "stiffness_matrix"))
    assert C == pytest.approx(alpha * M + beta * K)
    assert data["proportional_damping"] is True
    λ, V = np.linalg.eig(np.linalg.solve(M, K))
    order = np.argsort(λ.real)
    ω, V = np.sqrt(λ.real[order]), V.real[:, order]
    Φ = V / np.sqrt(np.diag(V.T @ M @ V))              # Φᵀ M Φ = I
    D = Φ.T @ C @ Φ
    assert np.abs(D - np.diag(np.diag(D))).max() < 1e-9 * np.abs(D).max()
    ζ = np.diag(D) / (2 * ω)
    assert data["natural_frequencies"] == pytest.approx(ω, rel=1e-10)
    assert data["damping_ratios"] == pytest.approx(ζ, rel=1e-9)
    assert data["damping_ratios"] == pytest.approx(alpha / (2 * ω) + beta * ω / 2, rel=1e-9)
    assert data["mode_kinds"] == ["overdamped" if z > 1 else "underdamped" for z in ζ]


def test_proportional_damping_with_equal_frequencies_is_recognised():
    """Two equal uncoupled blocks (ω₁ = ω₂) and C = βK + a coupling C can still diagonalise: any
    basis of the plane is a set of modes, and the one that diagonalises C is taken; a C that no
    basis of modes diagonalises is not proportional."""
    from mdof.linear import modal_damping_ratios, proportional_damping

    M, K = np.eye(2), 100 * np.eye(2)
    C = np.array([[3.0, -1.0], [-1.0, 3.0]])       # commutes with K = 100 I: proportional
    assert proportional_damping(M, C, K)
    modes = damped_modes(M, C, K)
    assert sorted(modal_damping_ratios(M, C, K)) == pytest.approx(sorted(modes.ζ), rel=1e-9)
    assert not proportional_damping(np.diag([1.0, 2.0]), C, np.diag([100.0, 300.0]))
