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

import numpy as np
import sympy as sp

from mdof import draw, i18n
from mdof.i18n import LANGUAGES
from mdof.linear import frequency_response, integrate_free_response, modal_free_response
from mdof.report.literate import eq, figure, md, say, table



def words(key: str, lang: str, **values) -> str:
    """The narration's text ``key`` in ``lang`` (``i18n/<lang>/report.yaml``), formatted with ``values``."""
    return i18n.word("report", key, lang).format(**values)


def say_words(key: str, **values) -> None:
    """Show the text ``key`` on every language's page."""
    say(**{lang: words(key, lang, **values) for lang in LANGUAGES})


# -- formatting ---------------------------------------------------------------------------------

def tex(d, expr) -> str:
    return sp.latex(expr, symbol_names=d.model.symbol_names)


def termwise(terms, each=lambda e: e) -> sp.Expr:
    """An energy kept as the sum of its element terms, each factored: short enough to read."""
    return sp.Add(*[sp.factor(each(e)) for _, e in terms])


def _element(d, f):
    return next((e for e in d.model.springs + d.model.dampers if e.name == f.source), None)


def term(d, f, c) -> tuple[bool, str]:
    """(negative?, LaTeX) of one force's contribution; a spring's as k·(elongation)."""
    e = _element(d, f) if f is not None and f.kind in ("spring", "damper") else None
    if e is not None:
        inner = sp.expand(c / e.coefficient)
        sign = 1
        if inner.could_extract_minus_sign() and not isinstance(inner, sp.Add):
            inner, sign = -inner, -1
        k = tex(d, e.coefficient)
        body = rf"{k}\left({tex(d, inner)}\right)" if isinstance(inner, sp.Add) else f"{k} {tex(d, inner)}"
        return sign < 0, body
    c = sp.factor(c)
    if c.could_extract_minus_sign():
        return True, tex(d, -c)
    return False, tex(d, c)


def signed_sum(d, parts, forces=None) -> str:
    """Terms written one by one, as a student adds them up."""
    out = ""
    for i, c in enumerate(parts):
        negative, body = term(d, forces[i] if forces else None, c)
        out += (" - " if negative else (" + " if out else "")) + body
    return out or "0"


def equation(d, expr) -> str:
    """An expression that equals zero, ordered by accelerations, rates, coordinates."""
    return f"$$ {tex(d, sp.collect(sp.expand(expr), d.model.qdd + d.model.qd))} = 0 $$"


def matrix_eq(d, M, C, K, F) -> str:
    q = sp.Matrix(d.model.q)
    parts = [f"{tex(d, M)} {tex(d, sp.Matrix(d.model.qdd))}"]
    if C != sp.zeros(*C.shape):
        parts.append(f"{tex(d, C)} {tex(d, sp.Matrix(d.model.qd))}")
    parts.append(f"{tex(d, K)} {tex(d, q)}")
    return "$$ " + " + ".join(parts) + f" = {tex(d, F)} $$"


def coord(d, i) -> str:
    return f"${d.model.coordinates[i].latex}$"


def name(d, body, lang):
    b = d.model.body(body)
    return b.text.get(lang, body)


# -- sections -------------------------------------------------------------------------------------

def model_section(d):
    m = d.model
    say(**{lang: m.description.get(lang, "") for lang in LANGUAGES})
    figure("esquema", lambda lang: draw.plot_schematic(m, lang=lang).figure,
           caption={lang: words("schematic_caption", lang, title=m.title[lang].split(':')[0].lower())
                    for lang in LANGUAGES})

    def tables(lang):
        rows = [[f"${p.latex}$", p.text.get(lang, "")] for p in m.parameters]
        crow = [[f"${c.latex}$", c.text.get(lang, "")] for c in m.coordinates]
        return (words("parameters_heading", lang) + "\n\n"
                + table(rows, [words("head_symbol", lang), words("head_meaning", lang)])
                + "\n\n" + words("coordinates_heading", lang) + "\n\n"
                + table(crow, [words("head_coordinate", lang), words("head_meaning", lang)]))

    say(**{lang: tables(lang) for lang in LANGUAGES})


