"""One cache of laid-out text for every figure of a page and every renderer (a build's speed-up).

matplotlib lays a text out (``Text._get_layout``: its lines measured, their ascent and descent
taken from the font's tables, the box aligned and rotated) every time anything asks for its
extent or draws it, and keeps nothing but each renderer's measurements: a label was laid out
anew for every spot :mod:`mdof.draw.labels` tried, once more for the tight box of each save and
once more for its drawing, in every language and arrangement. The layout is relative to the
text's anchor (its position is added after, by the caller), and it depends only on the words,
the font, the alignment, the rotation, the line spacing, the figure's dpi and the kind of renderer
(with the renderer's dpi for a raster one): :func:`shared_text_layout` keys one cache by all of
them, so a layout reused is the one matplotlib would have computed, to the bit: the same bytes.

It is a patch of matplotlib's private ``Text._get_layout``, installed for the span of a block,
never by an import: by the build (the figures of a page saved into the build's store,
:func:`mdof.report.figures.figure`), whose cache the languages and arrangements of a figure
share, and outside a build by each layout (:func:`mdof.draw.layout.finish`, whose passes measured
every label again) and each save (:func:`mdof.draw.svg.save_svg`, whose tight box and drawing
did) for its own span; within a build's block these use the build's cache.
``tests/test_patches.py`` fails when a pinned matplotlib changes what it reads.
A text set in TeX, wrapped to its figure (whose lines depend on where it is), of a class that
changes how it is laid out, or measured by another kind of renderer is laid out as before; a
change of any rcParam of fonts, text or mathtext empties the cache.
"""
from __future__ import annotations

import contextlib

#: The rcParams a layout may read (through the fonts found, their hinting and mathtext).
RC_PREFIXES = ("font.", "text.", "mathtext.")

#: The methods of ``Text`` a layout reads, besides its attributes: a class that overrides any of
#: them (``mpl_toolkits``' texts) is laid out by matplotlib every time.
READS = ("_get_layout", "_get_wrapped_text", "_preprocess_math", "_get_multialignment", "get_rotation",
         "get_usetex", "get_parse_math", "get_rotation_mode", "get_wrap", "get_text")

_installed: dict | None = None  # the cache (and its counts) while a block has the patch installed


def _kinds():
    """The renderers whose measurements depend on the kind and its dpi only: SVG (text as
    paths, 72 dpi) and Agg (the figures' measuring canvas, :func:`mdof.draw.layout.new_figure`,
    and the SVG's rasterized parts): kind -> whether its dpi keys the layout."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.backends.backend_svg import RendererSVG

    return {RendererSVG: False, RendererAgg: True}


@contextlib.contextmanager
def shared_text_layout():
    """A block within which a text laid out once is not laid out again while nothing its layout
    depends on has changed (see the module); ``True`` is yielded if this block installed the
    patch (a block within another uses the outer one's cache). The bytes are the same.

    >>> from matplotlib.figure import Figure
    >>> from matplotlib.backends.backend_agg import FigureCanvasAgg
    >>> fig = Figure(); r = FigureCanvasAgg(fig).get_renderer()
    >>> plain = fig.text(0.5, 0.5, r"$\\ddot{x}_1$ pared").get_window_extent(r).bounds
    >>> with shared_text_layout() as installed:
    ...     same = [fig.text(0.5, y, r"$\\ddot{x}_1$ pared").get_window_extent(r) for y in (0.5, 0.2)]
    ...     counts = layout_counts()
    >>> installed, same[0].bounds == plain, bool(same[1].width == same[0].width), counts
    (True, True, True, (1, 1))
    """
    from matplotlib import rcParams
    from matplotlib.backends.backend_mixed import MixedModeRenderer
    from matplotlib.text import Text

    global _installed
    if _installed is not None:
        yield False
        return
    original = vars(Text)["_get_layout"]
    kinds = _kinds()
    names = [k for k in rcParams if k.startswith(RC_PREFIXES)]
    read = dict.__getitem__  # the stored values, as RcParams._get reads them (no validation)
    plain_classes: dict[type, bool] = {}
    state = {"cache": {}, "rc": None, "hits": 0, "misses": 0}

    def _get_layout(self, renderer):
        kind = type(self)
        plain = plain_classes.get(kind)
        if plain is None:
            plain = plain_classes[kind] = all(getattr(kind, m) is getattr(Text, m) for m in READS)
        # An SVG save measures through a mixed renderer: the one it hands on to is what measures.
        measuring = renderer._renderer if type(renderer) is MixedModeRenderer else renderer
        by_dpi = kinds.get(type(measuring))
        if not plain or by_dpi is None or self._usetex or self._wrap:
            return original(self, renderer)
        rc = [read(rcParams, k) for k in names]
        if rc != state["rc"]:
            state["cache"].clear()
            state["rc"] = rc
        p = self._fontproperties  # what its hash (and equality) is made of, as values
        key = (type(measuring), measuring.dpi if by_dpi else None, self.get_figure(root=True).dpi,
               self._text, self._parse_math, self._linespacing, self._multialignment,
               self._horizontalalignment, self._verticalalignment, self._rotation_mode, self.get_rotation(),
               tuple(p.get_family()), p.get_slant(), p.get_variant(), p.get_weight(), p.get_stretch(),
               p.get_size(), p.get_file(), p.get_math_fontfamily())
        laid = state["cache"].get(key)
        if laid is None:
            state["misses"] += 1
            bbox, lines, box = original(self, renderer)
            laid = state["cache"][key] = (bbox.frozen(), tuple(lines), box)
        else:
            state["hits"] += 1
        bbox, lines, box = laid
        return bbox.frozen(), list(lines), box  # a Bbox of its own for each caller, as before

    Text._get_layout = _get_layout
    _installed = state
    try:
        yield True
    finally:
        Text._get_layout = original
        _installed = None


def layout_counts() -> tuple[int, int] | None:
    """``(laid out, reused)`` by the installed cache so far, or ``None`` outside it."""
    return None if _installed is None else (_installed["misses"], _installed["hits"])
