"""How a person writes the mathematics of the report, the one printer of pages and figures: the
order of the terms of a sum and of the factors of a product, the LaTeX printer that writes them
so (:class:`Printer`, with the settings a model gives it, :func:`settings`), the groups the
parameters fall in (:func:`parameter_groups`: masses, inertias, damping, stiffness, gravity,
lengths, each with its unit), and a spring's or damper's term as coefficient times elongation
(:func:`element_term`), and the name of each body's mass centre (:func:`centre_names`). The pages (:mod:`mdof.report.narration`, :func:`latex`) and the figures
(:func:`mdof.draw.tex.tex`) print through it, so that a force reads the same in a figure and in
its table.

* Factors (:func:`factor_key`): unknowns (reactions) first, then the parameters in the model's
  writing order (:func:`writing_order`, :attr:`mdof.Model.writing_order`: ``m g L``), then the
  coordinates, then functions (``\\sin\\theta``), then the rest.
* Terms (:func:`ordered_terms`): by the first coordinate each one holds, in the order given
  (accelerations, rates, coordinates, inputs), terms with none last; a short sum that would
  start with a minus starts with its first positive term (``x_2 - x_1 - c \\sin\\theta``).

>>> m, L, th = sp.symbols("m L theta")
>>> sorted([sp.sin(th), L, th, m], key=lambda f: factor_key(f, {m: 0, L: 1}, {th: 0}))
[m, L, theta, sin(theta)]
>>> x1, x2, c = sp.symbols("x1 x2 c")
>>> ordered_terms(sp.Add.make_args(x2 - x1 - c * sp.sin(th)), {x1: 0, th: 1, x2: 2})
[x2, -x1, -c*sin(theta)]
>>> Printer({"parameters": [m, L], "coordinates": [th]}).doprint(L * m * th / 2)
'\\\\frac{1}{2} m L \\\\theta'
"""
from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.latex import LatexPrinter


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


# -- the parameters ---------------------------------------------------------------------------

#: The roles a parameter plays, in the order a product writes them (``m c k g L``).
ROLES = ("mass", "inertia", "damping", "stiffness", "gravity", "length")


def _free(exprs) -> set:
    out: set = set()
    for e in exprs:
        out |= getattr(sp.sympify(e), "free_symbols", set())
    return out


def parameter_groups(model) -> list[tuple[str, set, str]]:
    """The groups the parameters of ``model`` fall in, each ``(role, symbols, SI unit)``, in the
    order of :data:`ROLES`: the bodies' masses (kg) and inertias (kg·m²), each damper's and each
    spring's coefficient (its law's unit on its path: N·s/m, N·m·s/rad, N/m, N·m/rad; the
    dampers' first), gravity (m/s²), the lengths of the geometry (m). A parameter belongs to
    the first group that holds it; the writing order and the units table both read these."""
    m = model
    groups = [("mass", _free(b.mass for b in m.bodies), "kg"),
              ("inertia", {b.inertia for b in m.bodies if getattr(b.inertia, "is_Symbol", False)}, "kg·m²")]
    for role, matrix in (("damping", "C"), ("stiffness", "K")):
        groups += [(role, _free([e.coefficient]), e.law.unit(e.path)) for e in m.elements if e.law.matrix == matrix]
    groups.append(("gravity", m.gravity.free_symbols if m.gravity is not None else set(), "m/s²"))
    lengths = _free([b.position for b in m.bodies] + [p.local for p in m.points.values()])
    lengths |= _free(v for b in m.bodies for v in (b.shape or {}).values() if isinstance(v, (sp.Basic, int, float)))
    groups.append(("length", lengths, "m"))
    return groups


def role(symbol: sp.Symbol, groups) -> tuple[str | None, str | None]:
    """The role and the unit of ``symbol`` among ``groups`` (:func:`parameter_groups`): the first
    group that holds it, or ``(None, None)``."""
    return next(((r, unit) for r, group, unit in groups if symbol in group), (None, None))


def writing_order(model) -> list[sp.Symbol]:
    """The parameters in the order a person writes them in a product: by role (:data:`ROLES`:
    masses, inertias, damping, stiffness, gravity; lengths and the rest last), each role in the
    file's order (``m g L``, ``\\frac{1}{2} m L``)."""
    groups = parameter_groups(model)
    symbols = [p.symbol for p in model.parameters]
    rest = ROLES.index("length")
    rank = {s: min(ROLES.index(role(s, groups)[0] or "length"), rest) for s in symbols}
    return sorted(symbols, key=lambda s: (rank[s], symbols.index(s)))


# -- the printer ------------------------------------------------------------------------------

def centre_names(model) -> dict[str, str]:
    """The name each body's mass centre is written with, the same in the sketch, the free-body
    diagrams, the kinematics and the balances: G, and with two or more rigid bodies G₁, G₂, …
    for those, numbered in the order of the bodies (example 7.3's bars AB and BC: ``G_{1}``,
    ``G_{2}``), as a student names the centres of a chain of bars. A particle keeps G: its
    diagram marks no centre, and its balances, under its own heading, use only its a_G."""
    rigid = [b.name for b in model.bodies if b.kind == "rigid"]
    numbered = {name: f"G_{{{k + 1}}}" for k, name in enumerate(rigid)} if len(rigid) > 1 else {}
    return {b.name: numbered.get(b.name, "G") for b in model.bodies}


