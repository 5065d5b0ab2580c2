"""The narration every literate source shares: a derivation told section by section.

Every formula shown comes from the engine's objects (:class:`mdof.Derivation`); the words
around them are the same for every system and are kept by name in the catalogues
``mdof/i18n/<lang>/report.yaml`` (:func:`words`), one per language of :mod:`mdof.i18n`. A source
imports it as ``from mdof.report import narration as R`` and calls, in order,
:func:`model_section`, :func:`fbd_section`, :func:`lagrange_section`, :func:`agreement_section`,
:func:`results_section` (and :func:`printed_section`, :func:`influence_section` for the chapter's
examples). What is particular to one system is written in its source, not here.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef

from mdof import draw, i18n, plain, writing
from mdof.analysis import load_analysis
from mdof.i18n import LANGUAGES
from mdof.model import ModelError
from mdof.linear import (damped_free_response, damped_modes, frequency_response, integrate_free_response,
                         modal_damping_ratios, modal_free_response, proportional_damping)
from mdof.linear import rows as linear_rows
from mdof.report.checks import require
from mdof.report.lines import BUDGET, broken, signed, width
from mdof.report.literate import figure, md, say
from mdof.report.markup import latex, table
from mdof.statics import deflection_latex, plus_deflection
from mdof.zero import is_zero
from mdof.report.numbering import figure_ref, label, ref, refs

#: The room, in em, an equation's number takes at the right margin.
TAG = 2.5
#: The widest row, in em, that holds a position's (or velocity's) x and y side by side; a wider
#: pair is written one component per row, as a student does with a long acceleration.
PAIR = 24.0



def words(key: str, lang: str, **values) -> str:
    """The narration's text ``key`` in ``lang`` (``i18n/<lang>/report.yaml``), formatted with ``values``."""
    return i18n.word("report", key, lang).format(**values)


def say_words(key: str, **values) -> None:
    """Show the text ``key`` on every language's page."""
    say(**{lang: words(key, lang, **values) for lang in LANGUAGES})


# -- formatting ---------------------------------------------------------------------------------

def _options(d) -> dict:
    # sin θ, not sin(θ): as a student writes it and as the figures label it (the one printer).
    return writing.settings(d.model)


def tex(d, expr) -> str:
    """LaTeX of ``expr`` with the terms and factors in a student's order (:class:`mdof.writing.Printer`)."""
    return latex(expr, **_options(d))


def termwise(terms, each=lambda e: e) -> sp.Expr:
    """An energy kept as the sum of its element terms, each factored: short enough to read."""
    return sp.Add(*[sp.factor(each(e)) for _, e in terms])


def term(d, f, c) -> tuple[bool, str]:
    """(negative?, LaTeX) of one force's contribution; a spring's as k·(elongation), written as
    in the force table (and the figure, :func:`mdof.writing.element_term`): ``- 2k(x_2 - x_1)``,
    not ``2k(x_1 - x_2)``."""
    e = f.element if f is not None else None
    if e is not None and e.law.preloads and e.preload != 0:
        # A preloaded spring's force with its static part, k (δ_st + δ), times what the
        # balance takes of it (1, −1, a component or an arm).
        body = plus_deflection(d.model, e, tex(d, e.coefficient), tex(d, sp.expand(e.measure(d.model))))
        share = sp.factor(sp.cancel(c / e.size(d.model)))
        if share.could_extract_minus_sign():
            return True, body if share == -1 else rf"{tex(d, -share)}\,{body}"
        return False, body if share == 1 else rf"{tex(d, share)}\,{body}"
    if e is not None:
        inner = sp.expand(c / e.coefficient)
        shown = sp.expand(e.measure(d.model))
        if shown != 0 and sp.expand(inner + shown) == 0:
            negative, body = writing.element_term(e, d.model, shown, print_=lambda x: tex(d, x))
            return not negative, body
        return writing.element_term(e, d.model, inner, print_=lambda x: tex(d, x))
    c = sp.factor(c)
    if c.could_extract_minus_sign():
        return True, tex(d, -c)
    return False, tex(d, c)


def moment(d, bal, f, c) -> tuple[bool, str]:
    r"""(negative?, LaTeX) of one force's moment in a moment balance as force × arm, the force as
    its table writes it and the arm shown (:func:`mdof.writing.moment_term`):
    ``k\left(x_1 - \frac{2}{3} L \sin\theta\right) \cdot \frac{2}{3} L \cos\theta``, not
    ``k\left(\frac{2}{3} L x_1 \cos\theta - \frac{4}{9} L^2 \cos\theta \sin\theta\right)``.
    A couple, or a moment the engine's arm does not give back exactly, is written as before."""
    arm = bal.arm(f)
    if arm is None or arm == 0 or not is_zero(f.magnitude * arm - c):
        return term(d, f, c)
    negative, body = term(d, f, f.magnitude)
    if f.element is None and isinstance(sp.factor(f.magnitude), sp.Add):
        body = rf"\left({body}\right)"
    return writing.moment_term((negative, body), arm, print_=lambda x: tex(d, x))


def balance_pieces(d, bal) -> list[str]:
    """The signed terms of a balance's external side: each force as its table writes it, in a
    moment balance times its arm (:func:`moment`)."""
    if bal.axis != "M":
        return signed_pieces(d, [c for _, c in bal.terms], [f for f, _ in bal.terms])
    return signed([moment(d, bal, f, c) for f, c in bal.terms])


def signed_sum(d, parts, forces=None) -> str:
    """Terms written one by one, as a student adds them up."""
    return " ".join(signed_pieces(d, parts, forces)) or "0"


def signed_pieces(d, parts, forces=None) -> list[str]:
    return signed([term(d, forces[i] if forces else None, c) for i, c in enumerate(parts)])


def _coordinate_of(d):
    """Which coordinate a term belongs to (its first one in the order accelerations, rates,
    coordinates), for grouping the terms of a long equation by coordinate."""
    m = d.model
    n = len(m.q)
    order = list(m.qdd) + list(m.qd) + list(m.q)

    def group(t):
        found = [order.index(s) for s in t.free_symbols if s in order]
        return min(found) % n if found else n
    return group


def collected(d, expr) -> list[tuple[sp.Expr, sp.Expr]]:
    """The terms of ``expr`` (expanded) with the same coordinates and inputs added up, as a
    student collects them: ``[(coefficient, what it multiplies)]``, ``(k_1 + k_2 + k_3, x_1)``
    for ``k_1 x_1 + k_2 x_1 + k_3 x_1``; the coefficient holds only numbers and parameters."""
    m = d.model
    variables = set(m.q) | set(m.qd) | set(m.qdd)
    groups: dict = {}
    for t in sp.Add.make_args(sp.expand(expr)):
        coefficient, part = [], []
        for f in sp.Mul.make_args(t):
            varies = f.free_symbols & variables or f.atoms(AppliedUndef) or f.has(sp.Derivative)
            (part if varies else coefficient).append(f)
        groups.setdefault(sp.Mul(*part), []).append(sp.Mul(*coefficient))
    return [(sp.factor_terms(sp.Add(*cs)), v) for v, cs in groups.items()]


def expr_pieces(d, expr) -> tuple[list[str], list[int]]:
    """The signed terms of ``expr`` (expanded) in a student's order, terms in the same coordinates
    collected (``(k_1 + k_2 + k_3) x_1``, :func:`collected`), and each one's coordinate."""
    group = _coordinate_of(d)
    sums = collected(d, expr)
    if all(not isinstance(c.as_coeff_Mul()[1], sp.Add) for c, _ in sums):
        terms = writing.terms(sp.expand(expr), **_options(d))
        pieces = signed([(t.could_extract_minus_sign(), tex(d, -t if t.could_extract_minus_sign() else t)) for t in terms])
        return pieces, [group(t) for t in terms]
    order = {s: i for i, s in enumerate(_options(d)["coordinates"])}
    written = []
    for c, v in sorted(sums, key=lambda cv: writing.term_key(sp.Mul(cv[0], cv[1], evaluate=False), order)):
        number, rest = c.as_coeff_Mul()
        if isinstance(rest, sp.Add):
            head = "" if abs(number) == 1 else f"{tex(d, abs(number))} "
            body = rf"{head}\left({tex(d, rest)}\right)" + ("" if v == 1 else f" {tex(d, v)}")
            written.append((number < 0, body, v))
        else:
            t = sp.expand(c * v)
            negative = t.could_extract_minus_sign()
            written.append((negative, tex(d, -t if negative else t), v))
    return signed([(n, b) for n, b, _ in written]), [group(v) for _, _, v in written]


