"""The LaTeX of expressions in figures (mathtext): names of symbols, signs, fractions.

:func:`tex` prints an expression with the model's names through the pages' printer
(:class:`mdof.writing.Printer`: the same order of terms and factors), each input y(t) named so,
short fractions folded when asked (``2 L/3``) and a thin space before a function, as a
typesetter sets it (``a\\,\\sin\\theta``: mathtext, unlike TeX, puts none, and ``a sinθ``
reads like arcsin); :func:`display` turns a force so that its magnitude reads positive;
:func:`mathtext` wraps a label in dollars.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from .. import writing
from ..model import Model
from ..statics import plus_deflection


def names(model: Model) -> tuple[dict, dict]:
    """The LaTeX names of every symbol (the model's own table, :attr:`Model.symbol_names`,
    the one the pages print with too), and the substitution of each input y(t) by a symbol
    named ``y(t)``."""
    out = dict(model.symbol_names)
    inputs = {}
    for i in model.inputs:
        s = sp.Symbol(f"_input_{i.name}")
        inputs[i.expr] = s
        out[s] = f"{i.latex}(t)"
    return out, inputs


def tex(expr, model: Model, fold: bool = False) -> str:
    """The LaTeX of an expression with the model's names (no dollars)."""
    table, inputs = names(model)
    expr = sp.sympify(expr).xreplace(inputs)
    # The pages' settings (mdof.writing), with the symbols standing for the inputs y(t).
    return writing.Printer(writing.settings(model, inputs=[inputs[i.expr] for i in model.inputs],
                                            symbol_names=table, fold_short_frac=fold,
                                            thin_space=True)).doprint(expr)


def name(symbol: str, model: Model) -> str:
    """The LaTeX name of a symbol called ``symbol`` (the name itself when the model has none)."""
    return names(model)[0].get(sp.Symbol(symbol), symbol)


def mathtext(s: str) -> str:
    """A label as mathtext: ``s`` between dollars (unless it already is)."""
    s = str(s).strip()
    return s if (s.startswith("$") and s.endswith("$") and len(s) > 1) else f"${s}$"


def negative(expr: sp.Expr) -> bool:
    """Every term of the expanded expression carries a minus sign."""
    terms = sp.Add.make_args(sp.expand(expr))
    return expr != 0 and all(bool(a.could_extract_minus_sign()) for a in terms)


def display(magnitude: sp.Expr, direction: np.ndarray) -> tuple[sp.Expr, np.ndarray]:
    """A force as drawn: a magnitude that reads positive (``k x_3`` rather than ``-k x_3``)
    with its arrow turned accordingly, common factors taken out (``2 k (x_2 - x_1)``)."""
    e = sp.expand(magnitude)
    d = np.asarray(direction, dtype=float)
    if negative(e):
        e, d = -e, -d
    return sp.factor_terms(e), d


def element_term(force, model: Model) -> tuple[bool, str]:
    """The force of a spring or damper as the procedure writes it: its coefficient times its
    elongation (or rate of elongation), ``2 k (x_2 - x_1)``, for the force drawn as tension
    (pulling each end towards the other, ``force.direction``). Returns (negative?, LaTeX of
    the rest): a single negative term shows its minus sign (``-k x_3``: a compression, with
    the arrow unchanged), as the tables of the report write it; a sum keeps its signs inside
    the parentheses. A couple of a twist reads the same, ``k_t (φ_2 - φ_1)``, for the couple
    drawn in the sense that resists the twist. ``None`` when the force is not an element's."""
    e = force.element
    if e is None:
        return None
    if e.law.preloads and e.preload != 0:
        # A preloaded spring: its static part with it, k (δ_st + δ), drawn as tension (as the
        # page's static balance says, that part holds the weights up).
        return False, plus_deflection(model, e, tex(e.coefficient, model), tex(sp.expand(e.measure(model)), model))
    return writing.element_term(e, model, print_=lambda x: tex(x, model))
