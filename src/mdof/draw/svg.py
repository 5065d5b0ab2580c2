"""Saving figures as SVG, reproducibly: the same figure gives the same bytes.

The ids are salted with :data:`SVG_HASHSALT` and rooted at a given id, the date is left
out and text is written as paths (no fonts needed to view it).
"""
from __future__ import annotations

import contextlib
import functools
from pathlib import Path

import matplotlib

#: Salt of the SVG ids, so that two saves of one figure give the same bytes.
SVG_HASHSALT = "mdof-figures"

#: Size of the shared cache of parsed mathtext (see :func:`_share_mathtext_cache`).
MATHTEXT_CACHE = 4096


def _share_mathtext_cache(size: int = MATHTEXT_CACHE) -> None:
    """One cache of parsed mathtext for every renderer, of ``size`` entries.

    matplotlib caches a parse per ``MathTextParser`` instance (50 entries), and every renderer
    (one per figure and per save) makes its own: each label of a page's figures was parsed anew
    at every measurement and save, in each language, and parsing is most of a save. The parse
    depends only on the output type and the arguments (the fonts and the parser are the class's),
    so one cache keyed by them gives the same results, hence the same bytes.
    """
    from matplotlib.mathtext import MathTextParser

    if getattr(MathTextParser, "_mdof_shared", False):
        return
    compute = MathTextParser._parse_cached.__wrapped__
    instances: dict[str, MathTextParser] = {}

    @functools.lru_cache(size)
    def shared(output_type, s, dpi, prop, antialiased, load_glyph_flags):
        return compute(instances[output_type], s, dpi, prop, antialiased, load_glyph_flags)

    def _parse_cached(self, s, dpi, prop, antialiased, load_glyph_flags):
        instances.setdefault(self._output_type, self)
        return shared(self._output_type, s, dpi, prop, antialiased, load_glyph_flags)

    MathTextParser._parse_cached = _parse_cached
    MathTextParser._mdof_shared = True


_share_mathtext_cache()


@contextlib.contextmanager
def _layout_only_first_draw(fig):
    """Within ``savefig(bbox_inches="tight")``, the first of its two draws only lays out.

    matplotlib's ``print_figure`` draws the whole figure once with no output (every tick, line
    and text), only to run the layout engine before it asks for the tight box, then draws it
    again for real. The tight box needs no draw: ``Figure.get_tightbbox`` asks each artist for
    its extent, which places its ticks, labels and legend itself. So the first draw runs the
    layout engine alone and the second is matplotlib's own; the bytes are the same (checked
    on every figure of the report: ``make report`` before and after), the draw once less.
    """
    def lay_out(renderer):
        del fig.draw  # the next draw (the real one) is the class's
        if fig.axes and fig.get_layout_engine() is not None:
            fig.get_layout_engine().execute(fig)

    fig.draw = lay_out
    try:
        yield
    finally:
        fig.__dict__.pop("draw", None)


def save_svg(fig, path, svg_id: str | None = None) -> Path:
    """Save a figure as SVG, reproducibly (same figure, same bytes), and close it.

    The SVG ids are salted with a fixed ``svg.hashsalt`` and rooted at ``svg_id``
    (default: the file's stem), the date is left out of the metadata and text is
    written as paths (no fonts needed to view it). Returns the path.
    """
    from matplotlib._pylab_helpers import Gcf

    fig = getattr(fig, "figure", fig)  # an Axes stands for its figure
    path = Path(path)
    rc = {"svg.hashsalt": SVG_HASHSALT, "svg.id": svg_id or path.stem, "svg.fonttype": "path"}
    try:
        with matplotlib.rc_context(rc), _layout_only_first_draw(fig):
            fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight", pad_inches=0.05)
    finally:
        for num, manager in list(Gcf.figs.items()):
            if manager.canvas.figure is fig:
                Gcf.destroy(num)
    return path
