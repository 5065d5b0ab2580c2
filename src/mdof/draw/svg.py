"""Saving figures as SVG, reproducibly: the same figure gives the same bytes.

The ids are salted with :data:`SVG_HASHSALT` and rooted at a given id, the date is left
out and text is written as paths (no fonts needed to view it). Since the bytes are a function
of the figure, a save can be skipped: with a ``store`` (a folder kept between builds),
:func:`save_svg` keys the figure by its whole state (:func:`figure_key`) and copies the SVG a
previous save of the same state wrote; an edit that changes one plot of a page redraws all
of them but renders only that one again.

The report's build also shares one cache of parsed mathtext between every renderer
(:func:`share_mathtext`, a patch of matplotlib's private ``MathTextParser._parse_cached``):
installed by the build (the first figure a source saves into the builder's store, or the live
preview's replay of the labels, :func:`replay_mathtext`), never by importing this module, and
removed by :func:`unshare_mathtext` (or scoped by :func:`shared_mathtext`). The bytes are the
same with it and without it.

A save itself does less of matplotlib's work twice, each by a patch installed for the span of
its ``savefig`` only and pinned by ``tests/test_patches.py``: the first of the two draws of a
tight box only lays out (:func:`_layout_only_first_draw`), an axis' ticks are placed once while
what they come from is unchanged (:func:`_ticks_once`), the ticks an axis lacks are copies of
the first one matplotlib makes (:func:`_ticks_cloned`), a string of plain text is laid out
from its font once per process (:func:`_glyphs_once`), and a text the tight box laid out is not
laid out again by the drawing (:func:`mdof.draw.text_layout.shared_text_layout`, the build's
cache within a build). The bytes are the same.
"""
from __future__ import annotations

import contextlib
import enum
import functools
import types
from pathlib import Path
from typing import Any

import matplotlib

#: Salt of the SVG ids, so that two saves of one figure give the same bytes.
SVG_HASHSALT = "mdof-figures"

#: Size of the shared cache of parsed mathtext (see :func:`share_mathtext`).
MATHTEXT_CACHE = 4096


def share_mathtext(size: int = MATHTEXT_CACHE) -> bool:
    """One cache of parsed mathtext for every renderer, of ``size`` entries, from now on in this
    process (until :func:`unshare_mathtext`); ``True`` if this call installed it.

    matplotlib caches a parse per ``MathTextParser`` instance (50 entries), and every renderer
    (one per figure and per save) makes its own: each label of a page's figures was parsed anew
    at every measurement and save, in each language, and parsing is most of a save. The parse
    depends only on the output type and the arguments (the fonts and the parser are the class's),
    so one cache keyed by them gives the same results, hence the same bytes.
    """
    from matplotlib.mathtext import MathTextParser

    global _shared, _original
    if _shared is not None:
        return False
    original = MathTextParser.__dict__["_parse_cached"]
    compute = original.__wrapped__  # matplotlib's own parse, under its per-instance lru_cache
    instances: dict[str, MathTextParser] = {}

    @functools.lru_cache(size)
    def shared(output_type, s, dpi, prop, antialiased, load_glyph_flags):
        return compute(instances[output_type], s, dpi, prop, antialiased, load_glyph_flags)

    def _parse_cached(self, s, dpi, prop, antialiased, load_glyph_flags):
        instances.setdefault(self._output_type, self)
        _parsed.setdefault((self._output_type, s, dpi, prop, antialiased, load_glyph_flags), None)
        return shared(self._output_type, s, dpi, prop, antialiased, load_glyph_flags)

    MathTextParser._parse_cached = _parse_cached
    _shared, _original = shared, original
    return True


def unshare_mathtext() -> None:
    """matplotlib's own ``_parse_cached`` again (each renderer its own cache)."""
    from matplotlib.mathtext import MathTextParser

    global _shared, _original
    if _shared is not None:
        MathTextParser._parse_cached = _original
        _shared = _original = None
        _parsed.clear()


