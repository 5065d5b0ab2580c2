"""The smooth surface (or guide): it pushes ``body`` at ``at`` along a fixed unit ``normal``.

One reaction N, of unknown sign. A block (``block: {coordinate: x1}``) implies one, normal to
its axis; ``joints: {H: {type: surface, body: …, normal: [1, 0]}}`` (or ``type: guide``) adds
one.

    >>> import mdof
    >>> j = mdof.load_model("derivations/systems/sistema_1.yaml").joints[0]
    >>> j.kind, j.body, j.reactions, list(j.normal)
    ('surface', 'b1', (N_b1,), [0, 1])
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..keys import PAIR, Entry
from .base import Joint, latex_name, register


@register
@dataclass(frozen=True)
class Surface(Joint):
    kind = "surface"
    KEYS = Entry({"normal": PAIR}, required=("normal",))
    aliases = ("guide",)

    @classmethod
    def build(cls, name: str, body: str, at: str, normal: sp.Matrix, latex: str | None = None) -> "Surface":
        """The one builder of a surface (from a ``joints:`` entry or implied by a block)."""
        latex = latex_name(name) if latex is None else latex
        return cls(name, body, at, (sp.Symbol(name, real=True),), (latex,), normal)

    @classmethod
    def read(cls, reader, name, raw, body, at):
        entry = f"joints.{name}"
        if "normal" not in raw:
            reader.fail("a surface needs its normal direction", entry, "normal")
        return cls.build(name, body, at, reader.unit(raw["normal"], entry, "normal"),
                         reader.latex(raw, entry, latex_name(name)))

    def directions(self, model):
        return [(self.reactions[0], self.normal)]

    def check(self, model):
        if self.at != self.body and model.owner(self.at) != self.body:
            self.fail(model, f"point '{self.at}' is not on body '{self.body}'", "at")
        r = model.position(self.at)
        # n · dr/dt entry by entry (a 2 × 1 matrix product costs more than its arithmetic).
        # (a zero component of the normal adds nothing: 0 · ṙ would ask sympy whether ṙ is finite)
        slip = sp.simplify(sp.Add(*[u * model.dt(x) for u, x in zip(self.normal, r) if u != 0]))
        if slip != 0:
            self.fail(model, f"'{self.body}' moves across the surface (normal velocity {slip})", "normal")
