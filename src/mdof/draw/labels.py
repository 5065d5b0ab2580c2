"""Placing labels so that they overlap nothing.

A :class:`Label` is a text with the point it names and the directions it would rather
go; :func:`place` tries each direction (the preferred ones first, then the eight of the
compass) at a few distances and keeps the spot that covers the fewest drawn points and
no other label; a ``fixed`` label stays where it is put (and is placed first).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np
from matplotlib.transforms import Bbox

COMPASS = [np.array([math.cos(a), math.sin(a)]) for a in np.deg2rad([90, 0, 270, 180, 45, 315, 225, 135])]
#: Distances (points) from the anchor tried for each direction, nearest first.
DISTANCES = (3.0, 7.0, 13.0, 22.0)


@dataclass
class Label:
    """A text to place near ``anchor`` (data units), in one of the ``prefer`` directions."""
    text: str
    anchor: np.ndarray
    prefer: list
    kw: dict
    fixed: bool = False
    artist: Any = None


def overlap(a: Bbox, b: Bbox) -> float:
    """The area two boxes share."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return w * h if (w > 0 and h > 0) else 0.0


def place(ax, labels: Sequence[Label], obstacles: Sequence[tuple[np.ndarray, float]], renderer) -> None:
    """Put every label of ``ax`` where it hides least: ``obstacles`` are the drawn geometry
    as sample points (data units) with the radius (points) each stands for."""
    T = ax.transData
    pt = ax.figure.dpi / 72.0
    groups: dict[float, list] = {}
    for pts, rad in obstacles:
        groups.setdefault(rad, []).append(pts)
    obst = [(T.transform(np.vstack(v)), rad * pt) for rad, v in groups.items()]
    axbox = ax.get_window_extent(renderer)
    placed: list[Bbox] = []
    for lab in sorted(labels, key=lambda lab: not lab.fixed):
        if lab.artist is None:
            lab.artist = ax.annotate(lab.text, xy=tuple(lab.anchor), xytext=(0, 0),
                                     textcoords="offset points", zorder=8,
                                     annotation_clip=False, **lab.kw)
        if lab.fixed:
            lab.artist.set_ha(lab.kw.get("ha", "center"))
            lab.artist.set_va(lab.kw.get("va", "center"))
            placed.append(lab.artist.get_window_extent(renderer))
            continue
        _, ha, va, off = _best_spot(lab, obst, placed, axbox, renderer, pt)
        lab.artist.set_ha(ha)
        lab.artist.set_va(va)
        lab.artist.xyann = off
        placed.append(lab.artist.get_window_extent(renderer))


def _best_spot(lab: Label, obst, placed: list[Bbox], axbox, renderer, pt: float):
    """(score, ha, va, offset) of the best spot for one label."""
    # The size of the text does not depend on where it goes: measure it once.
    lab.artist.set_ha("left")
    lab.artist.set_va("bottom")
    lab.artist.xyann = (0.0, 0.0)
    bb0 = lab.artist.get_window_extent(renderer)
    w, h = bb0.width, bb0.height
    best = None
    dirs = lab.prefer + COMPASS
    for i, u in enumerate(dirs):
        for j, r in enumerate(DISTANCES):
            ha = "left" if u[0] > 0.35 else "right" if u[0] < -0.35 else "center"
            va = "bottom" if u[1] > 0.35 else "top" if u[1] < -0.35 else "center"
            x0 = bb0.x0 + r * u[0] * pt - {"left": 0.0, "center": w / 2, "right": w}[ha]
            y0 = bb0.y0 + r * u[1] * pt - {"bottom": 0.0, "center": h / 2, "top": h}[va]
            bb = Bbox.from_bounds(x0, y0, w, h)
            box = bb.padded(1.5 * pt)
            hits = 0
            for P, rad in obst:
                inside = ((P[:, 0] > box.x0 - rad) & (P[:, 0] < box.x1 + rad)
                          & (P[:, 1] > box.y0 - rad) & (P[:, 1] < box.y1 + rad))
                hits += int(inside.sum())
            over = sum(overlap(box, b) for b in placed) / max(box.width * box.height, 1.0)
            inside_axes = (axbox.x0 <= bb.x0 and bb.x1 <= axbox.x1
                           and axbox.y0 <= bb.y0 and bb.y1 <= axbox.y1)
            score = 50.0 * over + hits + (0.0 if inside_axes else 0.01) + 0.02 * i + 0.05 * j
            if best is None or score < best[0]:
                best = (score, ha, va, (r * u[0], r * u[1]))
            if hits == 0 and over == 0 and inside_axes:
                break
        if best[0] < 0.02 * len(dirs) + 0.2 and hits == 0 and over == 0 and inside_axes:
            break
    return best


def text_bounds(ax, labels: Sequence[Label], bounds: Sequence[float], renderer) -> list[float]:
    """``bounds`` (x0, x1, y0, y1, data units) grown to hold every placed label."""
    inv = ax.transData.inverted()
    b = list(bounds)
    for lab in labels:
        bb = lab.artist.get_window_extent(renderer)
        (x0, y0), (x1, y1) = inv.transform([[bb.x0, bb.y0], [bb.x1, bb.y1]])
        b = [min(b[0], x0), max(b[1], x1), min(b[2], y0), max(b[3], y1)]
    return b
