"""The speed-ups that patch a pinned dependency's private parts (issue #20, part 5): each is
installed by the build, for its span, and each test here fails when the pinned version no longer
has what the patch relies on, or when the patch's effect is no longer seen.

* the figures' shared cache of parsed mathtext (matplotlib's ``MathTextParser._parse_cached``,
  :func:`mdof.draw.svg.share_mathtext`), installed by a figure saved into the build's store and
  by the live preview's replay of the labels;
* the figures' shared cache of laid-out text (matplotlib's ``Text._get_layout``,
  :func:`mdof.draw.text_layout.shared_text_layout`), installed by the figures of a build for
  the span of each ``figure(...)``, and by each layout (:func:`mdof.draw.layout.finish`) and
  each save (:func:`mdof.draw.svg.save_svg`) for its own span;
* the ticks of a save placed once per axis (matplotlib's ``Axis._update_ticks``,
  :func:`mdof.draw.svg._ticks_once`), installed by :func:`mdof.draw.svg.save_svg` for the span
  of its ``savefig``;
* the ticks an axis lacks made as copies of the first one matplotlib makes (matplotlib's
  ``Axis.get_major_ticks`` and ``get_minor_ticks``, :func:`mdof.draw.svg._ticks_cloned`),
  installed by :func:`mdof.draw.svg.save_svg` for the span of its ``savefig``;
* the plain text of the saves laid out from its font once per process (matplotlib's
  ``TextToPath.get_glyphs_with_font``, :func:`mdof.draw.svg._glyphs_once`), installed by
  :func:`mdof.draw.svg.save_svg` for the span of its ``savefig``;
* the theme's files listed once per process (the site engine's ``Theme.get_env`` and
  ``Files.add_files_from_theme``, :func:`mdof.report.engine.theme_listed_once`), installed by
  the engine's build, and with them the theme's templates compiled once per process (Jinja's
  ``BytecodeCache`` on those environments, :func:`mdof.report.engine.compiled_templates`);
* a page made of closed parts (the print pages) converted part by part, each part kept
  (:func:`mdof.report.engine.by_parts`: the engine's ``Page.render`` of each part, and
  Python-Markdown's ``toc`` extension given the page's ids and outline), installed with
  :func:`mdof.report.engine.rendered_once` by the engine's build;
* a page's conversion reused while what its links and images resolve to is the same (the
  engine's ``Page.render`` given :class:`mdof.report.engine.Looked` for the build's files, read
  only by ``get_file_from_path``), installed with :func:`mdof.report.engine.rendered_once`;
* the files of each language made once per process from what the i18n plugin reads of each
  (mkdocs-static-i18n's ``suffix.create_i18n_file``, :func:`mdof.report.engine.localized_once`),
  installed by the engine's build.
"""

from __future__ import annotations

import contextlib
import inspect
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def labelled_figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(2, 1.5))
    ax = fig.add_subplot()
    ax.set_xlabel(r"$\ddot{x}_{1}$ (m/s²)")
    ax.set_ylabel(r"$\theta_{2}$")
    return fig


def test_the_shared_mathtext_cache_relies_on_what_matplotlib_has(tmp_path):
    from matplotlib.font_manager import FontProperties
    from matplotlib.mathtext import MathTextParser

    from mdof.draw import svg

    svg.unshare_mathtext()  # matplotlib's own, whatever ran before in this process
    original = MathTextParser.__dict__["_parse_cached"]
    # what the patch relies on: a per-instance lru_cache over the parse, its arguments, and the
    # output type each instance keeps (the replay makes a parser from it)
    assert hasattr(original, "cache_info") and callable(original.__wrapped__)
    assert list(inspect.signature(original.__wrapped__).parameters) == [
        "self", "s", "dpi", "prop", "antialiased", "load_glyph_flags"]
    assert (MathTextParser("path")._output_type, MathTextParser("agg")._output_type) == ("vector", "raster")
    plain = svg.save_svg(labelled_figure(), tmp_path / "plain.svg", svg_id="f").read_bytes()
    assert svg._parsed == {}  # not installed by importing or saving: nothing recorded

    with svg.shared_mathtext():
        assert MathTextParser.__dict__["_parse_cached"] is not original
        before = svg._shared.cache_info()
        for _ in range(2):  # two renderers, one parse
            MathTextParser("path").parse(r"$\ddot{q}_{7}$", dpi=72, prop=FontProperties(size=9))
        after = svg._shared.cache_info()
        assert (after.misses - before.misses, after.hits - before.hits) == (1, 1)
        shared = svg.save_svg(labelled_figure(), tmp_path / "shared.svg", svg_id="f").read_bytes()
        assert any(call[1] == r"$\theta_{2}$" for call in json.loads(svg.recorded_mathtext()))
    assert MathTextParser.__dict__["_parse_cached"] is original  # removed after the block
    assert svg._shared is None
    assert shared == plain  # the same bytes with it and without it


def test_a_figure_of_a_build_installs_the_shared_cache(tmp_path, monkeypatch):
    from matplotlib.mathtext import MathTextParser

    from mdof.draw import svg
    from mdof.report import literate

    svg.unshare_mathtext()
    original = MathTextParser.__dict__["_parse_cached"]
    monkeypatch.setenv(literate.ENV_FIGURES, str(tmp_path / "figures"))
    monkeypatch.setenv(literate.ENV_STEM, "patches")
    try:
        literate.figure("outside", lambda lang: labelled_figure(), caption="x")
        assert MathTextParser.__dict__["_parse_cached"] is original  # no store: not a build
        monkeypatch.setenv(literate.ENV_SVG_STORE, str(tmp_path / "store"))
        literate.figure("inside", lambda lang: labelled_figure(), caption="x")
        assert MathTextParser.__dict__["_parse_cached"] is not original
        assert (tmp_path / "store" / "mathtext" / "patches.json").is_file()
    finally:
        svg.unshare_mathtext()