def turned(d, expr) -> bool:
    """Whether :func:`equation_tex` writes ``expr = 0`` turned (times −1): its first term, in a
    student's order, is negative."""
    m = d.model
    coords = set(m.q) | set(m.qd) | set(m.qdd)
    left = sp.Add(*[t for t in sp.Add.make_args(sp.expand(expr)) if t.free_symbols & coords])
    terms = writing.terms(left, **_options(d))
    return bool(terms) and terms[0].could_extract_minus_sign()


def turned_rows(d, shown_exprs, names: list[str], matrix: str) -> None:
    """Where an equation is written turned (:func:`turned`) and its row of the matrix form keeps
    the sign the method gives it (its own acceleration's coefficient positive), say so: row 3 of
    example 7.3's (15) is (14) times −1."""
    for i, e in enumerate(shown_exprs):
        if turned(d, e):
            say(**{lang: words("matrix_row_turned", lang, row=i + 1, matrix=ref(matrix), equation=ref(names[i]),
                               acceleration=tex(d, d.model.qdd[i]))
                   for lang in LANGUAGES})


def equation_tex(d, expr, budget: float = BUDGET) -> str:
    """``expr = 0`` as a student writes it: terms with the coordinates on the left, inertia then
    damping then stiffness, grouped by coordinate; inputs (terms without coordinates) on the
    right; broken into lines when wider than the text column."""
    m = d.model
    e = sp.expand(expr)
    coords = set(m.q) | set(m.qd) | set(m.qdd)
    left = sp.Add(*[t for t in sp.Add.make_args(e) if t.free_symbols & coords])
    right = -(e - left)
    if turned(d, e):
        left, right = -left, -right
    pieces, groups = expr_pieces(d, left)
    return broken(pieces, groups=groups, rhs=tex(d, right) if right != 0 else "0", budget=budget)


def numbered(body: str, name: str | None) -> str:
    """A display formula, numbered as equation ``name`` (:mod:`mdof.report.numbering`) when given."""
    return f"$$ {body} {label(name)} $$" if name else f"$$ {body} $$"


def equation(d, expr, name: str | None = None) -> str:
    """An expression that equals zero, as a display formula (:func:`equation_tex`), numbered as
    equation ``name`` when given."""
    return numbered(equation_tex(d, expr, BUDGET - TAG if name else BUDGET), name)


def matrix_eq(d, M, C, K, F, name: str | None = None) -> str:
    q = sp.Matrix(d.model.q)
    parts = [f"{tex(d, M)} {tex(d, sp.Matrix(d.model.qdd))}"]
    if C != sp.zeros(*C.shape):
        parts.append(f"+ {tex(d, C)} {tex(d, sp.Matrix(d.model.qd))}")
    parts.append(f"+ {tex(d, K)} {tex(d, q)}")
    return numbered(broken(parts, rhs=tex(d, F), budget=BUDGET - TAG), name)


def element_energy(d, element, e) -> str | None:
    """A spring's (or damper's) term of V (or D), ``e``, in the form its free-body diagram uses:
    one half its coefficient times the square of the elongation (or its rate) as the force is
    written, ``\\frac{1}{2} k\\left(x_1 - \\frac{2}{3} L \\sin\\theta\\right)^{2}``,
    ``\\frac{1}{2} \\left(2 k\\right) \\left(x_2 - x_1\\right)^{2}``, not ``\\frac{1}{18} k (3 x_1 - 2 L
    \\sin\\theta)^{2}``. ``None`` when ``e`` is not an element's or not of that form."""
    if element is None:
        return None
    inner = sp.expand(element.measure(d.model))
    k = element.coefficient
    if inner == 0 or sp.expand(k * inner**2 / 2 - e) != 0:
        return None
    coefficient = tex(d, k) if k.is_Symbol else rf"\left({tex(d, k)}\right)"
    square = rf"\left({tex(d, inner)}\right)^{{2}}" if isinstance(inner, sp.Add) else tex(d, inner**2)
    return rf"\frac{{1}}{{2}} {coefficient} {square}"


def energy(d, symbol, terms, name: str | None = None) -> str:
    """``T = …`` (or V, D) as the sum of its elements' terms, each factored; a factored term too
    long for a line is expanded into its own terms."""
    pieces = []
    elements = {el.name: el for el in d.model.elements}
    for who, e in terms:
        negative = e.could_extract_minus_sign()
        one = element_energy(d, elements.get(who), e) or tex(d, sp.factor(-e if negative else e))
        if one.startswith("-"):  # its factored form leads with a minus (a preload's P δ + k δ²/2)
            negative, one = not negative, one[1:].lstrip()
        if width(one) > BUDGET - 4:
            more, _ = expr_pieces(d, e)
            pieces += more if not pieces else [p if p.startswith(("+", "-")) else f"+ {p}" for p in more]
        else:
            pieces += signed([(negative, one)], first=not pieces)
    return numbered(broken(pieces, lhs=symbol, budget=BUDGET - TAG), name)


def num(x, lang: str, spec: str = i18n.RESULT, math: bool = False) -> str:
    """A number as each language writes it: a decimal comma in Spanish (``{,}`` inside math); a
    computed result by default, to the one precision of every result (:data:`mdof.i18n.RESULT`:
    four significant figures, 15,60 beside 29,85). A value the model file gives is written as
    given (``spec="g"``)."""
    return i18n.number(x, lang, spec, math)


def shape(Φ):
    """Mode shapes as a table and a caption write them: a component that is zero but for rounding
    (below 10⁻¹² of the mode's largest) written 0, not 1,110·10⁻¹⁶."""
    Φ = np.array(Φ, dtype=float)
    return np.where(np.abs(Φ) < 1e-12 * np.abs(Φ).max(axis=0, keepdims=True), 0.0, Φ)


def coord(d, i) -> str:
    return f"${d.model.coordinates[i].latex}$"


def upper_first(text: str) -> str:
    """The text with its first letter in capitals and the rest as it is (Barra AB, not Barra ab)."""
    return text[:1].upper() + text[1:]


def name(d, body, lang):
    """A body's name in ``lang`` as the model file gives it (raw: :func:`mdof.plain.markdown` for a page)."""
    b = d.model.body(body)
    return b.text.get(lang, body)


# -- sections -------------------------------------------------------------------------------------

def pretty_unit(unit: str) -> str:
    """An SI unit as a page writes it: ``kg*m^2`` → ``kg·m²``, ``m/s^2`` → ``m/s²``, ``1`` → ``—``
    (dimensionless).

    >>> pretty_unit("kg*m^2"), pretty_unit("N*s/m"), pretty_unit("m/s^2"), pretty_unit("1")
    ('kg·m²', 'N·s/m', 'm/s²', '—')
    """
    if unit.strip() in ("1", ""):
        return "—"
    text = re.sub(r"\^(-?\d)", lambda g: g.group(1).translate(i18n.SUPERSCRIPTS), unit.strip())
    return re.sub(r"\s*\*\s*", "·", text)


def parameter_units(d) -> dict[str, str]:
    """Each parameter's SI unit: from the model file's ``analysis:`` values when it has them, else
    from what the parameter is in the model (:func:`mdof.writing.parameter_groups`, the grouping
    the writing order reads too: a body's mass kg, an inertia kg·m², a damper's coefficient
    N·s/m, a spring's stiffness N/m, gravity m/s², a length in the geometry m), else ``—`` (it
    cannot be told)."""
    m = d.model
    source = Path(m.source)
    analysis = None
    if source.is_file():
        try:
            analysis = load_analysis(source, m)
        except ModelError:
            analysis = None
    if analysis is not None:
        return {p.name: pretty_unit(analysis.units[p.name]) for p in m.parameters}
    groups = writing.parameter_groups(m)
    return {p.name: writing.role(p.symbol, groups)[1] or "—" for p in m.parameters}


def symbol_spellings(m, lang: str) -> dict[str, str]:
    """How the model's words may spell its symbols (``x1``, ``k1``, ``θ1``), each mapped to the
    LaTeX the model declares, for :func:`mdof.plain.markdown`'s ``symbols``: the description
    writes x₁, m₁, k₁ as the formulas do, and the words of ``lang`` that are one letter ("a",
    "y") stay words."""
    from mdof.report.tex_plain import tex_text

    symbols = {s.name: (s.latex, tex_text(s.latex)) for s in [*m.parameters, *m.coordinates, *m.inputs]}
    return plain.symbol_spellings(symbols, set(str(i18n.language(lang).get("one_letter_words", "")).split()))


