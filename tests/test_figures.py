"""Every axis of every plot says its quantity and its unit, for every shipped model and
both languages; translations and rotations are never on one axis; the checker itself
finds an unlabelled axis."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from mdof import draw, i18n
from mdof.draw.frame import coordinate_units
from mdof.model import load_model

ROOT = Path(__file__).resolve().parents[1]
MODELS = sorted((ROOT / "derivations" / "systems").glob("*.yaml"))
UNIT = re.compile(r"\([^()]*\S[^()]*\)\s*$|\[[^\[\]]*\S[^\[\]]*\]\s*$")


def axes_without_units(fig) -> list[str]:
    """Each shown axis (x or y of an Axes that is on) whose label does not end with a unit in
    parentheses or brackets: ``"<axes n>.<x|y>: '<label>'"``."""
    bad = []
    for n, ax in enumerate(fig.axes):
        if not ax.axison:
            continue
        for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            if not axis.get_visible():
                continue
            label = axis.get_label_text().strip()
            if not label or not UNIT.search(label):
                bad.append(f"axes {n}.{which}: {label!r}")
    return bad


def _numbers(n: int):
    rng = np.random.default_rng(7)
    ω = np.arange(1, n + 1, dtype=float)
    Φ = rng.uniform(-1, 1, (n, n))
    t = np.linspace(0, 1, 60)
    X = np.vstack([np.sin((i + 1) * t) * 10.0 ** -i for i in range(n)])
    w = np.linspace(0.1, n + 1, 200)
    A = np.abs(rng.uniform(0.1, 1, (n, len(w))))
    return ω, Φ, t, X, w, A


def _plots(model, lang):
    n = len(model.coordinates)
    ω, Φ, t, X, w, A = _numbers(n)
    yield "modes", draw.plot_modes(ω, Φ, model, lang=lang).figure
    yield "modes (labels)", draw.plot_modes(ω, Φ, [f"${c.latex}$" for c in model.coordinates], lang=lang).figure
    yield "modes (not scaled)", draw.plot_modes(ω, Φ, model, lang=lang, normalize=False).figure
    yield "response", draw.plot_response(t, {"a": X, "b": X + 1e-9}, model, lang=lang).figure
    yield "frequency response", draw.plot_frequency_response(w, A, model, lang=lang, natural=ω).figure
    yield "frequency response under F₀", draw.plot_frequency_response(w, 1000 * A, model, lang=lang, natural=ω,
                                                                     force=1000.0).figure
    yield "linearity error", draw.plot_linearity_error(np.arange(1, 10.0), np.linspace(0, 0.1, 9), lang=lang).figure


@pytest.mark.parametrize("path", MODELS, ids=[p.stem for p in MODELS])
@pytest.mark.parametrize("lang", i18n.LANGUAGES)
def test_every_axis_has_a_quantity_and_a_unit(path, lang):
    model = load_model(path)
    for what, fig in _plots(model, lang):
        assert axes_without_units(fig) == [], (path.stem, lang, what)


@pytest.mark.parametrize("path", MODELS, ids=[p.stem for p in MODELS])
def test_translations_and_rotations_never_share_an_axis(path):
    model = load_model(path)
    units = coordinate_units(model)
    n = len(units)
    ω, Φ, t, X, w, A = _numbers(n)
    for fig in (draw.plot_modes(ω, Φ, model).figure, draw.plot_response(t, {"a": X}, model).figure,
                draw.plot_frequency_response(w, A, model).figure):
        ylabels = [ax.get_ylabel() for ax in fig.axes if ax.axison and ax.yaxis.get_visible()]
        assert len(ylabels) == len(set(units))
        for u in set(units):
            assert sum(f"({u}" in y for y in ylabels) == 1, (path.stem, ylabels)


def test_the_units_come_from_the_model():
    units = {p.stem: coordinate_units(load_model(p)) for p in MODELS}
    assert units["sistema_1"] == ["m", "m", "m"]
    assert units["sistema_2"] == ["rad", "m", "m"]
    assert units["example_7_2"] == ["m", "rad", "m"]
    assert units["example_7_3"] == ["m", "rad", "rad"]
    # From labels alone, and a ratio is dimensionless.
    ax = draw.plot_response(np.linspace(0, 1, 5), {"a": np.ones((1, 5))}, [r"$\theta_1/\theta_0$"], lang="en")
    assert ax.get_ylabel() == r"$\theta_1/\theta_0$ (dimensionless)"  # one coordinate names its axis
    ax = draw.plot_modes([1.0, 2.0], np.eye(2), ["x", r"\varphi"], lang="es")
    assert [a.get_ylabel() for a in ax.figure.axes] == ["componente modal, desplazamiento (m)",
                                                        "componente modal, giro (rad)"]
    with pytest.raises(ValueError, match="unknown unit"):
        draw.plot_modes([1.0], np.eye(1), ["x"], units=["kg"])


def test_the_frequency_response_axis_is_right_for_any_amplitude():
    """Per unit force (the shared results) the axis says m/N (rad/N·m under a couple); the
    amplitudes under a given F₀ (the harmonic forcing of analysis:) are in m and rad, never
    'per unit force' under a 1000 N force (issue #17, 5)."""
    w = np.linspace(1, 10, 50)
    A = np.ones((2, 50))
    per_unit = draw.plot_frequency_response(w, A, ["x", r"\varphi"], lang="es")
    assert [a.get_ylabel() for a in per_unit.figure.axes] == ["amplitud por unidad de fuerza, desplazamiento (m/N)",
                                                              "amplitud por unidad de fuerza, giro (rad/N)"]
    couple = draw.plot_frequency_response(w, A[:1], [r"\varphi"], lang="en", force_unit="N·m")
    assert couple.get_ylabel() == "amplitude per unit force (rad/N·m)"
    for lang, words in (("es", "amplitud estacionaria"), ("en", "steady-state amplitude")):
        under = draw.plot_frequency_response(w, 1000 * A, ["x", r"\varphi"], lang=lang, force=1000.0)
        labels = [a.get_ylabel() for a in under.figure.axes]
        assert labels[0].startswith(words) and labels[0].endswith("(m)") and labels[1].endswith("(rad)"), labels
        legend = [t.get_text() for t in under.figure.axes[-1].get_legend().get_texts()]
        assert not any("/N" in t for t in labels + legend), legend


def test_the_scaling_of_the_mode_shapes_is_said_on_the_plot():
    for lang in i18n.LANGUAGES:
        ax = draw.plot_modes([1.0, 2.0], np.array([[2.0, 1.0], [1.0, -4.0]]), ["x_1", "x_2"], lang=lang)
        legend = ax.figure.axes[-1].get_legend()
        assert "+1" in legend.get_title().get_text()
        heights = sorted(round(p.get_height(), 9) for p in ax.patches)
        assert heights == [-0.25, 0.5, 1.0, 1.0]


def test_the_checker_finds_an_unlabelled_axis():
    fig = Figure()
    ax = fig.add_subplot(1, 1, 1)
    ax.plot([0, 1], [0, 1])
    assert len(axes_without_units(fig)) == 2
    ax.set_xlabel("time $t$ (s)")
    ax.set_ylabel("response")
    assert axes_without_units(fig) == ["axes 0.y: 'response'"]
    ax.set_ylabel("response ()")
    assert len(axes_without_units(fig)) == 1
    ax.set_ylabel("displacement [m]")
    assert axes_without_units(fig) == []
    twin = ax.twinx()
    assert axes_without_units(fig) == ["axes 1.y: ''"]
    twin.set_ylabel("rotation (rad)")
    assert axes_without_units(fig) == []
    ax.set_axis_off()  # a diagram, not a plot: its axes are not shown
    twin.set_axis_off()
    assert axes_without_units(fig) == []