#: The names matplotlib's ``Text._get_layout`` reads, which the shared layout's key covers (see
#: mdof.draw.text_layout): a name read that is not here may be something the key misses.
LAYOUT_READS = ["Bbox", "_find_fonts_by_props", "_fontproperties", "_get_font_height_metrics",
                "_get_multialignment", "_get_text_metrics_with_cache", "_get_wrapped_text", "_ha_for_angle",
                "_horizontalalignment", "_linespacing", "_preprocess_math", "_rotate_point", "_va_for_angle",
                "_verticalalignment", "append", "dpi", "fontManager", "from_bounds", "functools", "get_figure",
                "get_font", "get_rotation", "get_rotation_mode", "get_sfnt_table", "get_size_in_points",
                "get_usetex", "hasattr", "itertools", "len", "list", "max", "min", "partial", "split",
                "starmap", "zip"]


def test_the_shared_text_layout_relies_on_what_matplotlib_has(tmp_path):
    from matplotlib import rc_context
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.backends.backend_mixed import MixedModeRenderer
    from matplotlib.backends.backend_svg import RendererSVG
    from matplotlib.figure import Figure
    from matplotlib.text import Text

    from mdof.draw import svg, text_layout

    original = vars(Text)["_get_layout"]
    # what the patch relies on: the layout of a text is relative to its anchor (the extent adds the
    # position after it), reads only what the key covers, and an SVG renderer measures text by
    # its outlines at 72 dpi whatever the figure's dpi (so the kind alone keys it), through a
    # mixed renderer that hands every measurement on to the renderer it holds
    assert list(inspect.signature(original).parameters) == ["self", "renderer"]
    assert sorted(original.__code__.co_names) == LAYOUT_READS
    assert {"_get_layout", "get_unitless_position", "translated"} <= set(Text.get_window_extent.__code__.co_names)
    assert RendererSVG.get_text_width_height_descent.__code__.co_names == ("_text2path", "get_text_width_height_descent")
    assert MixedModeRenderer.__getattr__.__code__.co_names == ("getattr", "_renderer")
    assert all(getattr(Text, name) for name in text_layout.READS)
    with pytest.MonkeyPatch.context() as mp:  # matplotlib's own layouts, not even for the save's span
        mp.setattr(text_layout, "shared_text_layout", lambda: contextlib.nullcontext(False))
        plain = svg.save_svg(labelled_figure(), tmp_path / "plain.svg", svg_id="f").read_bytes()

    def extents():  # one text, and the same words and look elsewhere, under two sets of fonts
        fig = Figure()
        r = FigureCanvasAgg(fig).get_renderer()
        seen = [fig.text(0.2, y, r"pared $k_{1}$", fontsize=11).get_window_extent(r).bounds for y in (0.2, 0.6)]
        with rc_context({"font.sans-serif": ["DejaVu Serif"]}):
            seen.append(fig.text(0.2, 0.4, r"pared $k_{1}$", fontsize=11).get_window_extent(r).bounds)
        return seen

    before = extents()
    with text_layout.shared_text_layout() as installed:
        assert installed and vars(Text)["_get_layout"] is not original
        with text_layout.shared_text_layout() as again:
            assert not again  # a block within: the outer one's cache
        inside = extents()
        laid_out, reused = text_layout.layout_counts()
        assert (laid_out, reused) == (2, 1)  # the second text reused the first one's layout, not the serif one
        shared = svg.save_svg(labelled_figure(), tmp_path / "shared.svg", svg_id="f").read_bytes()
        assert text_layout.layout_counts()[1] > reused  # the tight box's layouts, reused by the drawing
    assert vars(Text)["_get_layout"] is original and text_layout.layout_counts() is None  # removed after
    assert inside == before and before[2] != before[0]  # the same extents, and the fonts' change seen
    assert shared == plain  # the same bytes with it and without it


def test_a_figure_of_a_build_lays_its_text_out_once(tmp_path, monkeypatch):
    from matplotlib.text import Text

    from mdof.draw import svg
    from mdof.report import literate

    original = vars(Text)["_get_layout"]
    seen = []

    def drawn(lang):
        seen.append(vars(Text)["_get_layout"] is original)
        return labelled_figure()

    monkeypatch.setenv(literate.ENV_FIGURES, str(tmp_path / "figures"))
    monkeypatch.setenv(literate.ENV_STEM, "patches-layout")
    try:
        literate.figure("outside", drawn, caption="x")
        monkeypatch.setenv(literate.ENV_SVG_STORE, str(tmp_path / "store"))
        literate.figure("inside", drawn, caption="x")
    finally:
        svg.unshare_mathtext()
    assert seen == [True, True, False, False]  # not outside a build; in a build, for each language
    assert vars(Text)["_get_layout"] is original  # and only for the span of the figure
    for lang in ("es", "en"):  # the same bytes either way (the ids are the figure's name's)
        outside = (tmp_path / "figures" / "patches-layout" / f"outside.{lang}.svg").read_text()
        inside = (tmp_path / "figures" / "patches-layout" / f"inside.{lang}.svg").read_text()
        assert inside == outside.replace("patches-layout-outside-", "patches-layout-inside-")


