"""The pin joint: ``body`` turns about point ``at`` (of the ground or of another body).

Reactions (R_x, R_y) act on ``body`` at the pin, their opposites on the owner of ``at``. A rod
(``rod: {pin: A, …}``) implies one; ``joints: {O: {type: pin, body: …, at: A}}`` adds one.

    >>> import mdof
    >>> j = mdof.load_model("derivations/systems/sistema_2.yaml").joints[0]
    >>> j.kind, j.body, j.at, j.reactions
    ('pin', 'rod', 'O', (O_x, O_y))
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..kinematics import rotation
from .base import Joint, latex_name, register, simplified

X, Y = sp.Matrix([1, 0]), sp.Matrix([0, 1])


@register
@dataclass(frozen=True)
class Pin(Joint):
    kind = "pin"

    @classmethod
    def build(cls, name: str, body: str, at: str, latex: str | None = None) -> "Pin":
        """The one builder of a pin (from a ``joints:`` entry or implied by a rod)."""
        latex = latex_name(name) if latex is None else latex
        return cls(name, body, at, (sp.Symbol(f"{name}_x", real=True), sp.Symbol(f"{name}_y", real=True)),
                   (f"{latex}_x", f"{latex}_y"))

    @classmethod
    def read(cls, reader, name, raw, body, at):
        return cls.build(name, body, at, reader.latex(raw, f"joints.{name}", latex_name(name)))

    def directions(self, model):
        return [(self.reactions[0], X), (self.reactions[1], Y)]

    def pivot(self, model, body):
        if self.body == body and model.owner(self.at) is None:
            p = model.points.get(self.at)
            if p is not None and p.moves is None:
                return self.at
        return None

    def check(self, model):
        # The material point of the body that sits at the pin at rest must stay there.
        b = model.body(self.body)
        r_at = model.position(self.at)
        r0 = model.at_rest(r_at - b.position)
        local = rotation(-model.at_rest(b.angle)) * r0
        gap = simplified(b.position + rotation(b.angle) * local - r_at)
        if gap != sp.zeros(2, 1):
            self.fail(model, f"the kinematics of '{self.body}' do not keep it on the pin at '{self.at}' "
                             f"(gap {list(gap)})", "at")
