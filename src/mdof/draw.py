"""Figures: the system's schematic, its free-body diagrams and response plots.

Everything is drawn from the model and the free-body route, nothing is written for one
system: the same code draws every model file. Computing and plotting are kept apart,
in the style of the vibration toolbox: each ``plot_*(…, ax=None, lang="es")`` draws on
the given axes (or on a new :class:`matplotlib.figure.Figure`, never pyplot's state)
and returns the axes it drew on; response plots take numbers (arrays) computed
elsewhere. Words come from a small dictionary in Spanish (``es``) or English (``en``);
symbols come from the model's LaTeX names (mathtext).

* :func:`plot_schematic` — the system at equilibrium: walls and floors (hatched), blocks,
  rods and their pins, springs, dampers, applied loads, moving supports, dimensions of
  the rods and the positive sense of every coordinate.
* :func:`plot_free_body` / :func:`plot_free_bodies` — one body apart (or every body side
  by side), with exactly the forces of ``FreeBodyMethod.forces[body]``: each arrow is
  tagged ``gid = "force:<source>"`` so a drawn force the equations did not use cannot
  exist. For a rigid body the effective forces (m a_G and I_G α) are drawn beside it,
  after an "=".
* :func:`plot_modes`, :func:`plot_response`, :func:`plot_frequency_response` — mode
  shapes, time responses (several computations overlaid) and frequency responses.
* :func:`save_svg` — a reproducible SVG (same figure, same bytes).

Drawing hints come from the model file's ``drawing:`` section::

    drawing:
      values: {L: 3}          # numbers for symbolic lengths (default: every parameter = 1)
      displaced: {theta: 0.3} # the generic configuration of the free-body diagrams (rad)
      block_scale: 0.8        # size of the blocks (default: shrunk to leave room for springs)

Example::

    >>> from mdof.model import load_model
    >>> from mdof.fbd import FreeBodyMethod
    >>> from mdof import draw
    >>> model = load_model("derivations/systems/sistema_2.yaml")          # doctest: +SKIP
    >>> ax = draw.plot_schematic(model, lang="en")                         # doctest: +SKIP
    >>> draw.save_svg(ax.figure, "schematic.en.svg")                       # doctest: +SKIP
    >>> fig = draw.plot_free_bodies(FreeBodyMethod(model), lang="es")      # doctest: +SKIP
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import matplotlib
import numpy as np
import sympy as sp
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Polygon, Rectangle
from matplotlib.path import Path as MPath
from matplotlib.transforms import Bbox
from sympy.printing.latex import LatexPrinter

from .model import Model
from .model import t as _t

__all__ = ["plot_schematic", "plot_free_body", "plot_free_bodies", "plot_modes", "plot_response",
           "plot_frequency_response", "plot_linearity_error", "save_svg", "words", "SVG_HASHSALT"]

#: Salt of the SVG ids, so that two saves of one figure give the same bytes.
SVG_HASHSALT = "mdof-figures"

# ----------------------------------------------------------------------------------------
# Words
# ----------------------------------------------------------------------------------------

_WORDS: dict[str, tuple[str, str]] = {
    "wall": ("pared", "wall"),
    "pin": ("pasador", "pin"),
    "smooth": ("superficie lisa", "smooth surface"),
    "guide": ("guía lisa", "smooth guide"),
    "reaction": ("reacción", "reaction"),
    "reactions": ("reacciones", "reactions"),
    "weight": ("peso", "weight"),
    "elastic": ("resortes y amortiguadores", "springs and dampers"),
    "applied": ("cargas aplicadas", "applied loads"),
    "external": ("fuerzas externas", "external forces"),
    "effective": ("fuerzas efectivas", "effective forces"),
    "mode": ("modo", "mode"),
    "modal": ("componente modal (máx. = 1)", "modal component (max. = 1)"),
    "coordinate": ("coordenada", "coordinate"),
    "time": ("tiempo $t$ (s)", "time $t$ (s)"),
    "response": ("respuesta", "response"),
    "frequency": ("frecuencia de excitación $\\omega$ (rad/s)", "excitation frequency $\\omega$ (rad/s)"),
    "amplitude": ("amplitud", "amplitude"),
    "natural": ("frecuencia natural", "natural frequency"),
    "maxdiff": ("máx. |diferencia| con", "max. |difference| from"),
    "initial_amplitude": ("amplitud inicial", "initial amplitude"),
    "linear_error": ("error del modelo lineal (%)", "error of the linear model (%)"),
}
_LANGS = ("es", "en")


def words(key: str, lang: str = "es") -> str:
    """A word of the figures in ``lang`` (``"es"`` or ``"en"``)."""
    if lang not in _LANGS:
        raise ValueError(f"unknown language {lang!r} (es, en)")
    return _WORDS[key][_LANGS.index(lang)]


_COLOURS = {"spring": "#1f5fa8", "damper": "#1f5fa8", "applied": "#1e7d45", "moment": "#1e7d45",
            "weight": "#222222", "reaction": "#c0392b", "effective": "#7d3c98"}
_LEGEND_KEYS = {"spring": "elastic", "damper": "elastic", "applied": "applied", "moment": "applied",
                "weight": "weight", "reaction": "reactions", "effective": "effective"}
_BODY_FACE = "#d9dee5"
_ROD_COLOUR = "#56606b"
_INK = "#222222"
_FONT = 11

# ----------------------------------------------------------------------------------------
# LaTeX of expressions
# ----------------------------------------------------------------------------------------


class _Printer(LatexPrinter):
    """sympy's LaTeX with the positive terms of a sum first: ``x_2 - x_1``, not ``- x_1 + x_2``."""

    def _as_ordered_terms(self, expr, order=None):
        terms = list(super()._as_ordered_terms(expr, order=order))
        if isinstance(expr, sp.Add):
            terms.sort(key=lambda a: bool(a.could_extract_minus_sign()))
        return terms

    def _print_Mul(self, expr):
        c, rest = expr.as_coeff_Mul()
        if c.is_Rational and c.q != 1 and rest != 1:
            sign = "- " if c < 0 else ""
            body = self._print(rest)
            if isinstance(rest, sp.Add):
                body = rf"\left({body}\right)"
            if self._settings.get("fold_short_frac"):
                head = "" if abs(c.p) == 1 else f"{abs(c.p)} "
                return rf"{sign}{head}{body}/{c.q}"
            return rf"{sign}\frac{{{abs(c.p)}}}{{{c.q}}} {body}"
        return super()._print_Mul(expr)


def _names(model: Model) -> tuple[dict, dict]:
    """LaTeX names of every symbol, and the substitution of inputs y(t) by named symbols."""
    names = dict(model.symbol_names)
    for c in model.coordinates:  # \dot{x}_{2} rather than \dot{x_2}: the dot over the letter
        m = re.fullmatch(r"([A-Za-z]|\\[A-Za-z]+)_(\{[^{}]*\}|[A-Za-z0-9])", c.latex.strip())
        if m:
            base, sub = m.groups()
            sub = sub if sub.startswith("{") else "{" + sub + "}"
            names[c.qd] = rf"\dot{{{base}}}_{sub}"
            names[c.qdd] = rf"\ddot{{{base}}}_{sub}"
    inputs = {}
    for i in model.inputs:
        s = sp.Symbol(f"_input_{i.name}")
        inputs[i.expr] = s
        names[s] = f"{i.latex}(t)"
    return names, inputs


def _tex(expr, model: Model, fold: bool = False) -> str:
    """The LaTeX of an expression with the model's names (no dollars)."""
    names, inputs = _names(model)
    expr = sp.sympify(expr).xreplace(inputs)
    printer = _Printer({"symbol_names": names, "fold_func_brackets": True, "fold_short_frac": fold})
    return printer.doprint(expr)


def _math(s: str) -> str:
    s = str(s).strip()
    return s if (s.startswith("$") and s.endswith("$") and len(s) > 1) else f"${s}$"


def _negative(expr: sp.Expr) -> bool:
    """Every term of the expanded expression carries a minus sign."""
    terms = sp.Add.make_args(sp.expand(expr))
    return expr != 0 and all(bool(a.could_extract_minus_sign()) for a in terms)


def _display(magnitude: sp.Expr, direction: np.ndarray) -> tuple[sp.Expr, np.ndarray]:
    """A force as drawn: a magnitude that reads positive (``k x_3`` rather than ``-k x_3``)
    with its arrow turned accordingly, common factors taken out (``2 k (x_2 - x_1)``)."""
    e = sp.expand(magnitude)
    d = np.asarray(direction, dtype=float)
    if _negative(e):
        e, d = -e, -d
    return sp.factor_terms(e), d


# ----------------------------------------------------------------------------------------
# Numbers: a configuration of the model
# ----------------------------------------------------------------------------------------


def _values(model: Model) -> dict[sp.Symbol, float]:
    """Numbers for the parameters when drawing: ``drawing.values``, otherwise 1."""
    hint = dict((model.drawing or {}).get("values") or {})
    out = {}
    for p in model.parameters:
        v = hint.get(p.name, 1.0)
        try:
            out[p.symbol] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{model.source}: drawing.values.{p.name}: expected a number, got {v!r}") from None
    return out


