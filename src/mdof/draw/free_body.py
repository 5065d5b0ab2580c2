"""Free-body diagrams: one body apart with exactly the forces the equations use.

:func:`plot_free_body` draws one body of a :class:`~mdof.fbd.FreeBodyMethod` at a generic
displaced configuration with every force of ``fbd.forces[body]`` (each arrow tagged
``gid = "force:<source>"``, so a drawn force the equations did not use cannot exist) and,
for a rigid body, its effective forces beside it after an "="; :func:`plot_free_bodies`
draws every body side by side. Each arrow goes where it overlaps least.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .. import plain, writing
from ..model import Model
from .canvas import Canvas, dot, pin
from .frame import Frame, displaced
from .geometry import densify, perp, rot, unit
from .layout import finish, narrow, new_axes, new_figure, page_width
from .shapes import Bar, Block, Disk, Shape, shape_of
from .sketches import JOINTS, Sketch
from .style import COLOURS, FONT, INK, LEGEND_KEYS, SMALL, words
from .tex import display, element_term, mathtext, negative, tex

_THICK = 7.0  # width of a bar (points)


@dataclass
class _Arrow:
    tail: np.ndarray
    head: np.ndarray
    free: np.ndarray  # the end away from the body, where the label goes

    def away(self) -> np.ndarray:
        """The unit direction from the body towards the free end."""
        other = self.head if np.allclose(self.free, self.tail) else self.tail
        return unit(self.free - other)


def _candidates(s: Shape, p: np.ndarray, d: np.ndarray, ell: float, push_first: bool,
                shift: bool = True) -> list[_Arrow]:
    """Arrows of length ``ell`` along ``d`` for a force at ``p``: pulling away from the body
    or pushing onto it, at p or (``shift``) shifted a little across it."""
    t = perp(d)
    out = []
    shifts = [0.0, 0.32, -0.32] if shift else [0.0]
    size = s.half_along(t) if isinstance(s, Block) else 0.4 * ell
    for mode in (("push", "pull") if push_first else ("pull", "push")):
        for k in shifts:
            q = p + k * size * t
            if isinstance(s, Block) and not s.contains(q):
                continue
            if mode == "pull":
                a = s.exit(q, d)
                out.append(_Arrow(a, a + ell * d, a + ell * d))
            else:
                a = s.exit(q, -d)
                out.append(_Arrow(a - ell * d, a, a - ell * d))
    return out


def _arrow_cost(a: _Arrow, s: Shape, others: list[np.ndarray], tol: float) -> float:
    """How much an arrow crosses the body and what is drawn already."""
    pts = a.tail + np.outer(np.linspace(0.12, 0.98, 14), a.head - a.tail)
    if a is not None and np.allclose(a.free, a.tail):
        pts = a.head + np.outer(np.linspace(0.12, 0.98, 14), a.tail - a.head)
    cost = 0.0
    cost += s.hits(pts, tol)
    for o in others:
        if len(o):
            dist = np.min(np.hypot(*(pts[:, None, :] - o[None, :, :]).transpose(2, 0, 1)), axis=1)
            cost += 2.0 * float(np.sum(dist < tol))
    return cost


def _best(cands: list[_Arrow], s: Shape, placed: list[np.ndarray], tol: float) -> _Arrow:
    costs = [_arrow_cost(a, s, placed, tol) for a in cands]
    return cands[int(np.argmin(costs))]


def _fbd_frame(fbd, body: str):
    """The displaced configuration, the body's outline there and the arrow length."""
    model = fbd.model
    frame = Frame(model, displaced(model))
    s = shape_of(model, frame, body)
    ref = s.span()
    return model, frame, s, ref, 0.6 * ref


