"""Laying out drawn axes: equal-aspect limits, figure size, and room for the labels.

:func:`finish` fixes the limits of each :class:`~mdof.draw.canvas.Canvas`, places its
labels and grows the limits until they hold them; for a figure made here it also sets
the axes in rows and sizes the figure at a given number of inches per data unit.

Within :func:`one_layout` (``mdof.report.figures.figure`` draws each figure in every
language inside one), a figure whose geometry and labels are those of one laid out before
(the same free-body diagrams in another language: only titles and the legend change) takes
that layout instead of measuring every label again; the result is the same, to the byte.
A figure whose labels differ only in their words (a schematic's "pared" and "wall") takes it
too when each new word fits the box the first one took: the same spot, alignment and limits,
its text inside that box, so it covers nothing the first did not; a word that does not fit
makes a fresh layout, as outside the block.

The words are measured by one Agg renderer per dpi (:func:`renderer`), whatever the figure
and its size, and each is laid out once per :func:`finish` (its passes measure every label
again: :func:`mdof.draw.text_layout.shared_text_layout`, the build's cache within a build).

How wide a figure may be is the page's: :func:`page_width` (inches), :data:`WIDE` unless drawn
within :func:`narrow_page`, the arrangement a phone is shown (free bodies in rows of fewer
bodies, plots with a narrower plot area, the modes' legend under the bars). A figure at most
that wide, its smallest words at :data:`~mdof.draw.style.SMALL` points, reads at 9 px or more
where it is shown: the narrow one on a phone's column (358 CSS px at 390 px), the wide one on a
tablet's, a laptop's and A4's (688 CSS px and more; on paper 7 pt or more).
"""
from __future__ import annotations

import contextlib
import contextvars
import functools
import hashlib
from typing import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg
from matplotlib.figure import Figure
from matplotlib.text import Text

from .canvas import Canvas
from .text_layout import shared_text_layout


def new_figure() -> Figure:
    """A figure of its own (never pyplot's state), with an Agg canvas to measure text."""
    fig = Figure()
    FigureCanvasAgg(fig)
    return fig


def new_axes(ax):
    """``(ax, own)``: the given axes, or one filling a new figure (``own`` is then True)."""
    if ax is not None:
        return ax, False
    return new_figure().add_axes([0, 0, 1, 1]), True


#: The widest a figure is drawn (inches) for a wide page (a tablet, a laptop, the A4 sheet of
#: ``make pdf``) and for a narrow one (a phone): the text column is about 688 and 358 CSS px there,
#: and a figure W inches wide shown in a column C px wide sets its s-point words at s·C/(72·W) px.
WIDE = 9.0
NARROW = 4.9

_PAGE: contextvars.ContextVar[float] = contextvars.ContextVar("mdof_page_width", default=WIDE)


def page_width() -> float:
    """The widest (inches) a figure drawn now may be: :data:`WIDE`, or :data:`NARROW` within
    :func:`narrow_page`."""
    return _PAGE.get()


def narrow() -> bool:
    """Whether the figure drawn now is the arrangement for a narrow page (a phone)."""
    return _PAGE.get() < WIDE


@contextlib.contextmanager
def narrow_page(width: float = NARROW):
    """Within: figures are drawn for a narrow page, at most ``width`` inches wide."""
    token = _PAGE.set(width)
    try:
        yield
    finally:
        _PAGE.reset(token)


#: The layouts of the current :func:`one_layout`: signature of finish's inputs → what it measured.
_LAYOUTS: contextvars.ContextVar[dict | None] = contextvars.ContextVar("mdof_layouts", default=None)