def _direction(f, lang) -> str:
    if f.direction is None:
        return "↺"
    x, y = (float(v) for v in f.direction)
    arrows = {(1, 0): "→", (-1, 0): "←", (0, 1): "↑", (0, -1): "↓"}
    return arrows.get((round(x), round(y)) if abs(abs(x) + abs(y) - 1) < 1e-12 else None,
                      f"({x:.2f}, {y:.2f})")


def fbd_section(d):
    m, fbd = d.model, d.fbd
    figure("dcl", lambda lang: draw.plot_free_bodies(fbd, lang=lang),
           caption={lang: words("fbd_caption", lang) for lang in LANGUAGES})
    for b in m.bodies:
        forces = fbd.forces[b.name]
        rows = {lang: [[words(f"kind_{f.kind}", lang) + (f" ${f.label}$" if f.label and f.kind in ("spring", "damper") else ""),
                        "$" + ("-" if term(d, f, f.magnitude)[0] else "") + term(d, f, f.magnitude)[1] + "$",
                        _direction(f, lang)] for f in forces] for lang in LANGUAGES}
        say(**{lang: f"### {name(d, b.name, lang).capitalize()}\n\n" + words("forces_intro", lang) + "\n\n"
               + table(rows[lang], [words(k, lang) for k in ("head_force", "head_magnitude", "head_sense")], align="llc")
               for lang in LANGUAGES})
        for bal in (x for x in fbd.balances if x.body == b.name):
            if not bal.terms and bal.effective == 0:
                continue
            lhs = signed_sum(d, [c for _, c in bal.terms], [f for f, _ in bal.terms])
            if bal.axis in "xy":
                head = rf"\sum F_{bal.axis} = m\,a_{{G{bal.axis}}}:"
            elif bal.about == "G":
                head = r"\sum M_G = I_G\,\alpha:"
            else:
                head = rf"\sum M_{{{bal.about}}} = I_{{{bal.about}}}\,\alpha:"
            md(f"$$ {head}\\quad {lhs} = {tex(d, sp.factor(bal.effective)) if bal.effective != 0 else '0'} $$")
        pivot = fbd.pivot(b.name)
        if pivot:
            say_words("pivot_note", pivot=pivot)
    say(**{lang: f"### {words('reactions_heading', lang)}\n\n{words('reactions_intro', lang)}" for lang in LANGUAGES})
    rows = {lang: [] for lang in LANGUAGES}
    for step in fbd.steps:
        bal = fbd.balances[step.balance]
        what = {"x": r"$\sum F_x$", "y": r"$\sum F_y$", "M": r"$\sum M$"}[bal.axis]
        for lang in LANGUAGES:
            rows[lang].append([f"${tex(d, step.reaction)}$", f"{what}, {name(d, bal.body, lang)}",
                               f"${tex(d, fbd.reactions[step.reaction])}$"])
    say(**{lang: table(rows[lang], [words(k, lang) for k in ("head_reaction", "head_from_equation", "head_value")])
           for lang in LANGUAGES})
    say_words("equations_intro")
    for i, e in enumerate(fbd.equations):
        md(equation(d, e.lhs))
    lin = d.linear_fbd
    say_words("fbd_linearised")
    md(matrix_eq(d, lin.M, lin.C, lin.K, lin.F))


def lagrange_section(d):
    m, lag = d.model, d.lagrange
    say_words("energies_with_dissipation" if lag.dissipation_terms else "energies_without_dissipation")
    md(f"$$ T = {signed_sum(d, [e for _, e in lag.kinetic_terms])} $$")
    md(f"$$ V = {signed_sum(d, [e for _, e in lag.potential_terms])} $$")
    if lag.dissipation_terms:
        md(f"$$ D = {signed_sum(d, [e for _, e in lag.dissipation_terms])} $$")
    say_words("lagrangian_intro")
    for i, term in enumerate(lag.terms):
        c = m.coordinates[i]
        qd = tex(d, c.qd)
        q = c.latex
        say_words("coordinate_title", coordinate=q)
        lines = [rf"\frac{{\partial L}}{{\partial {qd}}} &= {tex(d, term.dL_dqd)}",
                 rf"\frac{{d}}{{dt}}\frac{{\partial L}}{{\partial {qd}}} &= {tex(d, term.ddt_dL_dqd)}",
                 rf"\frac{{\partial L}}{{\partial {q}}} &= {tex(d, term.dL_dq)}"]
        if lag.dissipation_terms:
            lines.append(rf"\frac{{\partial D}}{{\partial {qd}}} &= {tex(d, term.dD_dqd)}")
        lines.append(rf"Q_{{{q}}} &= {tex(d, term.Q)}")
        md("$$ \\begin{aligned} " + r" \\ ".join(lines) + " \\end{aligned} $$")
        md(equation(d, term.lhs))
    lin = d.linear
    say_words("lagrange_linearised")
    md(matrix_eq(d, lin.M, lin.C, lin.K, lin.F))


