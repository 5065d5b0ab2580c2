"""A gear pair in mesh: the pitch circles of two rotating ``bodies`` roll on each other.

``joints: {P: {type: gear, bodies: [gear1, gear2], radii: [r1, r2]}}`` joins two rigid bodies
whose mass centres are the centres of their pitch circles, of radii r₁ and r₂ (external mesh:
the centres are r₁ + r₂ apart). Each gear turns about its own pin (a ``pin`` joint of its own);
this joint only makes them roll. As for a rolling wheel, the constraint is in the kinematics:
the second body's angle is written in the coordinates (``angle: -r1/r2*th`` when the first
turns by ``th``), and :meth:`Gear.check` verifies that the material points of the two gears
at the pitch point P have the same velocity and that the pitch circles touch.

With e the unit vector from the centre G₁ of the first gear to the centre G₂ of the second,
P = G₁ + r₁ e is a geometric point (on neither gear's material at every instant). The one
reaction is the tangential mesh force F at P, along t = (−e_y, e_x): −F t on the first gear,
+F t on the second (action and reaction), so that F > 0 when the first gear drives the second
(it resists the first gear's positive turn: moment −r₁ F about G₁, −r₂ F about G₂). The radial
(separating) component of a real tooth force is left out: ideal involute teeth with zero
pressure angle, as the textbooks' equivalent-shaft model has it. The drawing (the two pitch
circles touching at P) is :mod:`mdof.draw.sketches`'s, registered for ``gear``.

    >>> import mdof
    >>> m = mdof.load_model("tests/fixtures/systems/gear_pair.yaml")
    >>> j = next(j for j in m.joints if j.kind == "gear")
    >>> j.body, j.other, j.radii, j.reactions, j.pitch_point(m).T
    ('gear1', 'gear2', (r1, r2), (F_P,), Matrix([[r1, 0]]))
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import sympy as sp

from ..forces import Force
from ..keys import NAME, NAME_PAIR, PAIR, TEXT, Entry
from .base import Joint, latex_name, register, simplified


def _perp(v: sp.Matrix) -> sp.Matrix:
    """v turned a quarter turn counter-clockwise (ẑ × v)."""
    return sp.Matrix([-v[1], v[0]])


@register
@dataclass(frozen=True)
class Gear(Joint):
    other: str = ""  # the second gear (``body`` is the first)
    radii: tuple[sp.Expr, sp.Expr] = (sp.S.One, sp.S.One)  # pitch radii of body and other

    kind = "gear"
    #: A gear pair names its two bodies in ``bodies``: no ``body``, no ``at`` (P is computed).
    common: ClassVar[Entry] = Entry({"type": NAME, "latex": TEXT}, required=("type",))
    KEYS = Entry({"bodies": NAME_PAIR, "radii": PAIR}, required=("bodies", "radii"))

    # -- reading -------------------------------------------------------------------------------
    @classmethod
    def subject(cls, reader, name, raw):
        entry = f"joints.{name}"
        bodies = raw.get("bodies")
        if not (isinstance(bodies, list) and len(bodies) == 2):
            reader.fail("a gear pair needs its two bodies, bodies: [gear1, gear2]", entry, "bodies")
        for b in bodies:
            if not isinstance(b, str) or b not in reader.model._bodies:
                reader.fail(f"unknown body {b!r}", entry, "bodies")
        if bodies[0] == bodies[1]:
            reader.fail(f"a gear meshes with another gear, not with itself ('{bodies[0]}' twice)", entry, "bodies")
        return bodies[0], bodies[0]

    @classmethod
    def read(cls, reader, name, raw, body, at):
        entry = f"joints.{name}"
        radii = raw.get("radii")
        if not (isinstance(radii, list) and len(radii) == 2):
            reader.fail("a gear pair needs the two pitch radii, radii: [r1, r2]", entry, "radii")
        r = tuple(reader.positive(v, entry, "radii", "pitch radius") for v in radii)
        latex = reader.latex(raw, entry, latex_name(name))
        return cls(name, body, at, (sp.Symbol(f"F_{name}", real=True),), (f"F_{{{latex}}}",), None,
                   raw["bodies"][1], r)

    # -- geometry ------------------------------------------------------------------------------
    @property
    def bodies(self) -> tuple[str, str]:
        return self.body, self.other

    @property
    def ratio(self) -> sp.Expr:
        """r₁/r₂: the second gear turns by −r₁/r₂ times the first's angle."""
        return self.radii[0] / self.radii[1]

    def line_of_centres(self, model) -> sp.Matrix:
        """e, the unit vector from the first gear's centre to the second's (the centres are
        r₁ + r₂ apart: :meth:`check`)."""
        d = model.position(self.other) - model.position(self.body)
        return (d / (self.radii[0] + self.radii[1])).applyfunc(sp.expand)

    def pitch_point(self, model) -> sp.Matrix:
        """P = G₁ + r₁ e, where the pitch circles touch (a geometric point)."""
        return (model.position(self.body) + self.radii[0] * self.line_of_centres(model)).applyfunc(sp.expand)

    def tangent(self, model) -> sp.Matrix:
        """t, the common tangent of the pitch circles at P (e turned a quarter turn)."""
        return _perp(self.line_of_centres(model))

    # -- the free-body diagram -----------------------------------------------------------------
    def directions(self, model):
        return [(self.reactions[0], -self.tangent(model))]

    def forces(self, model):
        F = self.reactions[0]
        P, t_ = self.pitch_point(model), self.tangent(model)
        return [Force(self.body, "reaction", self.name, self.name, P, F, -t_),
                Force(self.other, "reaction", self.name, self.name, P, F, t_)]

    # -- checks --------------------------------------------------------------------------------
    def check(self, model):
        for b in self.bodies:
            if model.body(b).kind != "rigid":
                self.fail(model, f"'{b}' must be a rigid body (give its angle and inertia) to be a gear", "bodies")
        r1, r2 = self.radii
        d = model.position(self.other) - model.position(self.body)
        gap = sp.simplify(sp.trigsimp(sp.expand(d[0] ** 2 + d[1] ** 2)) - (r1 + r2) ** 2)
        if gap != 0:
            apart = sp.sqrt(sp.factor(sp.simplify(sp.trigsimp(sp.expand(d[0] ** 2 + d[1] ** 2)))))
            self.fail(model, f"the pitch circles of '{self.body}' and '{self.other}' do not touch: their "
                             f"centres are {sp.sstr(apart)} apart, the radii add up to {sp.sstr(r1 + r2)}", "radii")
        b1, b2 = model.body(self.body), model.body(self.other)
        P = self.pitch_point(model)

        def material_velocity(b):  # of the body's material point at P: v_G + ω × (P − G)
            return model.dt(b.position) + model.dt(b.angle) * _perp(P - b.position)

        slip = simplified(material_velocity(b2) - material_velocity(b1))
        if slip != sp.zeros(2, 1):
            hint = ""
            if model.dt(b1.position) == sp.zeros(2, 1) and model.dt(b2.position) == sp.zeros(2, 1):
                φ1, φ2 = sp.sympify(b1.angle), sp.sympify(b2.angle)
                turn = sp.expand(φ1 - model.at_rest(φ1))
                expected = sp.expand(model.at_rest(φ2) - self.ratio * turn)
                hint = (f": with '{self.body}' turning by {sp.sstr(turn)}, the angle of '{self.other}' must be "
                        f"{sp.sstr(expected)} (bodies.{self.other}.angle), not {sp.sstr(φ2)}")
            self.fail(model, f"the pitch circles of '{self.body}' and '{self.other}' slip on each other (velocity "
                             f"of one pitch point relative to the other {list(slip)}){hint}", "radii")