@contextlib.contextmanager
def one_layout(layouts: dict | None = None):
    """Within: :func:`finish` lays out a figure once, and a figure drawn again with the same
    inputs (geometry, labels, sizes: the same figure in another language) reuses what it
    measured, kept in ``layouts`` (give the same dict to several blocks to share it); labels
    whose words changed are measured, and the layout is reused only when each fits the box
    of the words it replaces (else the figure is laid out anew). Outside, every figure is
    laid out anew, so that what a figure looks like never depends on what was drawn before it
    but within the same ``figure(...)``: there, the other languages take the first one's
    places when their words fit, and the figures of a page are the same in every language."""
    token = _LAYOUTS.set({} if layouts is None else layouts)
    try:
        yield
    finally:
        _LAYOUTS.reset(token)


def _signature(canvases, fig, *args) -> str:
    """Everything :func:`finish` reads but the labels' texts, as one digest: its arguments, the
    figure's size and dpi, and for each canvas its axes' place and limits, bounds, labels (where,
    which way, how written) and obstacles. The texts are compared apart (:func:`_fits`)."""
    h = hashlib.blake2b(digest_size=20)
    h.update(repr((args, tuple(fig.get_size_inches()), fig.dpi)).encode())
    for c in canvases:
        h.update(repr((tuple(c.ax.get_position().bounds), c.ax.get_xlim(), c.ax.get_ylim(),
                       tuple(c.bounds))).encode())
        for lab in c.labels:
            h.update(repr((tuple(lab.anchor), [tuple(p) for p in lab.prefer],
                           sorted((k, repr(v)) for k, v in lab.kw.items()), lab.fixed,
                           lab.artist is None)).encode())
        for pts, rad in c.obstacles:
            h.update(repr((pts.shape, pts.dtype.str, rad)).encode())
            h.update(pts.tobytes())
    return h.hexdigest()


def _size(fig, lab, r) -> tuple[float, float]:
    """The width and height (pixels) of a label's text as drawn, wherever it goes: measured on a
    text of the same words and look that is not added to the figure (so that nothing drawn
    changes), as an annotation of it measures them."""
    t = Text(0.0, 0.0, lab.text, **lab.kw)
    t.set_figure(fig)
    bb = t.get_window_extent(r)
    return bb.width, bb.height


def _fits(canvases, rec: dict, r) -> bool:
    """Whether the labels' texts are those of the record, or each changed one fits the box its
    predecessor took (no wider, no taller: with the same alignment and offset, its box lies
    inside the old one, which was placed clear of everything)."""
    fig = canvases[0].ax.figure
    for c, texts, sizes in zip(canvases, rec["texts"], rec["sizes"]):
        for lab, text, (w, h) in zip(c.labels, texts, sizes):
            if lab.text != text:
                w1, h1 = _size(fig, lab, r)
                if w1 > w or h1 > h:
                    return False
    return True


def _place(c: Canvas, r, record: dict | None, replay: list | None):
    """Place the labels of ``c`` and return their bounds (:meth:`Canvas.place`,
    :meth:`Canvas.text_bounds`), recording what was measured, or replaying a record: the same
    annotations with the same alignment and offset, the same bounds."""
    if replay is None:
        tb = c.text_bounds(r, c.place(r))  # the boxes the labels took, not measured again
        if record is not None:
            record["places"].append(([(lab.artist.get_ha(), lab.artist.get_va(), lab.artist.xyann)
                                      for lab in c.labels], tb))
        return tb
    spots, tb = replay.pop(0)
    # In the order labels.place makes the annotations (the fixed ones first): the same order
    # of the axes' children, hence of the drawing.
    for lab, (ha, va, off) in sorted(zip(c.labels, spots), key=lambda ls: not ls[0].fixed):
        if lab.artist is None:  # as labels.place makes it
            lab.artist = c.ax.annotate(lab.text, xy=tuple(lab.anchor), xytext=(0, 0),
                                       textcoords="offset points", zorder=8,
                                       annotation_clip=False, **lab.kw)
        lab.artist.set_ha(ha)
        lab.artist.set_va(va)
        lab.artist.xyann = off
    return tb


def renderer(fig):
    """The renderer the figures' words are measured with: one Agg renderer per dpi for every
    figure of the process (:func:`_measuring`)."""
    return _measuring(fig.dpi)