def model_section(d):
    m = d.model
    units = parameter_units(d)
    # The model file's words as text, never markup (mdof.plain), here and wherever they are
    # shown; only a word that spells one of its symbols is written as the model's own LaTeX.
    say(**{lang: plain.markdown(m.description.get(lang, ""), paragraphs=True, symbols=symbol_spellings(m, lang))
           for lang in LANGUAGES})
    figure("esquema", lambda lang: draw.plot_schematic(m, lang=lang).figure,
           caption={lang: words("schematic_caption", lang, title=plain.markdown(m.title[lang].split(':')[0]))
                    for lang in LANGUAGES})

    def tables(lang):
        spelled = symbol_spellings(m, lang)
        rows = [[f"${p.latex}$", plain.markdown(p.text.get(lang, ""), symbols=spelled), units[p.name]]
                for p in m.parameters]
        crow = [[f"${c.latex}$", plain.markdown(c.text.get(lang, ""), symbols=spelled)] for c in m.coordinates]
        return (words("parameters_heading", lang, figure=figure_ref("esquema")) + "\n\n"
                + table(rows, [words("head_symbol", lang), words("head_meaning", lang), words("head_unit", lang)],
                        align="llc")
                + "\n\n" + words("coordinates_heading", lang) + "\n\n"
                + table(crow, [words("head_coordinate", lang), words("head_meaning", lang)]))

    say(**{lang: tables(lang) for lang in LANGUAGES})


def _direction(f, lang, flip: bool = False, model=None) -> str:
    """The sense of a force (or ↺/↻ of a couple) for the force table, turned when ``flip``; a
    direction that moves with the coordinates (a link's, a preloaded spring's as its line turns)
    is told by its sense at equilibrium."""
    if f.direction is None:
        return "↻" if flip else "↺"
    x, y = (-float(v) if flip else float(v) for v in (model.at_rest(f.direction) if model is not None else f.direction))
    arrows = {(1, 0): "→", (-1, 0): "←", (0, 1): "↑", (0, -1): "↓"}
    return arrows.get((round(x), round(y)) if abs(abs(x) + abs(y) - 1) < 1e-12 else None,
                      f"({x:.2f}, {y:.2f})")


def centre(d, body: str) -> str:
    """The name of a body's mass centre as the sketch and the diagrams write it
    (:func:`mdof.writing.centre_names`): ``G``, or ``G_{1}``, ``G_{2}`` for the bars of a chain."""
    return writing.centre_names(d.model)[body]


def _sub(name: str) -> str:
    """A name as a subscript: ``G`` bare (``M_G``), ``G_{1}`` in braces (``M_{G_{1}}``)."""
    return name if len(name) == 1 else f"{{{name}}}"


def balance_head(d, bal) -> str:
    """The label of a balance, with the body's own mass and centre: ``\\sum F_x = 2 m\\,a_{Gx}:``
    on a body of mass 2m; a moment about the centre of mass ``\\sum M_G = I_G\\,\\alpha:`` (the
    inertia about G, whatever the model names it), about a pivot O ``I_O``. In a chain of rigid
    bodies each names its own centre, ``a_{G_{1}x}``, ``\\sum M_{G_{2}} = I_{G_{2}}\\,\\alpha``."""
    G = centre(d, bal.body)
    if bal.axis in "xy":
        return rf"\sum F_{bal.axis} = {tex(d, d.model.body(bal.body).mass)}\,a_{{{G}{bal.axis}}}:"
    if bal.about == "G":
        return rf"\sum M_{_sub(G)} = I_{_sub(G)}\,\alpha:"
    return rf"\sum M_{{{bal.about}}} = I_{{{bal.about}}}\,\alpha:"


def statics_step(d) -> None:
    """The static equilibrium at q = 0, as a student writes it before the free-body diagrams:
    each coordinate's balance of the springs' static forces k δ_st against the weights
    (k δ_st = (m₁ + m₂) g), and each static deflection δ_st = P/k (:mod:`mdof.statics`). The
    diagrams then draw each preloaded spring's force with its static part, k (δ_st + δ)."""
    m, st = d.model, d.model.statics
    if st is None:
        return
    preloaded = st.preloaded(m)
    if not preloaded:
        return
    δ = {e.name: sp.Symbol(f"delta_st_{e.name}") for e in m.elements if e.law.preloads}
    options = _options(d)
    options["symbol_names"] = {**options["symbol_names"],
                               **{s: deflection_latex(m, e) for e in m.elements if e.law.preloads
                                  for s in [δ.get(e.name)] if s is not None}}
    options["coordinates"] = options["coordinates"] + list(δ.values())
    lines = []
    for bal in st.balances:
        lhs = sp.Add(*[r * e.coefficient * δ[e.name] for e, r in bal.terms])
        rhs = bal.rhs
        if lhs == 0 and rhs == 0:
            continue
        if (lhs != 0 and sp.Add.make_args(sp.expand(lhs))[0].could_extract_minus_sign()) or (lhs == 0 and rhs.could_extract_minus_sign()):
            lhs, rhs = -lhs, -rhs
        lines.append(rf"{bal.coordinate.latex}:\quad & {latex(lhs, **options)} = {latex(sp.factor(rhs), **options)}")
    say(**{lang: f"### {words('statics_heading', lang)}\n\n{words('statics_intro', lang)}" for lang in LANGUAGES})
    md("$$ \\begin{aligned} " + r" \\ ".join(lines) + " \\end{aligned} $$")
    if st.determined:
        say_words("statics_deflections")
        rows = [rf"{deflection_latex(m, e)} &= {tex(d, sp.factor(e.preload / e.coefficient))}" for e in preloaded]
        md("$$ \\begin{aligned} " + r" \\ ".join(rows) + " \\end{aligned} $$")
    else:
        say_words("statics_indeterminate")
    turns = any(e.turning(m) for e in preloaded)
    say(**{lang: words("statics_cancel", lang, turn=words("statics_turn", lang) if turns else "") for lang in LANGUAGES})


def _component(d, e) -> str:
    """One component of a position, velocity or acceleration, factored when that is shorter
    (``\\frac{1}{2} L \\left(\\ddot\\theta \\cos\\theta - \\dot\\theta^2 \\sin\\theta\\right)``)."""
    e = sp.expand(e)
    factored = sp.factor(e)
    return tex(d, factored if width(tex(d, factored)) <= width(tex(d, e)) else e)


def _position(d, e, constant: str) -> str:
    """A position component: a bare number in it (where the model file placed a block in its
    sketch, ``at: [2, 0]``) is no length of the problem and is written as the constant
    ``constant`` (``x_{G0} + x_1``, not ``x_1 + 2``); lengths of the problem stay (``L + x_1``)."""
    e = sp.expand(e)
    number = sp.Add(*[t for t in sp.Add.make_args(e) if not t.free_symbols])
    if number == 0:
        return _component(d, e)
    rest = e - number
    if rest == 0:
        return constant
    shown = _component(d, rest)
    return f"{constant} {shown}" if shown.startswith("-") else f"{constant} + {shown}"


def _point_motion(d, r) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """A point's position r(q, t), its velocity ṙ and its acceleration r̈ (the chain rule over
    q, q̇ and t, :meth:`mdof.model.Model.dt`)."""
    m = d.model
    v = m.dt(r).applyfunc(sp.expand)
    return r.applyfunc(sp.expand), v, m.dt(v).applyfunc(sp.expand)


def force_points(d, body) -> list[str]:
    """The named points of ``body`` (other than its mass centre) where a force of its free-body
    diagram acts and that move: a fixed pivot is left out (its velocity is zero)."""
    m = d.model
    out = []
    for f in d.fbd.forces[body.name]:
        if f.point == body.name or f.point in out or f.point not in m.points:
            continue
        if any(sp.expand(c) != 0 for c in m.dt(f.position)):
            out.append(f.point)
    return out