def plotted_figure(log: bool = False):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(3, 2))
    ax = fig.add_axes([0.2, 0.2, 0.6, 0.6])
    ax.plot([0.5, 1, 2, 4], [3e-3, 1, 40, 2e3] if log else [0, 1, 0.5, 2])
    if log:
        ax.set_yscale("log")
    ax.twinx().plot([0.5, 4], [0, 1], color="C1")
    ax.set_xlabel("t (s)")
    return fig


@pytest.mark.parametrize("log", [False, True], ids=["linear", "log"])
def test_the_ticks_of_a_save_rely_on_what_matplotlib_has(tmp_path, monkeypatch, log):
    import contextlib

    from matplotlib.axis import Axis

    from mdof.draw import svg

    original = vars(Axis)["_update_ticks"]
    # what the patch relies on: the ticks are computed from what the key holds (the names
    # _update_ticks reads; the locators and formatters read the view interval, the room for
    # ticks and the smallest positive datum), and a save asks for them several times per axis
    assert list(inspect.signature(original).parameters) == ["self"]
    assert sorted(original.__code__.co_names) == sorted(svg.TICK_READS)
    calls = []

    def counted(self):
        calls.append(self)
        return original(self)

    Axis._update_ticks = counted
    try:
        with monkeypatch.context() as m:  # a save as matplotlib makes it, every request computed
            m.setattr(svg, "_ticks_once", contextlib.nullcontext)
            plain = svg.save_svg(plotted_figure(log), tmp_path / "plain.svg", svg_id="f").read_bytes()
        asked = len(calls)
        calls.clear()
        with svg._ticks_once():
            fig = plotted_figure(log)
            axis = fig.axes[0].yaxis
            def locs():
                return [tick.get_loc() for tick in axis._update_ticks()]

            first = locs()
            assert locs() == first and len(calls) == 1  # the same state: computed once
            fig.axes[0].set_ylim(*(v * 10 for v in fig.axes[0].get_ylim()))
            assert locs() != first and len(calls) == 2  # another view: computed again
    finally:
        Axis._update_ticks = original
    calls.clear()
    Axis._update_ticks = counted
    try:
        # within save_svg the patch wraps the counter: the calls that reach matplotlib's own
        once = svg.save_svg(plotted_figure(log), tmp_path / "once.svg", svg_id="f").read_bytes()
        assert vars(Axis)["_update_ticks"] is counted  # removed after the save
    finally:
        Axis._update_ticks = original
    assert len(calls) < asked / 2  # each axis' ticks computed once, not at every request
    assert once == plain  # the same bytes


def test_a_formatter_shared_by_two_axes_is_run_again_for_each(tmp_path, monkeypatch):
    import contextlib

    from matplotlib.figure import Figure
    from matplotlib.ticker import ScalarFormatter

    from mdof.draw import svg

    def shared():  # one formatter on two axes of far-apart ranges: each has its own offset
        fig = Figure(figsize=(4, 2))
        one = ScalarFormatter()
        for k, (lo, hi) in enumerate([(1e6 + 1, 1e6 + 5), (0, 2e-5)]):
            ax = fig.add_axes([0.15 + 0.45 * k, 0.2, 0.3, 0.7])
            ax.plot([0, 1], [lo, hi])
            ax.yaxis.set_major_formatter(one)
        return fig

    with monkeypatch.context() as m:
        m.setattr(svg, "_ticks_once", contextlib.nullcontext)
        plain = svg.save_svg(shared(), tmp_path / "plain.svg", svg_id="f").read_bytes()
    assert svg.save_svg(shared(), tmp_path / "once.svg", svg_id="f").read_bytes() == plain


def _same_state(a, b, path="tick"):
    """Whether two ticks (or parts of ticks) of two figures drawn alike hold the same state: the
    same attributes, of the same kinds, with equal values (transforms compared by what they do)."""
    import numpy as np
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import FigureBase
    from matplotlib.markers import MarkerStyle
    from matplotlib.path import Path as MplPath
    from matplotlib.transforms import TransformNode

    if isinstance(a, (Axes, FigureBase)):  # the figure's own: each tick points to it
        assert type(a) is type(b), path
    elif isinstance(a, (Artist, MarkerStyle)):
        assert type(a) is type(b) and sorted(vars(a)) == sorted(vars(b)), path
        for name in vars(a):
            _same_state(vars(a)[name], vars(b)[name], f"{path}.{name}")
    elif isinstance(a, TransformNode):
        def does(t):  # a transform's map of two points, a path's or a box's places
            if hasattr(t, "transform"):
                return t.transform(np.array([[0.3, 0.7], [2.0, 5.0]]))
            if hasattr(t, "get_fully_transformed_path"):
                return t.get_fully_transformed_path().vertices
            return t.frozen().get_points()

        assert np.array_equal(does(a), does(b), equal_nan=True), path
    elif isinstance(a, MplPath):
        assert np.array_equal(a.vertices, b.vertices) and a._interpolation_steps == b._interpolation_steps, path
    elif isinstance(a, np.ndarray):
        assert np.array_equal(a, b, equal_nan=True), path
    elif type(a).__name__ == "CallbackRegistry":
        assert a.callbacks == b.callbacks == {} and a._signals == b._signals, path
    elif callable(a) and not isinstance(a, type):
        assert getattr(a, "__qualname__", a) == getattr(b, "__qualname__", b), path
    else:
        assert type(a) is type(b) and (a == b or (a != a and b != b)), path


