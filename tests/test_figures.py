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
            # the unit an axis ends with
            assert sum(bool(re.search(rf"\({u}(/[^()]*)?\)\s*$", y)) for y in ylabels) == 1, (path.stem, ylabels)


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
    assert [a.get_ylabel() for a in ax.figure.axes] == ["desplazamiento modal, mayor = 1 (m)",
                                                        "giro modal, mayor = 1 (rad)"]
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
    """The y axis says how each mode is scaled (its largest component = 1), in every language (it
    was the legend's title, beside the bars, where the legend took 45 % of the width)."""
    for lang in i18n.LANGUAGES:
        ax = draw.plot_modes([1.0, 2.0], np.array([[2.0, 1.0], [1.0, -4.0]]), ["x_1", "x_2"], lang=lang)
        assert ax.get_ylabel().endswith(" = 1 (m)"), ax.get_ylabel()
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


# -- legends that cover no data (issue 19 §6) ---------------------------------------------------


def _display_samples(line) -> np.ndarray:
    """The points a line draws, in display coordinates, with its segments sampled every pixel
    or less (a peak between two samples, a dashed vertical line through the plot); a line of
    markers only is its points."""
    xy = line.get_transform().transform(np.asarray(line.get_xydata(), float))
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if line.get_linestyle() in ("None", "none", "", " ") or len(xy) < 2:
        return xy
    out = [xy[:1]]
    for p, q in zip(xy[:-1], xy[1:]):
        steps = max(1, int(np.ceil(np.hypot(*(q - p)))))
        out.append(p + np.outer(np.arange(1, steps + 1) / steps, q - p))
    return np.vstack(out)


def legend_overlaps(fig) -> list[str]:
    """Every drawn thing a legend of ``fig`` covers, measured in display coordinates as drawn:
    a line's sampled points inside the legend's box, a bar whose box overlaps it."""
    from mdof.draw.layout import renderer
    from mdof.draw.svg import _ticks_cloned, _ticks_once

    r = renderer(fig)
    # drawn as a save draws it: each axis' ticks placed once, the ones it lacks copies of its
    # first (the same ticks, tests/test_patches.py; making them was most of this draw's time)
    with _ticks_once(), _ticks_cloned():
        fig.draw_without_rendering()
    found = []
    for leg in [a.get_legend() for a in fig.axes if a.get_legend() is not None] + list(fig.legends):
        box = leg.get_window_extent(r)
        for k, ax in enumerate(fig.axes):
            for line in ax.get_lines():
                xy = _display_samples(line)
                inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
                if inside.any():
                    found.append(f"axes {k}: line {line.get_label()!r}, {int(inside.sum())} points")
            for patch in ax.patches:
                if patch.get_window_extent(r).overlaps(box):
                    found.append(f"axes {k}: bar at {patch.get_x():.3g}")
    return found


@pytest.fixture(scope="module")
def results():
    """The numbers the results pages draw, for the assigned systems (their analysis: values) and
    the vehicle on a moving base (a transmissibility)."""
    from conftest import derived
    from mdof.analysis import band, load_analysis
    from mdof.linear import frequency_response, modal_free_response

    out = {}
    for path in [ROOT / "derivations" / "systems" / f"{s}.yaml" for s in ("sistema_1", "sistema_2")] + \
            [ROOT / "tests" / "fixtures" / "systems" / "vehicle_on_moving_base.yaml"]:
        d = derived(path)  # once per process (tests/conftest.py): read only
        a = load_analysis(path, d.model)
        values = dict(a.values)
        ω, Φ = d.linear.modes(values)
        M, C, K = d.linear.numeric(values)
        labels = [f"${c.latex}$" for c in d.model.coordinates]
        units = coordinate_units(d.model)
        force = np.zeros(len(ω))
        force[a.force_on] = 1.0
        w = np.linspace(0.05 * ω[0], 1.5 * ω[-1], 1500)
        t = np.linspace(0, a.duration, 801)
        q0 = np.asarray(a.initial, float)
        plots = {"modes": lambda lang: draw.plot_modes(ω, Φ, labels, lang=lang, units=units),
                 "frequency response": lambda lang: draw.plot_frequency_response(
                     w, frequency_response(M, C, K, force, w), labels, lang=lang, natural=ω, units=units),
                 "free response": lambda lang: draw.plot_response(
                     t, {"a": modal_free_response(M, K, q0, 0 * q0, t)}, labels, lang=lang, units=units)}
        if getattr(a.forcing, "input", None):
            wb = band(a.forcing.frequencies)
            T = np.abs(d.linear.base_response(values, a.forcing.input, wb))
            plots["transmissibility"] = lambda lang: draw.plot_transmissibility(
                wb / ω[0], T, labels, lang=lang, natural=ω / ω[0], units=units)
        out[path.stem] = plots
    return out


