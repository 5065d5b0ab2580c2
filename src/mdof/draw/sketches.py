"""How each kind of joint, element and load is drawn in a schematic: one function per kind.

Three registries, keyed by the model's ``kind`` strings: :data:`JOINTS` (``j.kind``:
``pin``, ``surface``, ``gear``), :data:`ELEMENTS` (``e.kind``: ``spring``, ``damper``) and
:data:`LOADS` (``load.kind``: ``force``, ``moment``). A new kind adds its drawing by
registering one function here, without touching the schematic::

    @JOINTS.register("rolling", stage="ground")
    def _rolling(sc, joint):
        ...

The function receives the schematic's :class:`~mdof.draw.schematic.Scene` (the canvas
``sc.cv``, the numeric ``sc.frame``, the ``sc.shapes`` of the bodies, the unit length
``sc.u``, the language ``sc.lang`` and what the steps have gathered so far) and the
model's joint, element or load; an element's function also receives its two ends, already
moved to the outline of the bodies, and the half-width ``amp``. A joint is drawn at one of
two stages: ``ground`` (before the floors and walls are drawn: it adds to them) or
``joints`` (after them, on top). Asking for a kind nobody registered raises
:class:`UnknownKind`, which names it.

A joint class may instead own its drawing (so that a new kind is one module in
:mod:`mdof.joints`, with nothing to add here): a method ``sketch(self, scene)`` that draws
with the scene's canvas only (``scene.cv.line``, ``scene.cv.arrow``, the primitives of
:mod:`mdof.draw.canvas` imported inside the method), with the class attributes
``sketch_stage`` and ``sketch_at_point``. :data:`JOINTS` falls back to it for a kind no
function is registered for::

    @register
    class Hinge(Joint):
        kind = "hinge"
        sketch_stage = "joints"

        def sketch(self, sc):
            from mdof.draw.canvas import pin
            pin(sc.cv, sc.frame.pos(self.at), 0.09 * sc.u)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from .canvas import damper, dot, hatch, pin, spring
from .geometry import perp, unit
from .shapes import Block
from .style import COLOURS, FONT, words
from .tex import mathtext, name

if TYPE_CHECKING:  # pragma: no cover
    from .schematic import Scene

STAGES = ("ground", "joints")


class UnknownKind(ValueError):
    """No drawing is registered for a kind of joint, element or load."""


@dataclass(frozen=True)
class Sketch:
    """One registered drawing: what it draws, of which kind, at which stage."""
    what: str
    kind: str
    draw: Callable
    stage: str = "joints"
    at_point: bool = False  # it draws a support at the joint's point (no wall goes there)


class Registry:
    """The drawings of one family (``joint``, ``element`` or ``load``), by kind; ``fallback``
    (a kind → :class:`Sketch` or None) is asked for a kind no function is registered for."""

    def __init__(self, what: str, fallback: Callable[[str], "Sketch | None"] | None = None):
        self.what = what
        self._sketches: dict[str, Sketch] = {}
        self._fallback = fallback

    def register(self, kind: str, stage: str = "joints", at_point: bool = False):
        """Decorator: ``fn`` draws every ``kind`` of this family."""
        if stage not in STAGES:
            raise ValueError(f"unknown stage {stage!r} for a {self.what} sketch; expected one of {', '.join(STAGES)}")

        def add(fn: Callable) -> Callable:
            if kind in self._sketches:
                raise ValueError(f"a drawing for a {self.what} of kind {kind!r} is already registered")
            self._sketches[kind] = Sketch(self.what, kind, fn, stage, at_point)
            return fn
        return add

    def get(self, kind: str) -> Sketch:
        """The drawing of ``kind`` (a registered function, else the fallback's);
        :class:`UnknownKind` naming it when there is none."""
        if kind in self._sketches:
            return self._sketches[kind]
        found = self._fallback(kind) if self._fallback is not None else None
        if found is None:
            raise UnknownKind(
                f"no drawing for a {self.what} of kind {kind!r} (known: {', '.join(self.kinds())}); "
                f"register one in mdof/draw/sketches.py with @{self.what.upper()}S.register({kind!r})"
                + (" or give its class a sketch(self, scene) method" if self._fallback is not None else ""))
        return found

    def kinds(self) -> list[str]:
        """The kinds drawn: the registered ones and those the fallback knows."""
        extra = self._fallback(None) if self._fallback is not None else []
        return sorted(set(self._sketches) | set(extra or []))

    def __contains__(self, kind: str) -> bool:
        return kind in self._sketches or (self._fallback is not None and self._fallback(kind) is not None)


def _joint_hook(kind: str | None):
    """The drawing a joint class owns (its ``sketch`` method) for ``kind``; for ``None``, the
    kinds whose class owns one."""
    from ..joints import REGISTRY

    if kind is None:
        return [k for k, cls in REGISTRY.items() if callable(getattr(cls, "sketch", None))]
    cls = REGISTRY.get(kind) if isinstance(kind, str) else None
    hook = getattr(cls, "sketch", None)
    if not callable(hook):
        return None
    stage = getattr(cls, "sketch_stage", "joints")
    if stage not in STAGES:
        raise ValueError(f"unknown sketch_stage {stage!r} of joint class {cls.__name__}; "
                         f"expected one of {', '.join(STAGES)}")
    return Sketch("joint", kind, _call_sketch, stage, bool(getattr(cls, "sketch_at_point", False)))


def _call_sketch(sc: "Scene", joint) -> None:
    joint.sketch(sc)


JOINTS = Registry("joint", fallback=_joint_hook)
ELEMENTS = Registry("element")
LOADS = Registry("load")


# ----------------------------------------------------------------------------------------
# Elements
# ----------------------------------------------------------------------------------------


@ELEMENTS.register("spring")
def _spring(sc: "Scene", e, pa, pb, amp: float) -> None:
    spring(sc.cv, pa, pb, amp, color=COLOURS[e.kind], gid=f"element:{e.name}")


@ELEMENTS.register("damper")
def _damper(sc: "Scene", e, pa, pb, amp: float) -> None:
    damper(sc.cv, pa, pb, amp, color=COLOURS[e.kind], gid=f"element:{e.name}")


# ----------------------------------------------------------------------------------------
# Joints
# ----------------------------------------------------------------------------------------


@JOINTS.register("surface", stage="ground")
def _surface(sc: "Scene", j) -> None:
    """A smooth surface or guide: a stretch of floor under the body (drawn with the others)."""
    s = sc.shapes[j.body]
    nrm = unit(sc.frame.vec(j.normal))
    t = perp(nrm)
    if isinstance(s, Block):
        c = s.center - nrm * s.half_along(nrm)
        half = s.half_along(t)
    else:
        c = sc.frame.pos(j.at)
        half = 0.5 * sc.u
    sc.floor(nrm, c, half)


@JOINTS.register("pin", at_point=True)
def _pin(sc: "Scene", j) -> None:
    """A pin: a hinge, on a hatched support when it is on the ground (named with its point)."""
    cv, u = sc.cv, sc.u
    p = sc.frame.pos(j.at)
    r = 0.09 * u
    if sc.model.owner(j.at) is None:
        s = sc.shapes[j.body]
        if np.hypot(*(p - s.center)) > 1e-9 * max(1.0, sc.u):
            away = unit(p - s.center)
            side = perp(away)
            base = p + away * 0.5 * u
            tri = np.array([p, base + side * 0.3 * u, base - side * 0.3 * u, p])
            cv.line(tri, lw=1.3, zorder=5)
            spot = p + side * 0.45 * u
        else:  # an axle (a pulley's): a bracket behind the body, away from the other bodies
            others = [x.center for x in sc.shapes.values() if x.body != j.body]
            away = unit(p - np.mean(others, axis=0)) if others else np.array([0.0, 1.0])
            away = np.array([np.sign(away[0]), 0.0]) if abs(away[0]) > abs(away[1]) else np.array([0.0, np.sign(away[1]) or 1.0])
            side = perp(away)
            base = p + away * (s.half_along(away) + 0.35 * u)
            tri = np.array([p, base + side * 0.3 * u, base - side * 0.3 * u, p])
            cv.line(tri, lw=1.3, zorder=3)
            # Named from just outside the body: from inside a large disk (a gear's) every
            # spot within reach of the label covers the body's drawing.
            spot = p + side * (s.half_along(side) + 0.1 * u)
        hatch(cv, base + side * 0.55 * u, base - side * 0.55 * u, away, 0.22 * u)
        cv.label(f"${name(j.at, sc.model)}$ ({words('pin', sc.lang)})",
                 spot, prefer=[side, -side], fontsize=FONT - 1)
    elif j.at not in sc.named:
        cv.label(f"${j.at}$", p, prefer=[(-1, 1), (1, 1)], fontsize=FONT - 1)
    sc.named.add(j.at)
    pin(cv, p, r)


@JOINTS.register("gear")
def _gear(sc: "Scene", j) -> None:
    """A gear pair: the two pitch circles (dash-dotted, as a drawing of gears shows them)
    touching at the pitch point, short teeth outside them (none where they mesh, at P), a
    stretch of their common tangent at P, the point named."""
    frame, cv, u = sc.frame, sc.cv, sc.u
    gid = f"joint:{j.name}"
    a = np.linspace(0.0, 2 * np.pi, 121)
    P = frame.vec(j.pitch_point(sc.model))
    t = unit(frame.vec(j.tangent(sc.model)))
    for body, r in zip(j.bodies, j.radii):
        c, rn = frame.pos(body), frame.num(r)
        cv.line(c + rn * np.c_[np.cos(a), np.sin(a)], lw=0.9, ls="-.", zorder=4, gid=gid)
        depth = min(0.12 * rn, 0.08 * u)
        count = max(12, int(2 * np.pi * rn / (0.12 * u)))  # teeth about as far apart on both
        for b in np.linspace(0.0, 2 * np.pi, count, endpoint=False):
            e = np.array([np.cos(b), np.sin(b)])
            if np.hypot(*(c + rn * e - P)) > 0.25 * u:
                cv.line([c + rn * e, c + (rn + depth) * e], lw=1.1, zorder=4, gid=gid)
    cv.line([P - 0.3 * u * t, P + 0.3 * u * t], lw=0.9, zorder=4, gid=gid)
    dot(cv, P, 0.05 * u, filled=True)
    if j.name not in sc.named:
        sc.named.add(j.name)
        e = perp(t)
        cv.label(f"${j.name}$", P + t * 0.1 * u, prefer=[t, -t, e], fontsize=FONT - 1)


# ----------------------------------------------------------------------------------------
# Loads
# ----------------------------------------------------------------------------------------


@LOADS.register("moment")
def _moment(sc: "Scene", load) -> None:
    """A couple: a circular arrow round the body's centre; several on one body (a shaft's
    restoring moment and a driving torque) on arcs of growing radius, each turned a little
    further, so that neither hides the other."""
    colour = COLOURS["applied"]
    s = sc.shapes[load.body]
    i = [x.name for x in sc.model.loads if x.kind == "moment" and x.body == load.body].index(load.name)
    _, pts = sc.cv.arc(s.center, (0.45 + 0.2 * i) * sc.u, -0.6 + 0.9 * i, 3.6 + 0.9 * i, color=colour,
                       gid=f"load:{load.name}")
    sc.cv.label(mathtext(load.latex), pts[-1], prefer=[(1, 1)], color=colour)


@LOADS.register("force")
def _force(sc: "Scene", load) -> None:
    """A force: an arrow from its point (from a block's face, or above it when the face is taken)."""
    colour = COLOURS["applied"]
    u = sc.u
    ell = 0.9 * u
    s = sc.shapes[load.body]
    p = sc.frame.pos(load.point)
    d = unit(sc.frame.vec(load.direction))
    if isinstance(s, Block):
        busy = any(float(f @ d) > 0.9 for f in sc.faces.get(load.body, []))
        if not busy:
            tail = s.exit(p, d)
        else:
            _, ey = s.frame
            up = ey if ey[1] >= 0 else -ey
            tail = s.center + up * sc.above(load.body) - d * ell / 2
    else:
        tail = p
    sc.cv.arrow(tail, tail + ell * d, color=colour, gid=f"load:{load.name}")
    sc.cv.label(mathtext(load.latex), tail + ell * d, prefer=[d, (0, 1)], color=colour)
