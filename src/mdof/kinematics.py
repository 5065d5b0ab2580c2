"""Kinematics of a planar model: time, derivatives, positions of points, the state of rest.

This module owns the symbol ``t``, the fast partial derivative :func:`derivative`, the planar
helpers :func:`rotation` and :func:`cross`, :func:`split_accelerations` (rows linear in q̈ as
M q̈ = f), and :class:`Kinematics`, the part of :class:`mdof.model.Model` that answers where a
point is (:meth:`~Kinematics.position`), which body it belongs to (:meth:`~Kinematics.owner`),
the total time derivative (:meth:`~Kinematics.dt`, the chain rule over q, q̇ and t), the value
at equilibrium (:meth:`~Kinematics.at_rest`) and the elongation of an element from equilibrium.

    >>> import sympy as sp
    >>> rotation(sp.pi / 2) * sp.Matrix([1, 0])
    Matrix([
    [0],
    [1]])
    >>> cross(sp.Matrix([1, 0]), sp.Matrix([0, 2]))
    2
"""
from __future__ import annotations

import sympy as sp

t = sp.Symbol("t", real=True)


def derivative(e: sp.Expr, s: sp.Symbol) -> sp.Expr:
    """∂e/∂s for a plain symbol s. It calls the expression's own rule directly: sympy's
    ``diff`` builds and checks a ``Derivative`` object first, which dominates the cost on
    the many small terms of a long chain."""
    if s not in e.free_symbols:
        return sp.S.Zero
    try:
        out = e._eval_derivative(s)
    except (AttributeError, NotImplementedError, TypeError):
        out = None
    return sp.diff(e, s) if out is None else out


def split_accelerations(rows: list[sp.Expr], qdd: list[sp.Symbol]) -> tuple[sp.Matrix, sp.Matrix]:
    """Rows linear in the accelerations, ``row_i = Σ_j M_ij q̈_j − f_i``, as (M, f)."""
    n = len(qdd)
    M, f = sp.zeros(len(rows), n), sp.zeros(len(rows), 1)
    zero = {s: 0 for s in qdd}
    for i, row in enumerate(rows):
        present = row.free_symbols
        for j, s in enumerate(qdd):
            if s in present:
                M[i, j] = sp.expand(derivative(row, s))
        f[i] = sp.expand(-row.xreplace(zero))
    return M, f


def rotation(φ: sp.Expr) -> sp.Matrix:
    """Counter-clockwise rotation matrix of angle φ (2 × 2)."""
    return sp.Matrix([[sp.cos(φ), -sp.sin(φ)], [sp.sin(φ), sp.cos(φ)]])


def cross(r: sp.Matrix, F: sp.Matrix) -> sp.Expr:
    """z component of the planar cross product r × F."""
    return r[0] * F[1] - r[1] * F[0]


class Kinematics:
    """Positions, rates and the state of rest of a model (mixed into :class:`mdof.model.Model`).

    It needs ``coordinates``, ``inputs``, ``points`` and the index of bodies by name that
    :meth:`index` builds; call :meth:`index` again after changing ``bodies`` or ``points``.
    """

    def index(self) -> None:
        """(Re)build the index of bodies by name and forget cached positions."""
        self._bodies = {b.name: b for b in self.bodies}
        self._positions: dict[str, sp.Matrix] = {}

    def dt(self, expr):
        """Total time derivative of an expression (or matrix) of q, q̇ and t."""
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.dt)
        expr = sp.sympify(expr)
        free = expr.free_symbols
        out = sp.diff(expr, t) if (t in free) else sp.S.Zero
        for c in self.coordinates:
            if c.q in free:
                out += derivative(expr, c.q) * c.qd
            if c.qd in free:
                out += derivative(expr, c.qd) * c.qdd
        return out

    def position(self, point: str) -> sp.Matrix:
        """Position r(q, t) of a named point (a body's name stands for its mass centre)."""
        if point in self._bodies:
            return self._bodies[point].position
        if point not in self._positions:
            p = self.points[point]
            if p.body is None:
                r = p.local + (p.moves if p.moves is not None else sp.zeros(2, 1))
            else:
                b = self._bodies[p.body]
                r = b.position + rotation(b.angle) * p.local
            self._positions[point] = r.applyfunc(sp.expand)
        return self._positions[point]

    def owner(self, point: str) -> str | None:
        """The body a point belongs to (None for the ground)."""
        if point in self._bodies:
            return point
        return self.points[point].body

    def rest(self) -> dict:
        """The substitution of the equilibrium: q = 0, every input and its rates at zero."""
        zero: dict = {s: 0 for s in self.q}
        for i in self.inputs:
            zero.update({sp.Derivative(i.expr, (t, n)): 0 for n in (3, 2, 1)})
            zero[i.expr] = 0
        return zero

    def at_rest(self, expr):
        """The value at the equilibrium: q = 0 and every input (and its rates) at zero."""
        zero = self.rest()
        # xreplace rebuilds (and so evaluates: sin(0) → 0) and is far faster than subs.
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(lambda e: e.xreplace(zero))
        return sp.sympify(expr).xreplace(zero)

    def elongation(self, element) -> sp.Expr:
        """δ = axis · (Δr_b − Δr_a) of an element, measured from the equilibrium."""
        ra, rb = self.position(element.a), self.position(element.b)
        d = (rb - self.at_rest(rb)) - (ra - self.at_rest(ra))
        return sp.expand((element.axis.T * d)[0])