@contextlib.contextmanager
def shared_mathtext(size: int = MATHTEXT_CACHE):
    """A block within which every renderer shares one cache of parsed mathtext
    (:func:`share_mathtext`); the patch is removed after it if the block installed it."""
    installed = share_mathtext(size)
    try:
        yield
    finally:
        if installed:
            unshare_mathtext()


_shared = None  # the shared cache (functools.lru_cache), while installed
_original = None  # matplotlib's MathTextParser._parse_cached, while the shared cache replaces it


#: The mathtext this process asked to parse since it started (or since its last replay), in
#: order: the arguments of every call of the shared cache.
_parsed: dict[tuple, None] = {}


def recorded_mathtext() -> str:
    """The mathtext this process parsed, as JSON: the record :func:`replay_mathtext` reads."""
    import json

    calls = [[kind, s, dpi, {k: list(v) if isinstance(v, tuple) else v for k, v in vars(prop).items()},
              antialiased, flags.value] for kind, s, dpi, prop, antialiased, flags in _parsed]
    return json.dumps(calls, ensure_ascii=False)


def replay_mathtext(*paths: Path | str) -> int:
    """Parse again the mathtext recorded in ``paths`` (:func:`recorded_mathtext`), filling the
    shared cache ahead of the figures that need it (installing it, :func:`share_mathtext`): the
    live preview's waiting kernels parse the labels of the sources the last build ran (a fifth
    of a page's figure time). A file that is missing or not such a record is skipped. Returns
    the number of parses.

    The parse of a label depends only on its arguments, which the record holds whole, so a
    replayed entry is the one the figure would have made.
    """
    import json

    from matplotlib.font_manager import FontProperties
    from matplotlib.ft2font import LoadFlags
    from matplotlib.mathtext import MathTextParser

    share_mathtext()
    parsers: dict[str, MathTextParser] = {}
    count = 0
    for path in paths:
        try:
            calls = json.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        for call in calls if isinstance(calls, list) else []:
            try:
                kind, s, dpi, fields, antialiased, flags = call
                prop = FontProperties()
                vars(prop).update({k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()})
                if kind not in parsers:  # the record holds the output type; the constructor takes its name
                    parsers[kind] = MathTextParser({"vector": "path", "raster": "agg"}[kind])
                parser = parsers[kind]
                parser._parse_cached(s, dpi, prop, antialiased, LoadFlags(flags))
                count += 1
            except Exception:  # noqa: BLE001 - a stale or foreign entry: the figure parses it itself
                continue
    _parsed.clear()  # what the process needs is recorded from here on, not what was replayed
    return count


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


#: The names matplotlib's ``Axis._update_ticks`` reads: what :func:`_ticks_once` keys its result
#: by covers them (``tests/test_patches.py`` fails when a pinned matplotlib reads others).
TICK_READS = ('AssertionError', 'NullLocator', '_interval_contains_close', '_major_tick_kw',
              '_minor_tick_kw', '_tick_group_visible', 'append', 'axes', 'format_ticks', 'formatter',
              'get_loc', 'get_major_locator', 'get_major_ticks', 'get_majorticklocs', 'get_minor_locator',
              'get_minor_ticks', 'get_minorticklocs', 'get_transform', 'get_view_interval', 'hasattr',
              'isinstance', 'label1', 'label2', 'len', 'major', 'minor', 'mpl', 'mtransforms', 'name',
              'rcParams', 'set_text', 'transform', 'update_position', 'zip')


def _tick_state(axis) -> tuple:
    """What the ticks of ``axis`` are computed from, within one save: the view interval and the
    smallest positive datum (the locators' and formatters' inputs), the room for ticks (an
    ``auto`` locator's count), the locators, formatters and scale in use, and the dpi."""
    return (tuple(float(v) for v in axis.get_view_interval()), float(axis.get_minpos()), axis.get_tick_space(),
            id(axis.major.locator), id(axis.major.formatter), id(axis.minor.locator), id(axis.minor.formatter),
            id(axis._scale), axis.get_figure(root=True).dpi)


