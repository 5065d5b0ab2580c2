"""The LaTeX of expressions in figures (mathtext): names of symbols, signs, fractions.

:func:`tex` prints an expression with the model's names, its terms and factors in the pages'
order (:mod:`mdof.writing`) and short fractions folded (``2 L/3``); :func:`display` turns a force so that its magnitude reads
positive; :func:`mathtext` wraps a label in dollars.
"""
from __future__ import annotations

import numpy as np
import sympy as sp
from sympy.printing.latex import LatexPrinter

from ..model import Model
from ..statics import plus_deflection
from ..writing import factor_key, ordered_terms


class _Printer(LatexPrinter):
    """sympy's LaTeX with the terms of a sum and the factors of a product as the pages write them
    (:mod:`mdof.writing`): terms by the coordinates they hold (``x_2 - x_1 - c \\sin\\theta``),
    factors as the number, the parameters in the model's writing order, the coordinates, then
    functions (``\\frac{1}{2} m L \\ddot\\theta``, not sympy's alphabetical ``L m``), so a force
    reads the same in a figure and in its table. Without ``coordinates``, a sum only puts its
    positive terms first (``x_2 - x_1``)."""

    _default_settings = {**LatexPrinter._default_settings, "parameters": (), "coordinates": ()}

    def __init__(self, settings=None):
        super().__init__(settings)
        self._param = {s: i for i, s in enumerate(self._settings["parameters"])}
        self._coord = {s: i for i, s in enumerate(self._settings["coordinates"])}

    def _factor_key(self, f):
        return factor_key(f, self._param, self._coord)

    def _ordered(self, expr):
        """The product ``expr`` (no number in it) in the writing order, or None when sympy's own
        printing is better (negative or symbolic powers: a quotient)."""
        factors = list(sp.Mul.make_args(expr))
        if not self._settings["parameters"] or len(factors) < 2 or any(
                not (f.is_Symbol or f.is_Function or f.is_Add
                     or (f.is_Pow and f.exp.is_Integer and f.exp > 0)) for f in factors):
            return None
        factors.sort(key=self._factor_key)
        return " ".join(rf"\left({self._print(f)}\right)" if f.is_Add else self._print(f) for f in factors)

    def _as_ordered_terms(self, expr, order=None):
        if isinstance(expr, sp.Add) and self._coord:
            return ordered_terms(list(expr.args), self._coord)  # the pages' order (mdof.writing)
        terms = list(super()._as_ordered_terms(expr, order=order))
        if isinstance(expr, sp.Add):
            terms.sort(key=lambda a: bool(a.could_extract_minus_sign()))
        return terms

    def _print_Mul(self, expr):
        c, rest = expr.as_coeff_Mul()
        if c.is_Rational and c.q != 1 and rest != 1:
            sign = "- " if c < 0 else ""
            body = self._print(rest)
            if isinstance(rest, sp.Add):
                body = rf"\left({body}\right)"
            if self._settings.get("fold_short_frac"):
                head = "" if abs(c.p) == 1 else f"{abs(c.p)} "
                return rf"{sign}{head}{body}/{c.q}"
            return rf"{sign}\frac{{{abs(c.p)}}}{{{c.q}}} {body}"
        if c.is_Integer:
            body = self._ordered(rest)
            if body is not None:
                return {1: body, -1: f"- {body}"}.get(int(c), f"{c} {body}" if c > 0 else f"- {-c} {body}")
        return super()._print_Mul(expr)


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
    # The pages' order of coordinates: accelerations, rates, coordinates, then the inputs y(t)
    # (here the symbols standing for them).
    printer = _Printer({"symbol_names": table, "fold_func_brackets": True, "fold_short_frac": fold,
                        "parameters": model.writing_order,
                        "coordinates": [*model.qdd, *model.qd, *model.q, *(inputs[i.expr] for i in model.inputs)]})
    return printer.doprint(expr)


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
    inner = sp.expand(e.measure(model))
    if e.law.preloads and e.preload != 0:
        # A preloaded spring: its static part with it, k (δ_st + δ), drawn as tension (as the
        # page's static balance says, that part holds the weights up).
        return False, plus_deflection(model, e, tex(e.coefficient, model), tex(inner, model))
    negative_ = False
    if inner.could_extract_minus_sign() and not isinstance(inner, sp.Add):
        inner, negative_ = -inner, True
    k = tex(e.coefficient, model)
    body = rf"{k} \left({tex(inner, model)}\right)" if isinstance(inner, sp.Add) else f"{k} {tex(inner, model)}"
    return negative_, body