def plot_free_body(fbd, body: str, ax=None, lang: str = "es", effective: bool = True, legend: bool = True):
    """The free-body diagram of one body of a :class:`~mdof.fbd.FreeBodyMethod`; returns the axes.

    The body is drawn apart at a generic displaced configuration (rotations of a few
    tenths of a radian, so that angles show) with every force of ``fbd.forces[body]``
    and nothing else: an arrow at its point of application, labelled with its magnitude;
    reactions in red. A spring or damper force follows the procedure's convention and the
    report's tables: drawn as tension (towards the element's other end) and labelled its
    coefficient times the elongation, ``2 k (x_2 - x_1)`` or ``-k x_3`` (a compression
    keeps the arrow and shows its sign); any other force is turned when that makes its
    label read positive. The legend names only the kinds of force drawn. Each arrow
    has ``gid = "force:<source>"``. For a rigid body, with ``effective=True``, the
    effective forces m a_G (x and y components, at G) and I_G α are drawn beside it,
    after an "=" (gids ``effective:x``, ``effective:y``, ``effective:M``).
    """
    words("wall", lang)
    ax, own = new_axes(ax)
    cv = _draw_free_body(fbd, body, ax, lang, effective, own)
    finish([cv], own, 0.8 / cv.ell, top=0.4, bottom=0.1, legend=0.4 if legend else 0.0)
    if legend:
        handles = _legend_handles(fbd, [body], effective, lang)
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=len(handles),
                  frameon=False, fontsize=SMALL, handlelength=1.5)
    return ax


def plot_free_bodies(fbd, lang: str = "es", effective: bool = True, bodies=None) -> Figure:
    """Every body's free-body diagram side by side (one axes per body, in model order), or
    those of ``bodies`` (names) alone: one body's figure, for a page that shows each body's
    diagram under its own heading (:func:`free_body_groups`).

    A long effective force, m (ẍ + L θ̈₁ cos θ₁ + …), is set on two lines on a narrow page, and
    on a wide one too when on one line it makes the figure wider than the page
    (:func:`~mdof.draw.layout.page_width`): shown at the page's width, its words would then
    read under 7 pt on paper (example 7.3's bar BC, 10.3 in on one line)."""
    names = [b.name for b in fbd.model.bodies if bodies is None or b.name in bodies]
    fig = _free_bodies(fbd, names, lang, effective, split=narrow())
    if not narrow() and fig.get_size_inches()[0] > page_width() + 1e-9:
        fig = _free_bodies(fbd, names, lang, effective, split=True)
    return fig


def free_body_groups(fbd, effective: bool = True) -> list[list[str]]:
    """The bodies drawn together, one figure per group: all of them in one figure, or one
    figure per body when two or more rigid bodies carry their effective forces (a chain of
    rigid bodies, example 7.3's cart and two bars). Each such body with its effective copy
    after "=" takes a row of its own, 5 to 9 inches wide; two such rows and the others make a
    figure taller than a sheet, so that the print page shrinks it and its words read under
    7 pt, and on a screen the reader scrolls between a diagram and the balances read from
    it. One rigid body and particles (sistema 2, example 7.2) keep one figure: it fits a sheet."""
    names = [b.name for b in fbd.model.bodies]
    rigid = [b for b in fbd.model.bodies if b.kind == "rigid"] if effective else []
    return [[n] for n in names] if len(rigid) > 1 else [names]


