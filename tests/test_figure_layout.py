"""The shortcuts of figure making give what the long way gives (issue #12, "Speed").

* :func:`mdof.draw.one_layout`: a figure drawn again with the same geometry and labels (the
  same free-body diagrams in the other language) reuses the first layout, and its SVG is the
  one a fresh layout gives, to the byte; a figure whose words changed takes the first layout
  when each new word fits the old one's box (the same places and limits, deterministic), and
  is laid out anew, as a fresh figure, when one does not.
* :func:`mdof.draw.save_svg` lays out with one draw: the bytes are those of matplotlib's own
  ``savefig(bbox_inches="tight")``, for a figure with a layout engine and one without.
* The words of every figure are measured by one renderer per dpi (:func:`mdof.draw.layout.renderer`),
  not by a renderer of each figure's canvas made anew at each of its sizes: the same sizes.
* Outside a build too, a layout (:func:`mdof.draw.layout.finish`) and a save
  (:func:`mdof.draw.save_svg`) lay each text out once for its span
  (:func:`mdof.draw.text_layout.shared_text_layout`), not at each of its passes and measures.
* Plots of their own have a fixed layout: the plot area is the same in every language, and
  no text leaves the saved (cropped) figure or overlaps another.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pytest

from mdof import draw
from mdof.draw import layout
from mdof.draw.svg import SVG_HASHSALT
from mdof.fbd import FreeBodyMethod
from mdof.i18n import LANGUAGES
from mdof.model import load_model

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "derivations" / "systems"


@pytest.fixture(scope="module")
def fbd():
    return FreeBodyMethod(load_model(SYSTEMS / "sistema_2.yaml"))


def test_the_other_language_reuses_the_layout_and_gets_the_same_bytes(tmp_path):
    fbd = FreeBodyMethod(load_model(SYSTEMS / "sistema_1.yaml"))  # its diagrams' labels hold no word
    store: dict = {}
    for lang in LANGUAGES:
        with draw.one_layout(store):
            shared = draw.plot_free_bodies(fbd, lang=lang)
        fresh = draw.plot_free_bodies(fbd, lang=lang)
        a = draw.save_svg(shared, tmp_path / f"shared.{lang}.svg", svg_id="x").read_bytes()
        b = draw.save_svg(fresh, tmp_path / f"fresh.{lang}.svg", svg_id="x").read_bytes()
        assert a == b, lang
    assert len(store) == 1  # one layout measured, the other languages took it


def test_a_figure_whose_words_do_not_fit_is_laid_out_anew(fbd, tmp_path):
    model = fbd.model  # sistema_2: "smooth surface" is wider than "superficie lisa"
    store: dict = {}
    for lang in LANGUAGES:
        with draw.one_layout(store):
            shared = draw.plot_schematic(model, lang=lang).figure
        a = draw.save_svg(shared, tmp_path / f"s.{lang}.svg", svg_id="s").read_bytes()
        b = draw.save_svg(draw.plot_schematic(model, lang=lang).figure, tmp_path / f"f.{lang}.svg", svg_id="s").read_bytes()
        assert a == b, lang
    assert len(store) == 1  # one geometry; the other language's words were measured, and did not fit


def _labelled(words_: list[str]):
    """A small figure of our own: a bar with a label at each end, laid out by finish."""
    from mdof.draw.canvas import Canvas

    fig = layout.new_figure()
    cv = Canvas(fig.add_axes([0, 0, 1, 1]), 0.05)
    cv.line([[0.0, 0.0], [2.0, 0.0]])
    cv.line([[1.0, -0.6], [1.0, 0.6]])
    for w, p in zip(words_, ([0.0, 0.0], [2.0, 0.0], [1.0, 0.6])):
        cv.label(w, p, prefer=[(0, 1)])
    layout.finish([cv], True, 1.5)
    return fig, cv


def _spots(cv):
    return [(lab.artist.get_ha(), lab.artist.get_va(), tuple(lab.artist.xyann)) for lab in cv.labels]


def test_words_that_fit_take_the_first_layout_and_others_a_fresh_one(tmp_path):
    long_, short = ["a long word", "another long one", "$x_1$"], ["short", "tiny", "$x_1$"]
    store: dict = {}
    with draw.one_layout(store):
        first, cv0 = _labelled(long_)
        fits, cv1 = _labelled(short)  # narrower words: the same places, the same limits
    assert len(store) == 1
    assert _spots(cv1) == _spots(cv0)
    assert cv1.ax.get_xlim() == cv0.ax.get_xlim() and cv1.ax.get_ylim() == cv0.ax.get_ylim()
    r = layout.renderer(fits)
    for a, b in zip(cv1.labels, cv0.labels):  # each new text inside the box of the old one
        assert b.artist.get_window_extent(r).padded(1e-6).contains(*a.artist.get_window_extent(r).min)
        assert b.artist.get_window_extent(r).padded(1e-6).contains(*a.artist.get_window_extent(r).max)
    again = dict()
    with draw.one_layout(again):  # deterministic: the same two figures give the same bytes
        _labelled(long_)
        fits2, _ = _labelled(short)
    assert draw.save_svg(fits, tmp_path / "a.svg", svg_id="x").read_bytes() == \
        draw.save_svg(fits2, tmp_path / "b.svg", svg_id="x").read_bytes()
    with draw.one_layout(store):  # wider words than the first: laid out anew, as outside
        wide, _ = _labelled(["a much, much longer word", "and another one, longer", "$x_1$"])
    fresh, _ = _labelled(["a much, much longer word", "and another one, longer", "$x_1$"])
    assert draw.save_svg(wide, tmp_path / "c.svg", svg_id="x").read_bytes() == \
        draw.save_svg(fresh, tmp_path / "d.svg", svg_id="x").read_bytes()


def test_free_bodies_with_words_that_fit_share_the_layout(tmp_path):
    fbd = FreeBodyMethod(load_model(SYSTEMS / "example_7_2.yaml"))  # "external forces" under a rigid body
    store: dict = {}
    figs = {}
    for lang in LANGUAGES:
        with draw.one_layout(store):
            figs[lang] = draw.plot_free_bodies(fbd, lang=lang)
    assert len(store) == 1
    a, b = (figs[lang] for lang in LANGUAGES[:2])
    for x, y in zip(a.axes, b.axes):
        assert x.get_xlim() == y.get_xlim() and x.get_ylim() == y.get_ylim()
        assert [(t.get_ha(), t.get_va(), tuple(t.xyann)) for t in x.texts] == \
            [(t.get_ha(), t.get_va(), tuple(t.xyann)) for t in y.texts]


def test_the_words_are_measured_by_one_renderer_per_dpi_whatever_the_size(fbd, monkeypatch):
    from matplotlib.backends import backend_agg

    first = layout.renderer(layout.new_figure())
    made = []
    original = backend_agg.RendererAgg.__init__

    def counted(self, *args, **kwargs):
        made.append(args)
        original(self, *args, **kwargs)

    monkeypatch.setattr(backend_agg.RendererAgg, "__init__", counted)
    fig = draw.plot_free_bodies(fbd, lang=LANGUAGES[0])  # resized at every pass of its layout
    assert layout.renderer(fig) is first and made == []  # no renderer (nor pixels) per size
    monkeypatch.setattr(backend_agg.RendererAgg, "__init__", original)
    for size in ((3, 2), (9, 7)):  # and its sizes are those the figure's own canvas measures
        fig = layout.new_figure()
        fig.set_size_inches(*size)
        for words in (r"$\ddot{x}_{1}$ pared", "wall"):
            text = fig.text(0.3, 0.4, words, fontsize=11)
            assert text.get_window_extent(layout.renderer(fig)).bounds == \
                text.get_window_extent(fig.canvas.get_renderer()).bounds


def test_outside_a_build_a_layout_and_a_save_lay_each_text_out_once(fbd, tmp_path, monkeypatch):
    from matplotlib.backends.backend_mixed import MixedModeRenderer
    from matplotlib.text import Text

    from mdof.draw import svg, text_layout

    assert text_layout.layout_counts() is None  # no build's block around this test
    original = vars(Text)["_get_layout"]
    laid: list[tuple] = []

    def counted(self, renderer):  # matplotlib's own layout, as the cache calls it on a miss
        measuring = renderer._renderer if isinstance(renderer, MixedModeRenderer) else renderer
        laid.append((self.get_text(), type(measuring).__name__, self.get_ha(), self.get_va(),
                     self.get_rotation(), self.get_fontsize()))
        return original(self, renderer)

    monkeypatch.setattr(Text, "_get_layout", counted)
    fig = draw.plot_free_bodies(fbd, lang=LANGUAGES[1])  # four passes, each measuring every label
    drawn = len(laid)
    assert drawn and len(set(laid)) == drawn  # each text, alignment and renderer laid out once
    svg.save_svg(fig, tmp_path / "fbd.svg", svg_id="fbd")  # its tight box and its drawing
    saved = laid[drawn:]
    assert saved and len(set(saved)) == len(saved)
    assert vars(Text)["_get_layout"] is counted and text_layout.layout_counts() is None  # removed after


def test_outside_one_layout_nothing_is_kept(fbd):
    draw.plot_free_bodies(fbd, lang=LANGUAGES[0])
    assert layout._LAYOUTS.get() is None


def _matplotlib_save(fig, path, svg_id):
    rc = {"svg.hashsalt": SVG_HASHSALT, "svg.id": svg_id, "svg.fonttype": "path"}
    with matplotlib.rc_context(rc):
        fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight", pad_inches=0.05)
    return Path(path).read_bytes()


def _constrained_plot():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 3), layout="constrained")
    ax, bx = fig.subplots(1, 2)
    ax.plot([0, 1, 2], [1, 3, 2], label="$x_1$")
    ax.set_ylabel("desplazamiento (m)")
    ax.legend(loc="upper left", bbox_to_anchor=(1, 1))
    bx.semilogy([1, 2, 3], [1e-3, 1e-1, 10])
    bx.set_title(r"$\omega_1 = 10$ rad/s")
    return fig


@pytest.mark.parametrize("make", ["schematic", "free bodies", "constrained"])
def test_save_svg_gives_the_bytes_of_savefig(fbd, tmp_path, make):
    def new():
        if make == "schematic":
            return draw.plot_schematic(fbd.model, lang="es").figure
        if make == "free bodies":
            return draw.plot_free_bodies(fbd, lang="es")
        return _constrained_plot()

    ours = draw.save_svg(new(), tmp_path / "a.svg", svg_id="x").read_bytes()
    theirs = _matplotlib_save(new(), tmp_path / "b.svg", "x")
    assert ours == theirs


def _plots(lang):
    model = load_model(SYSTEMS / "sistema_2.yaml")  # a rotation and translations: two y axes
    n = len(model.coordinates)
    ω = np.arange(1.0, n + 1) * 7.5
    Φ = np.eye(n) + 0.3
    t = np.linspace(0, 2, 200)
    X = np.vstack([np.sin((i + 1) * 3 * t) * 10 ** -i for i in range(n)])
    w = np.linspace(1, 40, 300)
    A = np.abs(np.vstack([1 / (ωi ** 2 - w ** 2 + 1j * w) for ωi in ω]))
    yield "modes", draw.plot_modes(ω, Φ, model, lang=lang).figure
    yield "response", draw.plot_response(t, {"modal": X, "solve_ivp": X + 1e-9}, model, lang=lang).figure
    yield "frequency response", draw.plot_frequency_response(w, A, model, lang=lang, natural=ω).figure
    yield "linearity error", draw.plot_linearity_error(np.arange(1, 10.0), np.linspace(0, 0.1, 9), lang=lang).figure
    yield "modes, one kind", draw.plot_modes(ω[:2], np.eye(2), ["$x_1$", "$x_2$"], lang=lang).figure


def _drawn_ticklabels(ax):
    return [lab for axis in (ax.xaxis, ax.yaxis) for tick in axis._update_ticks()  # the ticks drawn
            for lab in (tick.label1, tick.label2) if lab.get_visible() and lab.get_text().strip()]


def _visible_texts(fig, renderer):
    """Every text drawn: axis labels, titles, annotations and the ticks' labels; each legend
    as one box (its texts are placed when it is drawn)."""
    texts, out = [], []
    for ax in fig.axes:
        texts += [ax.xaxis.label, ax.yaxis.label, ax.title, *ax.texts, *_drawn_ticklabels(ax)]
        if ax.get_legend() is not None:
            out.append(("legend", ax.get_legend().get_window_extent(renderer)))
    return out + [(t.get_text(), t.get_window_extent(renderer)) for t in texts if t.get_visible() and t.get_text().strip()]


@pytest.mark.parametrize("lang", LANGUAGES)
def test_plots_have_a_fixed_plot_area_and_no_text_leaves_the_saved_figure(lang, tmp_path):
    first = {name: fig for name, fig in _plots(LANGUAGES[0])}
    for name, fig in _plots(lang):
        assert fig.get_layout_engine() is None, name  # no constrained layout to run per save
        assert np.allclose(fig.axes[0].get_position().bounds, first[name].axes[0].get_position().bounds), name
        assert np.allclose(fig.get_size_inches(), first[name].get_size_inches()), name
        r = layout.renderer(fig)
        box = fig.get_tightbbox(r).padded(0.05)  # inches: what save_svg keeps
        texts = _visible_texts(fig, r)
        assert texts, name
        for text, bb in texts:
            x0, y0, x1, y1 = (v / fig.dpi for v in (bb.x0, bb.y0, bb.x1, bb.y1))
            assert box.x0 <= x0 + 1e-6 and x1 <= box.x1 + 1e-6 and box.y0 <= y0 + 1e-6 and y1 <= box.y1 + 1e-6, (name, text)
        # the axis labels and the legend overlap no tick label nor each other
        labels = [a.xaxis.label for a in fig.axes] + [a.yaxis.label for a in fig.axes]
        labels = [lab for lab in labels if lab.get_text()]
        ticks = [t for a in fig.axes for t in _drawn_ticklabels(a)]
        legends = [a.get_legend() for a in fig.axes if a.get_legend() is not None]
        boxes = [lab.get_window_extent(r) for lab in labels] + [lg.get_window_extent(r) for lg in legends]
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                assert not a.overlaps(b), (name, lang)
            for t in ticks:
                assert not a.overlaps(t.get_window_extent(r)), (name, lang, t.get_text())


def test_paused_collector_pauses_and_puts_it_back():
    import gc

    assert gc.isenabled()
    with draw.paused_collector():
        assert not gc.isenabled()
        with draw.paused_collector():
            assert not gc.isenabled()
        assert not gc.isenabled()  # an inner block leaves it as the outer one had it
    assert gc.isenabled()
    gc.disable()
    try:
        with draw.paused_collector():
            pass
        assert not gc.isenabled()  # disabled before: still disabled
    finally:
        gc.enable()
