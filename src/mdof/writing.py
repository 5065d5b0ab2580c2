"""The order in which a person writes the factors of a product, shared by the pages' printer
(:func:`mdof.report.literate.StudentPrinter`) and the figures' (:func:`mdof.draw.tex.tex`), so
that a force reads the same in a figure and in its table: unknowns (reactions) first, then the
parameters in the model's writing order (:attr:`mdof.Model.writing_order`: ``m g L``), then
the coordinates, then functions (``\\sin\\theta``), then the rest.

>>> import sympy as sp
>>> m, L, th = sp.symbols("m L theta")
>>> sorted([sp.sin(th), L, th, m], key=lambda f: factor_key(f, {m: 0, L: 1}, {th: 0}))
[m, L, theta, sin(theta)]
"""
from __future__ import annotations

from collections.abc import Mapping

import sympy as sp


def factor_key(f: sp.Basic, parameters: Mapping, coordinates: Mapping) -> tuple:
    """The sort key of the factor ``f`` (a power sorts as its base); ``parameters`` and
    ``coordinates`` map each symbol to its place in its order."""
    base = f.base if f.is_Pow else f
    if base in coordinates:
        return (2, coordinates[base], "")
    if base in parameters:
        return (1, parameters[base], "")
    if base.is_Symbol:
        return (0, 0, str(base))
    if base.is_Function:
        return (3, 0, sp.srepr(base))
    return (4, 0, sp.srepr(base))