#: The engine's names of its agreement checks (mdof.compare), and the key of each one's words.
_CHECKS = {
    "accelerations at numeric point": "check_numeric",
    "M and f equal after expand (T = I)": "check_expand",
    "each free-body row is a combination of the Lagrange rows (exact determinant test)": "check_combination",
}


def agreement_section(d):
    a = d.agreement
    assert a.holds, a.message
    rows = {lang: [] for lang in LANGUAGES}
    for check, ok, detail in a.checks:
        for lang in LANGUAGES:
            label = check
            for phrase, key in _CHECKS.items():  # the engine names its checks in English
                label = label.replace(phrase, words(key, lang))
            rows[lang].append([label, "✔" if ok else "✘"])
    say(**{lang: f"### {words('agreement_heading', lang)}\n\n{words('agreement_intro', lang)}\n\n"
           + table(rows[lang], [words("head_check", lang), ""]) for lang in LANGUAGES})
    say_words("identity_note" if a.identity else "combination_note")
    if not a.identity:
        md(f"$$ T(0) = {tex(d, a.relation_at_rest)} $$")


def results_section(d, values: dict, q0, *, force_on: int = 0, duration: float = 2.0,
                    forced_note: dict | None = None):
    m = d.model
    lin = d.linear
    labels = [f"${c.latex}$" for c in m.coordinates]
    rows = [[f"${p.latex}$", f"{values[p.name]:g}"] for p in m.parameters if p.name in values]
    say(**{lang: words("values_intro", lang) + "\n\n"
           + table(rows, [words("head_parameter", lang), words("head_value", lang)]) for lang in LANGUAGES})
    ω, Φ = lin.modes(values)
    sym = lin.symbolic_frequencies()
    if sym is not None:
        md("$$ " + r",\quad ".join(rf"\omega_{i + 1}^2 = {tex(d, r)}" for i, r in enumerate(sorted(sym, key=lambda r: float(r.subs({p.symbol: values.get(p.name, 1) for p in m.parameters}))))) + " $$")
    else:
        w2 = sp.Symbol(r"omega^2")
        say_words("characteristic_equation")
        md(f"$$ {tex(d, lin.characteristic_polynomial(w2))} = 0 $$")
    head = {lang: [words("head_mode", lang), "ω (rad/s)", "f (Hz)"] + labels for lang in LANGUAGES}
    body = [[str(r + 1), f"{ω[r]:.4g}", f"{ω[r] / (2 * np.pi):.4g}"] + [f"{x:.4g}" for x in Φ[:, r]]
            for r in range(len(ω))]
    say(**{lang: words("modes_intro", lang) + "\n\n" + table(body, head[lang]) for lang in LANGUAGES})
    figure("modos", lambda lang: draw.plot_modes(ω, Φ, labels, lang=lang).figure,
           caption={lang: words("modes_caption", lang) for lang in LANGUAGES})
    Mn, Cn, Kn = lin.numeric(values)
    time = np.linspace(0, duration, 801)
    q0 = np.asarray(q0, float)
    v0 = np.zeros_like(q0)
    modal = modal_free_response(Mn, Kn, q0, v0, time)
    ivp = integrate_free_response(Mn, Cn, Kn, q0, v0, time)
    err = float(np.abs(modal - ivp).max())
    assert err < 1e-6 * max(1.0, float(np.abs(q0).max())), err
    ic = ", ".join(f"{labels[i].strip('$')}(0) = {q0[i]:g}" for i in range(len(q0)))
    figure("respuesta_libre",
           lambda lang: draw.plot_response(time, {words("legend_modal", lang): modal, "solve_ivp": ivp},
                                           labels, lang=lang).figure,
           caption={lang: words("free_response_caption", lang, initial=ic, difference=err) for lang in LANGUAGES})
    force = np.zeros(len(ω))
    force[force_on] = 1.0
    w = np.linspace(0.05 * ω[0], 1.5 * ω[-1], 1500)
    amp = frequency_response(Mn, Cn, Kn, force, w)
    note = forced_note or {lang: words("forced_note", lang, coordinate=labels[force_on]) for lang in LANGUAGES}
    figure("respuesta_frecuencia",
           lambda lang: draw.plot_frequency_response(w, amp, labels, lang=lang, natural=ω).figure,
           caption={lang: words("frequency_response_caption", lang, note=note[lang]) for lang in LANGUAGES})
    return ω, Φ