def kinematics_rows(d, body) -> list[str]:
    """The rows of a body's kinematics, as a student writes them before the balances: the
    position of its mass centre G in terms of the coordinates, its velocity and acceleration
    (the a_G of ΣF = m a_G), its angular velocity and acceleration (the α of ΣM = I α), and the
    position and velocity of each moving point where a force acts (the spring's and damper's
    ends: why P moves ⅔L sin θ). Each row is ``name &= value``, an x and a y component on one
    row when they fit the line."""
    m = d.model
    rows: list[str] = []

    def pair(names, values, exprs=None):
        (nx, ny), (vx, vy) = names, values
        one = rf"{nx} &= {vx}, \qquad {ny} = {vy}"
        if width(one) <= PAIR:
            rows.append(one)
            return
        for n_, v_, e_ in zip(names, values, exprs or (None, None)):
            row = rf"{n_} &= {v_}"
            if width(row) > BUDGET and e_ is not None:
                # too long for a line even alone: broken at its terms, as every long formula
                pieces, groups = expr_pieces(d, e_)
                row = broken(pieces, lhs="LHS", groups=groups)  # its name may hold an "=" itself
                row = (row.replace(r"\begin{aligned} ", "").replace(r" \end{aligned}", "") if "&" in row
                       else row.replace(" = ", " &= ", 1)).replace("LHS", n_, 1)
            rows.append(row)

    r, v, a = _point_motion(d, body.position)
    G = centre(d, body.name)
    g = _sub(G)
    pair((f"x_{g}", f"y_{g}"), [_position(d, c, x) for c, x in zip(r, (f"x_{{{G}0}}", f"y_{{{G}0}}"))])
    pair((rf"\dot{{x}}_{g}", rf"\dot{{y}}_{g}"), [_component(d, c) for c in v], v)
    pair((rf"a_{{{G}x}} = \ddot{{x}}_{g}", rf"a_{{{G}y}} = \ddot{{y}}_{g}"), [_component(d, c) for c in a], a)
    ω = sp.expand(m.dt(body.angle))
    if body.kind == "rigid" and ω != 0:
        rows.append(rf"\omega &= {_component(d, ω)}, \qquad \alpha = {_component(d, m.dt(ω))}")
    for p in force_points(d, body):
        r, v, _ = _point_motion(d, m.position(p))
        pair((f"x_{{{p}}}", f"y_{{{p}}}"), [_position(d, c, x) for c, x in zip(r, (f"x_{{{p}0}}", f"y_{{{p}0}}"))])
        pair((rf"\dot{{x}}_{{{p}}}", rf"\dot{{y}}_{{{p}}}"), [_component(d, c) for c in v], v)
    return rows


def _named_points(points: list[str], lang: str) -> str:
    """``punto $P$``, ``puntos $A$, $B$ y $C$``: the points named as a sentence lists them."""
    if not points:
        return ""
    return words("kinematics_point" if len(points) == 1 else "kinematics_points", lang,
                 names=_listed([f"${p}$" for p in points], lang))


def _listed(items: list[str], lang: str) -> str:
    """``a``, ``a y b``, ``a, b y c``: items as a sentence lists them in ``lang``."""
    if len(items) < 2:
        return "".join(items)
    return f"{', '.join(items[:-1])} {words('list_and', lang)} {items[-1]}"


def kinematics_step(d) -> None:
    """Before the balances, the kinematics they use, body by body (:func:`kinematics_rows`):
    every position derived from the model's coordinates, every rate by the engine's chain rule."""
    m = d.model
    shown = {b.name: kinematics_rows(d, b) for b in m.bodies}
    # the sentence on a placement constant x_{G0} only where a position holds one
    placed = any(re.search(r"_\{\w+0\}", row) for rows in shown.values() for row in rows)
    balances = [r"$\sum F = m\,a_G$"] + ([r"$\sum M = I\,\alpha$"] if any(b.kind == "rigid" for b in m.bodies) else [])
    say(**{lang: f"### {words('kinematics_heading', lang)}\n\n"
                 + words("kinematics_intro", lang, balances=_listed(balances, lang),
                         placement=" " + words("kinematics_placement", lang) if placed else "")
           for lang in LANGUAGES})
    for b in m.bodies:
        points = force_points(d, b)
        say(**{lang: words("kinematics_body" + ("_points" if points else ""), lang,
                           body=f"**{plain.markdown(upper_first(name(d, b.name, lang)))}**", centre=centre(d, b.name),
                           points=_named_points(points, lang))
               for lang in LANGUAGES})
        md("$$ \\begin{aligned} " + r" \\ ".join(shown[b.name]) + " \\end{aligned} $$")


def fbd_section(d):
    m, fbd = d.model, d.fbd
    balances: dict[int, str] = {}  # balance index -> its equation label
    arms_said = False
    kinematics_step(d)
    statics_step(d)
    # One figure of every body, or one per body under its heading (a chain of rigid bodies:
    # draw.free_body_groups). A body's figure is named by its place in the model ("dcl-2"),
    # never by a word of the model file. The caption names only what the diagrams hold.
    groups = draw.free_body_groups(fbd)
    apart = len(groups) > 1
    drawn_in = {n: (f"dcl-{k + 1}" if apart else "dcl") for k, group in enumerate(groups) for n in group}
    if not apart:
        figure("dcl", lambda lang: draw.plot_free_bodies(fbd, lang=lang),
               caption={lang: draw.free_body_caption(fbd, lang) for lang in LANGUAGES})
    for b in m.bodies:
        forces = fbd.forces[b.name]
        # As the figure draws it: the sense the force acts in, its size positive (a printed
        # minus turns the sense: k x_3 ←, not -k x_3 →); the equations keep their signs.
        shown = [term(d, f, f.magnitude) for f in forces]
        rows = {lang: [[words(f"kind_{f.kind}" + (f.element.path.word if f.element is not None else ""), lang) + (f" ${f.label}$" if f.label and f.element is not None else ""),
                        f"${body}$", _direction(f, lang, flip=minus, model=m)] for f, (minus, body) in zip(forces, shown)]
                for lang in LANGUAGES}
        # The reading convention once, at the first body; the next ones name the figure only.
        intro = "forces_intro" if b is m.bodies[0] else "forces_intro_again"
        heading = {lang: f"### {plain.markdown(upper_first(name(d, b.name, lang)))}\n\n" for lang in LANGUAGES}
        if apart:  # the body's own diagram under its heading, before the forces read from it
            say(**heading)
            figure(drawn_in[b.name], lambda lang, names=[b.name]: draw.plot_free_bodies(fbd, lang=lang, bodies=names),
                   caption={lang: draw.free_body_caption(fbd, lang, bodies=[b.name]) for lang in LANGUAGES})
        say(**{lang: ("" if apart else heading[lang]) + words(intro, lang, figure=figure_ref(drawn_in[b.name])) + "\n\n"
               + table(rows[lang], [words(k, lang) for k in ("head_force", "head_magnitude", "head_sense")], align="llc")
               for lang in LANGUAGES})
        for j, bal in enumerate(fbd.balances):
            if bal.body != b.name:
                continue
            if not bal.terms and bal.effective == 0:
                continue
            balances[j] = f"bal-{j + 1}"
            lhs = balance_pieces(d, bal)
            head = balance_head(d, bal)
            rhs = tex(d, sp.factor(bal.effective)) if bal.effective != 0 else "0"
            one = broken(lhs, rhs=rhs, head=head + r"\quad", budget=BUDGET - TAG)
            if one.startswith(r"\begin{aligned}") and width(rhs) > BUDGET / 2:
                # A long effective side: its expanded terms, one coordinate per line, aligned at =.
                pieces, groups = expr_pieces(d, bal.effective)
                rows = [f"& {head}", f"& {' '.join(lhs)}"] if width(" ".join(lhs)) > BUDGET / 2 else [f"& {head}"]
                first = " ".join(lhs) if len(rows) == 1 else r"\qquad"
                body = broken(pieces, lhs=first, groups=groups).replace(r"\begin{aligned} ", "").replace(r" \end{aligned}", "")
                one = r"\begin{aligned} " + " \\\\ ".join(rows + [body if "&" in body else body.replace(" = ", " &= ", 1)]) + r" \end{aligned}"
            md(numbered(one, balances[j]))
            if bal.axis == "M" and not arms_said and any(bal.arm(f) for f, _ in bal.terms):
                # force × arm, said once at the first moment balance that has an arm
                arms_said = True
                say_words("moments_as_arms", centre=centre(d, b.name) if bal.about == "G" else bal.about)
        pivot = fbd.pivot(b.name)
        if pivot:
            say_words("pivot_note", pivot=pivot, centre=centre(d, b.name))
    say(**{lang: f"### {words('reactions_heading', lang)}\n\n{words('reactions_intro', lang)}" for lang in LANGUAGES})
    rows = {lang: [] for lang in LANGUAGES}
    for step in fbd.steps:
        bal = fbd.balances[step.balance]
        what = {"x": r"$\sum F_x$", "y": r"$\sum F_y$", "M": r"$\sum M$"}[bal.axis]
        for lang in LANGUAGES:
            # every balance a reaction is solved from holds terms, so it is numbered above
            rows[lang].append([f"${tex(d, step.reaction)}$",
                               f"{what} {ref(balances[step.balance])}, {plain.markdown(name(d, bal.body, lang))}"])
    say(**{lang: table(rows[lang], [words(k, lang) for k in ("head_reaction", "head_from_equation")])
           for lang in LANGUAGES})
    if fbd.steps:
        # The values as display lines, not table cells: a long one is broken at its terms like
        # every formula, never shrunk to fit a column.
        lines = []
        for step in fbd.steps:
            pieces, groups = expr_pieces(d, fbd.reactions[step.reaction])
            one = broken(pieces, lhs=tex(d, step.reaction), groups=groups)
            lines.append(one.replace(r"\begin{aligned} ", "").replace(r" \end{aligned}", "") if "&" in one
                         else one.replace(" = ", " &= ", 1))
        say_words("reactions_values")
        md("$$ \\begin{aligned} " + r" \\ ".join(lines) + " \\end{aligned} $$")
    labelled = list(balances.values())
    say_words("equations_intro", balances=refs(labelled[0], labelled[-1]) if labelled else "")
    eom = [f"fbd-{i + 1}" for i in range(len(fbd.equations))]
    for e, tag in zip(fbd.equations, eom):
        md(equation(d, e.lhs, tag))
    lin = d.linear_fbd
    shown = linearised_steps(d, lin, [e.lhs for e in fbd.equations], "fbd", eom)
    R0 = d.agreement.relation_at_rest
    if R0 is not None and not d.agreement.identity:
        n = len(m.q)
        mixed = [i for i in range(n) if any(R0[i, j] != (1 if i == j else 0) for j in range(n))]
        if mixed:
            names = shown or eom
            say(**{lang: words("fbd_combination_rows" + ("" if len(mixed) > 1 else "_one"), lang,
                               equations=_listed([ref(names[i]) for i in mixed], lang),
                               coordinates=_listed([f"${m.coordinates[i].latex}$" for i in mixed], lang))
                   for lang in LANGUAGES})
    symmetric = lin.M == lin.M.T and lin.K == lin.K.T and lin.C == lin.C.T
    matrix_form(shown or eom, linearised=bool(shown),
                note="" if symmetric else "fbd_not_symmetric")
    md(matrix_eq(d, lin.M, lin.C, lin.K, lin.F, "fbd-matrix"))
    turned_rows(d, linear_rows(lin) if shown else [e.lhs for e in fbd.equations], shown or eom, "fbd-matrix")


