"""How each kind of element path is drawn in a schematic: one function per path kind.

An element is a law on a path (:mod:`mdof.elements`). :data:`PATHS` maps a path's ``kind`` to
the function that draws every element on paths of that kind, given the schematic's
:class:`~mdof.draw.schematic.Scene` and those elements in the model's order:

- ``line``: the element between its two points (side by side when several join the same two
  points), each drawn by its law's sketch (:data:`mdof.draw.sketches.ELEMENTS`: a zig-zag for a
  spring, a dashpot for a damper), labelled with its coefficient; the ground points it reaches
  become walls or moving supports;
- ``twist``: a torsional spring (a spiral coil) or a torsional damper (two concentric drums) at
  the pivot of its body (its centre when it has none), anchored to a hatched ground for a twist
  to the ground; between two bodies with distinct centres, on the shaft that joins them.

A new path kind adds its function here with ``@path("kind")``. Every stroke of an element has
``gid = "element:<name>"``.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np

from .canvas import hatch
from .geometry import perp, unit
from .sketches import ELEMENTS, JOINTS
from .style import COLOURS, INK
from .tex import mathtext

if TYPE_CHECKING:  # pragma: no cover
    from .schematic import Scene

#: The drawing of each path kind: fn(scene, elements on paths of that kind).
PATHS: dict[str, Callable] = {}


def path(kind: str):
    """Decorator: ``fn(scene, elements)`` draws the elements on paths of ``kind``."""
    def add(fn: Callable) -> Callable:
        if kind in PATHS:
            raise ValueError(f"a drawing for the path kind {kind!r} is already registered")
        PATHS[kind] = fn
        return fn
    return add


def draw_elements(sc: "Scene") -> None:
    """Every element of the model, each path kind by its function (lines first)."""
    by_kind: dict[str, list] = {}
    for e in sc.model.elements:
        by_kind.setdefault(e.path.kind, []).append(e)
    for kind, members in by_kind.items():
        fn = PATHS.get(kind)
        if fn is None:
            raise ValueError(f"no drawing for an element path of kind {kind!r} (known: {', '.join(sorted(PATHS))}); "
                             f"register one in mdof/draw/paths.py with @path({kind!r})")
        fn(sc, members)


# ----------------------------------------------------------------------------------------
# A line between two points
# ----------------------------------------------------------------------------------------


@path("line")
def _lines(sc: "Scene", elements: list) -> None:
    model, frame, shapes, cv, u = sc.model, sc.frame, sc.shapes, sc.cv, sc.u
    groups: dict[frozenset, list] = {}
    for e in elements:
        groups.setdefault(frozenset((e.path.a, e.path.b)), []).append(e)
    for members in groups.values():
        for i, e in enumerate(members):
            a, b = e.path.a, e.path.b
            sketch = ELEMENTS.get(e.kind)
            pa, pb = frame.pos(a), frame.pos(b)
            axis = unit(pb - pa)
            off = (i - (len(members) - 1) / 2) * 0.56 * u * perp(axis)
            amp = 0.16 * u if len(members) == 1 else 0.1 * u
            pa, pb = pa + off, pb + off
            oa, ob = model.owner(a), model.owner(b)
            if oa is not None:
                pa = shapes[oa].exit(pa, axis)
                sc.faces.setdefault(oa, []).append(axis)
            if ob is not None:
                pb = shapes[ob].exit(pb, -axis)
                sc.faces.setdefault(ob, []).append(-axis)
            sketch.draw(sc, e, pa, pb, amp)
            colour = COLOURS.get(e.kind, INK)
            mid = (pa + pb) / 2
            n = perp(axis)
            if n[1] < 0 or (abs(n[1]) < 1e-9 and n[0] < 0):
                n = -n
            cv.label(mathtext(e.latex), mid + (amp * 1.1) * n, prefer=[n], color=colour)
            for end, p, d in ((a, pa, axis), (b, pb, -axis)):
                ground_end(sc, end, p, d)


def ground_end(sc: "Scene", end: str, p: np.ndarray, d: np.ndarray) -> None:
    """An element's end at ``p`` (``d`` into the element): on a moving ground point it is a
    moving support; on a fixed one, a wall, unless a joint there draws its own support."""
    model = sc.model
    if model.owner(end) is not None:
        return
    pt = model.points.get(end)
    if pt is not None and pt.moves is not None:
        sc.bases.setdefault(end, []).append((p, d))
    elif not any(j.at == end and JOINTS.get(j.kind).at_point for j in model.joints):
        key = (end, round(float(d[0]), 6), round(float(d[1]), 6))
        sc.walls.setdefault(key, []).append(p)


# ----------------------------------------------------------------------------------------
# A twist between two bodies, or a body and the ground
# ----------------------------------------------------------------------------------------


def _centre(sc: "Scene", body: str) -> np.ndarray:
    """Where a body turns in the drawing: its fixed pivot, else its centre."""
    model = sc.model
    for j in model.joints:
        p = j.pivot(model, body)
        if p is not None:
            return np.asarray(sc.frame.pos(p), dtype=float)
    return np.asarray(sc.shapes[body].center, dtype=float)


def _spiral(c: np.ndarray, r0: float, r1: float, turns: float = 2.25, start: float = 0.0) -> np.ndarray:
    """An Archimedean spiral from radius r0 to r1 round ``c`` (a torsional spring's coil)."""
    a = np.linspace(0.0, 2 * np.pi * turns, 120)
    r = r0 + (r1 - r0) * a / a[-1]
    return c + np.column_stack([r * np.cos(a + start), r * np.sin(a + start)])


def _symbol(sc: "Scene", e, c: np.ndarray, r: float, colour: str, gid: str) -> np.ndarray:
    """The law's symbol round ``c`` of outer radius ``r``; returns its outer end (angle 0)."""
    cv = sc.cv
    if e.law.matrix == "K":
        pts = _spiral(c, 0.25 * r, r)
        cv.line(pts, color=colour, lw=1.3, zorder=7, gid=gid)
        return pts[-1]
    # A torsional damper: an inner drum turning in an outer one filled with oil.
    a = np.linspace(0.0, 2 * np.pi, 73)
    ring = np.column_stack([np.cos(a), np.sin(a)])
    cv.line(c + r * ring, color=colour, lw=1.3, zorder=7, gid=gid)
    cv.line(c + 0.55 * r * ring, color=colour, lw=2.0, zorder=7, gid=gid)
    cv.line([c, c + np.array([0.55 * r, 0.0])], color=colour, lw=1.3, zorder=7, gid=gid)
    return c + np.array([r, 0.0])


@path("twist")
def _twists(sc: "Scene", elements: list) -> None:
    cv, u = sc.cv, sc.u
    rings: dict[tuple, int] = {}  # symbols already round a centre: the next one is drawn larger
    for e in elements:
        colour = COLOURS.get(e.kind, INK)
        gid = f"element:{e.name}"
        bodies = e.path.bodies
        centres = [_centre(sc, b) for b in bodies]
        if len(bodies) == 2 and np.hypot(*(centres[1] - centres[0])) > 1e-9 * max(1.0, u):
            # Two bodies apart: the shaft between them, the symbol at its middle.
            ca, cb = centres
            axis = unit(cb - ca)
            pa = sc.shapes[bodies[0]].exit(ca, axis)
            pb = sc.shapes[bodies[1]].exit(cb, -axis)
            cv.line([pa, pb], color=colour, lw=2.4, zorder=2, gid=gid)
            mid = (pa + pb) / 2
            _symbol(sc, e, mid, 0.22 * u, colour, gid)
            n = perp(axis)
            n = -n if n[1] < 0 else n
            cv.label(mathtext(e.latex), mid + 0.3 * u * n, prefer=[n], color=colour)
            continue
        c = centres[0]
        key = (round(float(c[0]), 9), round(float(c[1]), 9))
        k = rings.get(key, 0)
        rings[key] = k + 1
        r = (0.32 + 0.14 * k) * u
        end = _symbol(sc, e, c, r, colour, gid)
        if e.path.a is None or e.path.b is None:
            # To the ground: the outer end held by a hatched support beside the centre.
            foot = end + np.array([0.3 * u, 0.0])
            cv.line([end, foot], color=colour, lw=1.3, zorder=7, gid=gid)
            hatch(cv, foot + np.array([0.0, 0.22 * u]), foot - np.array([0.0, 0.22 * u]),
                  np.array([1.0, 0.0]), 0.15 * u)
            at = foot + np.array([0.05 * u, 0.3 * u])
        else:
            at = c + np.array([0.7, 0.7]) * r
        cv.label(mathtext(e.latex), at, prefer=[(1, 1), (1, -1)], color=colour)