@pytest.mark.parametrize("log", [False, True], ids=["linear", "log"])
def test_the_ticks_copied_in_a_save_rely_on_what_matplotlib_has(tmp_path, monkeypatch, log):
    import contextlib

    from matplotlib.axis import Axis

    from mdof.draw import svg

    # what the patch relies on: a call makes each missing tick as the one before (a new tick of
    # the axis' parameters, the first tick's properties copied onto it), and a tick and its parts
    # hold only kinds the copy knows (else every tick is matplotlib's, and the count says so)
    for name, ticks, locs in (("get_major_ticks", "majorTicks", "get_majorticklocs"),
                              ("get_minor_ticks", "minorTicks", "get_minorticklocs")):
        code = vars(Axis)[name].__code__
        assert list(inspect.signature(vars(Axis)[name]).parameters) == ["self", "numticks"]
        assert sorted(code.co_names) == sorted(["len", locs, ticks, "_get_tick", "append", "_copy_tick_props"])
    assert sorted(Axis._copy_tick_props.__code__.co_names) == sorted(
        ["label1", "label2", "tick1line", "tick2line", "gridline", "update_from", "_loc", "_size", "_width",
         "_base_pad", "_labelrotation", "_zorder", "_tickdir"])

    def figure():
        fig = plotted_figure(log)
        fig.axes[0].grid(which="both")  # the minor ticks' grid lines too
        return fig

    def ticks(fig):  # a dozen of each kind of tick of the axes, as made (not yet moved)
        return [t for axis in (fig.axes[0].xaxis, fig.axes[0].yaxis)
                for t in (*axis.get_major_ticks(12), *axis.get_minor_ticks(12))]

    made = ticks(figure())
    counts = {"made": 0, "copied": 0}
    with svg._ticks_cloned(counts):
        cloned = ticks(figure())
    assert vars(Axis)["get_minor_ticks"].__module__ == "matplotlib.axis"  # removed after the block
    assert counts == {"made": 4, "copied": 4 * 10}  # the first missing tick of each call matplotlib's
    assert len(cloned) == len(made)
    for a, b in zip(made, cloned):  # each copy is the tick matplotlib would have made
        _same_state(a, b)
    first, other = cloned[1], cloned[2]  # each copy has its own of what is changed in place
    assert first.label1._fontproperties is not other.label1._fontproperties
    assert first._callbacks is not other._callbacks and first.gridline._xy is not other.gridline._xy

    with monkeypatch.context() as m:  # a save as matplotlib makes it, every tick constructed
        m.setattr(svg, "_ticks_cloned", contextlib.nullcontext)
        plain = svg.save_svg(figure(), tmp_path / "plain.svg", svg_id="f").read_bytes()
    copied = svg.save_svg(figure(), tmp_path / "copied.svg", svg_id="f").read_bytes()
    assert copied == plain  # the same bytes


def test_the_glyphs_of_a_save_rely_on_what_matplotlib_has(tmp_path, monkeypatch):
    import contextlib

    from matplotlib import _text_helpers
    from matplotlib.textpath import TextToPath

    from mdof.draw import svg

    original = vars(TextToPath)["get_glyphs_with_font"]
    # what the patch relies on: the layout reads only the font, the string, its features and its
    # language (with the font's size set by the caller from the class' scale and dpi), unhinted,
    # and the outlines are the font's glyphs'
    assert list(inspect.signature(original).parameters) == [
        "self", "font", "s", "glyph_map", "return_new_glyphs_only", "features", "language"]
    assert sorted(original.__code__.co_names) == ["OrderedDict", "_get_glyph_repr", "_text_helpers", "append",
                                                  "ft_object", "get_path", "glyph_index", "layout", "len",
                                                  "list", "x", "y", "zip"]
    assert sorted(_text_helpers.layout.__code__.co_names) == ["LoadFlags", "NO_HINTING", "_layout", "ft_object",
                                                             "glyph_index", "load_glyph"]
    assert {"FONT_SCALE", "DPI", "set_size"} <= set(TextToPath._get_font.__code__.co_names)
    with monkeypatch.context() as m:  # saves as matplotlib makes them
        m.setattr(svg, "_glyphs_once", contextlib.nullcontext)
        plain = [svg.save_svg(plotted_figure(log), tmp_path / f"plain{log}.svg", svg_id="f").read_bytes()
                 for log in (False, True)]
    svg._glyph_layouts.clear()
    laid = []
    real = _text_helpers.layout

    def counted(s, font, **kwargs):
        laid.append(s)
        return real(s, font, **kwargs)

    monkeypatch.setattr(_text_helpers, "layout", counted)
    once = [svg.save_svg(plotted_figure(log), tmp_path / f"once{log}.svg", svg_id="f").read_bytes()
            for log in (False, True)]
    assert vars(TextToPath)["get_glyphs_with_font"] is original  # removed after each save
    assert "t (s)" in laid and laid.count("t (s)") == 1  # laid out by the first save, reused by the second
    assert len(laid) == len(set(laid))  # no string laid out twice
    assert once == plain  # the same bytes


