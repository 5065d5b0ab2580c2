"""Rolling without slipping: a round ``body`` of ``radius`` rolls on a fixed straight surface.

The surface has the fixed unit ``normal`` (pointing from the surface into the body). The
contact point C = G − radius · normal is a geometric point that moves along the surface with
the body; it is not a material point of the body (the material point there is at rest at that
instant). Two reactions act on the body at C: the normal force N along ``normal`` and the
friction force F along the tangent t = (n_y, −n_x) (for the floor, normal [0, 1]: t = [1, 0]).
The Lagrange route needs nothing from the joint: the rolling constraint is in the kinematics
(for the floor, angle = −x/R), and :meth:`Rolling.check` verifies that the material point at C
has zero velocity and that the centre stays at its height over the surface.

    >>> import sympy as sp, mdof
    >>> m = mdof.load_model("tests/fixtures/systems/rolling_disk.yaml")
    >>> j = m.joints[0]
    >>> j.kind, j.reactions, j.contact(m).T
    ('rolling', (N_C, F_C), Matrix([[x, 0]]))
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..forces import Force
from ..keys import EXPRESSION, PAIR, Entry
from .base import Joint, latex_name, register, simplified


@register
@dataclass(frozen=True)
class Rolling(Joint):
    radius: sp.Expr = sp.S.One

    kind = "rolling"
    KEYS = Entry({"normal": PAIR, "radius": EXPRESSION}, required=("normal", "radius"))

    @classmethod
    def read(cls, reader, name, raw, body, at):
        entry = f"joints.{name}"
        if at != body:
            reader.fail("a rolling joint acts at its computed contact point: leave 'at' out", entry, "at")
        for key in ("normal", "radius"):
            if key not in raw:
                reader.fail(f"a rolling joint needs its {key}", entry, key)
        normal = reader.unit(raw["normal"], entry, "normal")
        radius = reader.positive(raw["radius"], entry, "radius", "radius")
        latex = reader.latex(raw, f"joints.{name}", latex_name(name))
        return cls(name, body, body, (sp.Symbol(f"N_{name}", real=True), sp.Symbol(f"F_{name}", real=True)),
                   (f"N_{{{latex}}}", f"F_{{{latex}}}"), normal, radius)

    @property
    def tangent(self) -> sp.Matrix:
        return sp.Matrix([self.normal[1], -self.normal[0]])

    def contact(self, model) -> sp.Matrix:
        """Where the body touches the surface: G − radius · normal (a geometric point)."""
        return (model.position(self.body) - self.radius * self.normal).applyfunc(sp.expand)

    def directions(self, model):
        return [(self.reactions[0], self.normal), (self.reactions[1], self.tangent)]

    def forces(self, model):
        r = self.contact(model)
        return [Force(self.body, "reaction", self.name, self.name, r, R, d) for R, d in self.directions(model)]

    def check(self, model):
        b = model.body(self.body)
        if b.kind != "rigid":
            self.fail(model, f"'{self.body}' must be a rigid body (give its angle and inertia) to roll", "body")
        vG = model.dt(b.position)
        ω = model.dt(b.angle)
        d = -self.radius * self.normal
        v_material = simplified(vG + ω * sp.Matrix([-d[1], d[0]]))
        if v_material != sp.zeros(2, 1):
            self.fail(model, f"the kinematics of '{self.body}' slip at the contact (velocity of the "
                             f"material point there {list(v_material)}; for the floor use angle = -x/R)", "radius")
        lift = sp.simplify((self.normal.T * vG)[0])
        if lift != 0:
            self.fail(model, f"'{self.body}' leaves the surface (normal velocity {lift})", "normal")
