"""The schematic: the system at equilibrium, drawn from its model file.

:func:`plot_schematic` runs a few named steps on one :class:`Scene`: the bodies (with their
masses), the springs and dampers (which find the walls and moving supports they hang
from), the floors and walls, the joints, the moving supports, the applied loads, the
positive sense of every coordinate, each bar's mass centre G and the dimensions of the rods
(from the pin) and of the free bars (from G). Joints, the laws of elements on a line and loads
are drawn by the function registered for their ``kind`` in :mod:`mdof.draw.sketches`, each
element's path (a line, a twist) by :mod:`mdof.draw.paths`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sp
from matplotlib.patches import Circle

from .. import writing
from ..model import Model
from .canvas import Canvas, dot, hatch
from .frame import Frame
from .geometry import near_segment, perp, rot, unit
from .layout import finish, new_axes, page_width
from .shapes import Bar, Block, Disk, Shape, block_scale, shape_of, size
from .paths import draw_elements
from .sketches import JOINTS, LOADS
from .style import COLOURS, FONT, INK, SMALL, words
from .tex import mathtext, tex

_THICK = 7.0  # width of a bar (points)
_COORDINATE = "#444444"
_DIMENSION = "#555555"


@dataclass
class Scene:
    """What the steps of one schematic share, and what each leaves for the next."""
    model: Model
    frame: Frame
    shapes: dict[str, Shape]
    u: float  # the unit length: arrows, springs, walls scale with it
    cv: Canvas
    lang: str
    stack: dict[str, float] = field(default_factory=dict)  # height used above each block
    dim_side: dict[str, np.ndarray] = field(default_factory=dict)  # side of each bar's dimensions
    faces: dict[str, list] = field(default_factory=dict)  # directions elements leave each body by
    walls: dict[tuple, list] = field(default_factory=dict)  # (point, direction) → attachments
    bases: dict[str, list] = field(default_factory=dict)  # moving ground point → (attachment, direction)
    floors: dict[tuple, list] = field(default_factory=dict)  # (normal, level) → spans along it
    wall_segs: list = field(default_factory=list)  # [a, b, d]: a wall from a to b, d into the system
    named: set[str] = field(default_factory=set)  # points whose name is written
    floor_words: dict[tuple, str] = field(default_factory=dict)  # a floor's word, when not smooth/guide
    crossings: list = field(default_factory=list)  # [a, b]: a line (a link) a floor leaves a gap for

    def floor(self, normal: np.ndarray, centre: np.ndarray, half: float, word: str | None = None) -> None:
        """Ask for a stretch of floor (normal pointing out of it) at ``centre``, ``half`` either side;
        ``word`` (a key of the figures' catalogue, e.g. ``rough``) names it instead of smooth/guide."""
        t = perp(normal)
        key = (round(float(normal[0]), 6), round(float(normal[1]), 6), round(float(centre @ normal), 6))
        self.floors.setdefault(key, []).append((float(centre @ t) - half, float(centre @ t) + half))
        if word is not None:
            self.floor_words[key] = word

    def above(self, body: str, start: float | None = None) -> float:
        """A free height above a block for one more arrow (from ``start`` when nothing is there yet)."""
        level = (self.stack[body] if start is None else self.stack.get(body, start)) + 0.35 * self.u
        self.stack[body] = level + 0.25 * self.u
        return level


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
    ax, own = new_axes(ax)
    sc = _scene(model, ax, lang, own)
    _bodies(sc)
    _elements(sc)
    _walls(sc)
    _joints(sc, "ground")
    _floors(sc)
    _draw_walls(sc)
    _joints(sc, "joints")
    _moving_supports(sc)
    for load in model.loads:
        LOADS.get(load.kind).draw(sc, load)
    _coordinates(sc)
    _dimensions(sc)
    cv, u = sc.cv, sc.u
    across = page_width() - 1.4  # the page's width (mdof.draw.layout) less the pads and the labels beside
    scale = min(0.9 / u, across / max(cv.bounds[1] - cv.bounds[0], 1e-9), 7.0 / max(cv.bounds[3] - cv.bounds[2], 1e-9))
    finish([cv], own, scale, pad=0.3 * u)
    return ax


def _scene(model: Model, ax, lang: str, own: bool = False) -> Scene:
    frame = Frame(model)
    scale_b = block_scale(model, frame)
    shapes = {b.name: shape_of(model, frame, b.name, scale_b) for b in model.bodies}
    u = size(list(shapes.values()))
    return Scene(model, frame, shapes, u, Canvas(ax, u / 12, own), lang)


# ----------------------------------------------------------------------------------------
# Bodies
# ----------------------------------------------------------------------------------------


def _bodies(sc: Scene) -> None:
    """Every body, with its mass: inside a block, beside a bar or a plate."""
    model, shapes, cv = sc.model, sc.shapes, sc.cv
    sc.dim_side = {b.name: _dimension_side(sc, b.name) for b in model.bodies
                   if isinstance(shapes[b.name], Bar)}
    pins = [sc.frame.pos(j.at) for j in model.joints if JOINTS.get(j.kind).at_point]
    bars = [x for x in shapes.values() if isinstance(x, Bar)]
    for b in model.bodies:
        s = shapes[b.name]
        s.draw(cv, _THICK, gid=f"body:{b.name}")
        mass = mathtext(tex(b.mass, model))
        if isinstance(s, Block):
            cv.label(mass, _inside_spot(s, pins, bars), fixed=True, fontsize=FONT + 1, ha="center", va="center")
            sc.stack[b.name] = s.h / 2
        elif isinstance(s, Bar):
            cv.label(mass, s.center, prefer=[-sc.dim_side[b.name]], fontsize=FONT + 1)
        else:
            cv.label(mass, s.center, prefer=[(1, 1)], fontsize=FONT + 1)


def _dimension_side(sc: Scene, name: str) -> np.ndarray:
    """The unit normal of a bar pointing to the side with less on it (for its dimensions)."""
    model, frame, shapes = sc.model, sc.frame, sc.shapes
    s = shapes[name]
    n = perp(unit(s.ends[1] - s.ends[0]))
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


def _inside_spot(s: Block, pins: list, bars: list[Bar]) -> np.ndarray:
    """Where a block's mass label goes: its centre, or a quarter off it if a pin or a bar is there."""
    ex, ey = s.frame
    clear = 0.22 * min(s.w, s.h)
    for dx, dy in ((0, 0), (-0.25, 0.22), (0.25, 0.22), (-0.25, -0.22), (0.25, -0.22)):
        q = s.center + dx * s.w * ex + dy * s.h * ey
        if any(np.hypot(*(q - p)) < clear for p in pins):
            continue
        if not any(near_segment(q, *bar.ends) < clear for bar in bars):
            return q
    return s.center


# ----------------------------------------------------------------------------------------
# Springs and dampers, and the ground they hang from
# ----------------------------------------------------------------------------------------


def _elements(sc: Scene) -> None:
    """Every element, drawn by its path's function (:mod:`mdof.draw.paths`)."""
    draw_elements(sc)


def _walls(sc: Scene) -> None:
    """One wall per ground point and direction, long enough for what hangs from it."""
    u = sc.u
    for (end, dx, dy), pts in sc.walls.items():
        d = np.array([dx, dy])
        t = perp(d)
        along = [p @ t for p in pts]
        base = pts[0] - (pts[0] @ t) * t
        lo, hi = min(along) - 0.75 * u, max(along) + 0.75 * u
        sc.wall_segs.append([base + lo * t, base + hi * t, d])


def _joints(sc: Scene, stage: str) -> None:
    """The joints whose drawing belongs to ``stage`` (``ground``: before the floors and walls)."""
    for j in sc.model.joints:
        sketch = JOINTS.get(j.kind)
        if sketch.stage == stage:
            sketch.draw(sc, j)


def _floors(sc: Scene) -> None:
    """The floors asked for, each run to the walls that stand on it and cut where a rod
    crosses it, named (smooth surface or guide)."""
    cv, u = sc.cv, sc.u
    for (nx, ny, level), spans in sc.floors.items():
        nrm = np.array([nx, ny])
        t = perp(nrm)
        lo = min(a for a, _ in spans) - 0.5 * u
        hi = max(b for _, b in spans) + 0.5 * u
        lo, hi = _meet_walls(sc, nrm, t, level, lo, hi)
        pieces = _cut(sc, nrm, t, level, lo, hi)
        word = words(sc.floor_words.get((nx, ny, level)) or ("smooth" if abs(ny) > 0.7 else "guide"), sc.lang)
        for p0, p1 in pieces:
            hatch(cv, level * nrm + p0 * t, level * nrm + p1 * t, -nrm, 0.22 * u)
        if pieces:
            p0, p1 = max(pieces, key=lambda p: p[1] - p[0])
            cv.label(word, level * nrm + (p0 + p1) / 2 * t - nrm * 0.3 * u, prefer=[-nrm],
                     fontsize=SMALL, color="#555555", style="italic")


def _meet_walls(sc: Scene, nrm, t, level: float, lo: float, hi: float) -> tuple[float, float]:
    """Run the floor to the walls that stand on it, and start those walls at the floor."""
    for seg in sc.wall_segs:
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
        foot += (level - foot @ nrm) * nrm  # in place: the wall's end moves to the floor
    return lo, hi


def _cut(sc: Scene, nrm, t, level: float, lo: float, hi: float) -> list[list[float]]:
    """The pieces of the floor from lo to hi, leaving a gap where a rod hangs through it."""
    u = sc.u
    cuts = []
    for s in sc.shapes.values():
        if isinstance(s, Bar):
            a, b = s.ends
            da, db = a @ nrm - level, b @ nrm - level
            if da * db < 0:
                x = a + (b - a) * (da / (da - db))
                cuts.append((x @ t - 0.3 * u, x @ t + 0.3 * u))
    for a, b in sc.crossings:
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
    return pieces


def _draw_walls(sc: Scene) -> None:
    for wa, wb, d in sc.wall_segs:
        hatch(sc.cv, wa, wb, -d, 0.25 * sc.u)
        foot = wa if (wa[1] < wb[1] or (wa[1] == wb[1] and wa[0] < wb[0])) else wb
        sc.cv.label(words("wall", sc.lang), foot - d * 0.12 * sc.u, prefer=[-d, (0, -1)], fontsize=SMALL,
                    color="#555555", style="italic")


def _moving_supports(sc: Scene) -> None:
    """A plate on a wheel where an element meets a moving ground point, with an arrow for
    the prescribed motion of each input that moves it."""
    model, frame, cv, u = sc.model, sc.frame, sc.cv, sc.u
    for end, uses in sc.bases.items():
        pt = model.points[end]
        if len(uses) > 1 and all(np.allclose(d, uses[0][1]) for _, d in uses):
            uses = _one_plate(sc, uses)
        for p, d in uses:
            t = perp(d)
            cv.line([p - 0.45 * u * t, p + 0.45 * u * t], lw=3.0, zorder=5)
            wheel = p - d * 0.25 * u
            cv.ax.add_patch(Circle(tuple(wheel), 0.2 * u, facecolor="white", edgecolor=INK, lw=1.3, zorder=5))
            cv.mark(wheel + 0.2 * u * np.array([[1, 0], [-1, 0], [0, 1], [0, -1]]))
        for i in model.inputs:
            dm = sp.diff(pt.moves, i.expr) if pt.moves.has(i.expr) else None
            if dm is None:
                continue
            v = unit(frame.vec(dm))
            p, d = uses[0]
            side = perp(v)
            if side @ (p - np.mean([s.center for s in sc.shapes.values()], axis=0)) < 0:
                side = -side
            tail = p + side * 0.7 * u - v * 0.35 * u
            cv.arrow(tail, tail + v * 0.8 * u, color=COLOURS["applied"], gid=f"input:{i.name}")
            cv.line([tail - side * 0.15 * u, tail + side * 0.15 * u], lw=1.0, color=COLOURS["applied"])
            cv.label(mathtext(f"{i.latex}(t)"), tail + v * 0.8 * u, prefer=[v, side], color=COLOURS["applied"])


def _one_plate(sc: Scene, uses: list) -> list:
    """Several elements from one moving ground point (a spring and a damper side by side): one
    plate across all of them, on one wheel in the middle; the plate's ends are drawn here."""
    u = sc.u
    d = uses[0][1]
    t = perp(d)
    along = [float(p @ t) for p, _ in uses]
    p0 = uses[0][0]
    lo, hi = min(along), max(along)
    a, b = p0 + (lo - p0 @ t) * t, p0 + (hi - p0 @ t) * t
    sc.cv.line([a - 0.45 * u * t, b + 0.45 * u * t], lw=3.0, zorder=5)
    return [((a + b) / 2, d)]


# ----------------------------------------------------------------------------------------
# Coordinates and dimensions
# ----------------------------------------------------------------------------------------


def _coordinate_roles(model: Model) -> list[tuple[Any, str, str]]:
    """For each coordinate: ('rotation' | 'translation', body that shows it best)."""
    rest = {c.q: 0 for c in model.coordinates}
    out = []
    for c in model.coordinates:
        rot_ = [b for b in model.bodies if c.q in sp.sympify(b.angle).free_symbols]
        moving = [b for b in model.bodies
                  if any(e != 0 for e in sp.diff(b.position, c.q).subs(rest))]
        if rot_:
            exact = [b for b in rot_ if sp.simplify(b.angle - c.q) == 0 or sp.simplify(b.angle + c.q) == 0]
            if exact or not moving:  # a rolling disk's or a pulley's x is a translation (angle −x/R)
                out.append((c, "rotation", (exact or rot_)[0].name))
                continue
        else:
            swing = _swing(model, c)
            if swing is not None:
                out.append((c, "swing", swing))
                continue
        only = [b for b in moving
                if not ((b.position.free_symbols | sp.sympify(b.angle).free_symbols) & (set(model.q) - {c.q}))]
        choice = (only or moving)
        if choice:
            out.append((c, "translation", choice[0].name))
    return out


def _swing(model: Model, c) -> tuple[str, str] | None:
    """(point, centre) when a joint's point swings about its centre with ``c`` alone (a bob on a
    link: the ``swing`` its kind's sketch registers), for a curved arrow there."""
    others = set(model.q) - {c.q}
    for j in model.joints:
        hook = JOINTS.get(j.kind).swing
        if hook is None:
            continue
        end, centre = hook(j, model)
        rel = model.position(end) - model.position(centre)
        if c.q in rel.free_symbols and not (rel.free_symbols & others):
            return end, centre
    return None


def _coordinates(sc: Scene) -> None:
    """An arrow with the positive sense of every coordinate (a curved one for a rotation)."""
    for c, role, bname in _coordinate_roles(sc.model):
        if role == "translation":
            _translation(sc, c, bname)
        elif role == "swing":
            _swing_arrow(sc, c, *bname)
        else:
            _rotation(sc, c, bname)


def _swing_arrow(sc: Scene, c, end: str, centre: str) -> None:
    """The positive sense of an angle a point swings through about a centre (a pendulum's)."""
    cv, frame = sc.cv, sc.frame
    O, P = frame.pos(centre), frame.pos(end)
    rel = sc.model.position(end) - sc.model.position(centre)
    r0, v0 = P - O, frame.vec(sp.diff(rel, c.q))
    turn = r0[0] * v0[1] - r0[1] * v0[0]
    sign = 1.0 if turn >= 0 else -1.0
    dvec = unit(P - O)
    a0 = math.atan2(dvec[1], dvec[0])
    a1 = a0 + sign * 0.55
    r = _clear_radius(sc, O, 0.5 * float(np.hypot(*(P - O))), a0, a1)
    cv.line([O, O + 1.25 * r * np.array([math.cos(a1), math.sin(a1)])], color=_COORDINATE, lw=0.9, ls="--", zorder=1)
    _, pts = cv.arc(O, r, a0, a1, color=_COORDINATE, gid=f"coordinate:{c.name}", lw=1.3)
    mid = O + r * np.array([math.cos((a0 + a1) / 2), math.sin((a0 + a1) / 2)])
    cv.label(mathtext(c.latex), mid, prefer=[unit(mid - O)], color=_COORDINATE)


def _translation(sc: Scene, c, bname: str) -> None:
    cv, u = sc.cv, sc.u
    s = sc.shapes[bname]
    b = sc.model.body(bname)
    v = unit(sc.frame.vec(sp.diff(b.position, c.q)))
    if isinstance(s, Block):
        _, ey = s.frame
        up = ey if ey @ perp(v) >= 0 else -ey
        if abs(up @ v) > 0.9:
            up = perp(v)
        level = sc.above(bname, s.half_along(up))
        root = s.center + up * level - v * 0.2 * u
        cv.line([root - up * 0.15 * u, root + up * 0.15 * u], color=_COORDINATE, lw=1.0)
    else:
        up = perp(v)
        if up[0] > 0:
            up = -up
        root = s.center + up * (0.5 * u if not isinstance(s, Disk) else s.r + 0.3 * u)
        cv.line([root - v * 0.0, s.center + up * 0.1 * u], color=_COORDINATE, lw=0.8, ls=":")
        cv.line([root - up * 0.12 * u, root + up * 0.12 * u], color=_COORDINATE, lw=1.0)
    cv.arrow(root, root + v * 0.75 * u, color=_COORDINATE, gid=f"coordinate:{c.name}", lw=1.3)
    cv.label(mathtext(c.latex), root + v * 0.75 * u, prefer=[v, up], color=_COORDINATE)


def _rotation(sc: Scene, c, bname: str) -> None:
    cv, u = sc.cv, sc.u
    s = sc.shapes[bname]
    b = sc.model.body(bname)
    sign = 1.0 if sc.frame.num(sp.diff(b.angle, c.q)) >= 0 else -1.0
    if isinstance(s, Bar) and s.pin is not None:
        centre = s.ends[0]
        dvec = unit(s.ends[1] - s.ends[0])
        r = 0.42 * s.length
    else:
        centre = s.center
        dvec = rot(s.angle)[:, 0]
        r = 0.6 * u + (s.half_along(dvec) * 0.0)
    a0 = math.atan2(dvec[1], dvec[0])
    a1 = a0 + sign * 0.55
    r = _clear_radius(sc, centre, r, a0, a1)
    cv.line([centre, centre + 1.25 * r * np.array([math.cos(a1), math.sin(a1)])],
            color=_COORDINATE, lw=0.9, ls="--", zorder=1)
    _, pts = cv.arc(centre, r, a0, a1, color=_COORDINATE, gid=f"coordinate:{c.name}", lw=1.3)
    mid = centre + r * np.array([math.cos((a0 + a1) / 2), math.sin((a0 + a1) / 2)])
    cv.label(mathtext(c.latex), mid, prefer=[unit(mid - centre)], color=_COORDINATE)


def _clear_radius(sc: Scene, centre, r: float, a0: float, a1: float) -> float:
    """The radius (about r) whose arc and ray cross least of what is drawn already."""
    obst = np.vstack([o for o, _ in sc.cv.obstacles])
    best = None
    for f in (1.0, 0.7, 1.4, 1.8):
        a = np.linspace(a0 + 0.25 * (a1 - a0), a1, 12)
        arc = centre + f * r * np.c_[np.cos(a), np.sin(a)]
        ray = centre + np.outer(np.linspace(0.3, 1.25, 8) * f * r, [math.cos(a1), math.sin(a1)])
        pts = np.vstack([arc, ray])
        d = np.min(np.hypot(*(pts[:, None, :] - obst[None, :, :]).transpose(2, 0, 1)), axis=1)
        cost = float(np.sum(d < 0.12 * sc.u)) + 0.1 * abs(f - 1)
        if best is None or cost < best[0]:
            best = (cost, f * r)
    return best[1]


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


def centre_names(model: Model, shapes) -> dict[str, str]:
    """The name of each rigid bar's mass centre in a sketch of the whole system, as its
    free-body diagram and the page name it (:func:`mdof.writing.centre_names`): G when there is
    one rigid body; G₁, G₂, … in the order of the bodies when there are more (example 7.3's
    bars AB and BC were both labelled G)."""
    names = writing.centre_names(model)
    return {b.name: names[b.name] for b in model.bodies if b.kind == "rigid" and isinstance(shapes[b.name], Bar)}


def _centre(sc: Scene, b) -> None:
    """A rigid bar's mass centre: a dot named G (G₁, G₂, … with several bars: :func:`centre_names`)."""
    s = sc.shapes[b.name]
    if b.kind != "rigid" or not isinstance(s, Bar):
        return
    dot(sc.cv, s.center, 0.045 * sc.u)
    name = centre_names(sc.model, sc.shapes)[b.name]
    sc.cv.label(f"${name}$", s.center, prefer=[sc.dim_side[b.name], -sc.dim_side[b.name]], fontsize=FONT - 1)


def _bar_stations(sc: Scene, name: str) -> list[tuple[float, sp.Expr, str]]:
    """A free bar's named points on its axis: (signed distance from G in the figure, the distance
    written, the name), or none when one of them is off the axis."""
    model, s = sc.model, sc.shapes[name]
    e = unit(s.ends[1] - s.ends[0])
    out = []
    for pname, p in model.points.items():
        if p.body != name:
            continue
        if sp.simplify(p.local[1]) != 0:
            return []
        v = float((sc.frame.pos(pname) - s.center) @ e)
        if abs(v) > 1e-9:
            along = sp.sympify(p.local[0])  # its offset from G along the body's axis, written positive
            out.append((v, along if sc.frame.num(along) > 0 else -along, pname))
    return out


def _bar_dimensions(sc: Scene, b) -> None:
    """The distances from a free bar's mass centre G to each of its points (a, b, c of a vehicle
    body), each from G, nearest first on each side and further out, and the points' names."""
    cv, u, s = sc.cv, sc.u, sc.shapes[b.name]
    stations = _bar_stations(sc, b.name)
    if not stations:
        return
    e = unit(s.ends[1] - s.ends[0])
    n = sc.dim_side[b.name]
    G = s.center
    levels = {}
    for side in (-1, 1):
        mine = sorted((x for x in stations if x[0] * side > 0), key=lambda x: abs(x[0]))
        for i, x in enumerate(mine):
            levels[x[2]] = i
    deepest = max(levels.values())
    off = lambda i: (0.3 + 0.3 * i) * u  # noqa: E731  (close to the bar: springs and supports hang beyond)
    cv.line([G + n * 0.08 * u, G + n * (off(deepest) + 0.08 * u)], lw=0.7, color=_DIMENSION)
    for v, dist, pname in stations:
        i = levels[pname]
        q0, q1 = G + n * off(i), G + v * e + n * off(i)
        cv.line([G + v * e + n * 0.08 * u, q1 + n * 0.08 * u], lw=0.7, color=_DIMENSION)
        cv.arrow(q0, q1, style="<|-|>", lw=0.9, color=_DIMENSION, scale=9, zorder=3)
        cv.label(mathtext(tex(dist, sc.model, fold=True)), (q0 + q1) / 2, prefer=[n], color="#333333",
                 fontsize=FONT - 1)
        if pname not in sc.named:
            sc.named.add(pname)
            out = e if v > 0 else -e  # diagonally outwards next: clear of what hangs across the bar
            cv.label(f"${pname}$", G + v * e, prefer=[-n, -n + out, n + out, n], fontsize=FONT - 1)


def _dimensions(sc: Scene) -> None:
    """Dimensions along every rod, from its pin to each of its points, and along every free bar,
    from its mass centre; the points' names and the mass centres."""
    model, cv, u = sc.model, sc.cv, sc.u
    for b in model.bodies:
        s = sc.shapes[b.name]
        _centre(sc, b)
        if isinstance(s, Bar) and b.shape.get("type") != "rod" and not s.pin:
            _bar_dimensions(sc, b)
        if b.shape.get("type") != "rod":
            continue
        stations = {}
        for dist, pname in _rod_stations(model, b.name):
            v = sc.frame.num(dist)
            key = round(v, 9)
            if key not in stations or (stations[key][1] is None and pname):
                stations[key] = (dist, pname)
        order = sorted(stations)
        e = unit(s.ends[1] - s.ends[0])
        n = sc.dim_side[b.name]
        off = 0.55 * u
        ticks = [s.ends[0] + v * e + n * off for v in order]
        for v, q in zip(order, ticks):
            cv.line([s.ends[0] + v * e + n * 0.15 * u, q + n * 0.12 * u], lw=0.7, color=_DIMENSION)
        for (v0, v1), (q0, q1) in zip(zip(order[:-1], order[1:]), zip(ticks[:-1], ticks[1:])):
            cv.arrow(q0, q1, style="<|-|>", lw=0.9, color=_DIMENSION, scale=9, zorder=3)
            d = sp.simplify(stations[v1][0] - stations[v0][0])
            cv.label(mathtext(tex(d, model, fold=True)), (q0 + q1) / 2, prefer=[n], color="#333333",
                     fontsize=FONT - 1)
        for v in order:
            pname = stations[v][1]
            if pname and pname not in sc.named:
                sc.named.add(pname)
                cv.label(f"${pname}$", s.ends[0] + v * e, prefer=[-n, n], fontsize=FONT - 1)