@contextlib.contextmanager
def _ticks_once():
    """Within (one ``savefig``), an axis' ticks are placed and labelled once while what they are
    computed from is unchanged (:func:`_tick_state`).

    matplotlib's ``Axis._update_ticks`` runs the locators and the formatters, makes any missing
    tick and moves and labels every one, each time anything asks for the ticks: the tight box
    asks for each axis' ticks, its spines' and its twin's (to place the axis label), the
    drawing asks again, five or six times per axis and save. Its result depends only on the
    state the key holds, and it leaves the ticks as it found them when called again with that
    state (it sets the same places and words), so the list of the last call is returned while
    the key is the same: the same ticks, the same bytes. Only the last state of each axis is
    kept, so a hit always finds the ticks in the state it computed. A patch of matplotlib's
    private ``Axis._update_ticks`` for the span of the block (a save), never installed otherwise.
    A formatter that another axis ran since (one shared by two axes) is run again.
    """
    from matplotlib.axis import Axis

    original = vars(Axis)["_update_ticks"]
    last: dict[int, tuple] = {}
    # The axis whose ticks each formatter wrote last: a formatter keeps what it computed (the
    # offset, the order of magnitude), so one shared by two axes must be run again for the other.
    wrote: dict[int, Axis] = {}

    def _update_ticks(self):
        try:
            state = _tick_state(self)
        except Exception:  # noqa: BLE001 - an axis of another kind: matplotlib's own, every time
            return original(self)
        seen = last.get(id(self))
        if (seen is not None and seen[0] is self and seen[1] == state
                and wrote.get(id(self.major.formatter)) is self and wrote.get(id(self.minor.formatter)) is self):
            return list(seen[2])
        ticks = original(self)
        last[id(self)] = (self, state, list(ticks))
        wrote[id(self.major.formatter)] = wrote[id(self.minor.formatter)] = self
        return ticks

    Axis._update_ticks = _update_ticks
    try:
        yield
    finally:
        Axis._update_ticks = original


#: What a tick (and each of its lines and labels) may hold for :func:`_ticks_cloned` to copy it:
#: kinds shared as they are (matplotlib shares or replaces them, never changes one in place), and
#: kinds given a copy of their own. A tick holding anything else is made by matplotlib.
TICK_SHARED = (str, int, float, bool, type(None), tuple, enum.Enum, types.FunctionType)


def _shallow(obj):
    """A new object of the same class with the same attributes (what ``copy.copy`` makes of an
    object without a copy method of its own, without the trip through ``__reduce_ex__``)."""
    new = object.__new__(type(obj))
    new.__dict__.update(vars(obj))
    return new


def _tick_copier():
    """How each kind a tick's parts hold is copied (see :data:`TICK_SHARED`): a function of the
    type, from the kinds copied (their own copy) and those shared by reference (besides
    :data:`TICK_SHARED`, the axes, figures and transforms a tick points to: every tick of an axis
    points to the same ones); ``None`` for a kind the copy does not know."""
    import numpy as np
    from matplotlib.axes import Axes
    from matplotlib.cbook import CallbackRegistry
    from matplotlib.figure import FigureBase
    from matplotlib.font_manager import FontProperties
    from matplotlib.markers import MarkerStyle
    from matplotlib.path import Path as MplPath
    from matplotlib.transforms import TransformNode

    def callbacks(registry):
        if registry.callbacks or registry._signals is None:  # something listens to the tick
            raise LookupError("callbacks")
        return CallbackRegistry(signals=list(registry._signals))

    copiers = {list: list, dict: dict, np.ndarray: np.ndarray.copy, FontProperties: FontProperties.copy,
               MarkerStyle: _shallow, MplPath: _shallow, CallbackRegistry: callbacks}
    shared = (*TICK_SHARED, np.generic, TransformNode, FigureBase, Axes)
    known: dict[type, Any] = {}

    def copier(kind):
        if kind not in known:
            known[kind] = (lambda value: value) if issubclass(kind, shared) else copiers.get(kind)
        return known[kind]

    return copier


