"""What every joint is: :class:`Joint`, the registry of joint kinds, and their shared helpers.

A joint joins a body to the ground or to another body and carries unknown reactions. Each kind
is a small subclass (modelled on ``sympy.physics.mechanics.Joint``) that owns, through a few
hooks:

* :meth:`Joint.read` — reading its entry of the model file (``joints: {NAME: {type: KIND, …}}``),
  whose keys beyond the ones every joint has (``common``, :data:`COMMON` unless the kind names
  its bodies otherwise) it declares in ``KEYS`` (:mod:`mdof.keys`: the reader refuses any other
  key, ``mdof schema`` publishes them); :meth:`Joint.subject` reads which body it is on and
  where (``body`` and ``at``, unless the kind reads them otherwise: a gear pair's ``bodies``);
* its reaction symbols and their LaTeX names (``reactions``, ``latex``);
* :meth:`Joint.forces` — the :class:`~mdof.forces.Force` records it puts on each body's
  free-body diagram (by default the reactions along :meth:`Joint.directions` at ``at``);
* :meth:`Joint.check` — that the model's kinematics respect it (raise :class:`ModelError`);
* :meth:`Joint.pivot` — the fixed point a body turns about, when the joint gives one;
* ``kind`` — the name written in the file, by which :mod:`mdof.draw.sketches` finds its
  drawing too (the engine holds no drawing code and never imports :mod:`mdof.draw`).

An ideal joint does no work, so the Lagrange route needs nothing from it: its constraint is in
the kinematics (positions and angles of the bodies in terms of the coordinates).

Adding a kind: a module in :mod:`mdof.joints` with a subclass decorated by :func:`register`,
imported from ``mdof/joints/__init__.py``, and its drawing, one function registered in
:mod:`mdof.draw.sketches`.

    >>> sorted(REGISTRY)
    ['cable', 'gear', 'guide', 'link', 'pin', 'rolling', 'surface']
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import sympy as sp

from ..errors import ModelError
from ..forces import Force
from ..keys import NAME, TEXT, Entry

#: Joint kinds by the name written in a model file (``type: pin``).
REGISTRY: dict[str, type["Joint"]] = {}

#: The keys of every joint's entry (the reader reads ``type``, ``body`` and ``at``; each kind its
#: ``latex``); a kind adds its own in ``KEYS``.
COMMON = Entry({"type": NAME, "body": NAME, "at": NAME, "latex": TEXT}, required=("type", "body"))


def register(cls: type["Joint"]) -> type["Joint"]:
    """Class decorator: make a joint kind (and its aliases) readable from a model file."""
    for name in (cls.kind, *cls.aliases):
        if name in REGISTRY:
            raise ValueError(f"joint kind {name!r} registered twice")
        REGISTRY[name] = cls
    return cls


def latex_name(name: str) -> str:
    """``N_b1`` → ``N_{b1}``; ``O`` → ``O``.

    >>> latex_name("N_b1")
    'N_{b1}'
    """
    if "_" in name:
        head, tail = name.split("_", 1)
        return f"{head}_{{{tail}}}"
    return name


def simplified(v: sp.Matrix) -> sp.Matrix:
    return v.applyfunc(lambda e: sp.simplify(sp.expand(e)))


@dataclass(frozen=True)
class Joint:
    """A joint on ``body`` at point ``at`` (a point name, or a body name for its centre) with
    its reaction symbols and their LaTeX names. ``normal`` is the fixed unit normal of a
    surface (None for the kinds that have none)."""
    name: str
    body: str
    at: str
    reactions: tuple[sp.Symbol, ...]
    latex: tuple[str, ...]
    normal: sp.Matrix | None = None

    kind: ClassVar[str] = ""
    aliases: ClassVar[tuple[str, ...]] = ()
    #: The keys its entry takes besides ``common``.
    KEYS: ClassVar[Entry] = Entry({})
    #: The keys every joint of the kind shares: :data:`COMMON` (a kind that does not read
    #: ``body`` and ``at`` replaces it).
    common: ClassVar[Entry] = COMMON

    # -- reading -------------------------------------------------------------------------------
    @classmethod
    def subject(cls, reader, name: str, raw: dict) -> tuple[str, str]:
        """(body, at) of a ``joints:`` entry, checked: ``body`` a body of the model, ``at`` a
        point or a body (the body's centre when left out)."""
        entry = f"joints.{name}"
        body = raw.get("body")
        if not isinstance(body, str) or body not in reader.model._bodies:
            reader.fail(f"unknown body {body!r}", entry, "body")
        return body, reader.point_ref(raw.get("at", body), entry, "at")

    @classmethod
    def read(cls, reader, name: str, raw: dict, body: str, at: str) -> "Joint":
        """The joint of a ``joints:`` entry; ``body`` and ``at`` are already checked names.
        ``reader`` offers ``expr``, ``unit``, ``positive``, ``point_ref``, ``latex``, ``fail`` and ``model``."""
        raise NotImplementedError

    # -- the free-body diagram -----------------------------------------------------------------
    def directions(self, model) -> list[tuple[sp.Symbol, sp.Matrix]]:
        """Each reaction with the unit vector it acts along on ``body`` (its opposite acts on
        the owner of ``at``)."""
        raise NotImplementedError

    def forces(self, model) -> list[Force]:
        """The reactions on ``body`` at ``at``, and their opposites on the body ``at`` is on."""
        r = model.position(self.at)
        other = model.owner(self.at)
        out = []
        for R, d in self.directions(model):
            out.append(Force(self.body, "reaction", self.name, self.at, r, R, d))
            if other is not None and other != self.body:
                out.append(Force(other, "reaction", self.name, self.at, r, R, -d))
        return out

    def pivot(self, model, body: str) -> str | None:
        """The fixed ground point ``body`` turns about through this joint, if any."""
        return None

    # -- checks --------------------------------------------------------------------------------
    def check(self, model) -> None:
        """Raise :class:`ModelError` when the model's kinematics do not respect the joint."""

    def fail(self, model, message: str, field: str | None = None):
        raise ModelError(message, file=model.source, entry=f"joints.{self.name}", field=field)