THEME_PROBE = """
import json, sys
from pathlib import Path
import jinja2
from mdof.report import engine as engines, site

engine = engines.named(sys.argv[1]).activate()
files = engine.module("structure.files")
config = site.load_config(Path(sys.argv[2]), Path(sys.argv[3]), Path(sys.argv[4]), strict=True, engine=engine)
theme = config.theme
import inspect
relies = {"get_env": callable(vars(type(theme)).get("get_env")),
          "walk": "env.list_templates(filter_func=" in inspect.getsource(files.Files.add_files_from_theme),
          "dirs": bool(list(theme.dirs)), "static_templates": hasattr(theme, "static_templates")}
walks = []
real = jinja2.Environment.list_templates
def counted(self, *args, **kwargs):
    walks.append(kwargs.get("filter_func") or (args[1:2] or [None])[0])
    return real(self, *args, **kwargs)
jinja2.Environment.list_templates = counted

def listed():
    found = files.Files([])
    found.add_files_from_theme(theme.get_env(), config)
    return sorted(f.src_uri for f in found)

plain = listed()
with engines.theme_listed_once(theme) as installed:
    inside = [listed(), listed()]
    walks_inside = len(walks) - 1
after = listed()
print(json.dumps({"relies": relies, "installed": installed, "same": inside == [plain, plain] and after == plain,
                  "count": len(plain), "walks_inside": walks_inside, "walks": len(walks),
                  "removed": "get_env" not in vars(theme)}))
"""


@pytest.mark.parametrize("name", ["mkdocs", "properdocs"])
def test_the_theme_listed_once_relies_on_what_the_engine_has(name, tmp_path):
    result = subprocess.run([sys.executable, "-c", THEME_PROBE, name, str(ROOT / "mkdocs.yml"), str(ROOT / "docs"),
                             str(tmp_path / "site")], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout.splitlines()[-1])
    assert seen["relies"] == {"get_env": True, "walk": True, "dirs": True, "static_templates": True}
    assert seen["installed"] and seen["removed"]
    assert seen["same"] and seen["count"] > 10  # the theme's files (its scripts, styles, images), the same with the patch
    assert seen["walks_inside"] == 1  # two listings in the block, one walk of the theme
    assert seen["walks"] == 3  # and the engine's own walk before and after it


PARTS_PROBE = r"""
import inspect, json, sys
from pathlib import Path
import jinja2
import markdown
from markdown.extensions import toc
from mdof.report import engine as engines, site

engine = engines.named(sys.argv[1])
tmp = Path(sys.argv[2])
Page = engine.module("structure.pages").Page
render_code = inspect.getsource(Page.render)
run_code = inspect.getsource(toc.TocTreeprocessor.run)
convert_code = inspect.getsource(markdown.Markdown.convert)
registry = markdown.util.Registry()
for name in ("first", "second", "third"):
    registry.register(object(), name, 5)
relies = {
    # the engine's conversion: a Markdown of the configuration's extensions, one convert of the page's text
    "render": "extensions=config['markdown_extensions']" in render_code and "md.convert(self.markdown)" in render_code
              and "toc_tokens" in render_code,
    # toc: every id of the tree taken first, a heading's slug made unique with _N, the outline by build_toc_div
    "toc_ids": 'if "id" in el.attrib' in run_code and "unique(" in run_code and "self.build_toc_div(" in run_code,
    "idcount": toc.IDCOUNT_RE.pattern == engines._IDCOUNT.pattern,
    "nest": callable(getattr(toc, "nest_toc_tokens", None)),
    # equal priorities run in the order registered (toc, then the part's own, then the engine's anchors)
    "registry": [registry[i] is registry[n] for i, n in enumerate(("first", "second", "third"))] == [True] * 3,
    # the whole's serialisation: the tree's top-level elements, stripped at its two ends
    "strip": ".strip()" in convert_code and "stripTopLevelTags" in convert_code,
    "bytecode": all(hasattr(jinja2.bccache.Bucket, m) for m in ("bytecode_from_string", "bytecode_to_string"))
                and "bytecode_cache" in inspect.signature(jinja2.Environment).parameters,
}
docs, config = tmp / "docs", tmp / "mkdocs.yml"
docs.mkdir()
(docs / "index.md").write_text("# Home\n\n## Twice\n\nThe [book](book.md).\n")


def part(title, body):
    return f'<div class="print-page" markdown>\n\n## {title}\n\n{body}\n\n</div>\n'


parts = ['<div class="cover" markdown>\n\n# The book\n\n<p class="cover-course">A course</p>\n</div>\n',
         '<div class="print-toc" markdown>\n\n<p class="print-toc-title">Contents</p>\n\n[TOC]\n\n</div>\n',
         part("Equations", "### Results\n\nSee [home](index.md#twice), $x^2$ and\n\n$$\n\\ddot x = -k x\n$$\n\n"
                           "!!! note\n    A note.\n\n| a | b |\n|---|---|\n| 1 | 2 |"),
         part("Equations", "### Results\n\nAn equation, labelled:\n\n$$ y = 1 $$ {#eq-one}"),
         part("Results", "### Equations {#equations_1}\n\nA heading whose id an earlier heading's slug would take.\n\n"
                         '<div class="inner" markdown>\n\n#### Inner\n\nIn a block of its own.\n\n</div>'),
         part("Last", "### Summary\n\n* one\n* two")]
config.write_text("site_name: probe\ntheme: material\nuse_directory_urls: false\nmarkdown_extensions:\n"
                  "  - admonition\n  - attr_list\n  - md_in_html\n  - tables\n  - toc:\n      permalink: true\n"
                  "  - pymdownx.arithmatex:\n      generic: true\n"
                  "validation:\n  links:\n    not_found: warn\n    anchors: warn\n")
converted = []
real = Page.render
def counted(self, config, files):
    converted.append(self.markdown.count("<div class=\"print-page\" markdown>") if self.file.src_uri == "book.md" else -1)
    return real(self, config, files)
Page.render = counted
compiled = []
real_compile = jinja2.Environment.compile
def counted_compile(self, *a, **k):
    compiled.append(1)
    return real_compile(self, *a, **k)
jinja2.Environment.compile = counted_compile


def built(name, whole=False):
    converted.clear()
    compiled.clear()
    out = tmp / name
    at_least = engines.PARTS_AT_LEAST
    engines.PARTS_AT_LEAST = 10 ** 6 if whole else at_least
    try:
        with engine.log() as warnings:
            site.run_engine(site.load_config(config, docs, out, True, engine=engine), engine)
    finally:
        engines.PARTS_AT_LEAST = at_least
    pages = {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
             if p.suffix == ".html" or p.name == "search_index.json"}
    book = [c for c in converted if c != -1]
    return {"book": book, "warned": len(warnings), "pages": pages, "compiled": len(compiled)}


(docs / "book.md").write_text("\n".join(parts))
whole = built("whole", whole=True)
engines.RenderedPages.kept, engines.ConvertedParts.kept = {}, {}
first = built("first")
again = built("again")
# an edit of the first "Equations" part: a heading more, so the later ones' ids move on (_2 ...)
parts[2] = parts[2].replace("### Results", "### Results\n\n## Equations\n\n### Results", 1)
(docs / "book.md").write_text("\n".join(parts))
edited = built("edited")
edited_whole = built("edited-whole", whole=True)
engines.RenderedPages.kept, engines.ConvertedParts.kept = {}, {}
print(json.dumps({"relies": relies, "parts": len(engines.split_parts("\n".join(parts), {"markdown_extensions": [
                      "toc", "tables", "fenced_code", "admonition", "attr_list", "md_in_html", "pymdownx.arithmatex"],
                      "mdx_configs": {}}) or []),
                  "whole": whole["book"], "first": first["book"], "again": again["book"], "edited": edited["book"],
                  "warned": [whole["warned"], first["warned"], edited["warned"]],
                  "compiled": [whole["compiled"], first["compiled"], again["compiled"]],
                  "same_first": first["pages"] == whole["pages"], "same_again": again["pages"] == whole["pages"],
                  "same_edited": edited["pages"] == edited_whole["pages"], "changed": edited["pages"] != whole["pages"],
                  "ids": [t for t in ("equations_1", "equations_2", "equations_3", "results_3")
                          if f'id="{t}"'.encode() in edited["pages"]["book.html"]]}))
"""