def matrix_form(names: list[str], linearised: bool, note: str = "") -> None:
    """The sentence before the matrix form: which equations it writes, and whether they were
    linear already or were just linearised; ``note`` names a remark on the matrices."""
    key = "matrix_form_linearised" if linearised else "matrix_form_linear"
    say(**{lang: words(key, lang, equations=refs(names[0], names[-1]),
                       note=(" " + words(note, lang)) if note else "") for lang in LANGUAGES})


def _nonlinear(d, exact) -> bool:
    """Whether equations ``exact`` (expressions equal to zero) are not linear in q, q̇, q̈: then
    their linear form is shown and numbered apart (:func:`linearised_steps`)."""
    q = list(d.model.q) + list(d.model.qd) + list(d.model.qdd)
    return any(sp.Poly(sp.expand(e), *q).total_degree() > 1 if sp.expand(e).is_polynomial(*q) else True
               for e in exact)


def linearised_steps(d, lin, exact, prefix: str, names: list[str]) -> list[str]:
    """Between the exact equations and the matrix form, what a grader looks for: the small-motion
    substitutions used and the linear scalar equations they leave (nothing when the equations
    are linear already). ``names`` are the labels of the exact equations; returns the labels of
    the linear ones (``[]`` when nothing was shown)."""
    from mdof.linear import rows

    if not _nonlinear(d, exact):
        return []
    trig = any(e.has(sp.sin, sp.cos) for e in exact)
    q = set(d.model.q)
    differences = any(len(f.args[0].free_symbols & q) > 1 for e in exact for f in e.atoms(sp.sin, sp.cos))
    say(**{lang: words("small_angles" if trig else "small_motions", lang, equations=refs(names[0], names[-1]),
                       differences=words("angle_differences", lang) if differences else "") for lang in LANGUAGES})
    out = []
    for i, e in enumerate(rows(lin)):
        out.append(f"{prefix}-lin-{i + 1}")
        md(equation(d, e, out[-1]))
    return out


def lagrange_section(d):
    m, lag = d.model, d.lagrange
    pivot_inertia(d)  # I_O first, with its own sentence: T uses it
    say_words("energies_with_dissipation" if lag.dissipation_terms else "energies_without_dissipation")
    md(energy(d, "T", lag.kinetic_terms, "T"))
    md(energy(d, "V", lag.potential_terms, "V"))
    if lag.dissipation_terms:
        md(energy(d, "D", lag.dissipation_terms, "D"))
    L = r"\mathcal{L}"
    length_L = any(p.latex == "L" for p in m.parameters)
    say(**{lang: words("lagrangian_intro", lang, note=words("lagrangian_not_length", lang) if length_L else "")
           for lang in LANGUAGES})
    # The equation every coordinate's lines below fill in, written once as a student starts.
    general = rf"\frac{{d}}{{dt}}\frac{{\partial {L}}}{{\partial \dot q_i}} - \frac{{\partial {L}}}{{\partial q_i}}"
    if lag.dissipation_terms:
        general += r" + \frac{\partial D}{\partial \dot q_i}"
    md(numbered(general + " = Q_i", "lagrange"))
    functions = "from_potential_or_dissipation" if lag.dissipation_terms else "from_potential"
    say(**{lang: words("generalized_forces_note", lang, functions=words(functions, lang)) for lang in LANGUAGES})
    for i, term in enumerate(lag.terms):
        c = m.coordinates[i]
        qd = tex(d, c.qd)
        q = c.latex
        say_words("coordinate_title", coordinate=q, general=ref("lagrange"))
        lines = [(rf"\frac{{\partial {L}}}{{\partial {qd}}}", term.dL_dqd),
                 (rf"\frac{{d}}{{dt}}\frac{{\partial {L}}}{{\partial {qd}}}", term.ddt_dL_dqd),
                 (rf"\frac{{\partial {L}}}{{\partial {q}}}", term.dL_dq)]
        if lag.dissipation_terms:
            lines.append((rf"\frac{{\partial D}}{{\partial {qd}}}", term.dD_dqd))
        lines.append((rf"Q_{{{q}}}", term.Q))
        rows = []
        for lhs, value in lines:
            pieces, groups = expr_pieces(d, value) if value != 0 else (["0"], [0])
            one = broken(pieces, lhs=lhs, groups=groups)
            rows.append(one.replace(r"\begin{aligned} ", "").replace(r" \end{aligned}", "") if "&" in one
                        else one.replace(" = ", " &= ", 1))
        md("$$ \\begin{aligned} " + r" \\ ".join(rows) + " \\end{aligned} $$")
        md(equation(d, term.lhs, f"lag-{i + 1}"))
    lin = d.linear
    eom = [f"lag-{i + 1}" for i in range(len(lag.terms))]
    shown = linearised_steps(d, lin, [t.lhs for t in lag.terms], "lag", eom)
    matrix_form(shown or eom, linearised=bool(shown), note="lagrange_symmetric")
    md(matrix_eq(d, lin.M, lin.C, lin.K, lin.F, "lag-matrix"))
    turned_rows(d, linear_rows(lin) if shown else [t.lhs for t in lag.terms], shown or eom, "lag-matrix")
    equivalent_shaft(d)


def referred_shaft(d):
    """For a one-coordinate model with a gear pair, what the equivalent shaft is read from:
    ``(gear, other, ratio, J_eq, k_eq)`` with ``gear`` the gear whose angle is ± the coordinate
    (the shaft everything is referred to), ``ratio`` r_gear/r_other (the other gear turns by
    ∓ratio times that angle), J_eq = M₁₁ and k_eq = K₁₁ of the linear model (nothing typed: a
    gear's inertia enters M by ½ J φ̇², φ = ratio·θ); ``None`` when there is no such gear."""
    m = d.model
    if len(m.q) != 1:
        return None
    q = m.q[0]
    for j in m.joints:
        if j.kind != "gear":
            continue
        for shaft, other, (r_shaft, r_other) in ((j.body, j.other, j.radii), (j.other, j.body, j.radii[::-1])):
            if abs(sp.diff(m.body(shaft).angle, q)) == 1:
                return shaft, other, r_shaft / r_other, d.linear.M[0, 0], d.linear.K[0, 0]
    return None