def settings(model, inputs: list | None = None, **more) -> dict:
    """The printer's settings for ``model``: its names (:attr:`mdof.Model.symbol_names`), its
    parameters in the writing order, its coordinates in the order terms are written
    (accelerations, rates, coordinates, then the inputs, or the symbols ``inputs`` that stand for
    them), ``sin θ`` without brackets; ``more`` are further settings (``fold_short_frac``)."""
    m = model
    return {"symbol_names": m.symbol_names, "parameters": m.writing_order, "fold_func_brackets": True,
            "coordinates": [*m.qdd, *m.qd, *m.q, *(inputs if inputs is not None else [i.expr for i in m.inputs])],
            **more}


class Printer(LatexPrinter):
    """SymPy's LaTeX printer with the terms and factors in the order a person writes them.

    * A sum lists its terms by the first coordinate each one holds, in the order of the
      setting ``coordinates`` (give accelerations, then rates, then coordinates, then
      inputs: inertia, damping, stiffness, then the rest); terms with none come last. A short
      sum that would start with a minus starts with its first positive term (``x_2 - x_1``).
    * A product puts the number first, then the parameters in the order of ``parameters``
      (masses, damping, stiffness, gravity, lengths: ``m g L``), then coordinates, then
      functions (``\\frac{3}{2} m g L \\sin\\theta``); unknown symbols (reactions) go before
      the parameters. With ``fold_short_frac`` (a figure's label) a fraction of a product is
      written on the line: ``2 L/3``.
    * With ``thin_space`` (a figure's label) a factor and a function are set apart by TeX's thin
      space, ``a\\,\\sin\\theta``: TeX puts it by itself between an ordinary atom and an
      operator, mathtext does not, and ``a sinθ`` reads like arcsin.

    Without ``coordinates`` and ``parameters`` it prints as SymPy does.
    """

    _default_settings = {**LatexPrinter._default_settings, "coordinates": (), "parameters": (),
                         "thin_space": False}

    def __init__(self, settings=None):
        super().__init__(settings)
        self._coord = {s: i for i, s in enumerate(self._settings["coordinates"])}
        self._param = {s: i for i, s in enumerate(self._settings["parameters"])}

    # -- sums
    def _as_ordered_terms(self, expr, order=None):
        if not self._coord and not self._param:
            return super()._as_ordered_terms(expr, order=order)
        return ordered_terms(list(expr.args) if expr.is_Add else [expr], self._coord)

    def _print_Function(self, expr, exp=None):
        # sin θ may drop its brackets (fold_func_brackets); an input F(t) never does.
        if isinstance(expr, AppliedUndef) and self._settings.get("fold_func_brackets"):
            self._settings["fold_func_brackets"] = False
            try:
                return super()._print_Function(expr, exp)
            finally:
                self._settings["fold_func_brackets"] = True
        return super()._print_Function(expr, exp)

    def _print_Symbol(self, expr, style="plain"):
        text = super()._print_Symbol(expr, style=style)
        # The engine names a rate \\dot{x_1}; written \\dot{x}_{1}, its square sits right.
        return re.sub(r"^\\(d?dot)\{(\\?[A-Za-z]+)_(\{?[0-9A-Za-z]+\}?)\}$", r"\\\1{\2}_{\3}", text)

    # -- products
    def _factor_key(self, f):
        return factor_key(f, self._param, self._coord)

    def _gap(self, f) -> str:
        """The space written before the factor ``f`` of a product."""
        if self._settings["thin_space"]:
            base = f.base if f.is_Pow else f
            if base.is_Function and not isinstance(base, AppliedUndef):   # sin θ, not F(t)
                return r"\,"
        return " "

    def _product(self, factors):
        out = ""
        for i, f in enumerate(factors):
            text = self._print(f)
            if f.is_Add or (i and f.is_Rational and f.is_negative):
                text = rf"\left({text}\right)"
            out += (self._gap(f) + text) if i else text
        return out

    def _print_Mul(self, expr):
        if not self._coord and not self._param:
            return super()._print_Mul(expr)
        if any(a.is_Mul for a in expr.args):
            # A product read as written (unevaluated) may hold a signed product: -k3*c read as
            # c·(−k₃). Its factors in one product, the numbers first, so it prints − c k₃.
            flat = list(expr.args)
            while any(a.is_Mul for a in flat):
                flat = [b for a in flat for b in (a.args if a.is_Mul else (a,))]
            number = sp.Mul(*[a for a in flat if a.is_Number])
            factors = ([abs(number)] if abs(number) != 1 else []) + [a for a in flat if not a.is_Number]
            body = factors[0] if len(factors) == 1 else sp.Mul(*factors, evaluate=False)
            return ("- " if number.is_negative else "") + self._print(body)
        coeff, rest = expr.as_coeff_Mul()
        if coeff.is_negative:
            return "- " + self._print(-expr)
        if not coeff.is_Rational:
            return super()._print_Mul(expr)
        num, den = [], []
        for f in sp.Mul.make_args(rest):
            if f.is_Pow and f.exp.is_Rational and f.exp.is_negative:
                den.append(f.base ** -f.exp)
            else:
                num.append(f)
        if any(not (f.is_Symbol or f.is_Pow or f.is_Function or f.is_Add) for f in num + den):
            return super()._print_Mul(expr)
        num.sort(key=self._factor_key)
        den.sort(key=self._factor_key)
        p, q = coeff.p, coeff.q
        if den:
            top = (str(p) if p != 1 or not num else "") + (self._gap(num[0]) if p != 1 and num else "") + (
                (self._print(num[0]) if len(num) == 1 and p == 1 else self._product(num)) if num else "")
            bottom = " ".join(x for x in ((str(q) if q != 1 else ""), self._product(den)) if x)
            return rf"\frac{{{top}}}{{{bottom}}}"
        if q != 1 and num and self._settings.get("fold_short_frac"):
            return f"{'' if p == 1 else f'{p}{self._gap(num[0])}'}{self._product(num)}/{q}"  # 2 L/3, on the line
        if p == 1 and q != 1 and len(num) == 1 and num[0].is_Symbol:
            return rf"\frac{{{self._print(num[0])}}}{{{q}}}"  # L/2, as written
        lead = "" if coeff == 1 else (str(p) if q == 1 else rf"\frac{{{p}}}{{{q}}}")
        body = self._product(num)
        return (f"{lead}{self._gap(num[0])}{body}" if lead else body) if body else (lead or "1")