def _clone_artist(artist, copier, parts=()):
    """A copy of ``artist`` whose state is its state (see :func:`_ticks_cloned`); ``parts`` are the
    names of artists it holds, copied the same way. ``LookupError`` if it holds an unknown kind."""
    clone = object.__new__(type(artist))
    state = {}
    for name, value in vars(artist).items():
        if name in parts:
            state[name] = _clone_artist(value, copier)
        else:
            copy = copier(type(value))
            if copy is None:
                raise LookupError(name)
            state[name] = copy(value)
    clone.__dict__.update(state)
    return clone


#: The artists a matplotlib ``Tick`` holds, each copied by :func:`_ticks_cloned`.
TICK_PARTS = ("tick1line", "tick2line", "gridline", "label1", "label2")


@contextlib.contextmanager
def _ticks_cloned(counts: dict | None = None):
    """Within (one ``savefig``), the ticks an axis lacks are made as copies of the first one
    matplotlib makes, not each constructed anew.

    ``Axis.get_major_ticks`` and ``get_minor_ticks`` make each missing tick the same way: a new
    ``Tick`` of the axis' tick parameters at 0 (two lines with markers, a grid line and two
    texts, each set from the rcParams), with the properties of the axis' first tick copied onto it
    (a deep copy of each marker); only then is it moved and labelled. Every tick one call makes is
    therefore the same as the one before, and the log axis of a frequency response makes some 70
    per save, half of its tight box's time. So the first is matplotlib's, and the others are
    copies of it made before it is moved: each with its own copy of what matplotlib changes in
    place or gives each tick its own (lists, arrays, paths, fonts, markers, its registry of
    callbacks) and the same axes, figure and transforms. A tick holding any other kind of thing
    is left to matplotlib; ``counts`` (``{"made": ..., "copied": ...}``) tallies both. The same
    ticks, the same bytes. A patch of matplotlib's ``Axis.get_major_ticks`` and
    ``get_minor_ticks`` for the span of the block (a save), never installed otherwise.
    """
    from matplotlib.axis import Axis

    copier = _tick_copier()
    counts = {"made": 0, "copied": 0} if counts is None else counts
    originals = {name: vars(Axis)[name] for name in ("get_major_ticks", "get_minor_ticks")}

    def patched(name, ticks, locs):
        original = originals[name]

        def get_ticks(self, numticks=None):
            if numticks is None:
                numticks = len(getattr(self, locs)())
            have = getattr(self, ticks)  # the list matplotlib keeps (made with its first tick)
            if numticks - len(have) > 1:
                original(self, len(have) + 1)  # the first missing tick, matplotlib's
                counts["made"] += 1
                have = getattr(self, ticks)
                first = have[-1]
                try:
                    copies = [_clone_artist(first, copier, TICK_PARTS) for _ in range(numticks - len(have))]
                except LookupError:
                    copies = []  # something unknown in it: matplotlib makes every tick
                have.extend(copies)
                counts["copied"] += len(copies)
            return original(self, numticks)

        return get_ticks

    Axis.get_major_ticks = patched("get_major_ticks", "majorTicks", "get_majorticklocs")
    Axis.get_minor_ticks = patched("get_minor_ticks", "minorTicks", "get_minorticklocs")
    try:
        yield counts
    finally:
        for name, original in originals.items():
            setattr(Axis, name, original)


#: How many laid-out strings :func:`_glyphs_once` keeps (the oldest half is dropped beyond it).
GLYPH_CACHE = 4096

#: The laid-out strings of the saves so far: (font, scale, dpi, text, features, language) ->
#: the glyphs' ids and places, and each glyph's outline (see :func:`_glyphs_once`).
_glyph_layouts: dict[tuple, tuple] = {}


