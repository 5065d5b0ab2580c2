"""An inextensible cable from a rotating ``pulley`` to point ``at`` of ``body``.

The cable leaves the pulley at the geometric point P = O + ``leaves`` (an offset from the
pulley's centre, fixed in space: the tangent point, not a material point) and runs along the
fixed unit ``direction`` to ``at``. Its tension T is a reaction: −T·direction on ``body`` at
``at``, +T·direction on the pulley at P (whose moment about the centre is what turns the
pulley). :meth:`Cable.check` verifies the kinematics keep it inextensible: ``at`` moves along
the cable as fast as the rim point at P (ω × offset), i.e. for a pulley of radius r with the
cable on its right, angle = −x/r.

    >>> import mdof
    >>> m = mdof.load_model("tests/fixtures/systems/pulley_cable.yaml")
    >>> j = next(j for j in m.joints if j.kind == "cable")
    >>> j.reactions, j.tangent_point(m).T
    ((T,), Matrix([[r, 0]]))
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..forces import Force
from ..keys import NAME, PAIR, Entry
from .base import Joint, latex_name, register, simplified


@register
@dataclass(frozen=True)
class Cable(Joint):
    pulley: str = ""
    leaves: sp.Matrix | None = None
    direction: sp.Matrix | None = None

    kind = "cable"
    KEYS = Entry({"pulley": NAME, "leaves": PAIR, "direction": PAIR}, required=("pulley", "leaves", "direction"))

    @classmethod
    def read(cls, reader, name, raw, body, at):
        entry = f"joints.{name}"
        for key in ("pulley", "leaves", "direction"):
            if key not in raw:
                reader.fail(f"a cable needs its {key}", entry, key)
        pulley = raw["pulley"]
        if pulley not in reader.model._bodies or pulley == body:
            reader.fail(f"unknown pulley {pulley!r} (a rigid body other than '{body}')", entry, "pulley")
        leaves = reader.vector(raw["leaves"], entry, "leaves")
        if leaves.free_symbols & set(reader.model.q):
            reader.fail("the offset of the tangent point is fixed (no coordinate)", entry, "leaves")
        direction = reader.unit(raw["direction"], entry, "direction")
        latex = reader.latex(raw, f"joints.{name}", latex_name(name))
        return cls(name, body, at, (sp.Symbol(name, real=True),), (latex,), None, pulley, leaves, direction)

    def tangent_point(self, model) -> sp.Matrix:
        """P, where the cable leaves the pulley (fixed relative to its centre, not turning)."""
        return (model.position(self.pulley) + self.leaves).applyfunc(sp.expand)

    def directions(self, model):
        return [(self.reactions[0], -self.direction)]

    def forces(self, model):
        T = self.reactions[0]
        return [Force(self.body, "reaction", self.name, self.at, model.position(self.at), T, -self.direction),
                Force(self.pulley, "reaction", self.name, self.name, self.tangent_point(model), T,
                      self.direction)]

    def check(self, model):
        p = model.body(self.pulley)
        if p.kind != "rigid":
            self.fail(model, f"the pulley '{self.pulley}' must be a rigid body (angle, inertia)", "pulley")
        ω = model.dt(p.angle)
        v_rim = model.dt(p.position) + ω * sp.Matrix([-self.leaves[1], self.leaves[0]])
        v_end = model.dt(model.position(self.at))
        stretch = sp.simplify((self.direction.T * (v_end - v_rim))[0])
        if stretch != 0:
            self.fail(model, f"the kinematics stretch the cable (rate {stretch}: the end must move "
                             f"along the cable as fast as the rim)", "pulley")
        across = simplified(v_end - (self.direction.T * v_end)[0] * self.direction)
        if across != sp.zeros(2, 1):
            self.fail(model, f"'{self.at}' moves across the cable's line (velocity {list(across)})", "direction")
