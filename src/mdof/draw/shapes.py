"""Bodies as shapes: the outline of one body at one configuration, in numbers.

:class:`Shape` is the base; :class:`Block` (a rectangle), :class:`Bar` (a slender rod
between two ends), :class:`Disk`, :class:`Bob` (a point mass: a small filled circle) and
:class:`Polygon` (a plate through its points) each
say how big they are along a direction (:meth:`~Shape.half_along`), whether a point is
inside (:meth:`~Shape.contains`), where a ray from inside leaves them (:meth:`~Shape.exit`),
their outline, the points that cover them for the placing of labels
(:meth:`~Shape.samples`) and how they are drawn (:meth:`~Shape.draw`).
:func:`shape_of` builds the shape of a model's body from its ``shape`` and its points.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np
import sympy as sp
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon as _PolygonPatch, Rectangle

from ..elements import Line as LinePath
from ..model import Model
from .frame import Frame
from .geometry import densify, hull, near_segment, perp, rot, unit
from .style import BODY_FACE, INK, ROD_COLOUR


@dataclass
class Shape:
    """The outline of one body at one configuration: its mass centre and its angle (rad)."""
    body: str
    center: np.ndarray
    angle: float = 0.0

    def moved(self, d: np.ndarray) -> "Shape":
        """The same shape shifted by ``d``."""
        return replace(self, center=self.center + d)

    def half_along(self, e: np.ndarray) -> float:
        """Half the size of the shape along the unit direction e."""
        return float(np.max(np.abs((self.outline() - self.center) @ e)))

    def contains(self, p: np.ndarray, pad: float = 1e-9) -> bool:
        """Whether ``p`` is inside (a shape without an inside contains nothing)."""
        return False

    def exit(self, p: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Where the ray p + s d (s ≥ 0) leaves the shape (p itself when p is not inside)."""
        return p

    def outline(self) -> np.ndarray:
        """The outline as points (a polyline; closed shapes are not repeated at the end)."""
        raise NotImplementedError

    def extent(self) -> tuple[float, float, float, float]:
        """x min, x max, y min, y max of the outline."""
        pts = self.outline()
        return pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()

    def samples(self, step: float) -> np.ndarray:
        """Points covering the shape (outline and inside), for the placing of labels."""
        out = densify(np.vstack([self.outline(), self.outline()[:1]]), step)
        return np.vstack([out, self.center[None, :]])

    def size(self) -> float:
        """A characteristic length of the shape in a schematic (arrows, springs scale with it)."""
        x0, x1, y0, y1 = self.extent()
        return max(x1 - x0, y1 - y0) / 2

    def span(self) -> float:
        """The length a free-body diagram of the shape scales its arrows to."""
        x0, x1, y0, y1 = self.extent()
        return max(x1 - x0, y1 - y0) / 1.5

    def hits(self, pts: np.ndarray, tol: float) -> float:
        """How many of ``pts`` fall on the shape (an arrow drawn across it is a poor arrow)."""
        return 0.0

    def draw(self, cv, thick: float, alpha: float = 1.0, ls="-", gid=None) -> None:
        """Draw the shape on a :class:`~mdof.draw.canvas.Canvas` (``thick``: a bar's width, points)."""
        raise NotImplementedError


@dataclass
class Block(Shape):
    """A rectangle ``w`` × ``h``, its width along the angle."""
    w: float = 0.0
    h: float = 0.0

    @property
    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The block's unit axes (along its width, along its height)."""
        R = rot(self.angle)
        return R[:, 0], R[:, 1]

    def half_along(self, e):
        ex, ey = self.frame
        return abs(e @ ex) * self.w / 2 + abs(e @ ey) * self.h / 2

    def contains(self, p, pad=1e-9):
        ex, ey = self.frame
        d = p - self.center
        return abs(d @ ex) <= self.w / 2 + pad and abs(d @ ey) <= self.h / 2 + pad

    def exit(self, p, d):
        if not self.contains(p):
            return p
        ex, ey = self.frame
        q = np.array([(p - self.center) @ ex, (p - self.center) @ ey])
        dl = np.array([d @ ex, d @ ey])
        s = math.inf
        for i, half in ((0, self.w / 2), (1, self.h / 2)):
            if abs(dl[i]) > 1e-12:
                s = min(s, (math.copysign(half, dl[i]) - q[i]) / dl[i])
        return p + max(s, 0.0) * d

    def outline(self):
        ex, ey = self.frame
        c = self.center
        return np.array([c + sx * ex * self.w / 2 + sy * ey * self.h / 2
                         for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])

    def samples(self, step):
        ex, ey = self.frame
        nx = max(2, int(self.w / step) + 1)
        ny = max(2, int(self.h / step) + 1)
        u, v = np.meshgrid(np.linspace(-0.5, 0.5, nx) * self.w, np.linspace(-0.5, 0.5, ny) * self.h)
        return self.center + np.outer(u.ravel(), ex) + np.outer(v.ravel(), ey)

    def size(self):
        return min(self.w, self.h)

    def span(self):
        return max(self.w, self.h)

    def hits(self, pts, tol):
        return sum(1.0 for q in pts if self.contains(q, pad=-1e-6))

    def draw(self, cv, thick, alpha=1.0, ls="-", gid=None):
        corner = self.outline()[0]
        rect = Rectangle(tuple(corner), self.w, self.h, angle=math.degrees(self.angle), rotation_point="xy",
                         facecolor=BODY_FACE, edgecolor=INK, lw=1.5, zorder=4, alpha=alpha, ls=ls)
        if gid:
            rect.set_gid(gid)
        cv.ax.add_patch(rect)
        cv.mark(self.samples(cv.step))