@contextlib.contextmanager
def _glyphs_once():
    """Within (one ``savefig``), a string of plain text written as paths is laid out from the
    font once per process, not at every save that writes it.

    The SVG renderer writes a text as its glyphs' outlines (``svg.fonttype: path``): matplotlib's
    ``TextToPath.get_glyphs_with_font`` lays the string out with the font (``ft2font``'s shaping)
    and loads each glyph's outline, for every tick label, axis label and legend entry of every
    save, though the result depends only on the font (a file at a fixed size: the class' scale
    and dpi, unhinted), the string, its features and its language. The layout is kept by those;
    a later save writes the same glyphs, at the same places, with the same outlines, and the
    renderer's map of the glyphs it already defined is filled as matplotlib's would be (the new
    ones, in the order first met): the same bytes. A patch of matplotlib's private-by-use
    ``TextToPath.get_glyphs_with_font`` for the span of the block (a save), never installed
    otherwise; mathtext and TeX take other paths.
    """
    from collections import OrderedDict

    from matplotlib.textpath import TextToPath

    original = vars(TextToPath)["get_glyphs_with_font"]

    def get_glyphs_with_font(self, font, s, glyph_map=None, return_new_glyphs_only=False, *,
                             features=None, language=None):
        key = (font, self.FONT_SCALE, self.DPI, s, features, language)
        laid = _glyph_layouts.get(key)
        if laid is None:
            glyphs, outlines, rects = original(self, font, s, glyph_map=OrderedDict(),
                                               return_new_glyphs_only=True, features=features,
                                               language=language)
            laid = _glyph_layouts[key] = (tuple(glyphs), dict(outlines), rects)
            if len(_glyph_layouts) > GLYPH_CACHE:
                for old in list(_glyph_layouts)[:GLYPH_CACHE // 2]:
                    del _glyph_layouts[old]
        glyphs, outlines, rects = laid
        if glyph_map is None:
            glyph_map = OrderedDict()
        new = OrderedDict() if return_new_glyphs_only else glyph_map
        for glyph, _x, _y, _size in glyphs:
            if glyph not in glyph_map:
                new[glyph] = outlines[glyph]
        return list(glyphs), new, list(rects)

    TextToPath.get_glyphs_with_font = get_glyphs_with_font
    try:
        yield
    finally:
        TextToPath.get_glyphs_with_font = original


def _canonical_transform(obj):
    # A transform's state keys its parents by id(): memory addresses, different in every
    # process. Their order (that of construction) is what stays.
    state = obj.__getstate__()
    state["_parents"] = list(state.get("_parents", {}).values())
    return object.__new__, (type(obj),), state


def canonical_transforms() -> dict:
    """Entries of a pickler's ``dispatch_table`` that write every kind of matplotlib transform by
    its canonical state (:func:`_canonical_transform`), so that the same figure pickles to the same
    bytes in every process (:func:`figure_key`, :mod:`mdof.report.figure_inputs`). By type, in
    the pickler's own table (looked up in C): a hook asked about every object of a figure (some
    2 500) took a fifth of the key's time; the stream is the same."""
    from matplotlib.transforms import TransformNode

    kinds, found = [TransformNode], {TransformNode}
    for kind in kinds:
        for sub in kind.__subclasses__():
            if sub not in found:
                found.add(sub)
                kinds.append(sub)
    return {kind: _canonical_transform for kind in kinds}


#: Version of :func:`figure_key`'s recipe: raise it when what a key covers changes.
KEY_VERSION = 1


def figure_key(fig, svg_id: str, context: str = "") -> str | None:
    """A digest of everything an SVG save of ``fig`` reads, or ``None`` if it cannot be taken.

    The figure's whole state (matplotlib pickles a figure: every artist, its data, properties,
    transforms and fonts), the rcParams in force, matplotlib's version, the fonts it can
    choose from, the SVG id and ``context`` (the builder passes the digest of the engine and
    the pinned requirements, so a change of this module or of a dependency keys every figure
    anew). Two figures with the
    same key give the same bytes. Pickling takes a few milliseconds; a figure holding
    something that cannot be pickled (a lambda as callback) has no key and is always saved.

    >>> from matplotlib.figure import Figure
    >>> def drawn(y):
    ...     fig = Figure(); fig.add_subplot().plot([0, 1], [0, y]); return fig
    >>> figure_key(drawn(1), "a") == figure_key(drawn(1), "a")
    True
    >>> figure_key(drawn(1), "a") == figure_key(drawn(2), "a")
    False
    """
    import copyreg
    import hashlib
    import io
    import pickle

    buffer = io.BytesIO()
    pickler = pickle.Pickler(buffer, protocol=5)
    pickler.dispatch_table = {**copyreg.dispatch_table, **canonical_transforms()}
    try:
        pickler.dump(fig)
    except Exception:  # noqa: BLE001 - anything unpicklable: no key, the figure is saved
        return None
    digest = hashlib.sha256(f"mdof-svg {KEY_VERSION}\n{matplotlib.__version__}\n{svg_id}\n{context}\n"
                            f"{_fonts()}\n".encode())
    digest.update(repr(sorted(matplotlib.rcParams.items())).encode())
    digest.update(buffer.getvalue())
    return digest.hexdigest()[:32]


@functools.lru_cache(maxsize=1)
def _fonts() -> str:
    """A digest of the fonts matplotlib can choose from (a font installed later may be chosen
    before the bundled DejaVu, and text is saved as its outlines)."""
    import hashlib

    from matplotlib.font_manager import fontManager

    names = sorted(f"{f.fname}|{f.name}|{f.style}|{f.weight}" for f in [*fontManager.ttflist, *fontManager.afmlist])
    return hashlib.sha256("\n".join(names).encode()).hexdigest()


def save_svg(fig, path, svg_id: str | None = None, store=None, context: str = "") -> Path:
    """Save a figure as SVG, reproducibly (same figure, same bytes), and close it.

    The SVG ids are salted with a fixed ``svg.hashsalt`` and rooted at ``svg_id``
    (default: the file's stem), the date is left out of the metadata and text is
    written as paths (no fonts needed to view it). With ``store`` (files kept between
    builds, :class:`mdof.report.cache.Store`: ``find(name, key)`` and ``keep(name, key,
    data)``), a figure whose state was saved before (the same :func:`figure_key`, with
    ``context``) is copied from there instead of rendered again. Returns the path.
    """
    from matplotlib._pylab_helpers import Gcf

    fig = getattr(fig, "figure", fig)  # an Axes stands for its figure
    path = Path(path)
    svg_id = svg_id or path.stem
    rc = {"svg.hashsalt": SVG_HASHSALT, "svg.id": svg_id, "svg.fonttype": "path"}
    try:
        key = figure_key(fig, svg_id, context) if store is not None else None
        saved = store.find(svg_id, key) if key is not None else None
        if saved is not None:
            path.write_bytes(saved.read_bytes())
            return path
        from .text_layout import shared_text_layout
        with matplotlib.rc_context(rc), _layout_only_first_draw(fig), _ticks_once(), _ticks_cloned(), \
                _glyphs_once(), shared_text_layout():
            fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight", pad_inches=0.05)
        if key is not None:
            store.keep(svg_id, key, path.read_bytes())
    finally:
        for num, manager in list(Gcf.figs.items()):
            if manager.canvas.figure is fig:
                Gcf.destroy(num)
    return path


def width_of(path) -> float:
    """The width of a saved SVG figure, in inches (its viewBox is in points)."""
    import re

    head = Path(path).read_bytes()[:2000].decode("utf-8", "replace")
    box = re.search(r'viewBox="[-0-9.e]+ [-0-9.e]+ ([0-9.e]+) ', head)
    return float(box.group(1)) / 72 if box else 0.0