class _Frame:
    """The model evaluated at one configuration (coordinates given, rates and inputs zero)."""

    def __init__(self, model: Model, config: Mapping[sp.Symbol, float] | None = None):
        self.model = model
        sub: dict[Any, Any] = dict(_values(model))
        config = config or {}
        for c in model.coordinates:
            sub[c.q] = float(config.get(c.q, 0.0))
            sub[c.qd] = 0.0
            sub[c.qdd] = 0.0
        for i in model.inputs:
            sub[i.expr] = 0.0
        sub[_t] = 0.0
        self.sub = sub

    def num(self, expr) -> float:
        v = sp.sympify(sp.sympify(expr).xreplace(self.sub))
        return float(v) if v.is_Number else float(v.evalf())

    def pos(self, point: str) -> np.ndarray:
        r = self.model.position(point)
        return np.array([self.num(r[0]), self.num(r[1])])

    def vec(self, v) -> np.ndarray:
        return np.array([self.num(v[0]), self.num(v[1])])


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    n = float(np.hypot(*v))
    return v / n if n > 1e-12 else np.array([1.0, 0.0])


def _perp(v) -> np.ndarray:
    return np.array([-v[1], v[0]])


def _rot(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


# ----------------------------------------------------------------------------------------
# Bodies as shapes
# ----------------------------------------------------------------------------------------


@dataclass
class _Shape:
    """The outline of one body at one configuration (numbers)."""
    body: str
    kind: str  # block, bar, disk, poly
    center: np.ndarray
    angle: float = 0.0
    w: float = 0.0
    h: float = 0.0
    ends: tuple[np.ndarray, np.ndarray] | None = None
    r: float = 0.0
    poly: np.ndarray | None = None
    pin: str | None = None

    def moved(self, d: np.ndarray) -> "_Shape":
        out = _Shape(**{k: getattr(self, k) for k in self.__dataclass_fields__})
        out.center = self.center + d
        if self.ends is not None:
            out.ends = (self.ends[0] + d, self.ends[1] + d)
        if self.poly is not None:
            out.poly = self.poly + d
        return out

    @property
    def frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The block's unit axes (along its width, along its height)."""
        R = _rot(self.angle)
        return R[:, 0], R[:, 1]

    def half_along(self, e: np.ndarray) -> float:
        """Half the size of the shape along the unit direction e."""
        if self.kind == "block":
            ex, ey = self.frame
            return abs(e @ ex) * self.w / 2 + abs(e @ ey) * self.h / 2
        if self.kind == "bar":
            a, b = self.ends
            return abs(e @ (b - a)) / 2
        if self.kind == "disk":
            return self.r
        return float(np.max(np.abs((self.poly - self.center) @ e)))

    def contains(self, p: np.ndarray, pad: float = 1e-9) -> bool:
        if self.kind == "block":
            ex, ey = self.frame
            d = p - self.center
            return abs(d @ ex) <= self.w / 2 + pad and abs(d @ ey) <= self.h / 2 + pad
        if self.kind == "disk":
            return float(np.hypot(*(p - self.center))) <= self.r + pad
        return False

    def exit(self, p: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Where the ray p + s d (s ≥ 0) leaves the block (p itself for other shapes)."""
        if self.kind == "disk" and self.contains(p):
            # solve |p + s d - c| = r
            q = p - self.center
            b = q @ d
            s = -b + math.sqrt(max(b * b - (q @ q - self.r ** 2), 0.0))
            return p + s * d
        if self.kind != "block" or not self.contains(p):
            return p
        ex, ey = self.frame
        q = np.array([(p - self.center) @ ex, (p - self.center) @ ey])
        dl = np.array([d @ ex, d @ ey])
        s = math.inf
        for i, half in ((0, self.w / 2), (1, self.h / 2)):
            if abs(dl[i]) > 1e-12:
                s = min(s, (math.copysign(half, dl[i]) - q[i]) / dl[i])
        return p + max(s, 0.0) * d

    def extent(self) -> tuple[float, float, float, float]:
        pts = self.outline()
        return pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()

    def outline(self) -> np.ndarray:
        if self.kind == "block":
            ex, ey = self.frame
            c = self.center
            return np.array([c + sx * ex * self.w / 2 + sy * ey * self.h / 2
                             for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
        if self.kind == "bar":
            return np.array(self.ends)
        if self.kind == "disk":
            a = np.linspace(0, 2 * np.pi, 33)
            return self.center + self.r * np.c_[np.cos(a), np.sin(a)]
        return self.poly

    def samples(self, step: float) -> np.ndarray:
        """Points covering the shape (outline and inside), for the placing of labels."""
        if self.kind == "bar":
            return _densify(np.array(self.ends), step)
        if self.kind == "block":
            ex, ey = self.frame
            nx = max(2, int(self.w / step) + 1)
            ny = max(2, int(self.h / step) + 1)
            u, v = np.meshgrid(np.linspace(-0.5, 0.5, nx) * self.w, np.linspace(-0.5, 0.5, ny) * self.h)
            return self.center + np.outer(u.ravel(), ex) + np.outer(v.ravel(), ey)
        out = _densify(np.vstack([self.outline(), self.outline()[:1]]), step)
        return np.vstack([out, self.center[None, :]])


def _densify(pts: np.ndarray, step: float) -> np.ndarray:
    pts = np.asarray(pts, dtype=float)
    if len(pts) < 2 or step <= 0:
        return pts
    out = [pts[:1]]
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(math.ceil(float(np.hypot(*(b - a))) / step)))
        s = np.linspace(0, 1, n + 1)[1:]
        out.append(a + np.outer(s, b - a))
    return np.vstack(out)


def _block_axis(model: Model, frame: _Frame, name: str) -> np.ndarray | None:
    b = model.body(name)
    for c in model.coordinates:
        if c.q in b.position.free_symbols:
            d = frame.vec(sp.diff(b.position, c.q))
            if np.hypot(*d) > 1e-9:
                return _unit(d)
    return None


def _shape(model: Model, frame: _Frame, name: str, block_scale: float = 1.0) -> _Shape:
    """The outline of a body at a configuration, from its ``shape`` and its points."""
    b = model.body(name)
    s = dict(b.shape or {})
    c = frame.pos(name)
    φ = frame.num(b.angle)
    kind = s.get("type", "block")
    if kind == "block":
        axis = _block_axis(model, frame, name)
        a = math.atan2(axis[1], axis[0]) if axis is not None else φ
        w = frame.num(s.get("width", 1)) * block_scale
        h = frame.num(s.get("height", 0.8)) * block_scale
        return _Shape(name, "block", c, a, w, h)
    if kind == "rod":
        p0 = frame.pos(s["pin"])
        return _Shape(name, "bar", c, φ, ends=(p0, 2 * c - p0), pin=str(s["pin"]))
    if "length" in s:
        e = _rot(φ)[:, 0] * frame.num(s["length"]) / 2
        return _Shape(name, "bar", c, φ, ends=(c - e, c + e))
    if "width" in s and "height" in s:
        return _Shape(name, "block", c, φ, frame.num(s["width"]), frame.num(s["height"]))
    if "radius" in s:
        return _Shape(name, "disk", c, φ, r=frame.num(s["radius"]))
    # Otherwise: through the body's own points (a bar when they are in line with G).
    pts = [frame.pos(p) for p, pt in model.points.items() if pt.body == name]
    pts += [frame.pos(j.at) for j in model.joints if j.body == name and j.at != name]
    pts = [p for p in pts if np.hypot(*(p - c)) > 1e-9]
    if not pts:
        if b.kind == "particle":
            return _Shape(name, "block", c, 0.0, 0.8 * block_scale, 0.8 * block_scale)
        return _Shape(name, "disk", c, φ, r=0.3)
    P = np.array(pts) - c
    e = _rot(φ)[:, 0]  # the body's own x axis, if its points lie on it
    if np.abs(P @ _perp(e)).max() > 1e-6 * max(1.0, float(np.abs(P).max())):
        e = _unit(P[np.argmax(np.hypot(P[:, 0], P[:, 1]))])
    off = np.abs(P @ _perp(e))
    if off.max() < 1e-6 * max(1.0, float(np.abs(P).max())):
        along = P @ e
        lo, hi = min(along.min(), 0.0), max(along.max(), 0.0)
        pad = 0.08 * (hi - lo)
        return _Shape(name, "bar", c, math.atan2(e[1], e[0]), ends=(c + (lo - pad) * e, c + (hi + pad) * e))
    hull = _hull(np.vstack([P, [[0, 0]]])) * 1.15 + c
    return _Shape(name, "poly", c, φ, poly=hull)


def _hull(P: np.ndarray) -> np.ndarray:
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


def _block_scale(model: Model, frame: _Frame) -> float:
    """Blocks drawn smaller when their nominal size would leave no room for the springs."""
    hint = (model.drawing or {}).get("block_scale")
    if hint is not None:
        return float(hint)
    shapes = {b.name: _shape(model, frame, b.name) for b in model.bodies}
    f = 1.0
    for e in model.springs + model.dampers:
        pa, pb = frame.pos(e.a), frame.pos(e.b)
        D = float(np.hypot(*(pb - pa)))
        ax = _unit(pb - pa)
        half = 0.0
        for end in (e.a, e.b):
            owner = model.owner(end)
            if owner is not None and shapes[owner].kind == "block":
                half += shapes[owner].half_along(ax)
        if half > 0 and D > 0:
            f = min(f, 0.55 * D / half)
    return max(f, 0.05)


def _size(shapes: Sequence[_Shape]) -> float:
    """A characteristic length of the drawing (arrows, springs, walls scale with it)."""
    sizes = []
    for s in shapes:
        if s.kind == "block":
            sizes.append(min(s.w, s.h))
        elif s.kind == "bar":
            sizes.append(float(np.hypot(*(s.ends[1] - s.ends[0]))) / 2.5)
        elif s.kind == "disk":
            sizes.append(2 * s.r)
        else:
            x0, x1, y0, y1 = s.extent()
            sizes.append(max(x1 - x0, y1 - y0) / 2)
    return float(np.median(sizes)) if sizes else 1.0


# ----------------------------------------------------------------------------------------
# Placing labels so that they overlap nothing
# ----------------------------------------------------------------------------------------

_COMPASS = [np.array([math.cos(a), math.sin(a)]) for a in np.deg2rad([90, 0, 270, 180, 45, 315, 225, 135])]


@dataclass
class _Label:
    text: str
    anchor: np.ndarray
    prefer: list
    kw: dict
    fixed: bool = False
    artist: Any = None


class _Canvas:
    """What one axes shows: the drawn geometry (as sample points) and the labels to place."""

    def __init__(self, ax, step: float):
        self.ax = ax
        self.step = step
        self.obstacles: list[tuple[np.ndarray, float]] = []  # sample points, radius (points)
        self.labels: list[_Label] = []
        self.bounds = [math.inf, -math.inf, math.inf, -math.inf]

    # -- geometry ----------------------------------------------------------------------------
    def mark(self, pts, step: float | None = None, solid: bool = True, radius: float = 1.0) -> None:
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        if solid:
            self.obstacles.append((_densify(pts, step or self.step), radius))
        self.bounds = [min(self.bounds[0], pts[:, 0].min()), max(self.bounds[1], pts[:, 0].max()),
                       min(self.bounds[2], pts[:, 1].min()), max(self.bounds[3], pts[:, 1].max())]

    def line(self, pts, color=_INK, lw=1.4, zorder=2, gid=None, **kw):
        pts = np.asarray(pts, dtype=float)
        ln = Line2D(pts[:, 0], pts[:, 1], color=color, lw=lw, zorder=zorder, **kw)
        if gid:
            ln.set_gid(gid)
        self.ax.add_line(ln)
        self.mark(pts)
        return ln

    def arrow(self, tail, head, color=_INK, lw=1.6, gid=None, zorder=6, style="-|>", scale=13):
        a = FancyArrowPatch(tuple(tail), tuple(head), arrowstyle=style, mutation_scale=scale,
                            color=color, lw=lw, shrinkA=0, shrinkB=0, zorder=zorder)
        a.mdof_ends = (np.asarray(tail, float), np.asarray(head, float))  # for tests and readers
        if gid:
            a.set_gid(gid)
        self.ax.add_patch(a)
        self.mark(np.array([tail, head]))
        return a

    def arc(self, centre, r, a0, a1, color=_INK, lw=1.5, gid=None, zorder=6, head=True):
        """A circular arrow from angle a0 to a1 (radians; a1 > a0 is counter-clockwise)."""
        a = np.linspace(a0, a1, 40)
        pts = np.asarray(centre) + r * np.c_[np.cos(a), np.sin(a)]
        path = MPath(pts)
        p = FancyArrowPatch(path=path, arrowstyle="-|>" if head else "-", mutation_scale=12,
                            color=color, lw=lw, zorder=zorder, shrinkA=0, shrinkB=0)
        if gid:
            p.set_gid(gid)
        self.ax.add_patch(p)
        self.mark(pts)
        return p, pts

    def label(self, text, anchor, prefer=None, fixed=False, **kw) -> _Label:
        kw.setdefault("fontsize", _FONT)
        kw.setdefault("color", _INK)
        lab = _Label(text, np.asarray(anchor, dtype=float), [_unit(p) for p in (prefer or [])], kw, fixed)
        self.labels.append(lab)
        if fixed:
            self.mark(np.asarray(anchor)[None, :], solid=False)
        return lab

    # -- placing -----------------------------------------------------------------------------
    def place(self, renderer) -> None:
        ax = self.ax
        T = ax.transData
        pt = ax.figure.dpi / 72.0
        groups: dict[float, list] = {}
        for pts, rad in self.obstacles:
            groups.setdefault(rad, []).append(pts)
        obst = [(T.transform(np.vstack(v)), rad * pt) for rad, v in groups.items()]
        axbox = ax.get_window_extent(renderer)
        placed: list[Bbox] = []
        for lab in sorted(self.labels, key=lambda lab: not lab.fixed):
            if lab.artist is None:
                lab.artist = ax.annotate(lab.text, xy=tuple(lab.anchor), xytext=(0, 0),
                                         textcoords="offset points", zorder=8,
                                         annotation_clip=False, **lab.kw)
            if lab.fixed:
                lab.artist.set_ha(lab.kw.get("ha", "center"))
                lab.artist.set_va(lab.kw.get("va", "center"))
                placed.append(lab.artist.get_window_extent(renderer))
                continue
            # The size of the text does not depend on where it goes: measure it once.
            lab.artist.set_ha("left")
            lab.artist.set_va("bottom")
            lab.artist.xyann = (0.0, 0.0)
            bb0 = lab.artist.get_window_extent(renderer)
            w, h = bb0.width, bb0.height
            best = None
            dirs = lab.prefer + _COMPASS
            for i, u in enumerate(dirs):
                for j, r in enumerate((3.0, 7.0, 13.0, 22.0)):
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
                    over = sum(_overlap(box, b) for b in placed) / max(box.width * box.height, 1.0)
                    inside_axes = (axbox.x0 <= bb.x0 and bb.x1 <= axbox.x1
                                   and axbox.y0 <= bb.y0 and bb.y1 <= axbox.y1)
                    score = 50.0 * over + hits + (0.0 if inside_axes else 0.01) + 0.02 * i + 0.05 * j
                    if best is None or score < best[0]:
                        best = (score, ha, va, (r * u[0], r * u[1]))
                    if hits == 0 and over == 0 and inside_axes:
                        break
                if best[0] < 0.02 * len(dirs) + 0.2 and hits == 0 and over == 0 and inside_axes:
                    break
            _, ha, va, off = best
            lab.artist.set_ha(ha)
            lab.artist.set_va(va)
            lab.artist.xyann = off
            placed.append(lab.artist.get_window_extent(renderer))

    def text_bounds(self, renderer) -> list[float]:
        inv = self.ax.transData.inverted()
        b = list(self.bounds)
        for lab in self.labels:
            bb = lab.artist.get_window_extent(renderer)
            (x0, y0), (x1, y1) = inv.transform([[bb.x0, bb.y0], [bb.x1, bb.y1]])
            b = [min(b[0], x0), max(b[1], x1), min(b[2], y0), max(b[3], y1)]
        return b


def _overlap(a: Bbox, b: Bbox) -> float:
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return w * h if (w > 0 and h > 0) else 0.0


def _renderer(fig):
    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    return fig.canvas.get_renderer()


def _new_figure() -> Figure:
    fig = Figure()
    FigureCanvasAgg(fig)
    return fig


def _finish(canvases: Sequence[_Canvas], own: bool, scale, top: float = 0.1,
            bottom: float = 0.1, gap: float = 0.35, pad: float = 0.0, legend: float = 0.0,
            max_width: float = 12.0) -> None:
    """Fix the limits (equal aspect), place the labels and grow the limits to hold them.

    With ``own`` (a figure made here) the axes are laid out in rows (at most ``max_width``
    inches wide) at ``scale`` inches per data unit (one number, or one per axes) and the
    figure is sized to them, with ``legend`` inches left at the bottom.
    """
    fig = canvases[0].ax.figure
    scales = list(scale) if isinstance(scale, (list, tuple)) else [scale] * len(canvases)
    bounds = []
    for c in canvases:
        x0, x1, y0, y1 = c.bounds
        if not np.isfinite([x0, x1, y0, y1]).all():
            x0, x1, y0, y1 = -1, 1, -1, 1
        p = pad if pad else 0.04 * max(x1 - x0, y1 - y0, 1e-9)
        bounds.append([x0 - p, x1 + p, y0 - p, y1 + p])
    for _ in range(4):
        if own:
            widths = [(b[1] - b[0]) * k for b, k in zip(bounds, scales)]
            heights = [(b[3] - b[2]) * k for b, k in zip(bounds, scales)]
            rows: list[list[int]] = [[]]
            used = 0.0
            for i, w in enumerate(widths):  # fill rows up to max_width inches
                if rows[-1] and used + gap + w > max_width:
                    rows.append([])
                    used = 0.0
                used += (gap if rows[-1] else 0.0) + w
                rows[-1].append(i)
            row_w = [sum(widths[i] for i in r) + gap * (len(r) - 1) for r in rows]
            row_h = [max(heights[i] for i in r) + top + bottom for r in rows]
            W, H = max(row_w) + 0.2, sum(row_h) + legend
            fig.set_size_inches(W, H)
            y = H
            for r, rw, rh in zip(rows, row_w, row_h):
                y -= rh
                x = 0.1 + (W - 0.2 - rw) / 2
                hmax = rh - top - bottom
                for i in r:
                    w, h = widths[i], heights[i]
                    canvases[i].ax.set_position([x / W, (y + bottom + (hmax - h) / 2) / H, w / W, h / H])
                    x += w + gap
        for c, b in zip(canvases, bounds):
            c.ax.set_xlim(b[0], b[1])
            c.ax.set_ylim(b[2], b[3])
            c.ax.set_aspect("equal", adjustable="box" if own else "datalim")
            c.ax.apply_aspect()
        r = _renderer(fig)
        grown = False
        for k, c in enumerate(canvases):
            c.place(r)
            tb = c.text_bounds(r)
            b = bounds[k]
            x0, x1, y0, y1 = c.ax.get_xlim() + c.ax.get_ylim()
            m = 0.02 * max(x1 - x0, y1 - y0)
            need = [min(b[0], tb[0] - m), max(b[1], tb[1] + m), min(b[2], tb[2] - m), max(b[3], tb[3] + m)]
            if (need[0] < x0 - 1e-9 or need[1] > x1 + 1e-9 or need[2] < y0 - 1e-9 or need[3] > y1 + 1e-9):
                grown = True
                bounds[k] = need
        if not grown:
            break
    for c in canvases:
        c.ax.set_axis_off()


# ----------------------------------------------------------------------------------------
# Drawing primitives
# ----------------------------------------------------------------------------------------


def _spring(cv: _Canvas, p0, p1, amp: float, coils: int = 5, color=_INK, gid=None):
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    L = float(np.hypot(*(p1 - p0)))
    e = _unit(p1 - p0)
    n = _perp(e)
    lead = min(0.22 * L, 0.6 * amp + 0.05 * L)
    s = np.linspace(lead, L - lead, 2 * coils + 1)
    pts = [p0, p0 + lead * e]
    for i in range(2 * coils):
        mid = (s[i] + s[i + 1]) / 2
        pts.append(p0 + mid * e + (amp if i % 2 == 0 else -amp) * n)
    pts += [p0 + (L - lead) * e, p1]
    return cv.line(np.array(pts), color=color, lw=1.3, gid=gid, zorder=3)


def _damper(cv: _Canvas, p0, p1, amp: float, color=_INK, gid=None):
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    L = float(np.hypot(*(p1 - p0)))
    e = _unit(p1 - p0)
    n = _perp(e)
    a, b, piston = 0.3 * L, 0.72 * L, 0.55 * L
    cv.line([p0, p0 + a * e], color=color, gid=gid)
    cup = [p0 + b * e + amp * n, p0 + a * e + amp * n, p0 + a * e - amp * n, p0 + b * e - amp * n]
    cv.line(cup, color=color, gid=gid)
    cv.line([p0 + piston * e + 0.75 * amp * n, p0 + piston * e - 0.75 * amp * n], color=color, lw=2.2, gid=gid)
    cv.line([p0 + piston * e, p1], color=color, gid=gid)


def _hatch(cv: _Canvas, a, b, into, depth: float, color=_INK):
    """A ground line from a to b with short strokes on the side ``into`` (a unit vector)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    L = float(np.hypot(*(b - a)))
    tang = _unit(b - a)
    into = _unit(into)
    cv.line([a, b], color=color, lw=1.8, zorder=2)
    n = max(2, int(L / (0.8 * depth)))
    for s in np.linspace(0, L, n + 1)[:-1] + 0.4 * depth:
        if s > L:
            break
        q = a + s * tang
        cv.line([q, q + depth * into - 0.8 * depth * tang], color=color, lw=0.9, zorder=2)


def _draw_shape(cv: _Canvas, s: _Shape, thick: float, alpha: float = 1.0, ls="-", gid=None):
    if s.kind == "block":
        ex, _ = s.frame
        corner = s.outline()[0]
        rect = Rectangle(tuple(corner), s.w, s.h, angle=math.degrees(s.angle), rotation_point="xy",
                         facecolor=_BODY_FACE, edgecolor=_INK, lw=1.5, zorder=4, alpha=alpha, ls=ls)
        if gid:
            rect.set_gid(gid)
        cv.ax.add_patch(rect)
        cv.mark(s.samples(cv.step))
    elif s.kind == "bar":
        ln = Line2D(*np.array(s.ends).T, color=_ROD_COLOUR, lw=thick, solid_capstyle="round",
                    zorder=4, alpha=alpha, ls=ls)
        if gid:
            ln.set_gid(gid)
        cv.ax.add_line(ln)
        cv.mark(s.samples(cv.step / 2), radius=thick / 2 + 1.0)
    elif s.kind == "disk":
        c = Circle(tuple(s.center), s.r, facecolor=_BODY_FACE, edgecolor=_INK, lw=1.5, zorder=4,
                   alpha=alpha, ls=ls)
        cv.ax.add_patch(c)
        cv.mark(s.samples(cv.step))
    else:
        p = Polygon(s.poly, closed=True, facecolor=_BODY_FACE, edgecolor=_INK, lw=1.5, zorder=4,
                    alpha=alpha, ls=ls)
        cv.ax.add_patch(p)
        cv.mark(s.samples(cv.step))


def _pin(cv: _Canvas, p, r: float):
    cv.ax.add_patch(Circle(tuple(p), r, facecolor="white", edgecolor=_INK, lw=1.3, zorder=7))
    cv.mark(np.asarray(p)[None, :] + r * np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [0, 0]]), radius=3.0)


