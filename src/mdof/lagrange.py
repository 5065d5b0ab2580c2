"""Route 2: Lagrange's equations.

:class:`LagrangeMethod` builds the kinetic energy T, the potential energy V
(springs from equilibrium, gravity where a mass centre's height changes), Rayleigh's
dissipation function D and the generalized forces Q by virtual work, then writes,
for every coordinate q_i,

    d/dt(∂L/∂q̇_i) − ∂L/∂q_i + ∂D/∂q̇_i = Q_i,      L = T − V,

keeping every intermediate term for display (:class:`LagrangeTerms`). The energies
are kept as sums of per-body and per-element terms so that each derivative only
touches the terms that hold its variable: that is what keeps a 100-mass chain fast. Each
element gives its own energy (:meth:`mdof.elements.Element.potential`, ``dissipation``) and
each load its virtual work (:meth:`mdof.loads.Load.generalized_force`); ideal joints do no work,
their constraints are in the kinematics.

Example::

    >>> from mdof.model import load_model
    >>> from mdof.lagrange import LagrangeMethod
    >>> lag = LagrangeMethod(load_model("derivations/systems/sistema_1.yaml"))
    >>> lag.kinetic_energy
    m*x1_dot**2/2 + m*x2_dot**2/2 + m*x3_dot**2/2
    >>> lag.terms[0].lhs
    3*k*x1 - 2*k*x2 + m*x1_ddot
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from . import polynomial
from .kinematics import expand, expanded_combination, expanded_sum_derivative
from .model import Model
from .routes import Route
from .zero import trigsimp


@dataclass
class LagrangeTerms:
    """Every piece of the Lagrange equation of one coordinate."""
    coordinate: str
    dL_dqd: sp.Expr        # ∂L/∂q̇
    ddt_dL_dqd: sp.Expr    # d/dt ∂L/∂q̇
    dL_dq: sp.Expr         # ∂L/∂q
    dD_dqd: sp.Expr        # ∂D/∂q̇
    Q: sp.Expr             # generalized force
    Q_parts: list[tuple[str, sp.Expr]]
    #: The lhs as :meth:`LagrangeMethod.terms` added it, when it did (the pieces' polynomials).
    known_lhs: sp.Expr | None = field(default=None, repr=False, compare=False)

    @property
    def lhs(self) -> sp.Expr:
        """d/dt ∂L/∂q̇ − ∂L/∂q + ∂D/∂q̇ − Q, zero on every motion."""
        if self.known_lhs is not None:
            return self.known_lhs
        return expanded_combination([(1, self.ddt_dL_dqd), (-1, self.dL_dq), (1, self.dD_dqd), (-1, self.Q)])


class _Sum:
    """A sum kept as its terms, with the terms that hold each symbol indexed: ∂/∂s touches
    only those (two or three of a chain's n), found without a look at the others."""

    def __init__(self, terms: list[sp.Expr]):
        self.terms = terms
        self.holding: dict[sp.Symbol, list[int]] = {}
        self._polys: dict[int, dict | None] = {}
        for k, e in enumerate(terms):
            for s in e.free_symbols:
                self.holding.setdefault(s, []).append(k)

    def diff(self, s: sp.Symbol) -> sp.Expr:
        """∂/∂s of the sum, expanded: the derivatives of the terms that hold s, in their order."""
        return expanded_sum_derivative([self.terms[k] for k in self.holding.get(s, ())], s)

    def diff_poly(self, s: sp.Symbol) -> dict | None:
        """:meth:`diff` as a polynomial (:mod:`mdof.polynomial`), each term read once; None when
        a term or its derivative is not one."""
        total: dict = {}
        for k in self.holding.get(s, ()):
            p = self._polys.get(k)
            if p is None:
                p = self._polys[k] = polynomial.poly(self.terms[k])
            d = None if p is None else polynomial.derivative(p, s)
            if d is None:
                return None
            polynomial.add_to(total, d)
        return total


class LagrangeMethod(Route):
    """Lagrange's equations of a :class:`Model`.

    Results (properties): ``kinetic_energy`` T, ``potential_energy`` V (zero at
    equilibrium), ``dissipation`` D, ``lagrangian`` L, ``terms`` (one
    :class:`LagrangeTerms` per coordinate), ``equations`` (n expressions equal to
    zero), ``mass_matrix`` (n × n, symmetric) and ``forcing`` (n × 1) with
    ``mass_matrix * q̈ = forcing``.
    """

    # -- energies, as lists of terms -------------------------------------------------------------
    @cached_property
    def kinetic_terms(self) -> list[tuple[str, sp.Expr]]:
        m = self.model
        out = []
        for b in m.bodies:
            T = self._kinetic_poly(b)
            if T is not None:
                T = polynomial.expr(T)
            else:
                v = m.dt(b.position)
                T = sp.Rational(1, 2) * b.mass * (v[0] ** 2 + v[1] ** 2)
                if b.kind == "rigid":
                    T += sp.Rational(1, 2) * b.inertia * m.dt(b.angle) ** 2
            out.append((b.name, expand(trigsimp(expand(T)))))
        return out

    def _kinetic_poly(self, b) -> dict | None:
        """A body's T = m v²/2 (+ I ω²/2) multiplied out as a polynomial (:mod:`mdof.polynomial`):
        the same expression as ``expand(T)``, without the sums and products built on the way;
        None when a factor is not a polynomial."""
        m = self.model
        pieces = [(b.mass, m.dt_poly(b.position[0]), m.dt_poly(b.position[1]))]
        if b.kind == "rigid":
            pieces.append((b.inertia, m.dt_poly(sp.sympify(b.angle))))
        T: dict = {}
        for coefficient, *rates in pieces:
            c = polynomial.poly(coefficient)
            if c is None or any(v is None for v in rates):
                return None
            for v in rates:
                polynomial.add_to(T, polynomial.mul(c, polynomial.mul(v, v)), polynomial.Q(1, 2))
        return T

    @cached_property
    def potential_terms(self) -> list[tuple[str, sp.Expr]]:
        m = self.model
        out = [(e.name, V) for e in m.elements if (V := e.potential(m)) is not None]
        if m.gravity is not None:
            for b in m.bodies:
                h = b.position[1] - m.at_rest(b.position[1])
                if h != 0:
                    out.append((b.name, expand(b.mass * m.gravity * h)))
        return out

    @cached_property
    def dissipation_terms(self) -> list[tuple[str, sp.Expr]]:
        m = self.model
        return [(e.name, D) for e in m.elements if (D := e.dissipation(m)) is not None]

    @property
    def kinetic_energy(self) -> sp.Expr:
        return sp.Add(*[e for _, e in self.kinetic_terms])

    @property
    def potential_energy(self) -> sp.Expr:
        return sp.Add(*[e for _, e in self.potential_terms])

    @property
    def dissipation(self) -> sp.Expr:
        return sp.Add(*[e for _, e in self.dissipation_terms])

    @property
    def lagrangian(self) -> sp.Expr:
        return self.kinetic_energy - self.potential_energy

    # -- generalized forces by virtual work ---------------------------------------------------------
    def generalized_force(self, i: int) -> list[tuple[str, sp.Expr]]:
        """Q_i, load by load: F · ∂r/∂q_i for forces, M ∂φ/∂q_i for couples."""
        m = self.model
        q = m.coordinates[i].q   # not m.q[i]: the list of every q, built for each i, is O(n²)
        parts = []
        for load in m.loads:
            c = load.generalized_force(m, q)
            if c != 0:
                parts.append((load.name, c))
        return parts

    # -- the equations ----------------------------------------------------------------------------
    @cached_property
    def terms(self) -> list[LagrangeTerms]:
        m = self.model
        T = _Sum([e for _, e in self.kinetic_terms])
        V = _Sum([e for _, e in self.potential_terms])
        D = _Sum([e for _, e in self.dissipation_terms])
        out = []
        for i, c in enumerate(m.coordinates):
            # Polynomials (a chain's every term) kept as such from one piece to the next: the
            # same expressions as expanding each piece in turn, each read once.
            p_qd = T.diff_poly(c.qd)
            dL_dqd = T.diff(c.qd) if p_qd is None else polynomial.expr(p_qd)
            p_ddt = None if p_qd is None else m.dt_poly(dL_dqd, p_qd)
            ddt = m.dt_expanded(dL_dqd) if p_ddt is None else polynomial.expr(p_ddt)
            p_Tq, p_Vq = T.diff_poly(c.q), V.diff_poly(c.q)
            p_dq = None if p_Tq is None or p_Vq is None else polynomial.add_to(p_Tq, p_Vq, -1)
            dL_dq = expanded_combination([(1, T.diff(c.q)), (-1, V.diff(c.q))]) if p_dq is None else polynomial.expr(p_dq)
            p_dD = D.diff_poly(c.qd)
            dD = D.diff(c.qd) if p_dD is None else polynomial.expr(p_dD)
            parts = self.generalized_force(i)
            Q = sp.Add(*[e for _, e in parts])
            lhs = None
            if not any(x is None for x in (p_ddt, p_dq, p_dD)):
                p_Q = polynomial.poly(Q)
                if p_Q is not None:
                    lhs = p_ddt
                    for x, sign in ((p_dq, -1), (p_dD, 1), (p_Q, -1)):
                        polynomial.add_to(lhs, x, sign)
                    lhs = polynomial.expr(lhs)
            out.append(LagrangeTerms(c.name, dL_dqd, ddt, dL_dq, dD, Q, parts, lhs))
        return out

    @property
    def equations(self) -> list[sp.Expr]:
        return [term.lhs for term in self.terms]

    @property
    def rows(self) -> list[sp.Expr]:
        return self.equations