@pytest.mark.parametrize("name", ["mkdocs", "properdocs"])
def test_a_page_of_parts_is_converted_part_by_part_as_the_whole_is(name, tmp_path):
    """A page made of closed parts, as the print pages are (mdof.report.engine.by_parts): part
    by part it gives the bytes of its conversion whole -- the headings' ids unique across the
    page (a title repeated in two parts, an id set by hand in a later part that an earlier
    heading's slug would take), the [TOC] outline of every part, maths, a note, a table, a block
    inside a part, a link to another page's anchor; a build that follows converts none of its
    parts again, an edit that moves the later headings' ids converts again the edited part and
    those whose ids moved, and gives the whole's bytes. The theme's templates are compiled by
    the first build and not again (compiled_templates). Each fails when the pinned engine,
    Python-Markdown or Jinja no longer has what the patches rely on."""
    result = subprocess.run([sys.executable, "-c", PARTS_PROBE, name, str(tmp_path)], capture_output=True, text=True,
                            cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout.splitlines()[-1])
    assert all(seen["relies"].values()), seen["relies"]
    assert seen["parts"] == 6
    assert seen["whole"] == [4]  # the page converted whole once (four print-page parts in it)
    # part by part, from an empty store: each part, and again those whose neighbouring ids were
    # not known when they were converted (an id set by hand in a later part)
    assert seen["first"].count(0) >= 2 and 4 <= seen["first"].count(1) <= 8
    assert seen["same_first"] and seen["same_again"]
    assert seen["again"] == []  # the page as it was: nothing converted
    # the edited part, the parts after it whose headings' ids moved (the second "Equations" and
    # its "Results", the "Results" that becomes results_3), and the outline; the cover and the
    # last part (its heading's id stayed) are taken from the store
    assert sorted(seen["edited"]) == [0, 1, 1, 1]
    assert seen["same_edited"] and seen["changed"]
    assert seen["ids"] == ["equations_1", "equations_2", "equations_3", "results_3"]
    assert seen["warned"] == [0, 0, 0]
    assert seen["compiled"][0] > 0 and seen["compiled"][1:] == [0, 0]


