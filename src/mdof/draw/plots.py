"""Response plots, numbers in and figures out, in the style of the vibration toolbox.

Each ``plot_*(…, ax=None, lang="es")`` draws on the given axes (or on a new figure of its
own, never pyplot's state) and returns the axes it drew on: :func:`plot_modes` (mode
shapes as bars), :func:`plot_response` (several computations of one time response,
overlaid), :func:`plot_frequency_response` (steady-state amplitudes, log scale),
:func:`plot_transmissibility` (|X/Y| of a moving base against ω/ω₁) and
:func:`plot_linearity_error` (the error of the linear model against the amplitude).

Every axis names its quantity and its SI unit. The coordinates are given either as a
:class:`~mdof.model.Model` (labels from their LaTeX names, units from the model: a
coordinate is a rotation, in rad, when some body's angle depends on it, a translation, in
m, otherwise) or as labels, with ``units`` (``"m"``, ``"rad"`` or ``"1"`` for a ratio) or,
without it, units read from the labels (a Greek angle letter — θ, φ, ψ, α, β, γ — is a
rotation, a ratio ``a/b`` is dimensionless, anything else a translation). A plot that mixes
translations and rotations draws them on two y axes, translations on the left (m) and
rotations on the right (rad), never on one unlabelled axis; their ranges have a reason the
caption gives: one scale on both (mode shapes, frequency responses: 1 m level with 1 rad) or,
for a time response, each its own with the zeros level.

A legend covers no data: a band plot's goes where its box, measured in display coordinates,
holds no drawn point and no segment of a line (:func:`place_legend`, :func:`covers`), or under
the x label when no place inside is clear; the modes' and a time response's go under it.
"""
from __future__ import annotations

import re
import textwrap
from typing import Any, Mapping, Sequence

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import Formatter

from .. import i18n
from ..model import Model
from .frame import RATIO, ROTATION, TRANSLATION, coordinate_units
from .layout import narrow, new_figure, page_width
from .style import FONT, INK, SMALL, words

#: How a computed result is written on pages and in figures: four significant figures, trailing
#: zeros kept (15,60 beside 29,85, never 15,6), as :func:`mdof.i18n.number` writes it.
RESULT = i18n.RESULT
from .tex import mathtext

#: The units a coordinate may have, in the order their axes take (left axis first).
UNITS = (TRANSLATION, ROTATION, RATIO)
_QUANTITY = {TRANSLATION: "displacement", ROTATION: "rotation", RATIO: "normalised"}
#: A scaled mode's axis when translations and rotations share the plot: what it reads.
_MODAL = {TRANSLATION: "modal_displacement", ROTATION: "modal_rotation"}
_ANGLES = ("\\theta", "\\vartheta", "\\phi", "\\varphi", "\\psi", "\\alpha", "\\beta", "\\gamma",
           "θ", "φ", "ψ", "α", "β", "γ")


#: The decimal mark of each language's numbers (the pages write 0,5 in Spanish, 0.5 in English).
DECIMAL = {code: str(i18n.language(code).get("decimal", ".")) for code in i18n.LANGUAGES}


def decimal_mark(text: str, mark: str) -> str:
    """``text`` (a tick label, plain or mathtext) with ``mark`` as the decimal separator: only a
    point between two digits changes, in mathtext as ``{,}`` so that no space follows it.

    >>> decimal_mark("0.25", ","), decimal_mark("$-1.5$", ","), decimal_mark("10", ",")
    ('0,25', '$-1{,}5$', '10')
    """
    if mark == ".":
        return text
    return re.sub(r"(?<=\d)\.(?=\d)", "{,}" if "$" in text else mark, text)


