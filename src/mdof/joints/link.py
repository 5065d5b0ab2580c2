"""A massless rigid link or taut string between point ``at`` and a point ``end`` of ``body``.

It keeps their distance constant and pulls along the line between them with the tension T (a
reaction; positive when it pulls the ends together). Its direction moves with the coordinates:
on ``body`` at ``end`` it acts along e = (r_at − r_end)/|r_at − r_end|, and −e on the owner of
``at`` (nothing when ``at`` is on the ground). A bob on a string is a particle body with its
position in terms of the angle, and a link to the pivot.

    >>> import mdof
    >>> m = mdof.load_model("tests/fixtures/systems/simple_pendulum.yaml")
    >>> j = m.joints[0]
    >>> j.kind, j.reactions, j.direction(m).T
    ('link', (T,), Matrix([[-sin(theta), cos(theta)]]))
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..forces import Force
from ..keys import NAME, Entry
from .base import Joint, latex_name, register


@register
@dataclass(frozen=True)
class Link(Joint):
    end: str = ""

    kind = "link"
    KEYS = Entry({"end": NAME}, required=("at",))
    sketch_stage = "ground"  # before the floors: a floor it crosses leaves a gap for it
    sketch_at_point = True  # on the ground, it draws its own support at ``at``
    sketch_pulls = True  # its force is drawn pulling away from the body (a tension)

    def sketch_swing(self, model) -> tuple[str, str]:
        """For the drawing of an angle: ``end`` swings about ``at``."""
        return self.end, self.at

    def sketch(self, sc) -> None:
        """The drawing: a thin rod (or string) from ``at`` to the body's outline; a pin at
        ``at``, on a hatched support when ``at`` is on the ground."""
        from ..draw.canvas import hatch, pin
        from ..draw.geometry import perp, unit
        from ..draw.style import ROD_COLOUR

        model, cv, u = sc.model, sc.cv, sc.u
        a, b = sc.frame.pos(self.at), sc.frame.pos(self.end)
        e = unit(b - a)  # from the anchor to the body
        ends = [a, b]
        for i, (name, into) in enumerate(((self.at, e), (self.end, -e))):
            owner = model.owner(name)
            if owner is not None and name == owner:  # a body's centre: start at its outline
                ends[i] = sc.shapes[owner].exit(ends[i], into)
        cv.line(ends, color=ROD_COLOUR, lw=1.6, zorder=3, gid=f"joint:{self.name}", solid_capstyle="round")
        sc.crossings.append(ends)
        if model.owner(self.at) is None:
            up = -e
            side = perp(up)
            top = a + up * 0.35 * u
            cv.line([a, top], lw=1.3, zorder=3)
            hatch(cv, top + side * 0.45 * u, top - side * 0.45 * u, up, 0.2 * u)
        if model.owner(self.at) != self.at:
            pin(cv, a, 0.07 * u)
            if self.at not in sc.named:
                sc.named.add(self.at)
                side = perp(e)
                cv.label(f"${self.at}$", a, prefer=[side, -side], fontsize=10)

    @classmethod
    def read(cls, reader, name, raw, body, at):
        entry = f"joints.{name}"
        if "at" not in raw:
            reader.fail("a link needs the point it hangs from or is tied to", entry, "at")
        end = reader.point_ref(raw.get("end", body), entry, "end")
        if reader.model.owner(end) != body:
            reader.fail(f"point '{end}' is not on body '{body}'", entry, "end")
        latex = str(raw.get("latex", latex_name(name)))
        return cls(name, body, at, (sp.Symbol(name, real=True),), (latex,), None, end)

    def direction(self, model) -> sp.Matrix:
        """e, the unit vector from ``end`` towards ``at`` (it moves with the coordinates)."""
        d = (model.position(self.at) - model.position(self.end)).applyfunc(sp.expand)
        length = sp.sqrt(sp.trigsimp(sp.expand(d[0] ** 2 + d[1] ** 2)))
        return (d / length).applyfunc(lambda e: sp.expand(sp.trigsimp(e)))

    def directions(self, model):
        return [(self.reactions[0], self.direction(model))]

    def forces(self, model):
        e = self.direction(model)
        T = self.reactions[0]
        out = [Force(self.body, "reaction", self.name, self.end, model.position(self.end), T, e)]
        other = model.owner(self.at)
        if other is not None and other != self.body:
            out.append(Force(other, "reaction", self.name, self.at, model.position(self.at), T, -e))
        return out

    def check(self, model):
        d = model.position(self.at) - model.position(self.end)
        rate = sp.simplify(sp.trigsimp(sp.expand(model.dt(d[0] ** 2 + d[1] ** 2))))
        if rate != 0:
            self.fail(model, f"the kinematics change the length of the link from '{self.at}' to "
                             f"'{self.end}' (d|r|²/dt = {rate})", "at")
        if sp.simplify(model.at_rest(d[0] ** 2 + d[1] ** 2)) == 0:
            self.fail(model, "the two ends of the link coincide", "at")