@pytest.mark.parametrize("system", ["sistema_1", "sistema_2", "vehicle_on_moving_base"])
def test_no_legend_covers_a_plotted_line(results, system):
    """Each plot of a system's results, in both languages and both arrangements (wide, phone):
    its legend's box, as drawn, holds no point of any plotted line (sampled every pixel along
    each segment) and overlaps no bar. sistema_2's frequency response had its legend over the
    antiresonance of x₂ near 14 rad/s; its modes had it beside the bars, 45 % of the width."""
    from mdof.draw.layout import narrow_page

    for what, plot in results[system].items():
        for lang in i18n.LANGUAGES:
            for phone in (False, True):
                if phone:
                    with narrow_page():
                        fig = plot(lang).figure
                else:
                    fig = plot(lang).figure
                assert legend_overlaps(fig) == [], (system, what, lang, "phone" if phone else "wide")


def test_the_legend_check_sees_a_legend_over_a_line():
    """The checker itself: a legend placed over a curve's peak is found, one beside it is not."""
    fig = Figure(figsize=(4, 3))
    ax = fig.add_axes([0.15, 0.15, 0.8, 0.8])
    x = np.linspace(0, 1, 3)
    ax.plot(x, [0.0, 1.0, 0.0], label="peak")  # three samples: the segments make the peak
    ax.set_ylim(0, 1.1)
    ax.legend(loc="upper center")
    assert legend_overlaps(fig)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2))
    assert legend_overlaps(fig) == []
    # and what plots.covers decides agrees
    from mdof.draw.layout import renderer
    from mdof.draw.plots import covers, drawn_points
    legend = ax.legend(loc="upper center")
    assert covers(legend.get_window_extent(renderer(fig)), drawn_points(ax))
    legend = ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2))
    assert not covers(legend.get_window_extent(renderer(fig)), drawn_points(ax))


def test_a_nonlinear_and_a_linear_model_are_each_a_whole_line():
    """plot_response(models=True) (example 7.3's 45° plot): the second model is a dashed line in
    a colour of its own, not markers every few samples; the default keeps markers for a check of
    one solution computed twice."""
    t = np.linspace(0, 1, 400)
    both = {"nonlinear": np.sin(5 * t)[None], "linear": np.sin(6 * t)[None]}
    ax = draw.plot_response(t, both, [r"$\theta_1/\theta_0$"], units=["1"], models=True)
    lines = [line for line in ax.get_lines() if len(line.get_xdata()) == len(t)]
    assert [line.get_linestyle() for line in lines] == ["-", "--"]
    assert lines[0].get_color() != lines[1].get_color() and lines[1].get_marker() in ("None", "none", "")
    ax = draw.plot_response(t, both, [r"$\theta_1/\theta_0$"], units=["1"])
    assert [line.get_marker() for line in ax.get_lines() if len(line.get_xdata()) == len(t)][1] == "o"


def test_captions_give_units_precision_and_the_reading_of_the_modes():
    """A caption's initial state carries units (x₁(0) = 0,01 m, θ(0) = 0,05 rad); results have
    four significant figures, trailing zeros kept (15,60 beside 29,85); a mode that mixes m and
    rad is read as a ratio in m per rad, and the reason for one scale on both axes is given."""
    from mdof.report import narration as R

    assert R.initial_state(["$\\theta$", "$x_1$"], ["rad", "m"], [0.05, 0.0], "es") == \
        "\\theta(0) = 0{,}05\\,\\mathrm{rad},\\ x_1(0) = 0\\,\\mathrm{m}"
    assert [R.num(x, "es") for x in (15.6, 29.85, 4.75, 1.0)] == ["15,60", "29,85", "4,750", "1,000"]
    Φ = np.array([[1.0, 1.0], [0.8229, -0.2]])
    for lang, per in (("es", "m de $x_1$ por rad de $\\theta$"), ("en", "m of $x_1$ per rad of $\\theta$")):
        text = R.mode_reading(Φ, ["$\\theta$", "$x_1$"], ["rad", "m"], lang)
        assert "x_1 = " + R.num(0.8229, lang, math=True) + "\\,\\theta" in text and per in text, text
        assert "1 m" in text and "1 rad" in text
        assert R.mode_reading(Φ, ["$x_2$", "$x_1$"], ["m", "m"], lang).count("$") == 2
        assert R.twin_note(["m", "m"], "twin_zero")[lang] == "" and R.twin_note(["m", "rad"], "twin_zero")[lang]
        # an uncoupled mode has no ratio to read (it said y = 0,000 θ)
        alone = R.mode_reading(np.eye(2), ["$y$", "$\\theta$"], ["m", "rad"], lang)
        assert "$y$" in alone and "0" not in alone, alone


def test_a_bob_on_a_link_turns_in_radians():
    """A pendulum whose bob is a particle (no body angle) has its angle in rad, read from the
    sine and cosine of the bob's position: the hanging block's θ(0) was written 0,1 m."""
    fixtures = ROOT / "tests" / "fixtures" / "systems"
    assert coordinate_units(load_model(fixtures / "hanging_block_pendulum.yaml")) == ["m", "rad"]
    assert coordinate_units(load_model(fixtures / "simple_pendulum.yaml")) == ["rad"]
    assert coordinate_units(load_model(fixtures / "vehicle_on_moving_base.yaml")) == ["m", "m"]
