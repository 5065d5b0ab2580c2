"""How each kind of joint, element and load is drawn in a schematic: one function per kind.

Three registries, keyed by the model's ``kind`` strings: :data:`JOINTS` (``j.kind``:
``pin``, ``surface``, ``rolling``, ``link``, ``cable``, ``gear``), :data:`ELEMENTS` (``e.kind``:
``spring``, ``damper``) and :data:`LOADS` (``load.kind``: ``force``, ``moment``). This module is
the one home of their drawing: the engine's classes (:mod:`mdof.joints`, :mod:`mdof.elements`)
hold none and never import :mod:`mdof.draw`. A new kind adds its drawing by registering one
function here, without touching the schematic::

    @JOINTS.register("rolling", stage="ground")
    def _rolling(sc, joint):
        ...

The function receives the schematic's :class:`~mdof.draw.schematic.Scene` (the canvas
``sc.cv``, the numeric ``sc.frame``, the ``sc.shapes`` of the bodies, the unit length
``sc.u``, the language ``sc.lang`` and what the steps have gathered so far) and the
model's joint, element or load; an element's function also receives its two ends, already
moved to the outline of the bodies, and the half-width ``amp``. A joint is drawn at one of
two stages: ``ground`` (before the floors and walls are drawn: it adds to them) or
``joints`` (after them, on top). What else the figures need to know of a joint kind is
registered with its drawing: ``at_point`` (it draws a support at the joint's point, so no
wall goes there), ``pulls`` (the free-body diagrams draw its forces pulling away from the
body, as a string's or a cable's tension), ``on_point`` (they are drawn through their point,
never shifted across their line to clear the body: a gear's mesh force at the pitch point) and
``swing`` (``swing(joint, model) -> (end, centre)``: the point that swings about a centre, for
the curved arrow of an angle, a bob on a link). Asking for a kind nobody registered raises
:class:`UnknownKind`, which names it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from .canvas import damper, dot, hatch, pin, spring
from .geometry import perp, unit
from .shapes import Block
from .style import COLOURS, FONT, ROD_COLOUR, words
from .tex import mathtext, name

if TYPE_CHECKING:  # pragma: no cover
    from .schematic import Scene

STAGES = ("ground", "joints")


class UnknownKind(ValueError):
    """No drawing is registered for a kind of joint, element or load."""


@dataclass(frozen=True)
class Sketch:
    """One registered drawing: what it draws, of which kind, at which stage, and the hints the
    figures read for a joint kind (see the module's docstring)."""
    what: str
    kind: str
    draw: Callable
    stage: str = "joints"
    at_point: bool = False  # it draws a support at the joint's point (no wall goes there)
    pulls: bool = False  # its forces are drawn pulling away from the body (a tension)
    on_point: bool = False  # its forces are drawn at their point, never shifted off it
    swing: Callable | None = None  # (joint, model) -> (end, centre): ``end`` swings about ``centre``


class Registry:
    """The drawings of one family (``joint``, ``element`` or ``load``), by kind."""

    def __init__(self, what: str):
        self.what = what
        self._sketches: dict[str, Sketch] = {}

    def register(self, kind: str, stage: str = "joints", at_point: bool = False, pulls: bool = False,
                 on_point: bool = False, swing: Callable | None = None):
        """Decorator: ``fn`` draws every ``kind`` of this family."""
        if stage not in STAGES:
            raise ValueError(f"unknown stage {stage!r} for a {self.what} sketch; expected one of {', '.join(STAGES)}")

        def add(fn: Callable) -> Callable:
            if kind in self._sketches:
                raise ValueError(f"a drawing for a {self.what} of kind {kind!r} is already registered")
            self._sketches[kind] = Sketch(self.what, kind, fn, stage, at_point, pulls, on_point, swing)
            return fn
        return add

    def get(self, kind: str) -> Sketch:
        """The drawing of ``kind``; :class:`UnknownKind` naming it when there is none."""
        if kind not in self._sketches:
            raise UnknownKind(
                f"no drawing for a {self.what} of kind {kind!r} (known: {', '.join(self.kinds())}); "
                f"register one in mdof/draw/sketches.py with @{self.what.upper()}S.register({kind!r})")
        return self._sketches[kind]

    def kinds(self) -> list[str]:
        """The kinds drawn."""
        return sorted(self._sketches)

    def __contains__(self, kind: str) -> bool:
        return kind in self._sketches


JOINTS = Registry("joint")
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


@JOINTS.register("gear", on_point=True)  # the mesh force at the pitch point, along the tangent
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


@JOINTS.register("rolling", stage="ground")  # its floor joins the others
def _rolling(sc: "Scene", j) -> None:
    """A wheel rolling without slipping: the rough floor under the body, and the contact
    point, named."""
    nrm = unit(sc.frame.vec(j.normal))
    c = sc.frame.pos(j.body) - nrm * sc.frame.num(j.radius)  # G − radius · normal
    sc.floor(nrm, c, max(sc.frame.num(j.radius), 0.5 * sc.u), word="rough")
    dot(sc.cv, c, 0.05 * sc.u, filled=True)
    sc.cv.mark(c[None, :])
    if j.name not in sc.named:
        sc.named.add(j.name)
        sc.cv.label(f"${j.name}$", c + nrm * 0.05 * sc.u, prefer=[(1, 1), (-1, 1)], fontsize=10)


def _link_swing(j, model) -> tuple[str, str]:
    """For the drawing of an angle: a link's ``end`` swings about its ``at``."""
    return j.end, j.at


# Drawn before the floors (a floor it crosses leaves a gap for it); on the ground it draws its
# own support at ``at``; its tension pulls.
@JOINTS.register("link", stage="ground", at_point=True, pulls=True, swing=_link_swing)
def _link(sc: "Scene", j) -> None:
    """A link or a string: a thin rod from ``at`` to the body's outline; a pin at ``at``, on a
    hatched support when ``at`` is on the ground."""
    model, cv, u = sc.model, sc.cv, sc.u
    a, b = sc.frame.pos(j.at), sc.frame.pos(j.end)
    e = unit(b - a)  # from the anchor to the body
    ends = [a, b]
    for i, (point, into) in enumerate(((j.at, e), (j.end, -e))):
        owner = model.owner(point)
        if owner is not None and point == owner:  # a body's centre: start at its outline
            ends[i] = sc.shapes[owner].exit(ends[i], into)
    cv.line(ends, color=ROD_COLOUR, lw=1.6, zorder=3, gid=f"joint:{j.name}", solid_capstyle="round")
    sc.crossings.append(ends)
    if model.owner(j.at) is None:
        up = -e
        side = perp(up)
        top = a + up * 0.35 * u
        cv.line([a, top], lw=1.3, zorder=3)
        hatch(cv, top + side * 0.45 * u, top - side * 0.45 * u, up, 0.2 * u)
    if model.owner(j.at) != j.at:
        pin(cv, a, 0.07 * u)
        if j.at not in sc.named:
            sc.named.add(j.at)
            side = perp(e)
            cv.label(f"${j.at}$", a, prefer=[side, -side], fontsize=10)


@JOINTS.register("cable", pulls=True)  # its tension pulls
def _cable(sc: "Scene", j) -> None:
    """A cable: wound on the pulley's rim up to the tangent point, then straight along its
    direction to the body's outline."""
    model, frame, cv = sc.model, sc.frame, sc.cv
    P = frame.vec(j.tangent_point(model))
    O = frame.pos(j.pulley)
    d = unit(frame.vec(j.direction))
    end = frame.pos(j.at)
    owner = model.owner(j.at)
    if owner is not None and j.at == owner:
        end = sc.shapes[owner].exit(end, -d)
    gid = f"joint:{j.name}"
    cv.line([P, end], lw=1.5, zorder=3, gid=gid)
    # A quarter turn of cable on the rim, ending at P (it arrives tangent to the rim).
    r = float(np.hypot(*(P - O)))
    a1 = float(np.arctan2(*(P - O)[::-1]))
    r0 = P - O
    turn = 1.0 if r0[0] * d[1] - r0[1] * d[0] < 0 else -1.0  # the side the cable comes from
    a = np.linspace(a1 + turn * np.pi / 2, a1, 16)
    cv.line(O + (r + 0.012 * sc.u) * np.c_[np.cos(a), np.sin(a)], lw=1.5, zorder=5, gid=gid)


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