# ----------------------------------------------------------------------------------------
# The schematic
# ----------------------------------------------------------------------------------------


def _rod_stations(model: Model, name: str) -> list[tuple[sp.Expr, str | None]]:
    """Distances from a rod's pin to its points along it (symbolic), with the point names."""
    b = model.body(name)
    L = b.shape["length"]
    out = [(sp.S.Zero, b.shape["pin"]), (sp.sympify(L), None)]
    for pname, p in model.points.items():
        if p.body == name and sp.simplify(p.local[0]) == 0:
            out.append((sp.simplify(L / 2 - p.local[1]), pname))
    for j in model.joints:
        if j.at in model.points and model.points[j.at].body == name and sp.simplify(model.points[j.at].local[0]) == 0:
            out.append((sp.simplify(L / 2 - model.points[j.at].local[1]), j.at))
    return out


def _coordinate_roles(model: Model) -> list[tuple[Any, str, str]]:
    """For each coordinate: ('rotation' | 'translation', body that shows it best)."""
    rest = {c.q: 0 for c in model.coordinates}
    out = []
    for c in model.coordinates:
        rot = [b for b in model.bodies if c.q in sp.sympify(b.angle).free_symbols]
        if rot:
            exact = [b for b in rot if sp.simplify(b.angle - c.q) == 0 or sp.simplify(b.angle + c.q) == 0]
            out.append((c, "rotation", (exact or rot)[0].name))
            continue
        moving = [b for b in model.bodies
                  if any(e != 0 for e in sp.diff(b.position, c.q).subs(rest))]
        only = [b for b in moving
                if not ((b.position.free_symbols | sp.sympify(b.angle).free_symbols) & (set(model.q) - {c.q}))]
        choice = (only or moving)
        if choice:
            out.append((c, "translation", choice[0].name))
    return out


