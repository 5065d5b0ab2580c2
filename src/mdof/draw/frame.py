"""The model in numbers: parameter values for drawing and a configuration's positions.

:class:`Frame` evaluates the model at one configuration (the coordinates given, their
rates and every input zero) with the parameters at ``drawing.values`` (default 1);
:func:`displaced` is the generic configuration of the free-body diagrams.
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import sympy as sp

from ..model import Model
from ..model import t as _t


def values(model: Model) -> dict[sp.Symbol, float]:
    """Numbers for the parameters when drawing: ``drawing.values``, otherwise 1."""
    hint = dict((model.drawing or {}).get("values") or {})
    out = {}
    for p in model.parameters:
        v = hint.get(p.name, 1.0)
        try:
            out[p.symbol] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{model.source}: drawing.values.{p.name}: expected a number, got {v!r}") from None
    return out


def displaced(model: Model) -> dict:
    """A generic configuration: rotations at distinct small angles, translations at zero
    (``drawing.displaced`` overrides them)."""
    hint = dict((model.drawing or {}).get("displaced") or {})
    angles = [0.25, 0.45, 0.35, 0.55]
    out = {}
    k = 0
    rot = set()
    for b in model.bodies:
        rot |= sp.sympify(b.angle).free_symbols
        for f in sp.Matrix(b.position).atoms(sp.sin, sp.cos):  # a bob swinging on a link
            rot |= f.free_symbols
    for c in model.coordinates:
        if c.name in hint:
            out[c.q] = float(hint[c.name])
        elif c.q in rot:
            out[c.q] = angles[k % len(angles)]
            k += 1
    return out


class Frame:
    """The model evaluated at one configuration (coordinates given, rates and inputs zero)."""

    def __init__(self, model: Model, config: Mapping[sp.Symbol, float] | None = None):
        self.model = model
        sub: dict[Any, Any] = dict(values(model))
        config = config or {}
        for c in model.coordinates:
            sub[c.q] = float(config.get(c.q, 0.0))
            sub[c.qd] = 0.0
            sub[c.qdd] = 0.0
        for i in model.inputs:
            sub[i.expr] = 0.0
        sub[_t] = 0.0
        self.sub = sub

    def num(self, expr) -> float:
        """An expression as a number at this configuration."""
        if isinstance(expr, str):   # a text of a model file is read by mdof.expression, never here
            raise TypeError(f"the drawing got a text, not an expression: {expr[:40]!r}")
        v = sp.sympify(sp.sympify(expr).xreplace(self.sub))
        return float(v) if v.is_Number else float(v.evalf())

    def pos(self, point: str) -> np.ndarray:
        """Where a named point (or a body's mass centre) is."""
        r = self.model.position(point)
        return np.array([self.num(r[0]), self.num(r[1])])

    def vec(self, v) -> np.ndarray:
        """A 2 × 1 expression as a numeric vector."""
        return np.array([self.num(v[0]), self.num(v[1])])


#: The SI unit of a coordinate that is a rotation, a translation, or a ratio (dimensionless).
ROTATION, TRANSLATION, RATIO = "rad", "m", "1"


def coordinate_units(model: Model) -> list[str]:
    """The SI unit of each coordinate, in model order: ``"rad"`` when some body's angle
    depends on it or it is the argument of a sine or cosine of a body's position (a bob on a
    link, whose body has no angle: ``L sin θ``), a rotation; ``"m"`` otherwise (a translation)."""
    rot: set = set()
    for b in model.bodies:
        rot |= sp.sympify(b.angle).free_symbols
        for f in sp.Matrix(b.position).atoms(sp.sin, sp.cos, sp.tan):
            rot |= f.args[0].free_symbols
    return [ROTATION if c.q in rot else TRANSLATION for c in model.coordinates]