LOOKUPS_PROBE = r"""
import ast, inspect, json, sys, textwrap
from pathlib import Path
from mdof.report import engine as engines, site

engine = engines.named(sys.argv[1])
tmp = Path(sys.argv[2])
pages_module = engine.module("structure.pages")
Page = pages_module.Page


def uses(code, is_files):
    # how the code reads the build's files (the nodes ``is_files`` says are them): for each, the
    # node it is a part of (the call it is given to, the attribute read of it, the assignment)
    tree = ast.parse(textwrap.dedent(code if isinstance(code, str) else inspect.getsource(code)))
    parents = {child: node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.Name, ast.Attribute)) and isinstance(node.ctx, ast.Load) and is_files(node):
            up = parents[node]
            if isinstance(up, ast.Call) and node in up.args:
                found.append(("given to", ast.unparse(up.func)))
            elif isinstance(up, ast.Attribute):
                found.append(("read", up.attr))
            elif isinstance(up, ast.Assign):
                found.append(("kept as", ast.unparse(up.targets[0])))
            else:
                found.append(("used", ast.unparse(up).strip()))
    return sorted(set(found))


def named(node):
    return isinstance(node, ast.Name) and node.id == "files"


def kept(node):
    return isinstance(node, ast.Attribute) and node.attr == "files" and isinstance(node.value, ast.Name) \
        and node.value.id == "self"


relpath, anchors = pages_module._RelativePathTreeprocessor, pages_module._ExtractAnchorsTreeprocessor
# what Looked records is all the conversion reads of the files: render gives them only to its two
# treeprocessors; the anchors' ignores them; the links' keeps them and reads them only by
# get_file_from_path
relies = {
    "render": uses(Page.render, named) == [("given to", "_ExtractAnchorsTreeprocessor"),
                                           ("given to", "_RelativePathTreeprocessor")],
    "anchors": uses(anchors, named) == [] and uses(anchors, kept) == [],
    "relpath": uses(relpath, named) == [("kept as", "self.files")]
               and uses(relpath, kept) == [("read", "get_file_from_path")],
}


# the check above sees a read that lists the files (what Looked could not record)
relies["checked"] = uses("def run(self):\n    return [f.url for f in self.files]\n", kept) == [
    ("used", "for f in self.files")]
docs, config = tmp / "docs", tmp / "mkdocs.yml"
(docs / "img").mkdir(parents=True)
(docs / "index.md").write_text("# Home\n\nSee [the second](second.md#twice), [a third](third.md) and "
                               "![a figure](img/figure.svg).\n")
(docs / "second.md").write_text("# Second\n\n## Twice\n\nBack [home](index.md).\n")
(docs / "other.md").write_text("# Other\n\nNo link to another file.\n")
(docs / "img" / "figure.svg").write_text("<svg/>")


def part(title, body):
    return f'<div class="print-page" markdown>\n\n## {title}\n\n{body}\n\n</div>\n'


# a page of parts (as the print pages): one part links to the third page
(docs / "book.md").write_text("\n".join([part("One", "Plain."), part("Two", "To [a third](third.md)."),
                                         part("Three", "To [the second](second.md#twice)."), part("Four", "Last.")]))
# a hook that moves the second page (its url) when the file "moved" is beside the configuration
(tmp / "hook.py").write_text(
    "from pathlib import Path\n"
    "def on_files(files, config):\n"
    "    if (Path(config.config_file_path).parent / 'move-second').exists():\n"
    "        f = files.get_file_from_path('second.md')\n"
    "        f.dest_uri = f.url = 'moved/second.html'\n")
config.write_text("site_name: probe\ntheme: material\nuse_directory_urls: false\nhooks:\n  - hook.py\n"
                  "markdown_extensions:\n  - attr_list\n  - md_in_html\n  - toc:\n      permalink: true\n"
                  "validation:\n  links:\n    not_found: ignore\n    anchors: warn\n")
converted, listing = [], []
real = Page.render
def counted(self, config, files):
    if listing:  # a version that reads the files another way (their number)
        len(files)
    parts = self.markdown.count('<div class="print-page" markdown>')
    converted.append(self.file.src_uri if parts != 1 else f"{self.file.src_uri}: {self.markdown.split('## ')[1].split()[0]}")
    return real(self, config, files)
Page.render = counted


def built(name, cold=False):
    if cold:
        engines.RenderedPages.kept, engines.ConvertedParts.kept = {}, {}
    converted.clear()
    out = tmp / name
    with engine.log() as warnings:
        site.run_engine(site.load_config(config, docs, out, True, engine=engine), engine)
    pages = {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
             if p.suffix in (".html", ".svg") or p.name == "search_index.json"}
    return {"converted": sorted(converted), "warned": len(warnings), "pages": pages}


steps = {"first": built("first")}
# a new page and a new figure that no page links to (as a new model file's): nothing else converted
(docs / "new.md").write_text("# New\n")
(docs / "img" / "new.svg").write_text("<svg/>")
steps["new"] = built("new")
steps["new_cold"] = built("new-cold", cold=True)
(docs / "third.md").write_text("# Third\n")  # the missing link's target appears
steps["third"] = built("third")
steps["third_cold"] = built("third-cold", cold=True)
(tmp / "move-second").write_text("")  # a link's target moves
steps["moved"] = built("moved")
steps["moved_cold"] = built("moved-cold", cold=True)
listing.append(True)
steps["listing"] = built("listing", cold=True)
steps["listing_again"] = built("listing-again")
looked = engines.Looked(engine.module("structure.files").Files([]))
looked.get_file_from_path("x.md")
records = [looked.complete, looked.answers]
list(looked)
records.append(looked.complete)
print(json.dumps({"relies": relies, **{k: v["converted"] for k, v in steps.items()},
                  "warned": [v["warned"] for v in steps.values()],
                  "same": {k: steps[k]["pages"] == steps[f"{k}_cold"]["pages"] for k in ("new", "third", "moved")},
                  "records": records,
                  "links": [b'href="third.md"' in steps[k]["pages"]["index.html"] for k in ("first", "third")]
                           + [b'href="moved/second.html#twice"' in steps[k]["pages"]["index.html"] for k in ("third", "moved")]}))
"""