def _dimension_side(model: Model, frame: _Frame, shapes: dict, name: str) -> np.ndarray:
    """The unit normal of a bar pointing to the side with less on it (for its dimensions)."""
    s = shapes[name]
    n = _perp(_unit(s.ends[1] - s.ends[0]))
    φ = sp.sympify(model.body(name).angle)
    for c in model.coordinates:  # away from the arc that shows a rotation
        if c.q in φ.free_symbols:
            return -n if frame.num(sp.diff(φ, c.q)) >= 0 else n
    others = [x.center for x in shapes.values() if x.body != name]
    others += [frame.pos(p) for p, pt in model.points.items() if pt.body != name]
    score = sum(float(np.sign(round(float((o - s.ends[0]) @ n), 9))) for o in others)
    if score > 0 or (score == 0 and n[0] > 0):
        n = -n
    return n


def _inside_spot(s: _Shape, pins: list, bars: list) -> np.ndarray:
    """Where a block's mass label goes: its centre, or a quarter off it if a pin or a bar is there."""
    ex, ey = s.frame
    clear = 0.22 * min(s.w, s.h)
    for dx, dy in ((0, 0), (-0.25, 0.22), (0.25, 0.22), (-0.25, -0.22), (0.25, -0.22)):
        q = s.center + dx * s.w * ex + dy * s.h * ey
        if any(np.hypot(*(q - p)) < clear for p in pins):
            continue
        near = False
        for bar in bars:
            A, B = bar.ends
            AB = B - A
            x = np.clip(((q - A) @ AB) / max(AB @ AB, 1e-12), 0, 1)
            near |= bool(np.hypot(*(q - (A + x * AB))) < clear)
        if not near:
            return q
    return s.center


