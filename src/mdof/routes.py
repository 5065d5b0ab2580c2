"""What a route to the equations of motion is, and what the other modules ask of one.

:class:`EquationsOfMotion` is the protocol :mod:`mdof.linear`, :mod:`mdof.simulate` and
:mod:`mdof.compare` accept: a ``model`` and ``M(q) q̈ = f(q, q̇, t)`` as ``mass_matrix`` and
``forcing``. :class:`Route` is the base both engine routes share (:class:`mdof.fbd.FreeBodyMethod`
and :class:`mdof.lagrange.LagrangeMethod`): a route supplies its ``rows`` (n expressions, zero on
every motion, linear in q̈) and the base splits them once into the matrices.

    >>> import mdof
    >>> from mdof.lagrange import LagrangeMethod
    >>> lag = LagrangeMethod(mdof.load_model("derivations/systems/sistema_1.yaml"))
    >>> isinstance(lag, EquationsOfMotion), lag.mass_matrix
    (True, Matrix([
    [m, 0, 0],
    [0, m, 0],
    [0, 0, m]]))
"""
from __future__ import annotations

from functools import cached_property
from typing import Protocol, runtime_checkable

import sympy as sp

from .collector import paused_collector
from .kinematics import split_accelerations
from .model import Model


@runtime_checkable
class EquationsOfMotion(Protocol):
    """``mass_matrix * q̈ = forcing`` of a ``model`` (n × n and n × 1 sympy matrices)."""
    model: Model

    @property
    def mass_matrix(self) -> sp.Matrix: ...

    @property
    def forcing(self) -> sp.Matrix: ...


class Route:
    """A derivation of the equations of motion of a :class:`Model`.

    Subclasses give :attr:`rows`; the base gives ``mass_matrix`` (n × n) and ``forcing``
    (n × 1) with ``mass_matrix * q̈ = forcing``.
    """

    def __init__(self, model: Model):
        self.model = model

    @property
    def rows(self) -> list[sp.Expr]:
        """n expressions, zero on every motion, linear in the accelerations (row i mainly
        governs coordinate i)."""
        raise NotImplementedError

    @cached_property
    @paused_collector()   # the route's whole derivation, asked for here: no cycles to find
    def _matrices(self) -> tuple[sp.Matrix, sp.Matrix]:
        return split_accelerations(self.rows, self.model.qdd)

    @property
    def mass_matrix(self) -> sp.Matrix:
        """M(q), n × n, with ``mass_matrix * q̈ = forcing``."""
        return self._matrices[0]

    @property
    def forcing(self) -> sp.Matrix:
        """f(q, q̇, t), n × 1, with ``mass_matrix * q̈ = forcing``."""
        return self._matrices[1]
