"""The record of one force on one body, as a free-body diagram shows it: :class:`Force`.

Elements, loads, joints and gravity each say which forces they put on which body
(``forces(model)``); the free-body route collects them (:attr:`mdof.fbd.FreeBodyMethod.forces`),
the balances sum them and the drawing draws them, so a picture never shows a force the
equations did not use.

    >>> import sympy as sp
    >>> f = Force("b1", "spring", "k1", "b1", sp.Matrix([0, 0]), sp.Symbol("F"), sp.Matrix([-1, 0]))
    >>> f.vector.T
    Matrix([[-F, 0]])
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp


@dataclass(frozen=True)
class Force:
    """One force (or couple) on one body, as a free-body diagram shows it.

    The force is ``magnitude * direction`` acting at ``position`` (the point named
    ``point``); ``direction`` is the arrow drawn when the magnitude is positive (a unit
    vector, fixed or moving with the coordinates, as the line of a link does). A couple
    (``kind='moment'``) has ``direction=None`` and a counter-clockwise ``magnitude``.
    ``kind`` is one of spring, damper, weight, applied, moment, reaction; ``source`` names
    the element, load or joint it comes from, and ``element`` is that element itself when it is
    one (:class:`mdof.elements.Element`: its law and path say how to write and draw it).
    """
    body: str
    kind: str
    source: str
    point: str
    position: sp.Matrix
    magnitude: sp.Expr
    direction: sp.Matrix | None
    label: str = ""
    element: Any = field(default=None, compare=False, repr=False)

    @property
    def vector(self) -> sp.Matrix:
        return self.magnitude * self.direction if self.direction is not None else sp.zeros(2, 1)