def plot_schematic(model: Model, ax=None, lang: str = "es"):
    """Draw the system at its equilibrium position and return the axes.

    Walls (hatched) at the fixed ground points springs and dampers attach to, the smooth
    floor under blocks that slide on a surface, pins with their supports, blocks with
    their mass, rods as thick bars with dimensions from the pin to their points, springs
    (zig-zag) and dampers (dashpots) with their coefficients, applied loads, moving
    supports with their prescribed motion, and an arrow with the positive sense of every
    coordinate (a curved one for a rotation).
    """
    words("wall", lang)
    own = ax is None
    if own:
        fig = _new_figure()
        ax = fig.add_axes([0, 0, 1, 1])
    frame = _Frame(model)
    scale_b = _block_scale(model, frame)
    shapes = {b.name: _shape(model, frame, b.name, scale_b) for b in model.bodies}
    u = _size(list(shapes.values()))
    cv = _Canvas(ax, u / 12)
    thick_pt = 7.0
    amp = 0.16 * u

    # -- bodies ---------------------------------------------------------------------------
    stack: dict[str, float] = {}  # height used above each block (for arrows drawn over it)
    dim_side = {b.name: _dimension_side(model, frame, shapes, b.name) for b in model.bodies
                if shapes[b.name].kind == "bar"}
    pins = [frame.pos(j.at) for j in model.joints if j.kind == "pin"]
    for b in model.bodies:
        s = shapes[b.name]
        _draw_shape(cv, s, thick_pt, gid=f"body:{b.name}")
        mass = _math(_tex(b.mass, model))
        if s.kind == "block":
            cv.label(mass, _inside_spot(s, pins, [x for x in shapes.values() if x.kind == "bar"]),
                     fixed=True, fontsize=_FONT + 1, ha="center", va="center")
            stack[b.name] = s.h / 2
        elif s.kind == "bar":
            cv.label(mass, s.center, prefer=[-dim_side[b.name]], fontsize=_FONT + 1)
        else:
            cv.label(mass, s.center, prefer=[(1, 1)], fontsize=_FONT + 1)

    # -- springs and dampers --------------------------------------------------------------
    groups: dict[frozenset, list] = {}
    for e in model.springs + model.dampers:
        groups.setdefault(frozenset((e.a, e.b)), []).append(e)
    walls: dict[tuple, list] = {}
    bases: dict[str, list] = {}
    faces: dict[str, list] = {}  # attachment directions on each block (to keep loads clear)
    for members in groups.values():
        for i, e in enumerate(members):
            pa, pb = frame.pos(e.a), frame.pos(e.b)
            axis = _unit(pb - pa)
            off = (i - (len(members) - 1) / 2) * 0.56 * u * _perp(axis)
            amp = 0.16 * u if len(members) == 1 else 0.1 * u
            pa, pb = pa + off, pb + off
            oa, ob = model.owner(e.a), model.owner(e.b)
            if oa is not None:
                pa = shapes[oa].exit(pa, axis)
                faces.setdefault(oa, []).append(axis)
            if ob is not None:
                pb = shapes[ob].exit(pb, -axis)
                faces.setdefault(ob, []).append(-axis)
            colour = _COLOURS[e.kind]
            if e.kind == "spring":
                _spring(cv, pa, pb, amp, color=colour, gid=f"element:{e.name}")
            else:
                _damper(cv, pa, pb, amp, color=colour, gid=f"element:{e.name}")
            mid = (pa + pb) / 2
            n = _perp(axis)
            if n[1] < 0 or (abs(n[1]) < 1e-9 and n[0] < 0):
                n = -n
            cv.label(_math(e.latex), mid + (amp * 1.1) * n, prefer=[n], color=colour)
            for end, p, d in ((e.a, pa, axis), (e.b, pb, -axis)):
                if model.owner(end) is None:
                    pt = model.points.get(end)
                    if pt is not None and pt.moves is not None:
                        bases.setdefault(end, []).append((p, d))
                    elif not any(j.kind == "pin" and j.at == end for j in model.joints):
                        key = (end, round(float(d[0]), 6), round(float(d[1]), 6))
                        walls.setdefault(key, []).append(p)

    # -- walls and floors ----------------------------------------------------------------------
    wall_segs = []  # [a, b, d]: a wall from a to b, d pointing from the wall into the system
    for (end, dx, dy), pts in walls.items():
        d = np.array([dx, dy])
        t = _perp(d)
        along = [p @ t for p in pts]
        base = pts[0] - (pts[0] @ t) * t
        lo, hi = min(along) - 0.75 * u, max(along) + 0.75 * u
        wall_segs.append([base + lo * t, base + hi * t, d])
    floors: dict[tuple, list] = {}
    for j in model.joints:
        if j.kind != "surface":
            continue
        s = shapes[j.body]
        nrm = _unit(frame.vec(j.normal))
        t = _perp(nrm)
        if s.kind == "block":
            c = s.center - nrm * s.half_along(nrm)
            half = s.half_along(t)
        else:
            c = frame.pos(j.at)
            half = 0.5 * u
        key = (round(float(nrm[0]), 6), round(float(nrm[1]), 6), round(float(c @ nrm), 6))
        floors.setdefault(key, []).append((float(c @ t) - half, float(c @ t) + half))
    for (nx, ny, level), spans in floors.items():
        nrm = np.array([nx, ny])
        t = _perp(nrm)
        lo = min(a for a, _ in spans) - 0.5 * u
        hi = max(b for _, b in spans) + 0.5 * u
        # Run the floor to the walls that stand on it, and start those walls at the floor.
        for seg in wall_segs:
            wa, wb, d = seg
            if abs(d @ nrm) > 0.1:
                continue
            na, nb = wa @ nrm, wb @ nrm
            if not (min(na, nb) - 1e-9 <= level <= max(na, nb) + 1e-9):
                continue
            w = float(wa @ t)
            if w < lo and d @ t > 0:
                lo = w
            elif w > hi and d @ t < 0:
                hi = w
            else:
                continue
            foot = wa if na < nb else wb
            foot += (level - foot @ nrm) * nrm
        # Leave a gap where another body crosses the floor line (a rod hanging through it).
        cuts = []
        for s in shapes.values():
            if s.kind == "bar":
                a, b = s.ends
                da, db = a @ nrm - level, b @ nrm - level
                if da * db < 0:
                    x = a + (b - a) * (da / (da - db))
                    cuts.append((x @ t - 0.3 * u, x @ t + 0.3 * u))
        pieces = [[lo, hi]]
        for c0, c1 in cuts:
            new = []
            for s0, s1 in pieces:
                if c1 <= s0 or c0 >= s1:
                    new.append([s0, s1])
                else:
                    if c0 > s0:
                        new.append([s0, c0])
                    if c1 < s1:
                        new.append([c1, s1])
            pieces = new
        word = words("smooth" if abs(ny) > 0.7 else "guide", lang)
        for p0, p1 in pieces:
            _hatch(cv, level * nrm + p0 * t, level * nrm + p1 * t, -nrm, 0.22 * u)
        if pieces:
            p0, p1 = max(pieces, key=lambda p: p[1] - p[0])
            cv.label(word, level * nrm + (p0 + p1) / 2 * t - nrm * 0.3 * u, prefer=[-nrm],
                     fontsize=_FONT - 2, color="#555555", style="italic")
    for wa, wb, d in wall_segs:
        _hatch(cv, wa, wb, -d, 0.25 * u)
        foot = wa if (wa[1] < wb[1] or (wa[1] == wb[1] and wa[0] < wb[0])) else wb
        cv.label(words("wall", lang), foot - d * 0.12 * u, prefer=[-d, (0, -1)], fontsize=_FONT - 2,
                 color="#555555", style="italic")

    # -- pins -------------------------------------------------------------------------------
    named: set[str] = set()  # points whose name is written
    for j in model.joints:
        if j.kind != "pin":
            continue
        p = frame.pos(j.at)
        r = 0.09 * u
        if model.owner(j.at) is None:
            away = _unit(p - shapes[j.body].center)
            side = _perp(away)
            base = p + away * 0.5 * u
            tri = np.array([p, base + side * 0.3 * u, base - side * 0.3 * u, p])
            cv.line(tri, lw=1.3, zorder=5)
            _hatch(cv, base + side * 0.55 * u, base - side * 0.55 * u, away, 0.22 * u)
            cv.label(f"${_names(model)[0].get(sp.Symbol(j.at), j.at)}$ ({words('pin', lang)})",
                     p + side * 0.45 * u, prefer=[side, -side], fontsize=_FONT - 1)
        elif j.at not in named:
            cv.label(f"${j.at}$", p, prefer=[(-1, 1), (1, 1)], fontsize=_FONT - 1)
        named.add(j.at)
        _pin(cv, p, r)

    # -- moving supports ----------------------------------------------------------------------
    for end, uses in bases.items():
        pt = model.points[end]
        for p, d in uses:
            t = _perp(d)
            cv.line([p - 0.45 * u * t, p + 0.45 * u * t], lw=3.0, zorder=5)
            wheel = p - d * 0.25 * u
            cv.ax.add_patch(Circle(tuple(wheel), 0.2 * u, facecolor="white", edgecolor=_INK, lw=1.3, zorder=5))
            cv.mark(wheel + 0.2 * u * np.array([[1, 0], [-1, 0], [0, 1], [0, -1]]))
        for i in model.inputs:
            dm = sp.diff(pt.moves, i.expr) if pt.moves.has(i.expr) else None
            if dm is None:
                continue
            v = _unit(frame.vec(dm))
            p, d = uses[0]
            side = _perp(v)
            if side @ (p - np.mean([s.center for s in shapes.values()], axis=0)) < 0:
                side = -side
            tail = p + side * 0.7 * u - v * 0.35 * u
            cv.arrow(tail, tail + v * 0.8 * u, color=_COLOURS["applied"], gid=f"input:{i.name}")
            cv.line([tail - side * 0.15 * u, tail + side * 0.15 * u], lw=1.0, color=_COLOURS["applied"])
            cv.label(_math(f"{i.latex}(t)"), tail + v * 0.8 * u, prefer=[v, side], color=_COLOURS["applied"])

    # -- applied loads --------------------------------------------------------------------------
    ell = 0.9 * u
    for load in model.loads:
        colour = _COLOURS["applied"]
        s = shapes[load.body]
        if load.kind == "moment":
            _, pts = cv.arc(s.center, 0.45 * u, -0.6, 3.6, color=colour, gid=f"load:{load.name}")
            cv.label(_math(load.latex), pts[-1], prefer=[(1, 1)], color=colour)
            continue
        p = frame.pos(load.point)
        d = _unit(frame.vec(load.direction))
        if s.kind == "block":
            busy = any(float(f @ d) > 0.9 for f in faces.get(load.body, []))
            if not busy:
                tail = s.exit(p, d)
            else:
                _, ey = s.frame
                up = ey if ey[1] >= 0 else -ey
                level = stack[load.body] + 0.35 * u
                stack[load.body] = level + 0.25 * u
                tail = s.center + up * level - d * ell / 2
        else:
            tail = p
        cv.arrow(tail, tail + ell * d, color=colour, gid=f"load:{load.name}")
        cv.label(_math(load.latex), tail + ell * d, prefer=[d, (0, 1)], color=colour)

    # -- coordinates ------------------------------------------------------------------------------
    coord_colour = "#444444"
    for c, role, bname in _coordinate_roles(model):
        s = shapes[bname]
        b = model.body(bname)
        if role == "translation":
            v = _unit(frame.vec(sp.diff(b.position, c.q)))
            if s.kind == "block":
                _, ey = s.frame
                up = ey if ey @ _perp(v) >= 0 else -ey
                if abs(up @ v) > 0.9:
                    up = _perp(v)
                level = stack.get(bname, s.half_along(up)) + 0.35 * u
                stack[bname] = level + 0.25 * u
                root = s.center + up * level - v * 0.2 * u
                cv.line([root - up * 0.15 * u, root + up * 0.15 * u], color=coord_colour, lw=1.0)
            else:
                up = _perp(v)
                if up[0] > 0:
                    up = -up
                root = s.center + up * 0.5 * u
                cv.line([root - v * 0.0, s.center + up * 0.1 * u], color=coord_colour, lw=0.8, ls=":")
                cv.line([root - up * 0.12 * u, root + up * 0.12 * u], color=coord_colour, lw=1.0)
            cv.arrow(root, root + v * 0.75 * u, color=coord_colour, gid=f"coordinate:{c.name}", lw=1.3)
            cv.label(_math(c.latex), root + v * 0.75 * u, prefer=[v, up], color=coord_colour)
        else:
            sign = 1.0 if frame.num(sp.diff(b.angle, c.q)) >= 0 else -1.0
            if s.kind == "bar" and s.pin is not None:
                centre = s.ends[0]
                dvec = _unit(s.ends[1] - s.ends[0])
                r = 0.42 * float(np.hypot(*(s.ends[1] - s.ends[0])))
            else:
                centre = s.center
                dvec = _rot(s.angle)[:, 0]
                r = 0.6 * u + (s.half_along(dvec) * 0.0)
            a0 = math.atan2(dvec[1], dvec[0])
            a1 = a0 + sign * 0.55
            # The radius whose arc crosses least of what is drawn already.
            obst = np.vstack([o for o, _ in cv.obstacles])
            best = None
            for f in (1.0, 0.7, 1.4, 1.8):
                a = np.linspace(a0 + 0.25 * (a1 - a0), a1, 12)
                arc = centre + f * r * np.c_[np.cos(a), np.sin(a)]
                ray = centre + np.outer(np.linspace(0.3, 1.25, 8) * f * r, [math.cos(a1), math.sin(a1)])
                pts = np.vstack([arc, ray])
                d = np.min(np.hypot(*(pts[:, None, :] - obst[None, :, :]).transpose(2, 0, 1)), axis=1)
                cost = float(np.sum(d < 0.12 * u)) + 0.1 * abs(f - 1)
                if best is None or cost < best[0]:
                    best = (cost, f * r)
            r = best[1]
            cv.line([centre, centre + 1.25 * r * np.array([math.cos(a1), math.sin(a1)])],
                    color=coord_colour, lw=0.9, ls="--", zorder=1)
            _, pts = cv.arc(centre, r, a0, a1, color=coord_colour, gid=f"coordinate:{c.name}", lw=1.3)
            mid = centre + r * np.array([math.cos((a0 + a1) / 2), math.sin((a0 + a1) / 2)])
            cv.label(_math(c.latex), mid, prefer=[_unit(mid - centre)], color=coord_colour)

    # -- dimensions of rods ---------------------------------------------------------------------------
    for b in model.bodies:
        s = shapes[b.name]
        if b.shape.get("type") != "rod":
            continue
        stations = {}
        for dist, pname in _rod_stations(model, b.name):
            v = frame.num(dist)
            key = round(v, 9)
            if key not in stations or (stations[key][1] is None and pname):
                stations[key] = (dist, pname)
        order = sorted(stations)
        e = _unit(s.ends[1] - s.ends[0])
        n = dim_side[b.name]
        off = 0.55 * u
        ticks = [s.ends[0] + v * e + n * off for v in order]
        for v, q in zip(order, ticks):
            cv.line([s.ends[0] + v * e + n * 0.15 * u, q + n * 0.12 * u], lw=0.7, color="#555555")
        for (v0, v1), (q0, q1) in zip(zip(order[:-1], order[1:]), zip(ticks[:-1], ticks[1:])):
            cv.arrow(q0, q1, style="<|-|>", lw=0.9, color="#555555", scale=9, zorder=3)
            d = sp.simplify(stations[v1][0] - stations[v0][0])
            cv.label(_math(_tex(d, model, fold=True)), (q0 + q1) / 2, prefer=[n], color="#333333",
                     fontsize=_FONT - 1)
        for v in order:
            pname = stations[v][1]
            if pname and pname not in named:
                named.add(pname)
                cv.label(f"${pname}$", s.ends[0] + v * e, prefer=[-n, n], fontsize=_FONT - 1)

    scale = min(0.9 / u, 12.0 / max(cv.bounds[1] - cv.bounds[0], 1e-9), 7.0 / max(cv.bounds[3] - cv.bounds[2], 1e-9))
    _finish([cv], own, scale, pad=0.3 * u)
    return ax


