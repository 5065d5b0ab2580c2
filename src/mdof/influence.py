"""Route 3 for linear models: stiffness and flexibility influence coefficients.

Stiffness: put the system in the state q = e_j (a unit value of coordinate j, every
other coordinate zero, held there statically). Each element whose law enters K (a spring, on a
line or across a twist: :mod:`mdof.elements`) then has the deformation δ_e = ∂δ_e/∂q_j (an
elongation or an angle) and resists with k_e δ_e; the generalized force needed at coordinate i
to hold the state is k_ij = Σ_e k_e (∂δ_e/∂q_i)(∂δ_e/∂q_j), plus the restoring
effect of gravity on bodies whose height changes, Σ_b m_b g ∂²y_G/∂q_i∂q_j at q = 0, and a
preloaded spring's static force on the second-order part of its elongation, Σ_e P_e ∂²δ_e/∂q_i∂q_j.
Column j of K lists those holding forces.

Flexibility: apply a unit generalized force at coordinate j and find the static
displacements it causes: column j of A solves K a_j = e_j. A is the inverse of K when
K is regular (the chapter's A = K⁻¹).

Example::

    >>> import sympy as sp
    >>> from mdof.model import load_model
    >>> from mdof.influence import stiffness_influence, flexibility_influence
    >>> model = load_model("derivations/systems/sistema_1.yaml")
    >>> stiffness_influence(model) == sp.Matrix([[3, -2, 0], [-2, 3, -1], [0, -1, 2]]) * sp.Symbol("k", positive=True)
    True
"""
from __future__ import annotations

import sympy as sp

from .model import Model, ModelError, derivative


def unit_state(model: Model, j: int) -> dict:
    """q = e_j: coordinate j at one, the others at zero."""
    return {c.q: (1 if i == j else 0) for i, c in enumerate(model.coordinates)}


def stiffening(model: Model) -> list:
    """The elements whose coefficient enters K (the springs, whatever their path)."""
    return [e for e in model.elements if e.law.matrix == "K"]


def elongation_rates(model: Model) -> list[list[sp.Expr]]:
    """∂δ_e/∂q_j at q = 0 for every spring e (rows) and coordinate j (columns)."""
    return [[model.at_rest(derivative(e.deformation(model), c.q)) for c in model.coordinates]
            for e in stiffening(model)]


def stiffness_influence(model: Model) -> sp.Matrix:
    """K (n × n) from the unit-displacement states: column j = holding forces for q = e_j."""
    n = len(model.coordinates)
    B = elongation_rates(model)
    K = sp.zeros(n, n)
    for j in range(n):
        # Spring forces in the state q = e_j, and the generalized force each needs at q_i.
        for e, rates in zip(stiffening(model), B):
            δ = rates[j]
            if δ != 0:
                for i in range(n):
                    K[i, j] += e.coefficient * δ * rates[i]
    if model.gravity is not None:
        for b in model.bodies:
            y = b.position[1]
            for i, ci in enumerate(model.coordinates):
                if ci.q not in y.free_symbols:
                    continue
                for j, cj in enumerate(model.coordinates):
                    K[i, j] += b.mass * model.gravity * model.at_rest(derivative(derivative(y, ci.q), cj.q))
    # A preloaded spring's static force P does work on the second-order part of its elongation
    # (its line turning, its elongation curved in the coordinates): P ∂²δ/∂q_i∂q_j.
    for e in stiffening(model):
        if e.preload == 0:
            continue
        δ = e.deformation(model)
        for i, ci in enumerate(model.coordinates):
            if not δ.has(ci.q):
                continue
            for j, cj in enumerate(model.coordinates):
                K[i, j] += e.preload * model.at_rest(derivative(derivative(δ, ci.q), cj.q))
    return K.applyfunc(sp.expand)


def flexibility_influence(model: Model, K: sp.Matrix | None = None) -> sp.Matrix:
    """A (n × n) from the unit-force states: column j = displacements under a unit force at q_j."""
    K = stiffness_influence(model) if K is None else K
    n = K.shape[0]
    if K.det(method="berkowitz").equals(0):
        raise ModelError("the stiffness matrix is singular: a rigid-body motion has no flexibility",
                         file=model.source, entry="springs")
    columns = [K.LUsolve(sp.Matrix([1 if i == j else 0 for i in range(n)])) for j in range(n)]
    return sp.Matrix.hstack(*columns).applyfunc(sp.factor)
