"""Linear results on every shipped system: the mode shapes' normalisation (largest entry +1, sign
included) and the potential energy's zero (V = 0 at the equilibrium q = 0)."""
from __future__ import annotations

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
    for j, r in enumerate(sorted(float(r) for r in sp.Poly(λ ** 3 - 8 * λ ** 2 + 16 * λ - 7).nroots())):
        # Row 3: −φ2 + (2 − λ) φ3 = 0; row 1: (3 − λ) φ1 − 2 φ2 = 0. Take φ3 = 1.
        φ3 = 1.0
        φ2 = (2 - r) * φ3
        φ1 = 2 * φ2 / (3 - r)
        v = np.array([φ1, φ2, φ3])
        v = v / v[np.argmax(np.abs(v))]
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
