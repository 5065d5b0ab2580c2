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


def place(ax, labels: Sequence[Label], obstacles: Sequence[tuple[np.ndarray, float]], renderer) -> list[Bbox]:
    """Put every label of ``ax`` where it hides least: ``obstacles`` are the drawn geometry
    as sample points (data units) with the radius (points) each stands for. Returns the box
    (display units) each label takes where it was put, in the order of ``labels``."""
    T = ax.transData
    pt = ax.figure.dpi / 72.0
    groups: dict[float, list] = {}
    for pts, rad in obstacles:
        groups.setdefault(rad, []).append(pts)
    obst = [(T.transform(np.vstack(v)), rad * pt) for rad, v in groups.items()]
    axbox = ax.get_window_extent(renderer)
    placed: list[Bbox] = []
    taken: dict[int, Bbox] = {}
    for lab in sorted(labels, key=lambda lab: not lab.fixed):
        if lab.artist is None:
            lab.artist = ax.annotate(lab.text, xy=tuple(lab.anchor), xytext=(0, 0),
                                     textcoords="offset points", zorder=8,
                                     annotation_clip=False, **lab.kw)
        if lab.fixed:
            lab.artist.set_ha(lab.kw.get("ha", "center"))
            lab.artist.set_va(lab.kw.get("va", "center"))
            placed.append(lab.artist.get_window_extent(renderer))
            taken[id(lab)] = placed[-1]
            continue
        _, ha, va, off = _best_spot(lab, obst, placed, axbox, renderer, pt)
        lab.artist.set_ha(ha)
        lab.artist.set_va(va)
        lab.artist.xyann = off
        placed.append(lab.artist.get_window_extent(renderer))
        taken[id(lab)] = placed[-1]
    return [taken[id(lab)] for lab in labels]


def _best_spot(lab: Label, obst, placed: list[Bbox], axbox, renderer, pt: float):
    """(score, ha, va, offset) of the best spot for one label: the spots are tried in order (each
    direction at each distance), the first that covers nothing ends the search of its direction,
    and a good enough one the whole search. The scores are computed for many spots at once
    (:func:`_scores`): the first direction's, then the others' when the search goes on."""
    # The size of the text does not depend on where it goes: measure it once.
    lab.artist.set_ha("left")
    lab.artist.set_va("bottom")
    lab.artist.xyann = (0.0, 0.0)
    bb0 = lab.artist.get_window_extent(renderer)
    dirs = lab.prefer + COMPASS
    spots = [(i, j, u, r, "left" if u[0] > 0.35 else "right" if u[0] < -0.35 else "center",
              "bottom" if u[1] > 0.35 else "top" if u[1] < -0.35 else "center")
             for i, u in enumerate(dirs) for j, r in enumerate(DISTANCES)]
    first = len(DISTANCES)
    scores, clear = _scores(spots[:first], bb0, obst, placed, axbox, pt)
    best = None
    k = 0
    for i in range(len(dirs)):
        for j in range(len(DISTANCES)):
            if k == first:
                more = _scores(spots[first:], bb0, obst, placed, axbox, pt)
                scores, clear = scores + more[0], clear + more[1]
            _, _, u, r, ha, va = spots[k]
            if best is None or scores[k] < best[0]:
                best = (scores[k], ha, va, (r * u[0], r * u[1]))
            k += 1
            if clear[k - 1]:
                break
        if best[0] < 0.02 * len(dirs) + 0.2 and clear[k - 1]:
            break
    return best


def _scores(spots, bb0, obst, placed: list[Bbox], axbox, pt: float) -> tuple[list[float], list[bool]]:
    """For each spot ``(i, j, direction, distance, ha, va)`` of a text whose box at its anchor is
    ``bb0``: its score (the drawn points its padded box covers, 50 times the share of it other
    labels cover, a hundredth if it leaves the axes, and a little for each direction and distance
    tried before) and whether it is clear (covers nothing and stays inside). Each number is
    computed as one spot at a time would (the same operations in the same order), so the same
    spot wins."""
    w, h = bb0.width, bb0.height
    I = np.array([s[0] for s in spots], dtype=float)
    J = np.array([s[1] for s in spots], dtype=float)
    U = np.array([s[2] for s in spots], dtype=float)
    R = np.array([s[3] for s in spots], dtype=float)
    dx = np.array([{"left": 0.0, "center": w / 2, "right": w}[s[4]] for s in spots])
    dy = np.array([{"bottom": 0.0, "center": h / 2, "top": h}[s[5]] for s in spots])
    x0 = bb0.x0 + R * U[:, 0] * pt - dx
    y0 = bb0.y0 + R * U[:, 1] * pt - dy
    x1, y1 = x0 + w, y0 + h  # the text's box there (Bbox.from_bounds)
    p = 1.5 * pt  # padded (Bbox.padded)
    bx0, by0, bx1, by1 = x0 + -p, y0 + -p, x1 + p, y1 + p
    hits = np.zeros(len(spots), dtype=int)
    for P, rad in obst:
        left, right, low, high = bx0 - rad, bx1 + rad, by0 - rad, by1 + rad
        # Only the points within reach of some spot can be covered by one: those, spot by spot.
        near = P[(P[:, 0] > left.min()) & (P[:, 0] < right.max()) & (P[:, 1] > low.min()) & (P[:, 1] < high.max())]
        px, py = near[:, 0][None, :], near[:, 1][None, :]
        inside = (px > left[:, None]) & (px < right[:, None]) & (py > low[:, None]) & (py < high[:, None])
        hits += inside.sum(axis=1)
    covered = np.zeros(len(spots))
    for b in placed:  # in order, as a sum of each box's overlap (labels.overlap)
        ow = np.minimum(bx1, b.x1) - np.maximum(bx0, b.x0)
        oh = np.minimum(by1, b.y1) - np.maximum(by0, b.y0)
        covered = covered + np.where((ow > 0) & (oh > 0), ow * oh, 0.0)
    over = covered / np.maximum((bx1 - bx0) * (by1 - by0), 1.0)
    inside_axes = (axbox.x0 <= x0) & (x1 <= axbox.x1) & (axbox.y0 <= y0) & (y1 <= axbox.y1)
    score = 50.0 * over + hits + np.where(inside_axes, 0.0, 0.01) + 0.02 * I + 0.05 * J
    clear = (hits == 0) & (over == 0) & inside_axes
    return [float(v) for v in score], [bool(v) for v in clear]


def text_bounds(ax, labels: Sequence[Label], bounds: Sequence[float], renderer,
                boxes: Sequence[Bbox] | None = None) -> list[float]:
    """``bounds`` (x0, x1, y0, y1, data units) grown to hold every placed label; ``boxes`` are
    the boxes :func:`place` returned, if nothing moved since (else each label is measured)."""
    inv = ax.transData.inverted()
    b = list(bounds)
    for k, lab in enumerate(labels):
        bb = boxes[k] if boxes is not None else lab.artist.get_window_extent(renderer)
        (x0, y0), (x1, y1) = inv.transform([[bb.x0, bb.y0], [bb.x1, bb.y1]])
        b = [min(b[0], x0), max(b[1], x1), min(b[2], y0), max(b[3], y1)]
    return b