class DecimalFormatter(Formatter):
    """A tick formatter that writes what ``inner`` writes with another decimal mark (an axis'
    own formatter — scalar, logarithmic — keeps choosing the ticks, the offset and the digits)."""

    def __init__(self, inner: Formatter, mark: str):
        self.inner, self.mark = inner, mark

    def set_axis(self, axis):
        super().set_axis(axis)
        self.inner.set_axis(axis)

    def create_dummy_axis(self, **kwargs):
        super().create_dummy_axis(**kwargs)
        self.inner.create_dummy_axis(**kwargs)

    def set_locs(self, locs):
        self.inner.set_locs(locs)

    def __call__(self, x, pos=None):
        return decimal_mark(self.inner(x, pos), self.mark)

    def format_ticks(self, values):
        return [decimal_mark(t, self.mark) for t in self.inner.format_ticks(values)]

    def get_offset(self):
        return decimal_mark(self.inner.get_offset(), self.mark)

    def format_data_short(self, value):
        return decimal_mark(self.inner.format_data_short(value), self.mark)


def localize_ticks(ax, lang: str):
    """The tick labels of ``ax`` and of its twin axes with the decimal mark of ``lang``
    (:data:`DECIMAL`: a comma in Spanish, a point in English), major and minor."""
    mark = DECIMAL.get(lang, ".")
    if mark == ".":
        return ax
    for a in {ax, *ax.get_shared_x_axes().get_siblings(ax)}:
        for axis in (a.xaxis, a.yaxis):
            for get, put in ((axis.get_major_formatter, axis.set_major_formatter),
                             (axis.get_minor_formatter, axis.set_minor_formatter)):
                inner = get()
                if not isinstance(inner, DecimalFormatter):
                    put(DecimalFormatter(inner, mark))
    return ax


#: Room (inches) left around the plot area of a figure made here: left, bottom, right, top.
#: Only a canvas to draw on: the saved figure is cropped to what is drawn (``save_svg``).
_MARGINS = (1.0, 1.3, 1.0, 0.3)
#: What a plot's words take beside its plot area, once cropped (inches): the left axis' tick
#: labels and label, and a twin axis' on the right.
_LABELS = 1.7


def _axes(ax, area=(5.85, 3.28), right: float = 0.0):
    """The given axes, or one on a figure of its own with a plot area of ``area`` inches
    (and ``right`` inches more on the right, for a legend there).

    A fixed layout rather than constrained layout: a plot of its own is one axes (and its
    twin), whose ticks, labels and legends matplotlib places around it, so nothing can
    overlap whatever the words of the language, and the saved figure is cropped to what is
    drawn. Constrained layout only squeezed the plot area into a given outer size, at the
    price of measuring every tick and label twice more per save (a third of a plot's time);
    now the plot area is the same in every language, and the outer size follows the words.
    """
    if ax is not None:
        return ax
    left, bottom, r, top = _MARGINS
    w, h = area
    # No wider than the page (mdof.draw.layout.page_width): the cropped figure is the plot area,
    # its tick labels and axis labels (about _LABELS inches) and what is on the right.
    w = max(min(w, page_width() - _LABELS - right), 2.4)
    W, H = left + w + r + right, bottom + h + top
    fig = new_figure()
    fig.set_size_inches(W, H)
    return fig.add_axes([left / W, bottom / H, w / W, h / H])


def unit_of_label(label: str) -> str:
    """The unit a coordinate's label suggests: ``"1"`` for a ratio (``\\theta_1/\\theta_0``),
    ``"rad"`` for a Greek angle letter, ``"m"`` otherwise."""
    s = str(label).strip().strip("$").strip()
    if "/" in s or "\\frac" in s:
        return RATIO
    return ROTATION if s.startswith(_ANGLES) else TRANSLATION