def latex(expr: Any, **options: Any) -> str:
    """LaTeX of a SymPy expression (or anything ``sympy.latex`` accepts); a ``str`` is returned
    unchanged. With ``coordinates`` or ``parameters`` (sequences of symbols, as
    :func:`settings` gives them) the terms and factors are ordered as a person writes them
    (:class:`Printer`); the other ``options`` are SymPy's (``mat_delim="["``)."""
    if isinstance(expr, str):
        return expr
    if options.get("coordinates") or options.get("parameters"):
        return Printer(options).doprint(expr)
    options.pop("coordinates", None)
    options.pop("parameters", None)
    return sp.latex(expr, **options)


def terms(expr: Any, **options: Any) -> list:
    """The terms of ``expr`` in the order :class:`Printer` writes them with ``options``."""
    expr = sp.sympify(expr)
    if not expr.is_Add:
        return [expr]
    return Printer(options)._as_ordered_terms(expr)


def element_term(element, model, inner: sp.Expr | None = None, print_=None) -> tuple[bool, str]:
    """The term of a spring or a damper as the procedure writes it: its coefficient times what it
    multiplies (the elongation or its rate, ``element.measure(model)``, or ``inner``),
    ``2 k\\left(x_2 - x_1\\right)``. Returns (negative?, LaTeX of the rest): a single negative
    term is turned and says so (``-k x_3``) and printed as one product (``\\frac{1}{2} k L^{2}
    \\sin 2\\theta``); a sum keeps its signs inside the parentheses. ``print_`` prints one
    expression (with the page's or the figure's names; default: the model's settings)."""
    print_ = print_ or (lambda e: latex(e, **settings(model)))
    inner = sp.expand(element.measure(model) if inner is None else inner)
    negative = False
    if inner.could_extract_minus_sign() and not isinstance(inner, sp.Add):
        inner, negative = -inner, True
    if not isinstance(inner, sp.Add):
        return negative, print_(element.coefficient * inner)
    k = print_(element.coefficient)
    if isinstance(element.coefficient, sp.Add):
        k = rf"\left({k}\right)"
    return negative, rf"{k}\left({print_(inner)}\right)"


def moment_term(force: tuple[bool, str], arm: sp.Expr, print_=None, model=None) -> tuple[bool, str]:
    """A force's moment as the procedure writes it: the force as its table writes it (``force``,
    (negative?, LaTeX) as :func:`element_term` gives it) times its arm, with the arm shown,
    ``k\\left(x_1 - \\frac{2}{3} L \\sin\\theta\\right) \\cdot \\frac{2}{3} L \\cos\\theta``, not
    the product multiplied out. A negative arm turns the sign; an arm that is a sum is put in
    parentheses. Returns (negative?, LaTeX)."""
    print_ = print_ or (lambda e: latex(e, **settings(model)))
    negative, body = force
    arm = sp.factor(arm)
    if arm.could_extract_minus_sign():
        arm, negative = -arm, not negative
    if arm == 1:
        return negative, body
    shown = print_(arm)
    if isinstance(arm, sp.Add):
        shown = rf"\left({shown}\right)"
    return negative, rf"{body} \cdot {shown}"
