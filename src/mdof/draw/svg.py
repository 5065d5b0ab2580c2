"""Saving figures as SVG, reproducibly: the same figure gives the same bytes.

The ids are salted with :data:`SVG_HASHSALT` and rooted at a given id, the date is left
out and text is written as paths (no fonts needed to view it).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

#: Salt of the SVG ids, so that two saves of one figure give the same bytes.
SVG_HASHSALT = "mdof-figures"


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
        with matplotlib.rc_context(rc):
            fig.savefig(path, format="svg", metadata={"Date": None}, bbox_inches="tight", pad_inches=0.05)
    finally:
        for num, manager in list(Gcf.figs.items()):
            if manager.canvas.figure is fig:
                Gcf.destroy(num)
    return path
