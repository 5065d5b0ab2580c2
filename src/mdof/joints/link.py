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
from ..zero import trigsimp
from .base import Joint, latex_name, register


@register
@dataclass(frozen=True)
class Link(Joint):
    end: str = ""

    kind = "link"
    KEYS = Entry({"end": NAME}, required=("at",))

    @classmethod
    def read(cls, reader, name, raw, body, at):
        entry = f"joints.{name}"
        if "at" not in raw:
            reader.fail("a link needs the point it hangs from or is tied to", entry, "at")
        end = reader.point_ref(raw.get("end", body), entry, "end")
        if reader.model.owner(end) != body:
            reader.fail(f"point '{end}' is not on body '{body}'", entry, "end")
        latex = reader.latex(raw, f"joints.{name}", latex_name(name))
        return cls(name, body, at, (sp.Symbol(name, real=True),), (latex,), None, end)

    def direction(self, model) -> sp.Matrix:
        """e, the unit vector from ``end`` towards ``at`` (it moves with the coordinates)."""
        d = (model.position(self.at) - model.position(self.end)).applyfunc(sp.expand)
        length = sp.sqrt(trigsimp(sp.expand(d[0] ** 2 + d[1] ** 2)))
        return (d / length).applyfunc(lambda e: sp.expand(trigsimp(e)))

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
        rate = sp.simplify(trigsimp(sp.expand(model.dt(d[0] ** 2 + d[1] ** 2))))
        if rate != 0:
            self.fail(model, f"the kinematics change the length of the link from '{self.at}' to "
                             f"'{self.end}' (d|r|²/dt = {rate})", "at")
        if sp.simplify(model.at_rest(d[0] ** 2 + d[1] ** 2)) == 0:
            self.fail(model, "the two ends of the link coincide", "at")