def equivalent_shaft(d):
    """A gear pair referred to one shaft: the equivalent inertia J_eq = M₁₁ and stiffness
    k_eq = K₁₁ of the one-coordinate model, written with the gear ratio, J₁ + J₂ (r₁/r₂)²
    as a textbook writes them (the ratio kept whole when it is a ratio of two parameters)."""
    found = referred_shaft(d)
    if found is None:
        return
    ref, other, ratio, J_eq, k_eq = found
    options = _options(d)
    num_, den = sp.fraction(ratio)
    shown = {}
    if num_.is_Symbol and den.is_Symbol:
        # r₁ = n r₂, n shown as (r₁/r₂): the other shaft's terms carry n², the ratio squared.
        n = sp.Dummy("n", positive=True)
        names = dict(options["symbol_names"])
        names[n] = rf"\left(\frac{{{tex(d, num_)}}}{{{tex(d, den)}}}\right)"
        options = {**options, "symbol_names": names, "parameters": [*options["parameters"], n]}
        for key, value in (("J", J_eq), ("k", k_eq)):
            with_n = sp.expand(value.subs(num_, n * den))
            require(sp.expand(with_n.subs(n, ratio) - value) == 0, system=Path(d.model.source).stem,
                    check="equivalent shaft", detail=f"{key}_eq written with the gear ratio")
            shown[key] = latex(with_n, **options)
    J_tex = shown.get("J")
    k_tex = shown.get("k")
    lines = [rf"J_{{eq}} &= M_{{11}} = {J_tex + ' = ' if J_tex and J_tex != tex(d, J_eq) else ''}{tex(d, J_eq)}",
             rf"k_{{eq}} &= K_{{11}} = {k_tex + ' = ' if k_tex and k_tex != tex(d, k_eq) else ''}{tex(d, k_eq)}"]
    say(**{lang: words("equivalent_shaft", lang, gear=plain.markdown(name(d, ref, lang)),
                       other=plain.markdown(name(d, other, lang)), coordinate=d.model.coordinates[0].latex,
                       ratio=tex(d, ratio))
           for lang in LANGUAGES})
    md(numbered(r"\begin{aligned} " + r" \\ ".join(lines) + r" \end{aligned}", "equivalent-shaft"))


def pivot_inertia(d):
    """For a rod turning about a fixed pin, the parallel-axis step behind its kinetic energy."""
    fbd = d.fbd
    for b in d.model.bodies:
        pivot = fbd.pivot(b.name) if b.kind == "rigid" else None
        if not pivot:
            continue
        point = d.model.points.get(pivot)
        if point is None or point.body is not None:
            continue
        rest = {s: 0 for s in d.model.q}
        arm = (b.position.subs(rest) - point.local)
        d2 = sp.simplify(arm.dot(arm))
        if d2 == 0:  # pinned at its centre (a gear, a pulley): I_O is I_G, no step to show
            continue
        io = sp.factor(b.inertia + b.mass * d2)
        dist = sp.sqrt(d2)
        say_words("pivot_inertia_intro", pivot=pivot, centre=centre(d, b.name))
        md(numbered(f"I_{{{pivot}}} = I_{_sub(centre(d, b.name))} + m\\,d^2 = {tex(d, b.inertia)} + {tex(d, b.mass)}\\left({tex(d, dist)}\\right)^2"
                    f" = {tex(d, io)}", f"I-{pivot}"))
        say_words("pivot_energy", pivot=pivot, equation=ref(f"I-{pivot}"))


#: The engine's names of its agreement checks (mdof.compare), and the key of each one's words.
_CHECKS = {
    "accelerations at numeric point": "check_numeric",
    "M and f equal after expand (T = I)": "check_expand",
    "each free-body row is a combination of the Lagrange rows (exact determinant test)": "check_combination",
}


def check_label(check: str, lang: str) -> str:
    """The engine's name of an agreement check in a student's words (``words('check_*')``)."""
    for phrase, key in _CHECKS.items():  # the engine names its checks in English
        if check.startswith(phrase):
            rest = check[len(phrase):].strip()
            return words(key, lang, n=rest) if rest else words(key, lang, n="").replace("  ", " ").strip()
    return check


def agreement_checks(d, lang: str) -> str:
    """The table of every agreement check the build ran on ``d`` (the test states chosen at
    random, then the exact test), for the page on how the report was built, not the system's."""
    rows = [[check_label(check, lang), "✔" if ok else "✘"] for check, ok, _ in d.agreement.checks]
    return table(rows, [words("head_check", lang), ""])


def agreement_section(d):
    """The agreement of the two routes, said once as a student says it; the checks that prove it
    (:func:`agreement_checks`) are on the page on how the report was built."""
    a = d.agreement
    require(a.holds, system=d.model.name, check="agreement of the free-body and Lagrange routes",
            detail=a.message)
    say(**{lang: f"### {words('agreement_heading', lang)}\n\n{words('agreement_intro', lang)} "
           + words("identity_note" if a.identity else "combination_note", lang) for lang in LANGUAGES})
    if not a.identity:
        md(f"$$ \\mathbf{{R}}(0) = {tex(d, a.relation_at_rest)} $$")
        combinations(d)


def _balance_words(d, bal, lang: str) -> str:
    """What a balance is, in words: the moments about the body's mass centre G (or a pivot), or
    the sum of forces along x or y."""
    if bal.axis in "xy":
        return words("balance_forces", lang, axis=bal.axis)
    if bal.about == "G":
        return words("balance_moments_G", lang, centre=centre(d, bal.body))
    return words("balance_moments_about", lang, point=bal.about)


def combinations(d) -> None:
    """Each free-body equation that is not the Lagrange equation of its coordinate (a row of
    R(0) other than the identity's: moments taken about a moving centre of mass, as in the
    chapter's example 7.3), said so and shown as the combination of Lagrange's linear equations
    that it is, with R(0)'s coefficients (the engine's relation, :class:`mdof.compare.Agreement`);
    where that mixes a coordinate's stiffness with the other coordinates' equations (a negative
    coefficient where Lagrange's is positive), said what the coefficient is not."""
    m, a = d.model, d.agreement
    R0 = a.relation_at_rest
    if R0 is None:
        return
    fbd_rows, lag_rows = linear_rows(d.linear_fbd), linear_rows(d.linear)
    prefix = "lag-lin" if _nonlinear(d, [t.lhs for t in d.lagrange.terms]) else "lag"
    n = len(m.q)
    for i in range(n):
        if all(R0[i, j] == (1 if i == j else 0) for j in range(n)):
            continue
        combination = sp.Add(*[R0[i, j] * lag_rows[j] for j in range(n)])
        require(sp.expand(fbd_rows[i] - combination) == 0, system=m.name,
                check=f"free-body equation {i + 1} as R(0)'s combination of Lagrange's",
                detail=f"{sp.expand(fbd_rows[i] - combination)} left over")
        # the row as the free-body page writes it: turned when its first term is negative
        row, turn = (-fbd_rows[i], -1) if turned(d, fbd_rows[i]) else (fbd_rows[i], 1)
        pieces, groups = expr_pieces(d, row)
        parts = []
        for j in range(n):
            r = sp.factor(turn * R0[i, j])
            if r == 0:
                continue
            negative = r.could_extract_minus_sign()
            r = -r if negative else r
            parts.append((negative, ref(f"{prefix}-{j + 1}") if r == 1 else rf"{tex(d, r)} \cdot {ref(f'{prefix}-{j + 1}')}"))
        bal = d.fbd.balances[d.fbd.equations[i].balance]
        q = m.coordinates[i].latex
        say(**{lang: words("combination_row", lang, coordinate=q, balance=_balance_words(d, bal, lang),
                           body=plain.markdown(upper_first(name(d, bal.body, lang))))
               for lang in LANGUAGES})
        md(numbered(broken(pieces, groups=groups, rhs=" ".join(signed(parts))), None))
        Kf, Kl = sp.factor(turn * d.linear_fbd.K[i, i]), sp.factor(d.linear.K[i, i])
        if Kf != 0 and Kl != 0 and Kf.could_extract_minus_sign() != Kl.could_extract_minus_sign():
            others = [j for j in range(n) if j != i and d.linear_fbd.M[i, j] != 0]
            accelerations = [f"${tex(d, m.qdd[j])}$" for j in others]
            say(**{lang: words("combination_stiffness", lang, coordinate=q, fbd=tex(d, Kf), lagrange=tex(d, Kl),
                               accelerations=_listed(accelerations, lang), equation=ref(f"{prefix}-{i + 1}"))
                   for lang in LANGUAGES})


def force_unit(units, i: int) -> str:
    """The unit of a generalized force on coordinate ``i`` of ``units`` (m or rad): N on a
    translation, N·m (a couple) on a rotation."""
    return "N·m" if units[i] == "rad" else "N"


