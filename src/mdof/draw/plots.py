"""Response plots, numbers in and figures out, in the style of the vibration toolbox.

Each ``plot_*(…, ax=None, lang="es")`` draws on the given axes (or on a new figure of its
own, never pyplot's state) and returns the axes it drew on: :func:`plot_modes` (mode
shapes as bars), :func:`plot_response` (several computations of one time response,
overlaid), :func:`plot_frequency_response` (steady-state amplitudes, log scale) and
:func:`plot_linearity_error` (the error of the linear model against the amplitude).
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np
from matplotlib.lines import Line2D

from .layout import new_figure
from .style import FONT, INK, words
from .tex import mathtext


def _axes(ax, size=(6.4, 3.8)):
    if ax is not None:
        return ax
    fig = new_figure()
    fig.set_size_inches(*size)
    fig.set_layout_engine("constrained")
    return fig.add_subplot(1, 1, 1)


def _labels(coordinate_labels: Sequence[str], n: int) -> list[str]:
    labels = [(mathtext(c) if c else f"$q_{{{i + 1}}}$") for i, c in enumerate(coordinate_labels)]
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
    ax.axhline(0, color=INK, lw=0.8, zorder=2)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=FONT + 1)
    ax.set_xlabel(words("coordinate", lang))
    ax.set_ylabel(words("modal", lang) if normalize else words("amplitude", lang))
    ax.grid(axis="y", alpha=0.3, zorder=0)
    ax.legend(fontsize=FONT - 2, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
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
    ax.axhline(0, color=INK, lw=0.6, zorder=1)
    ax.set_xlabel(words("time", lang))
    ax.set_ylabel(words("response", lang))
    ax.set_xlim(t[0], t[-1])
    ax.grid(alpha=0.3)
    rows = max(len(coords), len(methods))
    blank = [Line2D([], [], ls="none", label=" ") for _ in range(rows)]
    handles = (coords + blank)[:rows] + (methods + blank)[:rows]  # coordinates | computations
    # Below the x label at a distance in font sizes, not in axes fractions, so that a short
    # axes (a panel of a larger figure) does not bring it onto its label.
    ax.legend(handles=handles, fontsize=FONT - 2, loc="upper center", bbox_to_anchor=(0.5, 0.0),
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
                        fontsize=FONT - 1, color="#555555")
    ax.set_xlabel(words("frequency", lang))
    ax.set_ylabel(words("amplitude", lang))
    ax.set_xlim(ω[0], ω[-1])
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=FONT - 2, loc="lower left", frameon=True, framealpha=0.85)
    return ax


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
        ax.annotate(f"{a:.1f}°", (a, 100 * threshold), xytext=(8, -16), textcoords="offset points",
                    color="C3", fontsize=FONT)
    ax.set_xlabel(f"{words('initial_amplitude', lang)} {quantity} (°)")
    ax.set_ylabel(words("linear_error", lang))
    ax.grid(alpha=0.3)
    return ax
