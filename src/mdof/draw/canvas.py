"""The drawing primitives: what one axes shows, and the strokes every figure is made of.

A :class:`Canvas` wraps an axes: each primitive (:meth:`~Canvas.line`,
:meth:`~Canvas.arrow`, :meth:`~Canvas.arc`) draws and records the points it covers, and
:meth:`~Canvas.label` queues a text for :mod:`mdof.draw.labels` to place clear of them.
Built on those: :func:`spring` (zig-zag), :func:`damper` (dashpot), :func:`hatch` (a
ground line), :func:`pin` (a hinge) and :func:`dot` (a marked point).
"""
from __future__ import annotations

import math

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch
from matplotlib.path import Path as MPath

from . import labels as _labels
from .geometry import densify, perp, unit
from .labels import Label
from .style import FONT, INK


class Canvas:
    """What one axes shows: the drawn geometry (as sample points) and the labels to place."""

    def __init__(self, ax, step: float, own: bool = False):
        self.ax = ax
        self.step = step
        # On axes of a figure made here (``own``), finish sets the limits and the box aspect
        # from the recorded bounds, and nothing reads the axes' data limits: the strokes are
        # added without updating them (add_line / add_patch compute every path's extent for
        # that, a tenth of a diagram's drawing). On given axes the limits adjust to the data
        # (aspect by "datalim"), so there they are kept.
        self._add_line = ax.add_artist if own else ax.add_line
        self._add_patch = ax.add_artist if own else ax.add_patch
        self._add_collection = ax.add_artist if own else ax.add_collection
        self.obstacles: list[tuple[np.ndarray, float]] = []  # sample points, radius (points)
        self.labels: list[Label] = []
        self.bounds = [math.inf, -math.inf, math.inf, -math.inf]

    # -- geometry ----------------------------------------------------------------------------
    def mark(self, pts, step: float | None = None, solid: bool = True, radius: float = 1.0) -> None:
        """Record drawn points: labels keep off them (``solid``) and the limits hold them."""
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        if solid:
            self.obstacles.append((densify(pts, step or self.step), radius))
        self.bounds = [min(self.bounds[0], pts[:, 0].min()), max(self.bounds[1], pts[:, 0].max()),
                       min(self.bounds[2], pts[:, 1].min()), max(self.bounds[3], pts[:, 1].max())]

    def line(self, pts, color=INK, lw=1.4, zorder=2, gid=None, **kw):
        pts = np.asarray(pts, dtype=float)
        ln = Line2D(pts[:, 0], pts[:, 1], color=color, lw=lw, zorder=zorder, **kw)
        if gid:
            ln.set_gid(gid)
        self._add_line(ln)
        self.mark(pts)
        return ln

    def lines(self, segments, color=INK, lw=1.4, zorder=2, **kw):
        """Many straight strokes as one artist (a ``LineCollection``: one to make and measure, not
        a line each), written as the lines would be (a path each, in order); each is marked."""
        segments = [np.asarray(s, dtype=float) for s in segments]
        lc = LineCollection(segments, colors=color, linewidths=lw, zorder=zorder, **kw)
        self._add_collection(lc)
        for s in segments:
            self.mark(s)
        return lc

    def arrow(self, tail, head, color=INK, lw=1.6, gid=None, zorder=6, style="-|>", scale=13):
        a = FancyArrowPatch(tuple(tail), tuple(head), arrowstyle=style, mutation_scale=scale,
                            color=color, lw=lw, shrinkA=0, shrinkB=0, zorder=zorder)
        a.mdof_ends = (np.asarray(tail, float), np.asarray(head, float))  # for tests and readers
        if gid:
            a.set_gid(gid)
        self._add_patch(a)
        self.mark(np.array([tail, head]))
        return a

    def arc(self, centre, r, a0, a1, color=INK, lw=1.5, gid=None, zorder=6, head=True):
        """A circular arrow from angle a0 to a1 (radians; a1 > a0 is counter-clockwise)."""
        a = np.linspace(a0, a1, 40)
        pts = np.asarray(centre) + r * np.c_[np.cos(a), np.sin(a)]
        path = MPath(pts)
        p = FancyArrowPatch(path=path, arrowstyle="-|>" if head else "-", mutation_scale=12,
                            color=color, lw=lw, zorder=zorder, shrinkA=0, shrinkB=0)
        if gid:
            p.set_gid(gid)
        self._add_patch(p)
        self.mark(pts)
        return p, pts

    def label(self, text, anchor, prefer=None, fixed=False, **kw) -> Label:
        """Queue a label near ``anchor`` (placed later, clear of what is drawn)."""
        kw.setdefault("fontsize", FONT)
        kw.setdefault("color", INK)
        lab = Label(text, np.asarray(anchor, dtype=float), [unit(p) for p in (prefer or [])], kw, fixed)
        self.labels.append(lab)
        if fixed:
            self.mark(np.asarray(anchor)[None, :], solid=False)
        return lab

    # -- placing -----------------------------------------------------------------------------
    def place(self, renderer) -> list:
        return _labels.place(self.ax, self.labels, self.obstacles, renderer)

    def text_bounds(self, renderer, boxes=None) -> list[float]:
        return _labels.text_bounds(self.ax, self.labels, self.bounds, renderer, boxes)