@pytest.mark.parametrize("name", ["mkdocs", "properdocs"])
def test_a_conversion_is_reused_while_its_lookups_of_the_files_give_the_same_answers(name, tmp_path):
    """A page's conversion reads the build's files only by the lookups of its links' and
    images' targets (mdof.report.engine.Looked, with rendered_once and by_parts): the pinned
    engine's Page.render and treeprocessors read them no other way (a version that lists them
    fails here). A new page and figure that no page links to (a new model file's) convert only
    the new page; a link's target that appears or moves converts again the pages and the parts
    that link to it (and the moved page); each gives a cold build's bytes. A conversion that
    reads the files another way is not kept: the next build converts every page again."""
    result = subprocess.run([sys.executable, "-c", LOOKUPS_PROBE, name, str(tmp_path)], capture_output=True,
                            text=True, cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout.splitlines()[-1])
    assert all(seen["relies"].values()), seen["relies"]
    every = ["book.md: Four", "book.md: One", "book.md: Three", "book.md: Two", "index.md", "other.md", "second.md"]
    assert seen["first"] == every
    assert seen["new"] == ["new.md"]
    assert seen["third"] == ["book.md: Two", "index.md", "third.md"]  # the missing link now resolves
    assert seen["moved"] == ["book.md: Three", "index.md", "second.md"]  # the second page's url moved
    assert seen["same"] == {"new": True, "third": True, "moved": True}
    assert seen["links"] == [True, False, False, True]  # third.md unresolved, then resolved; the moved url
    assert seen["listing"] == seen["listing_again"] == sorted([*every, "new.md", "third.md"])
    assert seen["records"] == [True, {"x.md": None}, False]
    assert seen["warned"] == [0] * 9


I18N_PROBE = r"""
import ast, inspect, json, sys, textwrap
from pathlib import Path
from mdof.report import engine as engines, site

engine = engines.named(sys.argv[1]).activate()
tmp = Path(sys.argv[2])
suffix = engines._i18n_suffix()
real = suffix.create_i18n_file
# what the plugin reads of the file it is given: the fields it makes the new file from, before the
# name is the new file's
function = ast.parse(textwrap.dedent(inspect.getsource(real))).body[0]
given = function.args.args[0].arg
read, rebound = set(), False
for statement in function.body:
    for node in ast.walk(statement):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == given:
            read.add(node.attr)
    if isinstance(statement, ast.Assign) and any(isinstance(t, ast.Name) and t.id == given for t in statement.targets):
        rebound = True
        break
relies = {"reads": sorted(read) == sorted(engines.FILE_READ), "rebound": rebound,
          "arguments": [a.arg for a in function.args.args][1:] == ["current_language", "default_language",
                                                                   "all_languages", "config"],
          "alternates": "file.alternates = {current_language: file}" in inspect.getsource(real)}
made = []
def counted(*args, **kwargs):
    made.append(args[0].src_uri)
    return real(*args, **kwargs)
suffix.create_i18n_file = counted

docs, config = tmp / "docs", tmp / "mkdocs.yml"
(docs / "img").mkdir(parents=True)
for lang in ("es", "en"):
    (docs / f"index.{lang}.md").write_text(f"# {lang}\n\n![a figure](img/figure.png)\n\n[the other](other.md)\n")
    (docs / f"other.{lang}.md").write_text(f"# other {lang}\n")
(docs / "img" / "figure.png").write_bytes(b"PNG figure")
(docs / "img" / "figure.en.png").write_bytes(b"PNG figure in English")
config.write_text("site_name: probe\ntheme: material\nuse_directory_urls: false\n"
                  "plugins:\n  - i18n:\n      docs_structure: suffix\n      languages:\n"
                  "        - {locale: es, name: Español, default: true, build: true}\n"
                  "        - {locale: en, name: English, build: true}\n")

def built():
    made.clear()
    out = tmp / "site"
    site.run_engine(site.load_config(config, docs, out, True, engine=engine), engine)
    return len(made), {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}

(first, first_site), (again, again_site) = built(), built()
engines.LocalizedFiles.kept = {}
cold, cold_site = built()
print(json.dumps({"relies": relies, "made": [first, again, cold], "same": again_site == first_site == cold_site,
                  "restored": suffix.create_i18n_file is counted, "english": again_site.get("en/img/figure.png", b"").decode()}))
"""


@pytest.mark.parametrize("name", ["mkdocs", "properdocs"])
def test_the_files_of_each_language_made_once_rely_on_what_the_i18n_plugin_has(name, tmp_path):
    """mkdocs-static-i18n makes a file of each language for every file of the site at every
    build (mdof.report.engine.localized_once): the pinned plugin reads of the file it is given
    only engine.FILE_READ, before the name is the new file's, and lists the new file among its
    own alternates; a second build of the process makes none (each made again from the fields
    kept), and every build gives the same bytes as a build of a process that kept none, a
    figure of its own for a language included."""
    result = subprocess.run([sys.executable, "-c", I18N_PROBE, name, str(tmp_path)], capture_output=True, text=True,
                            cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout.splitlines()[-1])
    assert all(seen["relies"].values()), seen["relies"]
    first, again, cold = seen["made"]
    assert first >= 10 and again == 0 and cold == first
    assert seen["same"] and seen["restored"]
    assert seen["english"] == "PNG figure in English"  # the English build's own figure