@functools.lru_cache(maxsize=8)
def _measuring(dpi: float) -> RendererAgg:
    """An Agg renderer that only measures, at ``dpi``.

    What a text, an annotation or a legend measures depends on the renderer's dpi alone, never
    on its canvas' size. A figure's own canvas made a new renderer (and a pixel buffer) at each
    size: :func:`finish` resizes the figure at every pass, so matplotlib's caches of text metrics
    and of parsed mathtext, kept per renderer, started empty at each pass of each figure. One
    renderer per dpi keeps them: the same sizes, measured once."""
    return RendererAgg(1, 1, dpi)


def _rows(canvases, bounds, scales, gap, top, bottom, legend, max_width) -> None:
    """Set the axes in rows (at most ``max_width`` inches) and size the figure to them."""
    fig = canvases[0].ax.figure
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


@shared_text_layout()  # each label's words laid out once for every pass (the build's cache in a build)
def finish(canvases: Sequence[Canvas], own: bool, scale, top: float = 0.1,
           bottom: float = 0.1, gap: float = 0.35, pad: float = 0.0, legend: float = 0.0,
           max_width: float = 12.0) -> None:
    """Fix the limits (equal aspect), place the labels and grow the limits to hold them.

    With ``own`` (a figure made here) the axes are laid out in rows (at most ``max_width``
    inches wide, and never wider than :func:`page_width`) at ``scale`` inches per data unit (one number, or one per axes) and the
    figure is sized to them, with ``legend`` inches left at the bottom.
    """
    fig = canvases[0].ax.figure
    scales = list(scale) if isinstance(scale, (list, tuple)) else [scale] * len(canvases)
    max_width = min(max_width, page_width() - 0.2)  # _rows adds 0.2 in of margin
    layouts = _LAYOUTS.get()
    record = replay = None
    if layouts is not None:
        key = _signature(canvases, fig, own, scales, top, bottom, gap, pad, legend, max_width)
        if key not in layouts:
            record = layouts[key] = {"texts": [[lab.text for lab in c.labels] for c in canvases],
                                     "sizes": None, "places": []}
        elif _fits(canvases, layouts[key], renderer(fig)):
            replay = list(layouts[key]["places"])
    bounds = []
    for c in canvases:
        x0, x1, y0, y1 = c.bounds
        if not np.isfinite([x0, x1, y0, y1]).all():
            x0, x1, y0, y1 = -1, 1, -1, 1
        p = pad if pad else 0.04 * max(x1 - x0, y1 - y0, 1e-9)
        bounds.append([x0 - p, x1 + p, y0 - p, y1 + p])
    for _ in range(4):
        if own:
            _rows(canvases, bounds, scales, gap, top, bottom, legend, max_width)
        for c, b in zip(canvases, bounds):
            c.ax.set_xlim(b[0], b[1])
            c.ax.set_ylim(b[2], b[3])
            c.ax.set_aspect("equal", adjustable="box" if own else "datalim")
            c.ax.apply_aspect()
        r = renderer(fig)
        grown = False
        for k, c in enumerate(canvases):
            tb = _place(c, r, record, replay)
            b = bounds[k]
            x0, x1, y0, y1 = c.ax.get_xlim() + c.ax.get_ylim()
            m = 0.02 * max(x1 - x0, y1 - y0)
            need = [min(b[0], tb[0] - m), max(b[1], tb[1] + m), min(b[2], tb[2] - m), max(b[3], tb[3] + m)]
            if (need[0] < x0 - 1e-9 or need[1] > x1 + 1e-9 or need[2] < y0 - 1e-9 or need[3] > y1 + 1e-9):
                grown = True
                bounds[k] = need
        if not grown:
            break
    if record is not None:  # each text's box, for another language's words (_fits)
        r = renderer(fig)
        record["sizes"] = [[_size(fig, lab, r) for lab in c.labels] for c in canvases]
    for c in canvases:
        c.ax.set_axis_off()