def spring(cv: Canvas, p0, p1, amp: float, coils: int = 5, color=INK, gid=None):
    """A zig-zag spring from p0 to p1, ``amp`` wide either side."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    L = float(np.hypot(*(p1 - p0)))
    e = unit(p1 - p0)
    n = perp(e)
    lead = min(0.22 * L, 0.6 * amp + 0.05 * L)
    s = np.linspace(lead, L - lead, 2 * coils + 1)
    pts = [p0, p0 + lead * e]
    for i in range(2 * coils):
        mid = (s[i] + s[i + 1]) / 2
        pts.append(p0 + mid * e + (amp if i % 2 == 0 else -amp) * n)
    pts += [p0 + (L - lead) * e, p1]
    return cv.line(np.array(pts), color=color, lw=1.3, gid=gid, zorder=3)


def damper(cv: Canvas, p0, p1, amp: float, color=INK, gid=None):
    """A dashpot from p0 (the cup) to p1 (the piston rod)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    L = float(np.hypot(*(p1 - p0)))
    e = unit(p1 - p0)
    n = perp(e)
    a, b, piston = 0.3 * L, 0.72 * L, 0.55 * L
    cv.line([p0, p0 + a * e], color=color, gid=gid)
    cup = [p0 + b * e + amp * n, p0 + a * e + amp * n, p0 + a * e - amp * n, p0 + b * e - amp * n]
    cv.line(cup, color=color, gid=gid)
    cv.line([p0 + piston * e + 0.75 * amp * n, p0 + piston * e - 0.75 * amp * n], color=color, lw=2.2, gid=gid)
    cv.line([p0 + piston * e, p1], color=color, gid=gid)


def hatch(cv: Canvas, a, b, into, depth: float, color=INK):
    """A ground line from a to b with short strokes on the side ``into`` (a unit vector)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    L = float(np.hypot(*(b - a)))
    tang = unit(b - a)
    into = unit(into)
    cv.line([a, b], color=color, lw=1.8, zorder=2)
    n = max(2, int(L / (0.8 * depth)))
    strokes = []
    for s in np.linspace(0, L, n + 1)[:-1] + 0.4 * depth:
        if s > L:
            break
        q = a + s * tang
        strokes.append([q, q + depth * into - 0.8 * depth * tang])
    # One collection (a schematic's ground is some 80 strokes), with a line's squared ends.
    cv.lines(strokes, color=color, lw=0.9, zorder=2, capstyle="projecting", joinstyle="round")


def pin(cv: Canvas, p, r: float):
    """A hinge: a small open circle of radius r at p."""
    cv.ax.add_patch(Circle(tuple(p), r, facecolor="white", edgecolor=INK, lw=1.3, zorder=7))
    cv.mark(np.asarray(p)[None, :] + r * np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [0, 0]]), radius=3.0)


def dot(cv: Canvas, p, r: float, lw: float = 1.2, filled: bool = False):
    """A marked point (a mass centre: open; a point of application: filled). Not an obstacle."""
    if filled:
        cv.ax.add_patch(Circle(tuple(p), r, facecolor=INK, edgecolor=INK, zorder=7))
    else:
        cv.ax.add_patch(Circle(tuple(p), r, facecolor="white", edgecolor=INK, lw=lw, zorder=7))