def _coordinates(coordinate_labels, n: int, units) -> tuple[list[str], list[str]]:
    """The mathtext label and the unit of each of the n coordinates."""
    if isinstance(coordinate_labels, Model):
        labels = [mathtext(c.latex) for c in coordinate_labels.coordinates]
        found = coordinate_units(coordinate_labels)
    else:
        labels = [(mathtext(c) if c else f"$q_{{{i + 1}}}$") for i, c in enumerate(coordinate_labels)]
        found = [unit_of_label(c) for c in labels]
    if len(labels) != n:
        raise ValueError(f"{len(labels)} coordinate labels for {n} coordinates")
    if units is not None:
        units = [str(u) for u in units]
        if len(units) != n:
            raise ValueError(f"{len(units)} units for {n} coordinates")
        odd = [u for u in units if u not in UNITS]
        if odd:
            raise ValueError(f"unknown unit {odd[0]!r} of a coordinate (known: {', '.join(UNITS)})")
        found = units
    return labels, found


def unit_text(unit: str, lang: str) -> str:
    """How a unit is written on an axis: ``m``, ``rad``, or the word for dimensionless."""
    return words("dimensionless", lang) if unit == RATIO else unit


def quantity(unit: str, lang: str) -> str:
    """The quantity a coordinate of this unit is: displacement, rotation, normalised response."""
    return words(_QUANTITY[unit], lang)


def _split(ax, units: Sequence[str]) -> dict[str, Any]:
    """One y axis per unit present: the first (translations) on ``ax``, the next on a twin
    on the right. More than two kinds of unit on one plot is refused."""
    groups = [u for u in UNITS if u in units]
    if len(groups) > 2:
        raise ValueError("a plot holds at most two kinds of coordinate (two y axes); "
                         f"got {', '.join(groups)}: draw them on separate axes")
    out = {groups[0]: ax}
    if len(groups) == 2:
        out[groups[1]] = ax.twinx()
    return out


def _align_zero(axes: dict[str, Any], ranges: dict[str, tuple[float, float]], pad: float = 1.06) -> None:
    """Limits for every y axis such that their zeros are level (and every curve fits)."""
    spans = {}
    for u, (lo, hi) in ranges.items():
        lo, hi = min(lo, 0.0), max(hi, 0.0)
        if hi - lo <= 0:
            lo, hi = -1.0, 1.0
        spans[u] = (lo, hi)
    a = max(-lo / (hi - lo) for lo, hi in spans.values())
    b = max(hi / (hi - lo) for lo, hi in spans.values())
    for u, (lo, hi) in spans.items():
        s = max(-lo / a if a > 0 else 0.0, hi / b if b > 0 else 0.0)
        axes[u].set_ylim(-a * s * pad, b * s * pad)




