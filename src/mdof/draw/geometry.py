"""Plane geometry on numbers: unit vectors, normals, rotations, sampled polylines, hulls."""
from __future__ import annotations

import functools
import math

import numpy as np


def unit(v) -> np.ndarray:
    """``v`` scaled to length 1 (the x axis for a vector too short to have a direction)."""
    v = np.asarray(v, dtype=float)
    n = float(np.hypot(*v))
    return v / n if n > 1e-12 else np.array([1.0, 0.0])


def perp(v) -> np.ndarray:
    """``v`` turned a quarter turn counter-clockwise."""
    return np.array([-v[1], v[0]])


def rot(a: float) -> np.ndarray:
    """The 2 × 2 rotation by ``a`` radians, counter-clockwise."""
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


@functools.lru_cache(maxsize=1024)
def _fractions(n: int) -> np.ndarray:
    """``linspace(0, 1, n + 1)[1:]``, computed once per ``n`` (read-only)."""
    s = np.linspace(0, 1, n + 1)[1:]
    s.flags.writeable = False
    return s


def densify(pts: np.ndarray, step: float) -> np.ndarray:
    """The polyline ``pts`` with points added so that none is more than ``step`` from the next.

    All segments at once (a drawing samples thousands of them for its labels to keep clear
    of): point j of segment a → b is ``a + s_j (b - a)``, the same floats as one segment at a
    time."""
    pts = np.asarray(pts, dtype=float)
    if len(pts) < 2 or step <= 0:
        return pts
    d = pts[1:] - pts[:-1]
    counts = [max(1, int(math.ceil(float(np.hypot(*v)) / step))) for v in d]
    s = np.concatenate([_fractions(n) for n in counts])
    seg = np.repeat(np.arange(len(d)), counts)
    return np.vstack([pts[:1], pts[seg] + s[:, None] * d[seg]])


def hull(P: np.ndarray) -> np.ndarray:
    """The convex hull of points (counter-clockwise, monotone chain)."""
    pts = sorted(map(tuple, np.round(P, 12)))
    if len(pts) < 3:
        return np.array(pts)

    def half(points):
        h: list = []
        for p in points:
            while len(h) >= 2 and ((h[-1][0] - h[-2][0]) * (p[1] - h[-2][1])
                                   - (h[-1][1] - h[-2][1]) * (p[0] - h[-2][0])) <= 0:
                h.pop()
            h.append(p)
        return h

    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def near_segment(q: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """The distance from ``q`` to the segment from ``a`` to ``b``."""
    ab = b - a
    x = np.clip(((q - a) @ ab) / max(ab @ ab, 1e-12), 0, 1)
    return float(np.hypot(*(q - (a + x * ab))))