# ----------------------------------------------------------------------------------------
# Free-body diagrams
# ----------------------------------------------------------------------------------------


def _displaced(model: Model) -> dict:
    """A generic configuration: rotations at distinct small angles, translations at zero."""
    hint = dict((model.drawing or {}).get("displaced") or {})
    angles = [0.25, 0.45, 0.35, 0.55]
    out = {}
    k = 0
    rot = set()
    for b in model.bodies:
        rot |= sp.sympify(b.angle).free_symbols
    for c in model.coordinates:
        if c.name in hint:
            out[c.q] = float(hint[c.name])
        elif c.q in rot:
            out[c.q] = angles[k % len(angles)]
            k += 1
    return out


@dataclass
class _Arrow:
    tail: np.ndarray
    head: np.ndarray
    free: np.ndarray  # the end away from the body, where the label goes


def _candidates(s: _Shape, p: np.ndarray, d: np.ndarray, ell: float, push_first: bool) -> list[_Arrow]:
    t = _perp(d)
    out = []
    shifts = [0.0, 0.32, -0.32]
    size = s.half_along(t) if s.kind == "block" else 0.4 * ell
    for mode in (("push", "pull") if push_first else ("pull", "push")):
        for k in shifts:
            q = p + k * size * t
            if s.kind == "block" and not s.contains(q):
                continue
            if mode == "pull":
                a = s.exit(q, d)
                out.append(_Arrow(a, a + ell * d, a + ell * d))
            else:
                a = s.exit(q, -d)
                out.append(_Arrow(a - ell * d, a, a - ell * d))
    return out


def _arrow_cost(a: _Arrow, s: _Shape, others: list[np.ndarray], tol: float) -> float:
    pts = a.tail + np.outer(np.linspace(0.12, 0.98, 14), a.head - a.tail)
    if a is not None and np.allclose(a.free, a.tail):
        pts = a.head + np.outer(np.linspace(0.12, 0.98, 14), a.tail - a.head)
    cost = 0.0
    if s.kind == "block":
        cost += sum(1.0 for q in pts if s.contains(q, pad=-1e-6))
    elif s.kind == "bar":
        A, B = s.ends
        AB = B - A
        for q in pts:
            x = np.clip(((q - A) @ AB) / (AB @ AB), 0, 1)
            if np.hypot(*(q - (A + x * AB))) < tol:
                cost += 1.0
    for o in others:
        if len(o):
            dist = np.min(np.hypot(*(pts[:, None, :] - o[None, :, :]).transpose(2, 0, 1)), axis=1)
            cost += 2.0 * float(np.sum(dist < tol))
    return cost


def _fbd_frame(fbd, body: str):
    """The displaced configuration, the body's outline there and the arrow length."""
    model = fbd.model
    frame = _Frame(model, _displaced(model))
    s = _shape(model, frame, body)
    if s.kind == "block":
        ref = max(s.w, s.h)
    elif s.kind == "bar":
        ref = float(np.hypot(*(s.ends[1] - s.ends[0]))) / 2.2
    else:
        x0, x1, y0, y1 = s.extent()
        ref = max(x1 - x0, y1 - y0) / 1.5
    return model, frame, s, ref, 0.6 * ref


def plot_free_body(fbd, body: str, ax=None, lang: str = "es", effective: bool = True, legend: bool = True):
    """The free-body diagram of one body of a :class:`~mdof.fbd.FreeBodyMethod`; returns the axes.

    The body is drawn apart at a generic displaced configuration (rotations of a few
    tenths of a radian, so that angles show) with every force of ``fbd.forces[body]``
    and nothing else: an arrow at its point of application, in its direction (turned
    when that makes its label read positive: ``k x_3`` to the left rather than
    ``-k x_3`` to the right), labelled with its magnitude; reactions in red. Each arrow
    has ``gid = "force:<source>"``. For a rigid body, with ``effective=True``, the
    effective forces m a_G (x and y components, at G) and I_G α are drawn beside it,
    after an "=" (gids ``effective:x``, ``effective:y``, ``effective:M``).
    """
    words("wall", lang)
    own = ax is None
    if own:
        fig = _new_figure()
        ax = fig.add_axes([0, 0, 1, 1])
    cv = _draw_free_body(fbd, body, ax, lang, effective)
    _finish([cv], own, 0.8 / cv.ell, top=0.4, bottom=0.1, legend=0.4 if legend else 0.0)
    if legend:
        handles = _legend_handles(fbd, [body], effective, lang)
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=len(handles),
                  frameon=False, fontsize=_FONT - 2, handlelength=1.5)
    return ax