def check_free_response(system: str, names, time, modal, integrated, q0, *, damped: bool) -> float:
    """The largest difference between the free response of the modal solution and of the
    numerical integration, required (:func:`mdof.report.checks.require`) to be below 10⁻⁶ of the
    initial state's size (at least 10⁻⁶): otherwise the page is not built, and the message names
    the coordinate and the instant where they differ most."""
    diff = np.abs(np.asarray(modal) - np.asarray(integrated))
    err = float(diff.max())
    allowed = 1e-6 * max(1.0, float(np.abs(np.asarray(q0, float)).max()))
    i, j = np.unravel_index(int(np.argmax(diff)), diff.shape)
    solution = "damped modal free response (complex modes of the state-space form)" if damped \
        else "modal free response (undamped modes)"
    require(err < allowed, system=system, check=f"{solution} against the numerical integration",
            detail=f"largest difference {err:.3g} at {names[i]}, t = {float(time[j]):.4g} s; allowed {allowed:.3g}")
    return err


#: How a page writes a coordinate's unit after a value, in math: 0,05 rad, 0,01 m.
UNIT_TEX = {"m": r"\,\mathrm{m}", "rad": r"\,\mathrm{rad}", "1": ""}


def initial_state(labels, units, q0, lang: str) -> str:
    r"""The initial displacements as a caption gives them, each with its unit (in math):
    ``x_1(0) = 0{,}01\,\mathrm{m},\ \theta(0) = 0\,\mathrm{rad}`` (a zero too: which coordinates
    are lengths and which angles is read here, not guessed)."""
    def one(i):
        return f"{labels[i].strip('$')}(0) = {num(float(q0[i]), lang, 'g', math=True)}{UNIT_TEX.get(units[i], '')}"
    return ",\\ ".join(one(i) for i in range(len(q0)))


def twin_note(units, key: str, **values) -> dict[str, str]:
    """Per language, the words that give the reason for two y axes' ranges (``twin_zero``: a
    time response, each axis its own scale with the zeros level; ``twin_matched``: one scale on
    both), or nothing when every coordinate is read on one axis."""
    mixed = len(set(units)) > 1
    return {lang: words(key, lang, **values) if mixed else "" for lang in LANGUAGES}


def mode_reading(Φ, labels, units, lang: str, mode: int = 0) -> str:
    r"""What a mode's components mean, read off one mode (the first): only the ratios between the
    coordinates count, written as one of them, ``x_1 = 0{,}8229\,\theta``, against the mode's
    largest component (scaled to 1); with translations and rotations, the other one is the
    largest of the other kind (its ratio in m per rad, or rad per m) and the sentence says how
    the largest component is chosen and that both axes have one scale."""
    φ = np.asarray(shape(Φ), float)[:, mode]
    ref = int(np.argmax(np.abs(φ)))
    φ = φ / φ[ref]
    others = [i for i in range(len(φ)) if i != ref]
    if not others:
        return ""
    mixed = len(set(units)) > 1
    moving = [i for i in others if φ[i] != 0]
    if not moving:  # a mode of one coordinate alone (uncoupled): no ratio to read
        return words("mode_alone", lang, mode=mode + 1, coordinate=labels[ref])
    pool = [i for i in moving if units[i] != units[ref]] if mixed else moving
    other = max(pool or moving, key=lambda i: (abs(φ[i]), -i))
    mixed = mixed and units[other] != units[ref]
    values = dict(mode=mode + 1, other=labels[other].strip("$"), reference=labels[ref].strip("$"),
                  ratio=num(φ[other], lang, math=True))
    if mixed:
        return words("mode_reading_mixed", lang, **values, other_unit=units[other], reference_unit=units[ref])
    return words("mode_reading", lang, **values)


def _damped_cells(modes, r: int, lang: str) -> list[str]:
    """The ζ and ω_d cells of mode ``r`` of the modes table."""
    ζ = modes.ζ[r]
    zeta = num(ζ, lang) if np.isfinite(ζ) else "—"
    if modes.oscillates[r]:
        return [zeta, num(modes.ω_d[r], lang)]
    if modes.critical[r]:
        return [zeta, words("critically_damped", lang)]
    return [zeta, words("overdamped", lang) if modes.overdamped[r] else "—"]


def results_section(d, values: dict, q0, *, force_on: int = 0, duration: float = 2.0,
                    forced_note: dict | None = None):
    """The numeric results of a system: values, natural frequencies and modes, free response
    (modal solution checked against the integration) and frequency response. With dampers
    (C ≠ 0 at these values) the free response and the frequency response are those of the damped
    equations, and the modes table gives each mode's ζ and ω_d from the state-space form
    (:func:`mdof.linear.damped_modes`)."""
    m = d.model
    lin = d.linear
    labels = [f"${c.latex}$" for c in m.coordinates]
    rows = {lang: [[f"${p.latex}$", num(values[p.name], lang, "g")] for p in m.parameters if p.name in values]
            for lang in LANGUAGES}
    say(**{lang: words("values_intro", lang) + "\n\n"
           + table(rows[lang], [words("head_parameter", lang), words("head_value", lang)]) for lang in LANGUAGES})
    ω, Φ = lin.modes(values)
    Φ = shape(Φ)
    Mn, Cn, Kn = lin.numeric(values)
    damped = bool(np.any(Cn != 0))
    sym = lin.symbolic_frequencies()
    if sym is not None:
        md(numbered(r",\quad ".join(rf"\omega_{i + 1}^2 = {tex(d, r)}" for i, r in enumerate(sorted(sym, key=lambda r: float(r.subs({p.symbol: values.get(p.name, 1) for p in m.parameters}))))), "frequencies"))
    else:
        w2, w = sp.Symbol("w2"), sp.Symbol(r"\omega", positive=True)
        say_words("characteristic_equation")
        poly = sp.expand(lin.characteristic_polynomial(w2).subs(w2, w ** 2))
        terms = sorted(sp.Add.make_args(poly), key=lambda t: (-sp.degree(t, w), sp.default_sort_key(t)))
        if terms[0].could_extract_minus_sign():
            terms = [-t for t in terms]
        # ω after the parameters, as a coordinate would be: m^3 ω^6, not ω^6 m^3.
        options = {**_options(d), "coordinates": _options(d)["coordinates"] + [w]}
        pieces = signed([(t.could_extract_minus_sign(), latex(-t if t.could_extract_minus_sign() else t, **options))
                         for t in terms])
        md(numbered(broken(pieces, rhs='0', budget=BUDGET - TAG), "characteristic"))
    if damped:
        # ζ and ω_d from the eigenvalues of A, each mode beside the undamped one it moves most.
        modes = damped_modes(Mn, Cn, Kn)
        say_words("state_space_intro")
        md(numbered(r"\dot{\mathbf{y}} = \mathbf{A}\,\mathbf{y}, \qquad \mathbf{A} = \begin{bmatrix} \mathbf{0} & \mathbf{I} \\"
                    r" -\mathbf{M}^{-1}\mathbf{K} & -\mathbf{M}^{-1}\mathbf{C} \end{bmatrix}", "state"))
        say_words("damping_note")
        if proportional_damping(Mn, Cn, Kn):
            # The undamped modes uncouple C: ζ from Φᵀ C Φ, which must be the state space's.
            ζ = modal_damping_ratios(Mn, Cn, Kn)
            both = np.isfinite(ζ) & np.isfinite(modes.ζ)
            worst = float(np.abs(ζ - modes.ζ)[both].max(initial=0.0))
            require(worst <= 1e-6 * max(1.0, float(np.abs(ζ[both]).max(initial=0.0))), system=m.name,
                    check="proportional damping: ζ from Φᵀ C Φ against the state-space eigenvalues",
                    detail=f"largest difference {worst:.3g}")
            say_words("proportional_note")
        else:
            say_words("nonproportional_note")
        head = {lang: [words("head_mode", lang), "ω (rad/s)", "f (Hz)", words("head_damping_ratio", lang),
                       words("head_damped_frequency", lang)] + labels for lang in LANGUAGES}
        body = {lang: [[str(r + 1), num(ω[r], lang), num(ω[r] / (2 * np.pi), lang)] + _damped_cells(modes, r, lang)
                       + [num(x, lang) for x in Φ[:, r]] for r in range(len(ω))] for lang in LANGUAGES}
        intro, shapes = "modes_intro_damped", "modes_caption_damped"
    else:
        head = {lang: [words("head_mode", lang), "ω (rad/s)", "f (Hz)"] + labels for lang in LANGUAGES}
        body = {lang: [[str(r + 1), num(ω[r], lang), num(ω[r] / (2 * np.pi), lang)] + [num(x, lang) for x in Φ[:, r]]
                       for r in range(len(ω))] for lang in LANGUAGES}
        intro, shapes = "modes_intro", "modes_caption"
    say(**{lang: words(intro, lang, figure=figure_ref("modos")) + "\n\n" + table(body[lang], head[lang]) for lang in LANGUAGES})
    units = draw.coordinate_units(d.model)  # m or rad, from the model: never guessed from a label
    figure("modos", lambda lang: draw.plot_modes(ω, Φ, labels, lang=lang, units=units).figure,
           caption={lang: words(shapes, lang, reading=mode_reading(Φ, labels, units, lang)) for lang in LANGUAGES})
    time = np.linspace(0, duration, 801)
    q0 = np.asarray(q0, float)
    v0 = np.zeros_like(q0)
    if damped:
        modal = damped_free_response(Mn, Cn, Kn, q0, v0, time)
    else:
        modal = modal_free_response(Mn, Kn, q0, v0, time)
    ivp = integrate_free_response(Mn, Cn, Kn, q0, v0, time)
    err = check_free_response(m.name, [c.name for c in m.coordinates], time, modal, ivp, q0, damped=damped)
    ic = {lang: initial_state(labels, units, q0, lang) for lang in LANGUAGES}
    axes = twin_note(units, "twin_zero")
    legend, caption = ("legend_modal_damped", "free_response_caption_damped") if damped else \
        ("legend_modal", "free_response_caption")
    say(**{lang: words("free_response_intro", lang, figure=figure_ref("respuesta_libre")) for lang in LANGUAGES})
    figure("respuesta_libre",
           lambda lang: draw.plot_response(time, {words(legend, lang): modal, words("legend_numeric", lang): ivp},
                                           labels, lang=lang, units=units).figure,
           caption={lang: words(caption, lang, initial=ic[lang], difference=num(err, lang, ".1e"), axes=axes[lang])
                    for lang in LANGUAGES})
    force = np.zeros(len(ω))
    force[force_on] = 1.0
    # From below the lowest mode that is not a rigid-body motion (ω = 0 makes K − ω²M singular).
    lowest = float(ω[ω > 0][0]) if np.any(ω > 0) else 1.0
    w = np.linspace(0.05 * lowest, 1.5 * max(float(ω[-1]), lowest), 1500)
    amp = frequency_response(Mn, Cn, Kn, force, w)   # with C: the damped steady state
    unit = force_unit(units, force_on)
    note = forced_note or {lang: words("forced_note", lang, coordinate=labels[force_on], unit=unit) for lang in LANGUAGES}
    say(**{lang: words("frequency_response_intro", lang, figure=figure_ref("respuesta_frecuencia"),
                       coordinate=labels[force_on]) for lang in LANGUAGES})
    figure("respuesta_frecuencia",
           lambda lang: draw.plot_frequency_response(w, amp, labels, lang=lang, natural=ω, units=units,
                                                     force_unit=unit).figure,
           caption={lang: words("frequency_response_caption_damped" if damped else "frequency_response_caption", lang,
                                note=note[lang],
                                axes=twin_note(units, "twin_matched", left=f"m/{unit}", right=f"rad/{unit}")[lang])
                    for lang in LANGUAGES})
    return ω, Φ


