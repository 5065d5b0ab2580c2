"""The order in which a person writes the terms of a sum and the factors of a product, shared
by the pages' printer (:func:`mdof.report.literate.StudentPrinter`) and the figures'
(:func:`mdof.draw.tex.tex`), so that a force reads the same in a figure and in its table.

* Factors (:func:`factor_key`): unknowns (reactions) first, then the parameters in the model's
  writing order (:attr:`mdof.Model.writing_order`: ``m g L``), then the coordinates, then
  functions (``\\sin\\theta``), then the rest.
* Terms (:func:`ordered_terms`): by the first coordinate each one holds, in the order given
  (accelerations, rates, coordinates, inputs), terms with none last; a short sum that would
  start with a minus starts with its first positive term (``x_2 - x_1 - c \\sin\\theta``).

>>> import sympy as sp
>>> m, L, th = sp.symbols("m L theta")
>>> sorted([sp.sin(th), L, th, m], key=lambda f: factor_key(f, {m: 0, L: 1}, {th: 0}))
[m, L, theta, sin(theta)]
>>> x1, x2, c = sp.symbols("x1 x2 c")
>>> ordered_terms(sp.Add.make_args(x2 - x1 - c * sp.sin(th)), {x1: 0, th: 1, x2: 2})
[x2, -x1, -c*sin(theta)]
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


def term_key(term: sp.Basic, coordinates: Mapping) -> tuple:
    """The sort key of a term of a sum: the places of the coordinates it holds (``coordinates``
    maps each to its place), the first one first; a term with none sorts last."""
    found = sorted(coordinates[s] for s in term.free_symbols | set(term.atoms(sp.Function)) if s in coordinates)
    return (found[0] if found else len(coordinates), tuple(found), sp.default_sort_key(term))


def ordered_terms(terms, coordinates: Mapping) -> list:
    """The terms of a sum in the order a person writes them (see the module's doc)."""
    terms = sorted(terms, key=lambda t: term_key(t, coordinates))
    if len(terms) <= 3 and terms and terms[0].could_extract_minus_sign():
        positive = next((t for t in terms if not t.could_extract_minus_sign()), None)
        if positive is not None:
            terms.remove(positive)
            terms.insert(0, positive)
    return terms