@dataclass
class Bar(Shape):
    """A slender bar from ``ends[0]`` to ``ends[1]``; ``pin`` names the point it hangs from."""
    ends: tuple[np.ndarray, np.ndarray] = None
    pin: str | None = None

    def moved(self, d):
        return replace(self, center=self.center + d, ends=(self.ends[0] + d, self.ends[1] + d))

    @property
    def length(self) -> float:
        return float(np.hypot(*(self.ends[1] - self.ends[0])))

    def half_along(self, e):
        a, b = self.ends
        return abs(e @ (b - a)) / 2

    def outline(self):
        return np.array(self.ends)

    def samples(self, step):
        return densify(np.array(self.ends), step)

    def size(self):
        return self.length / 2.5

    def span(self):
        return self.length / 2.2

    def hits(self, pts, tol):
        A, B = self.ends
        return sum(1.0 for q in pts if near_segment(q, A, B) < tol)

    def draw(self, cv, thick, alpha=1.0, ls="-", gid=None):
        ln = Line2D(*np.array(self.ends).T, color=ROD_COLOUR, lw=thick, solid_capstyle="round",
                    zorder=4, alpha=alpha, ls=ls)
        if gid:
            ln.set_gid(gid)
        cv.ax.add_line(ln)
        cv.mark(self.samples(cv.step / 2), radius=thick / 2 + 1.0)


@dataclass
class Disk(Shape):
    """A disk of radius ``r``."""
    r: float = 0.0

    def half_along(self, e):
        return self.r

    def contains(self, p, pad=1e-9):
        return float(np.hypot(*(p - self.center))) <= self.r + pad

    def exit(self, p, d):
        if not self.contains(p):
            return p
        q = p - self.center  # solve |p + s d - c| = r
        b = q @ d
        s = -b + math.sqrt(max(b * b - (q @ q - self.r ** 2), 0.0))
        return p + s * d

    def outline(self):
        a = np.linspace(0, 2 * np.pi, 33)
        return self.center + self.r * np.c_[np.cos(a), np.sin(a)]

    def size(self):
        return 2 * self.r

    #: How the circle is filled and stroked (a bob is a small dark dot on top).
    face, stroke, layer = BODY_FACE, 1.5, 4

    def draw(self, cv, thick, alpha=1.0, ls="-", gid=None):
        c = Circle(tuple(self.center), self.r, facecolor=self.face, edgecolor=INK, lw=self.stroke,
                   zorder=self.layer, alpha=alpha, ls=ls)
        if gid:
            c.set_gid(gid)
        cv.ax.add_patch(c)
        cv.mark(self.samples(cv.step))


@dataclass
class Bob(Disk):
    """A point mass (the bob of a pendulum): a small filled circle of radius ``r``; it counts
    as larger than it is for the arrows, springs and free-body diagrams drawn round it."""

    def size(self):
        return 5 * self.r

    def span(self):
        return 8 * self.r

    def hits(self, pts, tol):
        return sum(1.0 for q in pts if self.contains(q, pad=-1e-6))

    face, stroke, layer = ROD_COLOUR, 1.2, 5


@dataclass
class Polygon(Shape):
    """A plate: the polygon through ``points`` (its corners, in order)."""
    points: np.ndarray = None

    def moved(self, d):
        return replace(self, center=self.center + d, points=self.points + d)

    def outline(self):
        return self.points

    def draw(self, cv, thick, alpha=1.0, ls="-", gid=None):
        p = _PolygonPatch(self.points, closed=True, facecolor=BODY_FACE, edgecolor=INK, lw=1.5, zorder=4,
                          alpha=alpha, ls=ls)
        cv.ax.add_patch(p)
        cv.mark(self.samples(cv.step))


# ----------------------------------------------------------------------------------------
# The shape of a model's body
# ----------------------------------------------------------------------------------------


def _block_axis(model: Model, frame: Frame, name: str) -> np.ndarray | None:
    """The direction a block slides along (from its first coordinate), if it moves."""
    b = model.body(name)
    for c in model.coordinates:
        if c.q in b.position.free_symbols:
            d = frame.vec(sp.diff(b.position, c.q))
            if np.hypot(*d) > 1e-9:
                return unit(d)
    return None


