"""The exact arithmetic of the agreement check (mdof.trigring): the one fraction-free
elimination that gives both the determinant of a square matrix and the residue of a row against
the Lagrange rows, checked against sympy's own determinant on a double pendulum's mass matrix."""
from __future__ import annotations

import pytest
import sympy as sp

from mdof.trigring import Elimination, OutOfBudget, TrigRing, Work, det

θ1, θ2, m1, m2, l1, l2 = sp.symbols("theta1 theta2 m1 m2 l1 l2")
# The double pendulum of bobs (absolute angles): its mass matrix, and a forcing column.
M = sp.Matrix([[(m1 + m2) * l1 ** 2, m2 * l1 * l2 * sp.cos(θ1 - θ2)],
               [m2 * l1 * l2 * sp.cos(θ1 - θ2), m2 * l2 ** 2]])
f = sp.Matrix([-m2 * l1 * l2 * sp.sin(θ1 - θ2), m2 * l1 * l2 * sp.sin(θ1 - θ2)])


def _ring_rows(ring, X):
    return [[ring.fraction(e)[0] for e in X.row(i)] for i in range(X.rows)]


def _same(ring, p, e):
    return ring.reduce(p - ring.fraction(sp.expand(e))[0]) == 0


def test_double_pendulum_determinant_is_sympys():
    ring = TrigRing(list(M) + list(f))
    D = det(_ring_rows(ring, M), Work(10 ** 6))
    assert _same(ring, D, M.det())
    # Rows swapped (the pivot search's swap turns the sign): −det.
    assert _same(ring, det(_ring_rows(ring, M)[::-1], Work(10 ** 6)), -M.det())


def test_double_pendulum_singular_matrix_has_determinant_zero():
    S = M.row_join(M.col(0))[:, [0, 2]]   # two equal columns
    ring = TrigRing(list(S))
    assert det(_ring_rows(ring, S), Work(10 ** 6)) == 0
    E = Elimination(_ring_rows(ring, S.row_join(f)), Work(10 ** 6))
    assert E.singular and E.det == 0


def test_double_pendulum_row_residue_zero_exactly_for_a_combination_of_the_rows():
    A = M.row_join(f)
    ring = TrigRing(list(A))
    E = Elimination(_ring_rows(ring, A), Work(10 ** 6))
    assert _same(ring, E.det, M.det())
    combination = (sp.cos(θ2) * A.row(0) + m1 * A.row(1)).applyfunc(sp.expand)
    assert ring.reduce(E.residue(_ring_rows(ring, combination)[0])) == 0
    off = combination.copy()
    off[0, 2] += m2   # one forcing term more: no longer in the row space
    assert ring.reduce(E.residue([ring.fraction(e)[0] for e in off])) != 0


def test_elimination_past_its_budget_raises():
    ring = TrigRing(list(M))
    with pytest.raises(OutOfBudget):
        det(_ring_rows(ring, M), Work(1))
