"""Applied loads: a :class:`PointForce` ``magnitude · direction`` at a point of a body, and a
:class:`Couple` ``magnitude`` (counter-clockwise) on a body.

Each load kind owns reading its entry (its section, ``forces:`` or ``moments:``, is its key in
:data:`REGISTRY`), the :class:`~mdof.forces.Force` record it puts on its body's free-body
diagram and its generalized force by virtual work, Q_i = F · ∂r/∂q_i or M ∂φ/∂q_i.

    >>> import mdof
    >>> m = mdof.load_model("derivations/systems/example_7_1.yaml")
    >>> F = m.loads[0]
    >>> F.kind, F.body, F.generalized_force(m, m.q[2])
    ('force', 'b3', F(t))
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import sympy as sp

from .forces import Force
from .keys import EXPRESSION, NAME, PAIR, TEXT, Entry


@dataclass(frozen=True)
class Load:
    """An applied force at ``point`` of ``body`` along ``direction``, or a couple on ``body``."""
    name: str
    body: str | None
    point: str | None
    magnitude: sp.Expr
    direction: sp.Matrix | None
    latex: str

    kind: ClassVar[str] = ""
    #: The keys its entry takes (:mod:`mdof.keys`): the reader refuses any other, ``mdof schema``
    #: publishes them.
    KEYS: ClassVar[Entry] = Entry({})

    @classmethod
    def read(cls, reader, name: str, raw: dict, entry: str) -> "Load":
        raise NotImplementedError

    def forces(self, model) -> list[Force]:
        raise NotImplementedError

    def generalized_force(self, model, q: sp.Symbol) -> sp.Expr:
        raise NotImplementedError


def _magnitude(reader, raw, entry):
    if "magnitude" not in raw:
        reader.fail("missing the magnitude", entry, "magnitude")
    return reader.expr(raw["magnitude"], entry, "magnitude")


@dataclass(frozen=True)
class PointForce(Load):
    kind = "force"
    KEYS = Entry({"point": NAME, "magnitude": EXPRESSION, "direction": PAIR, "latex": TEXT},
                 required=("point", "magnitude"), what="a force")

    @classmethod
    def read(cls, reader, name, raw, entry):
        p = reader.point_ref(raw.get("point"), entry, "point")
        load = cls(name, reader.model.owner(p), p, _magnitude(reader, raw, entry),
                   reader.unit(raw.get("direction", [1, 0]), entry, "direction"), str(raw.get("latex", name)))
        if load.body is None:
            reader.fail("a force on the ground does nothing; put it on a body's point", entry, "point")
        return load

    def forces(self, model):
        return [Force(self.body, "applied", self.name, self.point, model.position(self.point),
                      self.magnitude, self.direction, self.latex)]

    def generalized_force(self, model, q):
        dr = sp.diff(model.position(self.point), q)
        return sp.expand((self.direction.T * dr)[0] * self.magnitude)


@dataclass(frozen=True)
class Couple(Load):
    kind = "moment"
    KEYS = Entry({"body": NAME, "magnitude": EXPRESSION, "latex": TEXT}, required=("body", "magnitude"),
                 what="a moment")

    @classmethod
    def read(cls, reader, name, raw, entry):
        b = raw.get("body")
        if b not in reader.model._bodies:
            reader.fail(f"unknown body {b!r}", entry, "body")
        return cls(name, b, None, _magnitude(reader, raw, entry), None, str(raw.get("latex", name)))

    def forces(self, model):
        return [Force(self.body, "moment", self.name, self.body, model.body(self.body).position,
                      self.magnitude, None, self.latex)]

    def generalized_force(self, model, q):
        return sp.expand(self.magnitude * sp.diff(model.body(self.body).angle, q))


#: Load kinds by the section of the model file they are written in.
REGISTRY: dict[str, type[Load]] = {"forces": PointForce, "moments": Couple}