def _length(model: Model, frame: Frame, v) -> float:
    """A length of a ``shape`` entry as a number (written with the file's names: ``r``, ``2*R``)."""
    return frame.num(model.read(v) if isinstance(v, str) else v)


def _bob_radius(model: Model, frame: Frame, name: str) -> float:
    """A bob's drawn radius: a fraction of the links or joints that hold it (0.12 alone)."""
    c = frame.pos(name)
    ds = [float(np.hypot(*(frame.pos(j.at) - c))) for j in model.joints if j.body == name and j.at != name]
    ds += [float(np.hypot(*(frame.pos(j.body) - c))) for j in model.joints if j.at == name and j.body != name]
    ds = [d for d in ds if d > 1e-9]
    return 0.08 * min(ds) if ds else 0.12


def shape_of(model: Model, frame: Frame, name: str, block_scale: float = 1.0) -> Shape:
    """The outline of a body at a configuration, from its ``shape`` and its points."""
    b = model.body(name)
    s = dict(b.shape or {})
    c = frame.pos(name)
    φ = frame.num(b.angle)
    kind = s.get("type", "block")
    if kind == "disk" and "radius" in s:
        return Disk(name, c, φ, r=_length(model, frame, s["radius"]))
    if kind == "bob":
        r = _length(model, frame, s["radius"]) if "radius" in s else _bob_radius(model, frame, name)
        return Bob(name, c, φ, r=r)
    if kind == "block":
        axis = _block_axis(model, frame, name)
        a = math.atan2(axis[1], axis[0]) if axis is not None else φ
        w = frame.num(s.get("width", 1)) * block_scale
        h = frame.num(s.get("height", 0.8)) * block_scale
        return Block(name, c, a, w=w, h=h)
    if kind == "rod":
        p0 = frame.pos(s["pin"])
        return Bar(name, c, φ, ends=(p0, 2 * c - p0), pin=str(s["pin"]))
    if "length" in s:
        e = rot(φ)[:, 0] * frame.num(s["length"]) / 2
        return Bar(name, c, φ, ends=(c - e, c + e))
    if "width" in s and "height" in s:
        return Block(name, c, φ, w=frame.num(s["width"]), h=frame.num(s["height"]))
    if "radius" in s:
        return Disk(name, c, φ, r=frame.num(s["radius"]))
    # Otherwise: through the body's own points (a bar when they are in line with G).
    pts = [frame.pos(p) for p, pt in model.points.items() if pt.body == name]
    pts += [frame.pos(j.at) for j in model.joints if j.body == name and j.at != name]
    pts = [p for p in pts if np.hypot(*(p - c)) > 1e-9]
    if not pts:
        if b.kind == "particle":
            return Block(name, c, 0.0, w=0.8 * block_scale, h=0.8 * block_scale)
        return Disk(name, c, φ, r=0.3)
    P = np.array(pts) - c
    e = rot(φ)[:, 0]  # the body's own x axis, if its points lie on it
    if np.abs(P @ perp(e)).max() > 1e-6 * max(1.0, float(np.abs(P).max())):
        e = unit(P[np.argmax(np.hypot(P[:, 0], P[:, 1]))])
    off = np.abs(P @ perp(e))
    if off.max() < 1e-6 * max(1.0, float(np.abs(P).max())):
        along = P @ e
        lo, hi = min(along.min(), 0.0), max(along.max(), 0.0)
        pad = 0.08 * (hi - lo)
        return Bar(name, c, math.atan2(e[1], e[0]), ends=(c + (lo - pad) * e, c + (hi + pad) * e))
    return Polygon(name, c, φ, points=hull(np.vstack([P, [[0, 0]]])) * 1.15 + c)


def block_scale(model: Model, frame: Frame) -> float:
    """Blocks drawn smaller when their nominal size would leave no room for the springs."""
    hint = (model.drawing or {}).get("block_scale")
    if hint is not None:
        return float(hint)
    shapes = {b.name: shape_of(model, frame, b.name) for b in model.bodies}
    f = 1.0
    for e in model.elements:
        if not isinstance(e.path, LinePath):  # a twist sits at a pivot: it needs no room between bodies
            continue
        pa, pb = frame.pos(e.path.a), frame.pos(e.path.b)
        D = float(np.hypot(*(pb - pa)))
        ax = unit(pb - pa)
        half = 0.0
        for end in (e.path.a, e.path.b):
            owner = model.owner(end)
            if owner is not None and isinstance(shapes[owner], Block):
                half += shapes[owner].half_along(ax)
        if half > 0 and D > 0:
            f = min(f, 0.55 * D / half)
    return max(f, 0.05)


def size(shapes: Sequence[Shape]) -> float:
    """A characteristic length of the drawing (arrows, springs, walls scale with it)."""
    sizes = [s.size() for s in shapes]
    return float(np.median(sizes)) if sizes else 1.0