# -- printed versus derived -------------------------------------------------------------------------

def printed_section(d, items: list[dict]):
    """A computed table: each item the chapter prints beside the engine's result.

    Each item: ``label``, ``printed`` (a string in the model file's names: an expression, a
    ``Matrix([...])`` or an equation ``lhs = rhs``), ``derived`` (the engine's expression or
    matrix; an equation is compared as lhs − rhs, up to a constant factor), optional ``rows``
    (derived equations a printed one may combine), and for an expected mismatch ``why``
    (``{"es": …, "en": …}``). Requires (:func:`mdof.report.checks.require`) that exactly the items
    with ``why`` mismatch, so a slip in the transcription shows up as a failure naming the items,
    not as a silent "differs".
    """
    from mdof.compare import match_printed

    m = d.model
    variables = m.qdd + m.qd + m.q + [i.expr for i in m.inputs]
    results = []
    for item in items:
        text = item["printed"]
        if "=" in text and not text.lstrip().startswith("Matrix"):
            lhs, rhs = text.split("=")
            printed = sp.expand(m.read(lhs) - m.read(rhs))
        else:
            printed = m.read(text)
        derived = item["derived"]
        if isinstance(printed, sp.MatrixBase):
            diff = (printed - derived).applyfunc(sp.simplify)
            bad = [(i, j) for i in range(diff.rows) for j in range(diff.cols) if diff[i, j] != 0]
            status = "differs" if bad else "equal"
            results.append((item, printed, derived, status, None, bad))
        else:
            r = match_printed(item["label"], printed, derived, rows=item.get("rows"), variables=variables)
            results.append((item, printed, derived, r.status, r.factor, None))
    def shown(item, derived):
        """(printed, derived) as display TeX, each broken into lines like every long formula."""
        text = item["printed"]
        if "=" in text and not text.lstrip().startswith("Matrix"):
            lhs, rhs = (m.read(side, evaluate=False) for side in text.split("="))
            terms = list(sp.Add.make_args(lhs))
            pieces = signed([(t.could_extract_minus_sign(), tex(d, -t if t.could_extract_minus_sign() else t))
                             for t in terms])
            return broken(pieces, rhs=tex(d, rhs)), equation_tex(d, derived)
        value = m.read(text, evaluate=False)
        if isinstance(derived, sp.MatrixBase):
            return tex(d, value), tex(d, derived)
        pieces, groups = expr_pieces(d, derived)
        printed_terms = list(sp.Add.make_args(value))
        p_pieces = signed([(t.could_extract_minus_sign(), tex(d, -t if t.could_extract_minus_sign() else t))
                           for t in printed_terms])
        return broken(p_pieces), broken(pieces, groups=groups)

    tables = {}
    for lang in LANGUAGES:
        blocks = []
        for item, printed, derived, status, factor, bad in results:
            word = words(f"status_{status}", lang, factor=f"${tex(d, factor)}$" if factor is not None else "")
            if bad:
                where = ", ".join(f"({i + 1},{j + 1})" for i, j in bad)
                word += f" {where}"
            mark = "✘" if status == "differs" else "✔"
            shown_p, shown_d = shown(item, derived)
            blocks.append(f"**{item['label']}** — {mark} {word}\n\n{words('head_printed', lang).capitalize()}:\n\n"
                          f"$$ {shown_p} $$\n\n{words('head_derived', lang).capitalize()}:\n\n$$ {shown_d} $$")
        tables[lang] = "\n\n".join(blocks)
    say(**{lang: f"### {words('printed_heading', lang)}\n\n{words('printed_intro', lang)}\n\n" + tables[lang]
           for lang in LANGUAGES})
    unexpected = [item["label"] for item, _, _, status, _, _ in results if (status == "differs") != ("why" in item)]
    require(not unexpected, system=m.name, check="printed versus derived",
            detail="printed and derived disagree where no explanation expects it (or agree where one "
                   f"does): {', '.join(unexpected)}")
    for item, printed, derived, status, factor, bad in results:
        if status == "differs":
            say(**{lang: f"!!! warning \"{item['label']}\"\n    " + item["why"][lang] for lang in LANGUAGES})
    return results


def influence_section(d):
    """K from unit-displacement states and A from unit-force states, checked against the routes
    (a :class:`~mdof.report.checks.CheckFailed` naming the system and the entries that differ)."""
    from mdof.influence import flexibility_influence, stiffness_influence

    system = d.model.name
    K = stiffness_influence(d.model)

    def differing(X: sp.Matrix, Y: sp.Matrix) -> str:
        D = (X - Y).applyfunc(sp.simplify)
        return ", ".join(f"({i + 1},{j + 1}): {sp.sstr(X[i, j])} vs {sp.sstr(Y[i, j])}"
                         for i in range(D.rows) for j in range(D.cols) if D[i, j] != 0)

    bad = differing(K, d.linear.K)
    require(not bad, system=system, check="influence coefficients K against Lagrange's K", detail=bad)
    if d.agreement.identity:   # the free-body rows are the Lagrange rows: their K is the same
        bad = differing(K, d.linear_fbd.K)
        require(not bad, system=system, check="influence coefficients K against the free-body K", detail=bad)
    A = flexibility_influence(d.model, K)
    bad = differing(A * d.linear.K, sp.eye(K.shape[0]))
    require(not bad, system=system, check="flexibility A times K is the identity", detail=bad)
    one = f"\\mathbf{{K}} = {tex(d, K)}, \\qquad \\mathbf{{A}} = \\mathbf{{K}}^{{-1}} = {tex(d, A)}"
    if width(one) <= BUDGET - TAG:
        md(numbered(one, "influence"))
    else:
        md(numbered(f"\\mathbf{{K}} = {tex(d, K)}", "influence-K"))
        md(numbered(f"\\mathbf{{A}} = \\mathbf{{K}}^{{-1}} = {tex(d, A)}", "influence-A"))
    say_words("influence_note")
    return K, A