# -- printed versus derived -------------------------------------------------------------------------

def printed_section(d, items: list[dict]):
    """A computed table: each item the chapter prints beside the engine's result.

    Each item: ``label``, ``printed`` (a string in the model file's names: an expression, a
    ``Matrix([...])`` or an equation ``lhs = rhs``), ``derived`` (the engine's expression or
    matrix; an equation is compared as lhs − rhs, up to a constant factor), optional ``rows``
    (derived equations a printed one may combine), and for an expected mismatch ``why``
    (``{"es": …, "en": …}``). Asserts that exactly the items with ``why`` mismatch, so a slip
    in the transcription shows up as a failure, not as a silent "differs".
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
    tables = {}
    for lang in LANGUAGES:
        rows = []
        for item, printed, derived, status, factor, bad in results:
            word = words(f"status_{status}", lang, factor=f"${tex(d, factor)}$" if factor is not None else "")
            if bad:
                where = ", ".join(f"({i + 1},{j + 1})" for i, j in bad)
                word += f" {where}"
            mark = "✘" if status == "differs" else "✔"
            text = item["printed"]
            if "=" in text and not text.lstrip().startswith("Matrix"):
                lhs, rhs = (tex(d, m.read(side, evaluate=False)) for side in text.split("="))
                shown_p, shown_d = f"${lhs} = {rhs}$", f"${equation(d, derived).strip('$ ')}$"
            else:
                shown_p, shown_d = f"${tex(d, m.read(text, evaluate=False))}$", f"${tex(d, derived)}$"
            rows.append([item["label"], shown_p, shown_d, f"{mark} {word}"])
        head = [words(k, lang) for k in ("head_equation", "head_printed", "head_derived", "head_result")]
        tables[lang] = table(rows, head)
    say(**{lang: f"### {words('printed_heading', lang)}\n\n{words('printed_intro', lang)}\n\n" + tables[lang]
           for lang in LANGUAGES})
    unexpected = [item["label"] for item, _, _, status, _, _ in results if (status == "differs") != ("why" in item)]
    assert not unexpected, f"printed and derived disagree where no explanation expects it (or agree where one does): {unexpected}"
    for item, printed, derived, status, factor, bad in results:
        if status == "differs":
            say(**{lang: f"!!! warning \"{item['label']}\"\n    " + item["why"][lang] for lang in LANGUAGES})
    return results


def influence_section(d):
    """K from unit-displacement states and A from unit-force states, asserted against the routes."""
    from mdof.influence import flexibility_influence, stiffness_influence

    K = stiffness_influence(d.model)
    assert (K - d.linear.K).applyfunc(sp.simplify) == sp.zeros(*K.shape), "influence K differs from Lagrange's"
    assert (K - d.linear_fbd.K).applyfunc(sp.simplify) == sp.zeros(*K.shape) or not d.agreement.identity
    A = flexibility_influence(d.model, K)
    assert (A * d.linear.K).applyfunc(sp.simplify) == sp.eye(K.shape[0]), "A K is not the identity"
    md(f"$$ \\mathbf{{K}} = {tex(d, K)}, \\qquad \\mathbf{{A}} = \\mathbf{{K}}^{{-1}} = {tex(d, A)} $$")
    say_words("influence_note")
    return K, A
