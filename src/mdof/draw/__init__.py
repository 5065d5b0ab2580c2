"""Figures: the system's schematic, its free-body diagrams and response plots.

Everything is drawn from the model and the free-body route, nothing is written for one
system: the same code draws every model file. Computing and plotting are kept apart,
in the style of the vibration toolbox: each ``plot_*(…, ax=None, lang="es")`` draws on
the given axes (or on a new :class:`matplotlib.figure.Figure`, never pyplot's state)
and returns the axes it drew on; response plots take numbers (arrays) computed
elsewhere. Words come from the catalogues ``mdof/i18n/<lang>/figures.yaml``
(:func:`words`); symbols come from the model's LaTeX names (mathtext).

* :func:`plot_schematic` — the system at equilibrium: walls and floors (hatched), blocks,
  rods and their pins, springs, dampers (on a line, or torsional across a twist: each path
  drawn by :mod:`mdof.draw.paths`), applied loads, moving supports, dimensions of the rods and
  the positive sense of every coordinate.
* :func:`plot_free_body` / :func:`plot_free_bodies` — one body apart (or every body side
  by side), with exactly the forces of ``FreeBodyMethod.forces[body]``: each arrow is
  tagged ``gid = "force:<source>"`` so a drawn force the equations did not use cannot
  exist. For a rigid body the effective forces (m a_G and I_G α) are drawn beside it,
  after an "=". Every arrow points the way its force acts and carries a positive size: a
  spring or damper force is drawn as tension labelled k times the elongation
  (:func:`~mdof.draw.tex.element_term`), turned to push when the elongation is one term with a
  minus (``k x_3`` pushing, not ``-k x_3`` pulling); the legend, and
  :func:`free_body_caption`, name only what the diagrams hold.
* :func:`plot_modes`, :func:`plot_response`, :func:`plot_frequency_response` — mode
  shapes, time responses (several computations overlaid) and frequency responses; every
  axis with its quantity and SI unit (:func:`coordinate_units`: rad for a coordinate some
  body's angle depends on, m otherwise), translations and rotations on two y axes.
* :func:`plot_transmissibility` — |X/Y| of a moving base against the frequency ratio ω/ω₁.
* :func:`plot_linearity_error` — the error of the linear model against the amplitude.
* :func:`save_svg` — a reproducible SVG (same figure, same bytes).
* :func:`one_layout` — a block within which a figure drawn again (in another language) reuses
  the label layout measured the first time, when nothing it depends on changed.
* :func:`page_width` / :func:`narrow_page` — how wide a figure may be (inches), and a block
  within which figures are drawn for a phone (``mdof.report.literate.figure`` draws each wide
  figure once more there).
* :func:`paused_collector` — a block in which Python's cyclic garbage collector waits (a
  figure's many small objects would start full collections of a kernel's whole heap).

One module per concern:

* :mod:`~mdof.draw.style` — colours, fonts and the words of the figures;
* :mod:`~mdof.draw.tex` — the LaTeX of expressions in figures;
* :mod:`~mdof.draw.frame` — the model in numbers (parameter values, positions);
* :mod:`~mdof.draw.geometry` — plane geometry on numbers;
* :mod:`~mdof.draw.shapes` — bodies as shapes (:class:`~mdof.draw.shapes.Shape` and its
  subclasses ``Block``, ``Bar``, ``Disk``, ``Bob``, ``Polygon``);
* :mod:`~mdof.draw.labels` — placing labels so that they overlap nothing;
* :mod:`~mdof.draw.canvas` — the drawing primitives (line, arrow, arc, spring, damper,
  hatch, pin);
* :mod:`~mdof.draw.layout` — limits, figure size, room for the labels;
* :mod:`~mdof.draw.sketches` — how each kind of joint, element and load is drawn (one
  registered function per kind: the engine holds no drawing);
* :mod:`~mdof.draw.schematic`, :mod:`~mdof.draw.free_body`, :mod:`~mdof.draw.plots`,
  :mod:`~mdof.draw.svg` — the figures themselves and their saving;
* :mod:`~mdof.draw.text_layout` — one cache of laid-out text for the saves of a figure in a
  build (a scoped patch of matplotlib, the same bytes).

Drawing hints come from the model file's ``drawing:`` section::

    drawing:
      values: {L: 3}          # numbers for symbolic lengths (default: every parameter = 1)
      displaced: {theta: 0.3} # the generic configuration of the free-body diagrams (rad)
      block_scale: 0.8        # size of the blocks (default: shrunk to leave room for springs)

Example::

    >>> from mdof.model import load_model
    >>> from mdof.fbd import FreeBodyMethod
    >>> from mdof import draw
    >>> import tempfile, pathlib
    >>> model = load_model("derivations/systems/sistema_2.yaml")
    >>> ax = draw.plot_schematic(model, lang="en")
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "schematic.en.svg"
    >>> draw.save_svg(ax.figure, out).read_bytes()[:5]
    b'<?xml'
    >>> fig = draw.plot_free_bodies(FreeBodyMethod(model), lang="es")
    >>> len(fig.axes)                       # the rod and the two blocks
    3
    >>> draw.coordinate_units(model)        # θ turns the rod; x1, x2 translate
    ['rad', 'm', 'm']
    >>> import matplotlib.pyplot as plt; plt.close("all")
"""
from __future__ import annotations

from ..collector import paused_collector
from .frame import coordinate_units
from .layout import narrow_page, one_layout, page_width
from .free_body import free_body_caption, free_body_groups, plot_free_bodies, plot_free_body
from .plots import plot_frequency_response, plot_linearity_error, plot_modes, plot_response, plot_transmissibility
from .schematic import plot_schematic
from .style import words
from .svg import SVG_HASHSALT, save_svg

__all__ = ["plot_schematic", "plot_free_body", "plot_free_bodies", "plot_modes", "plot_response",
           "plot_frequency_response", "plot_linearity_error", "plot_transmissibility", "save_svg", "words", "SVG_HASHSALT",
           "coordinate_units", "free_body_caption", "free_body_groups", "one_layout", "paused_collector", "page_width", "narrow_page"]