def _legend_handles(fbd, bodies, effective, lang):
    kinds = []
    for name in bodies:
        for f in fbd.forces[name]:
            k = _LEGEND_KEYS[f.kind]
            if k not in kinds:
                kinds.append(k)
        if effective and fbd.model.body(name).kind == "rigid" and "effective" not in kinds:
            kinds.append("effective")
    colour = {v: _COLOURS[k] for k, v in _LEGEND_KEYS.items()}
    order = ["weight", "elastic", "applied", "reactions", "effective"]
    return [Line2D([], [], color=colour[k], lw=2.0, label=words(k, lang)) for k in order if k in kinds]


def _force_tex(f, mag: sp.Expr, model: Model) -> str:
    """The label of a force; a weight reads ``m g`` (mass first), as it is written by hand."""
    b = model.body(f.body)
    if f.kind == "weight" and model.gravity is not None and sp.expand(mag - b.mass * model.gravity) == 0:
        return f"{_tex(b.mass, model)} {_tex(model.gravity, model)}"
    return _tex(mag, model)


def _away(arrow: _Arrow) -> np.ndarray:
    other = arrow.head if np.allclose(arrow.free, arrow.tail) else arrow.tail
    return _unit(arrow.free - other)


def _draw_free_body(fbd, body: str, ax, lang: str, effective: bool) -> _Canvas:
    model, frame, s, ref, ell = _fbd_frame(fbd, body)
    b = model.body(body)
    cv = _Canvas(ax, ref / 25)
    cv.ell = ell
    tol = 0.09 * ell
    thick = 7.0
    _draw_shape(cv, s, thick, gid=f"body:{body}")
    placed: list[np.ndarray] = [s.samples(cv.step)]
    ax.set_title(b.text.get(lang) or body, fontsize=_FONT + 1)
    along = _unit(s.ends[1] - s.ends[0]) if s.kind == "bar" else np.array([1.0, 0.0])
    side = -_perp(along) if s.kind == "bar" else np.array([-1.0, 1.0])
    if s.kind == "bar" and side[0] > 0:
        side = -side

    # Reference line and angle of a rotated body.
    if b.kind == "rigid":
        φ0, φ = _Frame(model).num(b.angle), frame.num(b.angle)
        if abs(φ - φ0) > 1e-3:
            centre = s.ends[0] if (s.kind == "bar" and s.pin) else s.center
            u1 = along if (s.kind == "bar" and s.pin) else _rot(φ)[:, 0]
            u0 = _rot(φ0 - φ) @ u1
            size = float(np.hypot(*(s.ends[1] - s.ends[0]))) if s.kind == "bar" else 2 * ref
            r_ref = 0.75 * size if (s.kind == "bar" and s.pin) else 0.45 * size
            cv.line([centre, centre + r_ref * u0], color="#777777", lw=0.9, ls="--", zorder=1)
            a0 = math.atan2(u0[1], u0[0])
            a1 = a0 + (φ - φ0)
            _, pts = cv.arc(centre, 0.55 * r_ref, a0, a1, color="#555555", lw=1.0)
            placed.append(pts)
            mid = centre + 0.55 * r_ref * np.array([math.cos((a0 + a1) / 2), math.sin((a0 + a1) / 2)])
            rel = sp.expand(b.angle - sp.nsimplify(φ0)) if abs(φ0) > 1e-12 else b.angle
            cv.label(_math(_tex(rel, model)), mid, prefer=[_unit(mid - centre)], color="#555555")

    # Mass centre, mass and named points.
    G = s.center
    if b.kind == "rigid":
        cv.ax.add_patch(Circle(tuple(G), 0.05 * ell, facecolor="white", edgecolor=_INK, lw=1.2, zorder=7))
        cv.label("$G$", G, prefer=[side], fontsize=_FONT - 1)
    elif s.kind == "block":
        cv.label(_math(_tex(b.mass, model)), G + np.array([0, 0.25 * s.h]), fixed=True,
                 fontsize=_FONT, ha="center", va="center", color="#444444")
    named = []
    for f in fbd.forces[body]:
        if b.kind == "rigid" and f.point != body and f.point not in named:
            named.append(f.point)
            p = frame.pos(f.point)
            if any(j.kind == "pin" and j.at == f.point for j in model.joints):
                _pin(cv, p, 0.05 * ell)
            else:
                cv.ax.add_patch(Circle(tuple(p), 0.03 * ell, facecolor=_INK, edgecolor=_INK, zorder=7))
            cv.label(f"${f.point}$", p, prefer=[side], fontsize=_FONT - 1)

    # The forces: the weight first (at G), then the others, each where it overlaps least.
    elements = {e.name: e for e in model.springs + model.dampers}
    forces = sorted(fbd.forces[body], key=lambda f: 0 if f.kind == "weight" else 1)
    for f in forces:
        colour = _COLOURS[f.kind]
        gid = f"force:{f.source}"
        if f.kind == "moment":
            mag = sp.expand(f.magnitude)
            ccw = not _negative(mag)
            mag = sp.factor_terms(mag if ccw else -mag)
            a0, a1 = (-0.8, 3.4) if ccw else (3.4, -0.8)
            _, pts = cv.arc(G, 0.4 * ell, a0, a1, color=colour, gid=gid)
            placed.append(pts)
            q = pts[len(pts) // 3]
            cv.label(_math(_tex(mag, model)), q, prefer=[_unit(q - G)], color=colour)
            continue
        mag, d = _display(f.magnitude, frame.vec(f.direction))
        d = _unit(d)
        p = frame.pos(f.point)
        if f.kind == "weight":
            arrow = _Arrow(G, G + ell * d, G + ell * d)
        else:
            if f.source in elements:
                e = elements[f.source]
                toward = frame.vec(e.axis) * (1 if f.point == e.a else -1)
                push_first = float(d @ toward) < 0  # a compression pushes on the element's side
            else:
                push_first = f.kind == "reaction" and s.kind == "block"
            cands = _candidates(s, p, d, ell, push_first)
            costs = [_arrow_cost(a, s, placed, tol) for a in cands]
            arrow = cands[int(np.argmin(costs))]
        cv.arrow(arrow.tail, arrow.head, color=colour, gid=gid)
        placed.append(_densify(np.array([arrow.tail, arrow.head]), tol / 2))
        away = _away(arrow)
        cv.label(_math(_force_tex(f, mag, model)), arrow.free, prefer=[away, _perp(away), -_perp(away)],
                 color=colour)

    if not (effective and b.kind == "rigid"):
        return cv

    # Effective forces, beside the body, after "=".
    x0, x1, y0, y1 = cv.bounds
    gap = 3.2 * ell
    shift = np.array([(x1 - x0) + gap + (G[0] - x0) * 0.0, 0.0])
    s2 = s.moved(np.array([x1 + gap - (s.extent()[0]), 0.0]))
    shift = s2.center - s.center
    _draw_shape(cv, s2, thick, alpha=0.55)
    G2 = G + shift
    cv.ax.add_patch(Circle(tuple(G2), 0.05 * ell, facecolor="white", edgecolor=_INK, lw=1.2, zorder=7))
    cv.label("$G$", G2, prefer=[side], fontsize=_FONT - 1)
    cv.label("$=$", np.array([x1 + gap / 2, G[1]]), fixed=True, fontsize=_FONT + 9, ha="center", va="center")
    colour = _COLOURS["effective"]
    eff_placed = [s2.samples(cv.step)]
    for bal in fbd.balances:
        if bal.body != body or bal.axis not in ("x", "y") or sp.expand(bal.effective) == 0:
            continue
        e_dir = np.array([1.0, 0.0]) if bal.axis == "x" else np.array([0.0, 1.0])
        mag, d = _display(bal.effective, e_dir)
        cands = [_Arrow(G2, G2 + ell * d, G2 + ell * d), _Arrow(G2 - ell * d, G2, G2 - ell * d)]
        costs = [_arrow_cost(a, s2, eff_placed, tol) for a in cands]
        arrow = cands[int(np.argmin(costs))]
        cv.arrow(arrow.tail, arrow.head, color=colour, gid=f"effective:{bal.axis}")
        eff_placed.append(_densify(np.array([arrow.tail, arrow.head]), tol / 2))
        away = _away(arrow)
        cv.label(_math(_tex(mag, model)), arrow.free, prefer=[away, _perp(away), -_perp(away)], color=colour)
    Iα = sp.expand(b.inertia * model.dt(model.dt(b.angle)))
    if Iα != 0:
        ccw = not _negative(Iα)
        Iα = sp.factor_terms(Iα if ccw else -Iα)
        a0, a1 = (-2.4, 1.4) if ccw else (1.4, -2.4)
        _, pts = cv.arc(G2, 0.35 * ell, a0, a1, color=colour, gid="effective:M")
        cv.label(_math(_tex(Iα, model)), pts[-1], prefer=[_unit(pts[-1] - G2)], color=colour)
    bottom = min(y0, s2.extent()[2]) - 0.15 * ell
    for text, xc in ((words("external", lang), (x0 + x1) / 2), (words("effective", lang), G2[0])):
        cv.label(text, np.array([xc, bottom]), prefer=[(0, -1)], fontsize=_FONT - 1, color="#555555",
                 style="italic")
    return cv


def plot_free_bodies(fbd, lang: str = "es", effective: bool = True) -> Figure:
    """Every body's free-body diagram side by side (one axes per body, in model order)."""
    words("wall", lang)
    fig = _new_figure()
    names = [b.name for b in fbd.model.bodies]
    canvases = []
    for name in names:
        ax = fig.add_axes([0, 0, 1, 1])
        canvases.append(_draw_free_body(fbd, name, ax, lang, effective))
    _finish(canvases, True, [0.8 / c.ell for c in canvases], top=0.4, bottom=0.1, gap=0.45, legend=0.4)
    handles = _legend_handles(fbd, names, effective, lang)
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False,
               fontsize=_FONT - 2, handlelength=1.5)
    return fig