def plot_modes(ω, Φ, coordinate_labels, ax=None, lang: str = "es", normalize: bool = True,
               units: Sequence[str] | None = None):
    """Mode shapes as groups of bars (one group per coordinate, one bar per mode).

    ``ω`` holds the n natural frequencies (rad/s) and ``Φ`` the mode shapes as columns
    (n × n); with ``normalize`` each mode is scaled so that its largest component is +1
    (numbers in SI compared as they are), which the y axis says: a bar then reads as the motion
    of its coordinate, in its unit, when the mode's largest one moves one unit of its own (in m
    or rad). The legend, under the bars, gives each mode's frequency. Translations are read on
    the left axis (m), rotations on the right one (rad), at the same scale.
    """
    words("mode", lang)
    ω = np.asarray(ω, dtype=float).ravel()
    Φ = np.atleast_2d(np.asarray(Φ, dtype=float))
    n, nm = Φ.shape
    if len(ω) != nm:
        raise ValueError(f"{len(ω)} frequencies for {nm} mode shapes")
    labels, units = _coordinates(coordinate_labels, n, units)
    mixed = len(set(units)) > 1
    # The legend under the bars (a row of modes, or as many as fit), never beside them: beside,
    # it took 45 % of the figure's width; the plot area takes that room instead.
    ax = _axes(ax, ((3.2 if mixed else 2.6) if narrow() else (4.6 if mixed else 4.2), 3.5))
    axes = _split(ax, units)
    width = 0.8 / nm
    x = np.arange(n)
    handles = []
    shown = []
    for j in range(nm):
        φ = Φ[:, j].copy()
        if normalize:
            i = int(np.argmax(np.abs(φ)))
            φ = φ / φ[i] if φ[i] != 0 else φ
        shown.append(φ)
        for u, a in axes.items():
            idx = [i for i in range(n) if units[i] == u]
            a.bar(x[idx] + (j - (nm - 1) / 2) * width, φ[idx], width * 0.92, color=f"C{j}", zorder=3)
        handles.append(Patch(color=f"C{j}", label=f"{words('mode', lang)} {j + 1}: "
                                                  f"$\\omega_{{{j + 1}}} = {i18n.number(ω[j], lang, RESULT, math=True)}$ rad/s"))
    values = np.array(shown)
    lo, hi = min(0.0, float(values.min())), max(0.0, float(values.max()))
    pad = 0.08 * (hi - lo or 1.0)
    for a in axes.values():
        a.set_ylim(lo - pad, hi + pad)  # one scale for both axes: 1 m on the left is level with 1 rad on the right
    ax.axhline(0, color=INK, lw=0.8, zorder=2)
    ax.set_xticks(x)
    # Each coordinate with its unit, under the axis label "coordinate (unit)".
    ax.set_xticklabels([f"{lab} ({unit_text(u, lang)})" for lab, u in zip(labels, units)], fontsize=FONT)
    ax.set_xlabel(words("coordinate", lang))
    # How the vector is scaled, on the axis ("mode shape, largest = 1"), and with two kinds of
    # coordinate which one the axis reads ("modal rotation, largest = 1 (rad)" on the right).
    head = words("modal_scaled", lang) if normalize else words("amplitude", lang)
    for u, a in axes.items():
        if mixed and normalize and u in _MODAL:
            what = words(_MODAL[u], lang)
        else:
            what = f"{head}, {quantity(u, lang)}" if mixed else head
        a.set_ylabel(f"{what} ({unit_text(u, lang)})")
    ax.grid(axis="y", alpha=0.3, zorder=0)
    legend_below(ax, list(axes.values())[-1], handles, fontsize=SMALL)
    return localize_ticks(ax, lang)


#: How each computation of a response is drawn, in order: when they check one another (the
#: same solution computed twice), the second as markers on the first's line.
_STYLES = [dict(ls="-", lw=1.8), dict(ls="none", marker="o", ms=4.5, mfc="none", mew=1.1),
           dict(ls=":", lw=1.6), dict(ls="none", marker="x", ms=5)]
#: When they are different models (nonlinear and linear), each one a whole line: markers every
#: few samples would leave the second model's curve to guess where it parts from the first.
_LINES = [dict(ls="-", lw=1.8), dict(ls="--", lw=1.5), dict(ls=":", lw=1.6), dict(ls="-.", lw=1.4)]