def _free_bodies(fbd, names, lang, effective, split) -> Figure:
    words("wall", lang)
    fig = new_figure()
    canvases = []
    for name in names:
        ax = fig.add_axes([0, 0, 1, 1])
        canvases.append(_draw_free_body(fbd, name, ax, lang, effective, True, split=split))
    handles = _legend_handles(fbd, names, effective, lang)
    # On a narrow page (mdof.draw.layout.narrow_page) the bodies go in rows and the legend in two columns.
    ncol = min(2, len(handles)) if narrow() else len(handles)
    inches = 0.6 if narrow() else 0.8  # per arrow: on a phone the words take the room, not the drawing
    finish(canvases, True, [inches / c.ell for c in canvases], top=0.4, bottom=0.1, gap=0.45,
           legend=0.1 + 0.3 * -(-len(handles) // ncol))
    fig.legend(handles=handles, loc="lower center", ncol=ncol, frameon=False,
               fontsize=SMALL, handlelength=1.5)
    return fig


def _legend_handles(fbd, bodies, effective, lang):
    kinds = []
    for name in bodies:
        for f in fbd.forces[name]:
            k = LEGEND_KEYS[f.kind]
            if k not in kinds:
                kinds.append(k)
        if effective and fbd.model.body(name).kind == "rigid" and "effective" not in kinds:
            kinds.append("effective")
    if "springs" in kinds and "dampers" in kinds:  # one colour for both: one entry
        kinds = [k for k in kinds if k != "dampers"]
        kinds[kinds.index("springs")] = "elastic"
    colour = {v: COLOURS[k] for k, v in LEGEND_KEYS.items()}
    colour["elastic"] = COLOURS["spring"]
    order = ["weight", "springs", "dampers", "elastic", "applied", "reactions", "effective"]
    return [Line2D([], [], color=colour[k], lw=2.0, label=words(k, lang)) for k in order if k in kinds]


def _force_tex(f, mag: sp.Expr, model: Model) -> str:
    """The label of a force; a weight reads ``m g`` (mass first), as it is written by hand."""
    b = model.body(f.body)
    if f.kind == "weight" and model.gravity is not None and sp.expand(mag - b.mass * model.gravity) == 0:
        return f"{tex(b.mass, model)} {tex(model.gravity, model)}"
    return tex(mag, model)


def _where(model: Model, frame: Frame, f) -> np.ndarray:
    """Where a force acts: its named point, or its ``position`` when the name is a joint's
    geometric point (a rolling contact, where a cable leaves its pulley)."""
    if f.point in model.points or f.point in model._bodies:
        return frame.pos(f.point)
    return frame.vec(f.position)


def _onto_edge(s: Shape, p: np.ndarray, d: np.ndarray, ell: float) -> bool:
    """Whether a force at ``p`` on the edge of ``s`` points into it (it pushes from outside)."""
    eps = 1e-2 * ell
    return s.contains(p) and s.contains(p + eps * d, pad=0.0) and not s.contains(p - eps * d, pad=0.0)


#: A label of more TeX characters than this is set on two lines on a narrow page.
_LONG = 70


def _two_lines(text: str) -> str:
    """A long m a_G, ``m \\left(a + b - c\\right)``, on two lines for a narrow page: broken at
    the sign inside the outer parentheses nearest the middle (``\\right.`` and ``\\left.`` close
    and open the lines), as a typesetter breaks a long product; any other text as it is."""
    text = text.strip("$")
    if len(text) <= _LONG:
        return text
    braces = parens = 0
    breaks = []
    i = 0
    while i < len(text):
        if text.startswith("\\left", i):
            parens += 1
            i += 5
        elif text.startswith("\\right", i):
            parens -= 1
            i += 6
        elif text[i] in "{}":
            braces += 1 if text[i] == "{" else -1
        elif text[i] in "+-" and braces == 0 and parens == 1 and text[i - 1] == " ":
            breaks.append(i)
        i += 1
    if not breaks or not text.rstrip().endswith("\\right)"):
        return text
    k = min(breaks, key=lambda j: abs(j - len(text) / 2))
    return f"${text[:k].rstrip()}\\right.$\n$\\left. {text[k:]}$"


def _label_arrow(cv: Canvas, arrow: _Arrow, text: str, colour) -> None:
    away = arrow.away()
    cv.label(mathtext(text), arrow.free, prefer=[away, perp(away), -perp(away)], color=colour)


# ----------------------------------------------------------------------------------------
# The steps of one diagram
# ----------------------------------------------------------------------------------------


def _draw_free_body(fbd, body: str, ax, lang: str, effective: bool, own: bool = False,
                    split: bool | None = None) -> Canvas:
    model, frame, s, ref, ell = _fbd_frame(fbd, body)
    b = model.body(body)
    cv = Canvas(ax, ref / 25, own)
    cv.ell = ell
    s.draw(cv, _THICK, gid=f"body:{body}")
    placed: list[np.ndarray] = [s.samples(cv.step)]
    ax.set_title(plain.mathtext(b.text.get(lang) or body), fontsize=FONT + 1)
    bar = isinstance(s, Bar)
    along = unit(s.ends[1] - s.ends[0]) if bar else np.array([1.0, 0.0])
    side = -perp(along) if bar else np.array([-1.0, 1.0])
    if bar and side[0] > 0:
        side = -side
    if b.kind == "rigid":
        _rotation(cv, model, frame, s, b, along, ref, placed)
    _points(cv, fbd, model, frame, s, b, side, along, ell)
    _forces(cv, fbd, model, frame, s, ell, placed)
    if effective and b.kind == "rigid":
        _effective(cv, fbd, model, s, b, side, ell, lang, narrow() if split is None else split)
    return cv


def _rotation(cv, model, frame, s, b, along, ref, placed) -> None:
    """The reference line and the angle of a rotated body."""
    φ0, φ = Frame(model).num(b.angle), frame.num(b.angle)
    if abs(φ - φ0) <= 1e-3:
        return
    hung = isinstance(s, Bar) and s.pin
    centre = s.ends[0] if hung else s.center
    u1 = along if hung else rot(φ)[:, 0]
    u0 = rot(φ0 - φ) @ u1
    size = s.length if isinstance(s, Bar) else 2 * ref
    r_ref = 0.75 * size if hung else 0.45 * size
    cv.line([centre, centre + r_ref * u0], color="#777777", lw=0.9, ls="--", zorder=1)
    a0 = math.atan2(u0[1], u0[0])
    a1 = a0 + (φ - φ0)
    _, pts = cv.arc(centre, 0.55 * r_ref, a0, a1, color="#555555", lw=1.0)
    placed.append(pts)
    mid = centre + 0.55 * r_ref * np.array([math.cos((a0 + a1) / 2), math.sin((a0 + a1) / 2)])
    # The turn from equilibrium, exactly (a bar written horizontal, angle pi/2 + θ, turns by θ).
    rel = sp.expand(b.angle - model.at_rest(b.angle)) if abs(φ0) > 1e-12 else b.angle
    cv.label(mathtext(tex(rel, model)), mid, prefer=[unit(mid - centre)], color="#555555")


def _points(cv, fbd, model, frame, s, b, side, along, ell) -> None:
    """The mass centre (or the mass of a particle) and the named points forces act at."""
    G = s.center
    if b.kind == "rigid":
        dot(cv, G, 0.05 * ell)
        cv.label(f"${writing.centre_names(model)[b.name]}$", G, prefer=[side], fontsize=FONT - 1)
    elif isinstance(s, Block):
        cv.label(mathtext(tex(b.mass, model)), G + np.array([0, 0.25 * s.h]), fixed=True,
                 fontsize=FONT, ha="center", va="center", color="#444444")
    named = []
    forces = {tex(f.magnitude, model) for f in fbd.forces[b.name] if f.kind == "reaction"}
    for f in fbd.forces[b.name]:
        if b.kind == "rigid" and f.point != b.name and f.point not in named:
            named.append(f.point)
            p = _where(model, frame, f)
            if any(j.kind == "pin" and j.at == f.point for j in model.joints):
                pin(cv, p, 0.05 * ell)
            else:
                dot(cv, p, 0.03 * ell, filled=True)
            if f.point in model.points or f.point not in forces:  # not "T" at the T of a cable
                # Beside its point: across a bar, else across and back along it (clear of a force
                # drawn through the point across the bar), else the other side.
                prefer = [side, side - along, -side] if isinstance(s, Bar) else [side]
                cv.label(f"${f.point}$", p, prefer=prefer, fontsize=FONT - 1)


#: What the figures know of a force that no drawn joint kind gives (a weight, an element's).
_UNDRAWN = Sketch("joint", "", lambda sc, j: None)


def _joint_sketch(joint) -> Sketch:
    """The registered sketch of a joint's kind (:mod:`mdof.draw.sketches`: does its force pull,
    is it drawn at its point), or :data:`_UNDRAWN` when the force is no joint's."""
    return JOINTS.get(joint.kind) if joint is not None and joint.kind in JOINTS else _UNDRAWN


def _forces(cv, fbd, model, frame, s, ell, placed) -> None:
    """The forces: the weight first (at G), then the others, each where it overlaps least."""
    G = s.center
    tol = 0.09 * ell
    joints = {j.name: j for j in model.joints}
    forces = sorted(fbd.forces[s.body], key=lambda f: 0 if f.kind == "weight" else 1)
    couples = 0
    for f in forces:
        colour = COLOURS[f.kind]
        gid = f"force:{f.source}"
        term = element_term(f, model)
        if f.direction is None:
            if term is not None:
                # An element's couple as its line's force: drawn in the sense that resists the
                # twist on this body, labelled k times the twist; a twist that prints as one term
                # with a minus turns the couple the other way, with the size positive.
                ccw = (sp.expand(f.magnitude - f.element.size(model)) == 0) != term[0]
                label = term[1]
            else:
                mag = sp.expand(f.magnitude)
                ccw = not negative(mag)
                label = tex(sp.factor_terms(mag if ccw else -mag), model)
            a0, a1 = (-0.8, 3.4) if ccw else (3.4, -0.8)
            # Several couples on one body: arcs of growing radius, so that none hides another.
            _, pts = cv.arc(G, (0.4 + 0.16 * couples) * ell, a0, a1, color=colour, gid=gid)
            couples += 1
            placed.append(pts)
            q = pts[len(pts) // 3]
            cv.label(mathtext(label), q, prefer=[unit(q - G)], color=colour)
            continue
        if term is not None:
            # The procedure's convention: an arrow points the way the force acts and carries a
            # positive size. Drawn as tension, labelled k times the elongation; an elongation
            # that prints as one term with a minus (-x_3: the spring is compressed) turns the
            # arrow and drops the minus, k x_3 pushing (the equations keep -k x_3 as tension).
            d = unit(frame.vec(f.direction)) * (-1.0 if term[0] else 1.0)
            label = term[1]
        else:
            mag, d = display(f.magnitude, frame.vec(f.direction))
            d = unit(d)
            label = _force_tex(f, mag, model)
        p = _where(model, frame, f)
        if f.kind == "weight" or (f.kind == "reaction" and type(s) is Disk and np.hypot(*(p - G)) < 1e-9 * ell):
            arrow = _Arrow(p, p + ell * d, p + ell * d)  # at G, or at the axle of a pulley
        else:
            if f.element is not None:
                line = f.element.path
                toward = frame.vec(line.axis) * (1 if f.point == line.a else -1)
                push_first = float(d @ toward) < 0  # a compression pushes on the element's side
            elif _joint_sketch(joints.get(f.source)).pulls:
                push_first = False  # a string or a cable pulls
            elif f.kind == "reaction" and not isinstance(s, Block):
                push_first = _onto_edge(s, p, d, ell)  # a contact pushes from outside (a rolling N)
            else:
                push_first = f.kind == "reaction" and isinstance(s, Block)
            drawn = _joint_sketch(joints.get(f.source))
            on_point = drawn.pulls or drawn.on_point  # a string from its point; a mesh force at P
            arrow = _best(_candidates(s, p, d, ell, push_first, shift=not on_point), s, placed, tol)
        cv.arrow(arrow.tail, arrow.head, color=colour, gid=gid)
        placed.append(densify(np.array([arrow.tail, arrow.head]), tol / 2))
        _label_arrow(cv, arrow, label, colour)


def _effective(cv, fbd, model, s, b, side, ell, lang, split: bool) -> None:
    """The effective forces m a_G and I_G α, on a faint copy of the body beside it, after "=";
    on a narrow page (:func:`mdof.draw.layout.narrow`), under it, after an "=" on its left.
    With ``split`` a long m a_G is set on two lines (:func:`_two_lines`)."""
    G = s.center
    tol = 0.09 * ell
    x0, x1, y0, y1 = cv.bounds
    below = narrow()
    gap = (1.8 if below else 3.2) * ell
    if below:  # the copy under the body: the row is as wide as the wider of the two
        s2 = s.moved(np.array([0.0, y0 - gap - s.extent()[3]]))
    else:
        s2 = s.moved(np.array([x1 + gap - (s.extent()[0]), 0.0]))
    shift = s2.center - s.center
    s2.draw(cv, _THICK, alpha=0.55)
    G2 = G + shift
    dot(cv, G2, 0.05 * ell)
    equals = np.array([s2.extent()[0] - 1.1 * ell, G2[1]]) if below else np.array([x1 + gap / 2, G[1]])
    cv.label("$=$", equals, fixed=True, fontsize=FONT + 9, ha="center", va="center")
    colour = COLOURS["effective"]
    eff_placed = [s2.samples(cv.step)]
    for bal in fbd.balances:
        if bal.body != b.name or bal.axis not in ("x", "y") or sp.expand(bal.effective) == 0:
            continue
        e_dir = np.array([1.0, 0.0]) if bal.axis == "x" else np.array([0.0, 1.0])
        mag, d = display(bal.effective, e_dir)
        cands = [_Arrow(G2, G2 + ell * d, G2 + ell * d), _Arrow(G2 - ell * d, G2, G2 - ell * d)]
        arrow = _best(cands, s2, eff_placed, tol)
        cv.arrow(arrow.tail, arrow.head, color=colour, gid=f"effective:{bal.axis}")
        eff_placed.append(densify(np.array([arrow.tail, arrow.head]), tol / 2))
        text = tex(mag, model)
        _label_arrow(cv, arrow, _two_lines(text) if split else text, colour)
    Iα = sp.expand(b.inertia * model.dt(model.dt(b.angle)))
    if Iα != 0:
        ccw = not negative(Iα)
        Iα = sp.factor_terms(Iα if ccw else -Iα)
        a0, a1 = (-2.4, 1.4) if ccw else (1.4, -2.4)
        _, pts = cv.arc(G2, 0.35 * ell, a0, a1, color=colour, gid="effective:M")
        cv.label(mathtext(tex(Iα, model)), pts[-1], prefer=[unit(pts[-1] - G2)], color=colour)
    # The centre's name after the effective forces' sizes, which have fewer places to go: a
    # numbered centre (G₂) is wider than G and took the place of I α beside it.
    cv.label(f"${writing.centre_names(model)[b.name]}$", G2, prefer=[side, -side], fontsize=FONT - 1)
    bottom = min(y0, s2.extent()[2]) - 0.15 * ell
    under = ((words("external", lang), np.array([(x0 + x1) / 2, y0 - 0.15 * ell])),
             (words("effective", lang), np.array([G2[0], s2.extent()[2] - 0.15 * ell]))) if below else \
        ((words("external", lang), np.array([(x0 + x1) / 2, bottom])), (words("effective", lang), np.array([G2[0], bottom])))
    for text, at in under:
        cv.label(text, at, prefer=[(0, -1)], fontsize=FONT - 1, color="#555555", style="italic")


def free_body_caption(fbd, lang: str = "es", effective: bool = True, bodies=None) -> str:
    """A caption for :func:`plot_free_bodies` that names only what the diagrams hold: the
    reactions when there are some, the effective forces when a rigid body has them (with
    the names of those bodies). With ``bodies`` (one name: :func:`free_body_groups`), the
    caption of that body's figure, which names it."""
    chosen = [b for b in fbd.model.bodies if bodies is None or b.name in bodies]
    one = bodies is not None and len(chosen) == 1
    if one:  # the body's name opens the caption (Markdown)
        named = chosen[0].text.get(lang) or chosen[0].name
        text = words("fbd_caption_body", lang).format(body=plain.markdown(named[:1].upper() + named[1:]))
    else:
        text = words("fbd_caption", lang)
    if any(f.kind == "reaction" for b in chosen for f in fbd.forces[b.name]):
        text += f" ({words('fbd_caption_reactions', lang)})"
    rigid = [b for b in chosen if b.kind == "rigid"] if effective else []
    if rigid and one:
        text += " " + words("fbd_caption_effective_body", lang)
    elif rigid:
        names = [plain.markdown(b.text.get(lang) or b.name) for b in rigid]  # the caption is Markdown
        joined = names[0] if len(names) == 1 else f"{', '.join(names[:-1])} {words('and', lang)} {names[-1]}"
        key = "fbd_caption_effective_one" if len(rigid) == 1 else "fbd_caption_effective_many"
        text += " " + words(key, lang).format(bodies=joined)
    return text + "."