# ----------------------------------------------------------------------------------------
# Response plots (numbers in, figures out)
# ----------------------------------------------------------------------------------------


def _axes(ax, size=(6.4, 3.8)):
    if ax is not None:
        return ax
    fig = _new_figure()
    fig.set_size_inches(*size)
    fig.set_layout_engine("constrained")
    return fig.add_subplot(1, 1, 1)


def _labels(coordinate_labels: Sequence[str], n: int) -> list[str]:
    labels = [(_math(c) if c else f"$q_{{{i + 1}}}$") for i, c in enumerate(coordinate_labels)]
    if len(labels) != n:
        raise ValueError(f"{len(labels)} coordinate labels for {n} coordinates")
    return labels


def plot_modes(ω, Φ, coordinate_labels: Sequence[str], ax=None, lang: str = "es", normalize: bool = True):
    """Mode shapes as groups of bars (one group per coordinate, one bar per mode).

    ``ω`` holds the n natural frequencies (rad/s) and ``Φ`` the mode shapes as columns
    (n × n); with ``normalize`` each mode is scaled so that its largest component is +1.
    The legend gives each mode's frequency.
    """
    words("mode", lang)
    ω = np.asarray(ω, dtype=float).ravel()
    Φ = np.atleast_2d(np.asarray(Φ, dtype=float))
    n, nm = Φ.shape
    if len(ω) != nm:
        raise ValueError(f"{len(ω)} frequencies for {nm} mode shapes")
    labels = _labels(coordinate_labels, n)
    ax = _axes(ax)
    width = 0.8 / nm
    x = np.arange(n)
    for j in range(nm):
        φ = Φ[:, j].copy()
        if normalize:
            i = int(np.argmax(np.abs(φ)))
            φ = φ / φ[i] if φ[i] != 0 else φ
        ax.bar(x + (j - (nm - 1) / 2) * width, φ, width * 0.92,
               label=f"{words('mode', lang)} {j + 1}: $\\omega_{{{j + 1}}} = {ω[j]:.4g}$ rad/s",
               color=f"C{j}", zorder=3)
    ax.axhline(0, color=_INK, lw=0.8, zorder=2)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=_FONT + 1)
    ax.set_xlabel(words("coordinate", lang))
    ax.set_ylabel(words("modal", lang) if normalize else words("amplitude", lang))
    ax.grid(axis="y", alpha=0.3, zorder=0)
    ax.legend(fontsize=_FONT - 2, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return ax


_STYLES = [dict(ls="-", lw=1.8), dict(ls="none", marker="o", ms=4.5, mfc="none", mew=1.1),
           dict(ls=":", lw=1.6), dict(ls="none", marker="x", ms=5)]


def plot_response(t, responses: Mapping[str, Any], coordinate_labels: Sequence[str], ax=None,
                  lang: str = "es"):
    """Several computations of the same time response, overlaid.

    ``responses`` maps the name of each computation (e.g. "superposición modal",
    "solve_ivp") to an array n × len(t). Colours tell the coordinates apart, line styles
    the computations (the first solid, the second as markers, …), so that their
    agreement is visible; the largest difference from the first is written in the legend.
    """
    words("time", lang)
    t = np.asarray(t, dtype=float).ravel()
    if not responses:
        raise ValueError("no response to draw")
    data = {k: np.atleast_2d(np.asarray(v, dtype=float)) for k, v in responses.items()}
    first_key = next(iter(data))
    n = data[first_key].shape[0]
    labels = _labels(coordinate_labels, n)
    ax = _axes(ax, (7.0, 3.8))
    every = max(1, len(t) // 40)
    for k, (name, X) in enumerate(data.items()):
        if X.shape != (n, len(t)):
            raise ValueError(f"response {name!r}: shape {X.shape}, expected {(n, len(t))}")
        style = dict(_STYLES[k % len(_STYLES)])
        if "marker" in style:
            style["markevery"] = (k * every // 3, every)
        for i in range(n):
            ax.plot(t, X[i], color=f"C{i}", zorder=3 + k, **style)
    coords = [Line2D([], [], color=f"C{i}", lw=2, label=labels[i]) for i in range(n)]
    methods = []
    ref = data[first_key]
    for k, (name, X) in enumerate(data.items()):
        style = {kk: v for kk, v in _STYLES[k % len(_STYLES)].items()}
        text = name
        if k > 0:
            diff = float(np.max(np.abs(X - ref)))
            text = f"{name} ({words('maxdiff', lang)} {first_key}: {diff:.2g})"
        methods.append(Line2D([], [], color="#555555", label=text, **style))
    ax.axhline(0, color=_INK, lw=0.6, zorder=1)
    ax.set_xlabel(words("time", lang))
    ax.set_ylabel(words("response", lang))
    ax.set_xlim(t[0], t[-1])
    ax.grid(alpha=0.3)
    rows = max(len(coords), len(methods))
    blank = [Line2D([], [], ls="none", label=" ") for _ in range(rows)]
    handles = (coords + blank)[:rows] + (methods + blank)[:rows]  # coordinates | computations
    # Below the x label at a distance in font sizes, not in axes fractions, so that a short
    # axes (a panel of a larger figure) does not bring it onto its label.
    ax.legend(handles=handles, fontsize=_FONT - 2, loc="upper center", bbox_to_anchor=(0.5, 0.0),
              borderaxespad=3.6, ncol=2, frameon=False)
    return ax


def plot_frequency_response(ω, amplitudes, coordinate_labels: Sequence[str], ax=None, lang: str = "es",
                            natural=None):
    """Steady-state amplitude of each coordinate against the excitation frequency (log scale).

    ``amplitudes`` is n × len(ω) (absolute values are drawn); ``natural`` adds a vertical
    dashed line at each natural frequency.
    """
    words("frequency", lang)
    ω = np.asarray(ω, dtype=float).ravel()
    A = np.abs(np.atleast_2d(np.asarray(amplitudes)))
    n = A.shape[0]
    if A.shape[1] != len(ω):
        raise ValueError(f"amplitudes have {A.shape[1]} columns for {len(ω)} frequencies")
    labels = _labels(coordinate_labels, n)
    ax = _axes(ax, (7.0, 3.8))
    for i in range(n):
        ax.semilogy(ω, np.where(A[i] > 0, A[i], np.nan), color=f"C{i}", lw=1.6, label=labels[i], zorder=3)
    if natural is not None:
        for j, w in enumerate(np.asarray(natural, dtype=float).ravel()):
            ax.axvline(w, color="#777777", ls="--", lw=1.0, zorder=2,
                       label=words("natural", lang) if j == 0 else None)
            ax.annotate(f"$\\omega_{{{j + 1}}}$", xy=(w, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(3, -3), textcoords="offset points", ha="left", va="top",
                        fontsize=_FONT - 1, color="#555555")
    ax.set_xlabel(words("frequency", lang))
    ax.set_ylabel(words("amplitude", lang))
    ax.set_xlim(ω[0], ω[-1])
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=_FONT - 2, loc="lower left", frameon=True, framealpha=0.85)
    return ax


# ----------------------------------------------------------------------------------------
# Saving
# ----------------------------------------------------------------------------------------


def save_svg(fig, path, svg_id: str | None = None) -> Path:
    """Save a figure as SVG, reproducibly (same figure, same bytes), and close it.

    The SVG ids are salted with a fixed ``svg.hashsalt`` and rooted at ``svg_id``
    (default: the file's stem), the date is left out of the metadata and text is
    written as paths (no fonts needed to view it). Returns the path.
    """
    from matplotlib._pylab_helpers import Gcf

    fig = getattr(fig, "figure", fig)  # an Axes stands for its figure
    path = Path(path)
    rc = {"svg.hashsalt": SVG_HASHSALT, "svg.id": svg_id or path.stem, "svg.fonttype": "path"}
    try:
        with matplotlib.rc_context(rc):
            fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight", pad_inches=0.05)
    finally:
        for num, manager in list(Gcf.figs.items()):
            if manager.canvas.figure is fig:
                Gcf.destroy(num)
    return path


def plot_linearity_error(amplitudes, errors, threshold: float = 0.05, ax=None, lang: str = "es",
                         quantity: str = r"$\theta_0$"):
    """Relative error of the linear model against the amplitude, with the amplitude at which
    it first exceeds ``threshold`` marked. ``amplitudes`` in degrees, ``errors`` as fractions."""
    amplitudes, errors = np.asarray(amplitudes, float), np.asarray(errors, float)
    ax = _axes(ax)
    ax.plot(amplitudes, 100 * errors, color="C0", lw=1.8)
    ax.axhline(100 * threshold, color="0.4", ls="--", lw=1)
    from .simulate import first_crossing
    a = first_crossing(amplitudes, errors, threshold)
    if a is not None:
        ax.axvline(a, color="C3", ls=":", lw=1.2)
        ax.plot([a], [100 * threshold], "o", color="C3", zorder=5)
        ax.annotate(f"{a:.1f}°", (a, 100 * threshold), xytext=(8, -16), textcoords="offset points",
                    color="C3", fontsize=_FONT)
    ax.set_xlabel(f"{words('initial_amplitude', lang)} {quantity} (°)")
    ax.set_ylabel(words("linear_error", lang))
    ax.grid(alpha=0.3)
    return ax