def plot_response(t, responses: Mapping[str, Any], coordinate_labels, ax=None,
                  lang: str = "es", units: Sequence[str] | None = None, models: bool = False):
    """Several computations of the same time response, overlaid.

    ``responses`` maps the name of each computation (e.g. "superposición modal",
    "solve_ivp") to an array n × len(t). Colours tell the coordinates apart, line styles
    the computations (the first solid, the second as markers, …), so that their
    agreement is visible; the largest difference from the first is written in the legend.
    With ``models`` they are different models (nonlinear and linear), each drawn as a whole
    line (solid, dashed, …), so that where they part is seen all along.
    Translations are read on the left axis (m), rotations on the right one (rad), their
    zeros level.
    """
    styles = _LINES if models else _STYLES
    words("time", lang)
    t = np.asarray(t, dtype=float).ravel()
    if not responses:
        raise ValueError("no response to draw")
    data = {k: np.atleast_2d(np.asarray(v, dtype=float)) for k, v in responses.items()}
    first_key = next(iter(data))
    n = data[first_key].shape[0]
    labels, units = _coordinates(coordinate_labels, n, units)
    ax = _axes(ax, (5.5 if len(set(units)) > 1 else 6.1, 2.66))
    axes = _split(ax, units)
    every = max(1, len(t) // 40)
    # One coordinate, different models: a colour per model as well as a line style (the dashed
    # linear model in the colour of the solid nonlinear one hid behind it where they agree).
    by_model = models and n == 1

    def colour(i: int, k: int) -> str:
        return f"C{k}" if by_model else f"C{i}"

    ranges: dict[str, tuple[float, float]] = {}
    for k, (name, X) in enumerate(data.items()):
        if X.shape != (n, len(t)):
            raise ValueError(f"response {name!r}: shape {X.shape}, expected {(n, len(t))}")
        style = dict(styles[k % len(styles)])
        if "marker" in style:
            style["markevery"] = (k * every // 3, every)
        for i in range(n):
            axes[units[i]].plot(t, X[i], color=colour(i, k), zorder=3 + k, **style)
            lo, hi = ranges.get(units[i], (0.0, 0.0))
            ranges[units[i]] = (min(lo, float(np.nanmin(X[i]))), max(hi, float(np.nanmax(X[i]))))
    if len(axes) > 1:
        _align_zero(axes, ranges)
    coords = [Line2D([], [], color=f"C{i}", lw=2, label=f"{labels[i]} ({unit_text(units[i], lang)})")
              for i in range(n)]
    methods = []
    ref = data[first_key]
    for k, (name, X) in enumerate(data.items()):
        style = dict(styles[k % len(styles)])
        text = name
        if k > 0:
            diff = float(np.max(np.abs(X - ref)))
            text = f"{name} ({words('maxdiff', lang)} {first_key}: {i18n.number(diff, lang, '.2g')})"
        # One coordinate: its colour on the computations' entries too, so that each entry looks
        # like what is drawn (a grey line that is nowhere in the plot read as a missing curve).
        if narrow() and "$" not in text:  # on a phone a long entry takes two lines or more
            text = textwrap.fill(text, 34)
        methods.append(Line2D([], [], color=colour(0, k) if n == 1 else "#555555", label=text, **style))
    ax.axhline(0, color=INK, lw=0.6, zorder=1)
    ax.set_xlabel(words("time", lang))
    for u, a in axes.items():
        a.set_ylabel(f"{quantity(u, lang)} ({unit_text(u, lang)})")
    if n == 1:  # the one coordinate names the axis; the legend tells the computations apart
        ax.set_ylabel(f"{labels[0]} ({unit_text(units[0], lang)})")
        coords = []
    ax.set_xlim(t[0], t[-1])
    ax.grid(alpha=0.3)
    rows = max(len(coords), len(methods))
    blank = [Line2D([], [], ls="none", label=" ") for _ in range(rows)]
    handles = ((coords + blank)[:rows] + (methods + blank)[:rows]  # coordinates | computations
               if coords else methods)
    columns = 2
    if narrow() and coords:  # on a phone: the coordinates in a row, then the computations
        handles, columns = coords + methods, 1
    # Below the x label at a distance in font sizes, not in axes fractions, so that a short
    # axes (a panel of a larger figure) does not bring it onto its label.
    list(axes.values())[-1].legend(handles=handles, fontsize=SMALL, loc="upper center",
                                   bbox_to_anchor=(0.5, 0.0), borderaxespad=3.6, ncol=columns, frameon=False)
    return localize_ticks(ax, lang)


def plot_frequency_response(ω, amplitudes, coordinate_labels, ax=None, lang: str = "es",
                            natural=None, units: Sequence[str] | None = None, force_unit: str = "N",
                            force: float | None = None):
    """Steady-state amplitude of each coordinate against the excitation frequency (log scale).

    Without ``force``, ``amplitudes`` (n × len(ω)) are per unit force: those of a harmonic force
    of unit amplitude, drawn as an amplitude per unit force, in m/N for a translation and rad/N
    for a rotation (``force_unit="N·m"`` for a couple). With ``force`` (the amplitude F₀ of the
    force they answer, which the caption gives) they are the amplitudes under that force, drawn
    as they are, in m or rad: the axis is right whatever F₀. Absolute values are drawn;
    ``natural`` adds a vertical dashed line at each natural frequency inside the band, numbered ω₁, ω₂, … in the order given.
    Translations on the left axis, rotations on the right one.
    """
    words("frequency", lang)

    def per(u):
        if force is not None:
            return unit_text(u, lang)
        return f"1/{force_unit}" if u == RATIO else f"{u}/{force_unit}"

    what = words("receptance" if force is None else "steady_amplitude", lang)
    return _band_plot(ω, amplitudes, coordinate_labels, ax, lang, natural, units, per,
                      words("frequency", lang), what, "amplitudes", "frequencies")


def _band_plot(band, values, coordinate_labels, ax, lang: str, natural, units, per, xlabel: str,
               what: str, of: str, over: str, unity: bool = False):
    """The one body of the frequency response and the transmissibility: |values| (n × len(band))
    of each coordinate on a log scale, in the unit ``per(u)`` of its axis, with ``unity`` the
    dotted line 1 (amplification above, isolation below) on the first axis that is not a
    rotation's, the natural frequencies, the axis words and the legend (:func:`_finish_band`)."""
    band = np.asarray(band, dtype=float).ravel()
    Y = np.abs(np.atleast_2d(np.asarray(values)))
    n = Y.shape[0]
    if Y.shape[1] != len(band):
        raise ValueError(f"{of} have {Y.shape[1]} columns for {len(band)} {over}")
    labels, units = _coordinates(coordinate_labels, n, units)
    ax = _axes(ax, (5.7 if len(set(units)) > 1 else 6.3, 3.28))
    axes = _split(ax, units)
    unit = {u: per(u) for u in axes}
    handles = []
    for i in range(n):
        line, = axes[units[i]].semilogy(band, np.where(Y[i] > 0, Y[i], np.nan), color=f"C{i}", lw=1.6,
                                        label=f"{labels[i]} ({unit[units[i]]})", zorder=3)
        handles.append(line)
    if unity and any(u != ROTATION for u in units):
        first = axes[next(u for u in UNITS if u in axes and u != ROTATION)]
        handles.append(first.axhline(1.0, color=INK, ls=":", lw=1.0, zorder=2, label="$|X/Y| = 1$"))
    _natural_lines(ax, natural, band, handles, lang)
    return _finish_band(ax, axes, handles, band, xlabel, what, unit, lang)


def _natural_lines(ax, natural, band, handles: list, lang: str) -> None:
    """A dashed line at each natural frequency (or ratio) inside ``band``, numbered ω₁, ω₂, … in
    the order given; every one keeps its number, those outside the band are not drawn. The first
    joins the legend's ``handles``."""
    if natural is None:
        return
    shown = [(j, w) for j, w in enumerate(np.asarray(natural, dtype=float).ravel()) if band[0] <= w <= band[-1]]
    for j, w in shown:
        first = j == shown[0][0]
        line = ax.axvline(w, color="#777777", ls="--", lw=1.0, zorder=2,
                          label=words("natural", lang) if first else None)
        if first:
            handles.append(line)
        ax.annotate(f"$\\omega_{{{j + 1}}}$", xy=(w, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(3, -3), textcoords="offset points", ha="left", va="top",
                    fontsize=FONT - 1, color="#555555")


def _finish_band(ax, axes: dict, handles: list, band, xlabel: str, what: str, per: dict, lang: str):
    """The axis words (``what`` and each axis' unit ``per[u]``, with the quantity when
    translations and rotations share the plot), the band as the x range, matched ranges on two
    y axes, the grid and the legend of a log-scale curve over a band of frequencies: the one
    finish of the frequency response and the transmissibility."""
    ax.set_xlabel(xlabel)
    mixed = len(axes) > 1
    for u, a in axes.items():
        a.set_ylabel(f"{f'{what}, {quantity(u, lang)}' if mixed else what} ({per[u]})")
    ax.set_xlim(band[0], band[-1])
    if mixed:  # one scale on both axes, as the caption says: 1 m/N on the left is level with 1 rad/N
        lows, highs = zip(*(a.get_ylim() for a in axes.values()))
        for a in axes.values():
            a.set_ylim(min(lows), max(highs))
    ax.grid(alpha=0.3, which="both")
    place_legend(ax, list(axes.values())[-1], handles, fontsize=SMALL, frameon=True, framealpha=0.85)
    return localize_ticks(ax, lang)


#: Where a legend may go inside a plot area, in the order tried (the corners first).
INSIDE = ("upper right", "lower right", "lower left", "upper left", "center right", "center left",
          "upper center", "lower center")


def drawn_points(ax) -> list[tuple[np.ndarray, bool]]:
    """What the lines of ``ax`` and its twins draw, in display coordinates: for each line its
    points and whether they are joined (a line) or not (markers only)."""
    out = []
    for a in {ax, *ax.get_shared_x_axes().get_siblings(ax)}:
        a.get_xlim(), a.get_ylim()  # the limits as drawn (autoscaling is lazy)
        for line in a.get_lines():
            if not line.get_visible():
                continue
            xy = line.get_transform().transform(np.asarray(line.get_xydata(), float))
            out.append((xy, line.get_linestyle() not in ("None", "none", "", " ")))
    return out


def covers(box, points: Sequence[tuple[np.ndarray, bool]], pad: float = 2.0) -> bool:
    """Whether the display box ``box`` (grown by ``pad`` px) holds a point of ``points``
    (:func:`drawn_points`) or is crossed by a segment joining two of a line's points (a peak
    drawn between two samples, a dashed vertical line through the whole plot)."""
    x0, y0, x1, y1 = box.x0 - pad, box.y0 - pad, box.x1 + pad, box.y1 + pad
    for xy, joined in points:
        xy = xy[np.all(np.isfinite(xy), axis=1)] if not joined else xy
        inside = (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
        if np.any(inside):
            return True
        if not joined or len(xy) < 2:
            continue
        p, q = xy[:-1], xy[1:]
        ok = np.all(np.isfinite(p), axis=1) & np.all(np.isfinite(q), axis=1)
        p, q = p[ok], q[ok]
        # Liang–Barsky: the part of each segment p + t (q − p), 0 ≤ t ≤ 1, inside the box.
        d = q - p
        t0, t1 = np.zeros(len(p)), np.ones(len(p))
        hit = np.ones(len(p), bool)
        for k, (lo, hi) in enumerate(((x0, x1), (y0, y1))):
            for den, num in ((-d[:, k], p[:, k] - lo), (d[:, k], hi - p[:, k])):
                flat = den == 0
                hit &= ~(flat & (num < 0))
                with np.errstate(divide="ignore", invalid="ignore"):
                    r = np.where(flat, 0.0, num / np.where(flat, 1.0, den))
                t0 = np.where(~flat & (den < 0), np.maximum(t0, r), t0)
                t1 = np.where(~flat & (den > 0), np.minimum(t1, r), t1)
        if np.any(hit & (t0 <= t1)):
            return True
    return False


def place_legend(ax, top, handles: list, **style):
    """The legend of ``handles`` on ``top`` (the last of ``ax``'s y axes, drawn over the others)
    where it covers no drawn point, no segment of a line and no annotation: the first place of
    :data:`INSIDE` that is clear, measured in display coordinates; when none is, under the x
    axis' label, in as many columns as the plot area's width holds. The figure's size and the
    axes' limits are final when this is called, so what is measured is what is saved."""
    from .layout import renderer

    r = renderer(ax.figure)
    points = drawn_points(ax)
    notes = [t.get_window_extent(r) for a in {ax, *ax.get_shared_x_axes().get_siblings(ax)} for t in a.texts]
    # One legend, moved from place to place: its box is the same wherever it goes (a legend
    # made anew at each place measured every entry again; the one kept is the same, to the byte).
    legend = top.legend(handles=handles, loc=INSIDE[0], **style)
    for loc in INSIDE:
        legend.set_loc(loc)
        box = legend.get_window_extent(r)
        if not covers(box, points) and not any(box.overlaps(n) for n in notes):
            return legend
    return legend_below(ax, top, handles, **{**style, "frameon": False})


def legend_below(ax, top, handles: list, columns: int | None = None, **style):
    """The legend under ``ax``'s x label (at a distance in font sizes, not in axes fractions, so
    that a short axes does not bring it onto its label), in ``columns`` columns, or in as many as
    the plot area's width holds (all the entries in one row when they fit)."""
    from .layout import renderer

    style.setdefault("frameon", False)
    place = dict(loc="upper center", bbox_to_anchor=(0.5, 0.0), borderaxespad=3.6)
    if columns is not None:
        return top.legend(handles=handles, ncol=columns, **place, **style)
    r = renderer(ax.figure)
    width = ax.get_window_extent(r).width
    for n in range(len(handles), 0, -1):
        legend = top.legend(handles=handles, ncol=n, **place, **style)
        if n == 1 or legend.get_window_extent(r).width <= width:
            return legend
    return legend


def plot_transmissibility(r, ratios, coordinate_labels, ax=None, lang: str = "es", natural=None,
                          units: Sequence[str] | None = None):
    """Transmissibility |X/Y| of each coordinate against the frequency ratio r = ω/ω₁ (log scale):
    the steady amplitude X per unit amplitude Y of a moving base (a length), dimensionless for a
    translation and in rad/m for a rotation (on the right axis). ``ratios`` (n × len(r)) are
    computed apart (:meth:`mdof.linear.LinearSystem.base_response`); ``natural`` (ratios ωᵢ/ω₁)
    adds a dashed line at each inside the band; the dotted line |X/Y| = 1 divides amplification
    from isolation."""
    words("frequency_ratio", lang)
    return _band_plot(r, ratios, coordinate_labels, ax, lang, natural, units,
                      lambda u: words("dimensionless", lang) if u != ROTATION else "rad/m",
                      words("frequency_ratio", lang), words("transmissibility", lang), "ratios",
                      "frequency ratios", unity=True)


def plot_linearity_error(amplitudes, errors, threshold: float = 0.05, ax=None, lang: str = "es",
                         quantity: str = r"$\theta_0$"):
    """Relative error of the linear model against the amplitude, with the amplitude at which
    it first exceeds ``threshold`` marked. ``amplitudes`` in degrees, ``errors`` as fractions."""
    amplitudes, errors = np.asarray(amplitudes, float), np.asarray(errors, float)
    ax = _axes(ax)
    ax.plot(amplitudes, 100 * errors, color="C0", lw=1.8)
    ax.axhline(100 * threshold, color="0.4", ls="--", lw=1)
    from ..simulate import first_crossing
    a = first_crossing(amplitudes, errors, threshold)
    if a is not None:
        ax.axvline(a, color="C3", ls=":", lw=1.2)
        ax.plot([a], [100 * threshold], "o", color="C3", zorder=5)
        ax.annotate(f"{i18n.number(a, lang, '.1f')}°", (a, 100 * threshold), xytext=(8, -16), textcoords="offset points",
                    color="C3", fontsize=FONT)
    ax.set_xlabel(f"{words('initial_amplitude', lang)} {quantity} (°)")
    ax.set_ylabel(words("linear_error", lang))
    ax.grid(alpha=0.3)
    return localize_ticks(ax, lang)
