"""The look of the figures: colours, ink, font size, and their words in every language.

The words live in the catalogues ``mdof/i18n/<lang>/figures.yaml`` (one key, one text in
each language); :func:`words` reads them. Colours are keyed by the kind of a force
(``spring``, ``weight``, ``reaction`` …) and :data:`LEGEND_KEYS` names the legend entry of
each kind.
"""
from __future__ import annotations

from .. import i18n

#: Colour of each kind of force (and of the element drawn for it).
COLOURS = {"spring": "#1f5fa8", "damper": "#1f5fa8", "applied": "#1e7d45", "moment": "#1e7d45",
           "weight": "#222222", "reaction": "#c0392b", "effective": "#7d3c98"}
#: The word of the legend that stands for each kind of force.
LEGEND_KEYS = {"spring": "springs", "damper": "dampers", "applied": "applied", "moment": "applied",
               "weight": "weight", "reaction": "reactions", "effective": "effective"}
BODY_FACE = "#d9dee5"
ROD_COLOUR = "#56606b"
INK = "#222222"
FONT = 11
#: The smallest type of a figure (legends, notes, tick labels, walls): with the page widths of
#: :mod:`mdof.draw.layout` (``WIDE``, ``NARROW``) it reads at 9 px or more on every screen and
#: at 7 pt or more on A4 (issue 19: 8 and 9 pt type in figures up to 12 in wide came out at 4 to
#: 6 px on a phone and about 6 pt on paper).
SMALL = 10


def words(key: str, lang: str = "es") -> str:
    """A word of the figures in ``lang`` (one of :data:`mdof.i18n.LANGUAGES`).

    A ValueError names the known languages for an unknown one; a KeyError names the
    catalogue for an unknown key.
    """
    return i18n.word("figures", key, i18n.check(lang))
