"""Elements between two points: the linear :class:`Spring` and the viscous :class:`Damper`.

Each element kind owns reading its entry (the section it is written in, ``springs:`` or
``dampers:``, is its kind's key in :data:`REGISTRY`), the forces it puts on the free-body
diagram of each end's body, and its energy for the Lagrange route: a spring's potential
k δ²/2, a damper's dissipation c δ̇²/2. An element acts along the fixed unit vector ``axis``
(from ``a`` to ``b`` at equilibrium); its elongation δ = axis · (Δr_b − Δr_a) is measured from
equilibrium, so static spring forces are left out.

    >>> import mdof
    >>> m = mdof.load_model("derivations/systems/sistema_1.yaml")
    >>> k1 = m.springs[0]
    >>> k1.kind, m.elongation(k1), k1.potential(m)
    ('spring', x1, k*x1**2/2)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import sympy as sp

from .forces import Force
from .keys import EXPRESSION, NAME_PAIR, PAIR, TEXT, Entry
from .kinematics import expand


def _keys(coefficient: str, what: str) -> Entry:
    """The keys of an element's entry (:mod:`mdof.keys`), with the one that holds its coefficient."""
    return Entry({"between": NAME_PAIR, coefficient: EXPRESSION, "axis": PAIR, "latex": TEXT},
                 required=("between", coefficient), what=what)


@dataclass(frozen=True)
class Element:
    """A two-point element: ``coefficient`` (stiffness or damping) along ``axis``."""
    name: str
    a: str
    b: str
    coefficient: sp.Expr
    axis: sp.Matrix
    latex: str

    kind: ClassVar[str] = ""
    #: The field of the entry that holds the coefficient.
    coefficient_field: ClassVar[str] = ""
    #: The keys its entry takes (:mod:`mdof.keys`): the reader refuses any other, ``mdof schema``
    #: publishes them.
    KEYS: ClassVar[Entry] = Entry({})

    @classmethod
    def read(cls, reader, name: str, raw: dict, entry: str) -> "Element":
        ends = raw.get("between")
        if not (isinstance(ends, list) and len(ends) == 2):
            reader.fail("expected two point names [a, b]", entry, "between")
        a, b = (reader.point_ref(e, entry, "between") for e in ends)
        field = cls.coefficient_field
        if field not in raw:
            reader.fail(f"missing the {field}", entry, field)
        k = reader.positive(raw[field], entry, field, field)
        return cls(name, a, b, k, reader.axis(raw, a, b, entry), str(raw.get("latex", sp.latex(k))))

    def size(self, model) -> sp.Expr:
        """The tension (positive when the element pulls its ends together)."""
        raise NotImplementedError

    def forces(self, model) -> list[Force]:
        """A positive tension pulls each end towards the other."""
        size = self.size(model)
        out = []
        for end, sign in ((self.a, 1), (self.b, -1)):
            owner = model.owner(end)
            if owner is not None:
                out.append(Force(owner, self.kind, self.name, end, model.position(end), size,
                                 sign * self.axis, self.latex))
        return out

    def potential(self, model) -> sp.Expr | None:
        """Its term of V (None when it stores no energy)."""
        return None

    def dissipation(self, model) -> sp.Expr | None:
        """Its term of Rayleigh's D (None when it dissipates none)."""
        return None


@dataclass(frozen=True)
class Spring(Element):
    kind = "spring"
    coefficient_field = "stiffness"
    KEYS = _keys(coefficient_field, "a spring")

    def size(self, model):
        return self.coefficient * model.elongation(self)

    def potential(self, model):
        return expand(self.coefficient * model.elongation(self) ** 2 / 2)


@dataclass(frozen=True)
class Damper(Element):
    kind = "damper"
    coefficient_field = "coefficient"
    KEYS = _keys(coefficient_field, "a damper")

    def size(self, model):
        return self.coefficient * model.dt(model.elongation(self))

    def dissipation(self, model):
        return expand(self.coefficient * model.dt(model.elongation(self)) ** 2 / 2)


#: Element kinds by the section of the model file they are written in.
REGISTRY: dict[str, type[Element]] = {"springs": Spring, "dampers": Damper}
