"""Shared narration of a derivation, for the literate sources of this folder.

Every formula shown comes from the engine's objects (:class:`mdof.Derivation`); the
words around them are the same for every system, in both languages. A source calls
these in order: :func:`model_section`, :func:`fbd_section`, :func:`lagrange_section`,
:func:`agreement_section`, :func:`results_section`.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from mdof import draw
from mdof.linear import frequency_response, integrate_free_response, modal_free_response
from mdof.report.literate import eq, figure, md, say, table

from mdof.i18n import LANGUAGES as LANG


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
    say(es=m.description.get("es", ""), en=m.description.get("en", ""))
    figure("esquema", lambda lang: draw.plot_schematic(m, lang=lang).figure,
           caption={"es": f"Esquema de {m.title['es'].split(':')[0].lower()} en su posición de equilibrio.",
                    "en": f"Sketch of {m.title['en'].split(':')[0].lower()} at its equilibrium position."})
    rows = {lang: [[f"${p.latex}$", p.text.get(lang, "")] for p in m.parameters] for lang in LANG}
    crow = {lang: [[f"${c.latex}$", c.text.get(lang, "")] for c in m.coordinates] for lang in LANG}
    say(es="**Parámetros**\n\n" + table(rows["es"], ["símbolo", "significado"]) +
        "\n\n**Coordenadas generalizadas** (medidas desde el equilibrio estático)\n\n" + table(crow["es"], ["coordenada", "significado"]),
        en="**Parameters**\n\n" + table(rows["en"], ["symbol", "meaning"]) +
        "\n\n**Generalized coordinates** (measured from static equilibrium)\n\n" + table(crow["en"], ["coordinate", "meaning"]))


_KIND = {
    "es": {"spring": "resorte", "damper": "amortiguador", "weight": "peso", "applied": "fuerza aplicada",
           "moment": "par aplicado", "reaction": "reacción"},
    "en": {"spring": "spring", "damper": "damper", "weight": "weight", "applied": "applied force",
           "moment": "applied couple", "reaction": "reaction"},
}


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
           caption={"es": "Diagramas de cuerpo libre en un instante arbitrario: fuerzas externas "
                          "(reacciones en otro color) y, para los cuerpos rígidos, fuerzas efectivas.",
                    "en": "Free-body diagrams at an arbitrary instant: external forces (reactions in "
                          "another colour) and, for rigid bodies, the effective forces."})
    for b in m.bodies:
        forces = fbd.forces[b.name]
        rows = {lang: [[_KIND[lang][f.kind] + (f" ${f.label}$" if f.label and f.kind in ("spring", "damper") else ""),
                        "$" + ("-" if term(d, f, f.magnitude)[0] else "") + term(d, f, f.magnitude)[1] + "$",
                        _direction(f, lang)] for f in forces] for lang in LANG}
        say(es=f"### {name(d, b.name, 'es').capitalize()}\n\nFuerzas sobre el cuerpo (la flecha indica el sentido "
               "cuando la magnitud es positiva; un resorte estirado tira de cada extremo hacia el otro):\n\n"
               + table(rows["es"], ["fuerza", "magnitud", "sentido"], align="llc"),
            en=f"### {name(d, b.name, 'en').capitalize()}\n\nForces on the body (the arrow is the sense when the "
               "magnitude is positive; a stretched spring pulls each end towards the other):\n\n"
               + table(rows["en"], ["force", "magnitude", "sense"], align="llc"))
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
            say(es=f"Como la barra gira alrededor del pasador fijo ${pivot}$, los momentos se toman respecto de "
                   f"él: las reacciones del pasador no aparecen y $I_{{{pivot}}} = I_G + m d^2$.",
                en=f"Since the rod turns about the fixed pin ${pivot}$, moments are taken about it: the pin "
                   f"reactions drop out and $I_{{{pivot}}} = I_G + m d^2$.")
    say(es="### Eliminación de las reacciones\n\nCada reacción se despeja de la ecuación más sencilla que la "
           "contiene y se sustituye en las demás:",
        en="### Eliminating the reactions\n\nEach reaction is solved from the simplest equation that holds it "
           "and put into the others:")
    rows = {lang: [] for lang in LANG}
    for step in fbd.steps:
        bal = fbd.balances[step.balance]
        what = {"x": r"$\sum F_x$", "y": r"$\sum F_y$", "M": r"$\sum M$"}[bal.axis]
        for lang in LANG:
            rows[lang].append([f"${tex(d, step.reaction)}$", f"{what}, {name(d, bal.body, lang)}",
                               f"${tex(d, fbd.reactions[step.reaction])}$"])
    say(es=table(rows["es"], ["reacción", "de la ecuación", "valor"]),
        en=table(rows["en"], ["reaction", "from the equation", "value"]))
    say(es="Quedan las ecuaciones de movimiento, una por coordenada:",
        en="What is left are the equations of motion, one per coordinate:")
    for i, e in enumerate(fbd.equations):
        md(equation(d, e.lhs))
    lin = d.linear_fbd
    say(es="Linealizadas alrededor del equilibrio ($q = 0$) y en forma matricial:",
        en="Linearised about the equilibrium ($q = 0$) and in matrix form:")
    md(matrix_eq(d, lin.M, lin.C, lin.K, lin.F))


def lagrange_section(d):
    m, lag = d.model, d.lagrange
    if lag.dissipation_terms:
        say(es="Energía cinética, energía potencial (desde el equilibrio) y función de disipación en un "
               "instante arbitrario:",
            en="Kinetic energy, potential energy (from equilibrium) and dissipation function at an "
               "arbitrary instant:")
    else:
        say(es="Energía cinética y energía potencial (desde el equilibrio) en un instante arbitrario; sin "
               "amortiguadores no hay función de disipación:",
            en="Kinetic energy and potential energy (from equilibrium) at an arbitrary instant; with no "
               "dampers there is no dissipation function:")
    md(f"$$ T = {signed_sum(d, [e for _, e in lag.kinetic_terms])} $$")
    md(f"$$ V = {signed_sum(d, [e for _, e in lag.potential_terms])} $$")
    if lag.dissipation_terms:
        md(f"$$ D = {signed_sum(d, [e for _, e in lag.dissipation_terms])} $$")
    say(es="El lagrangiano es $L = T - V$. Para cada coordenada:",
        en="The Lagrangian is $L = T - V$. For each coordinate:")
    for i, term in enumerate(lag.terms):
        c = m.coordinates[i]
        qd = tex(d, c.qd)
        q = c.latex
        say(es=f"**Coordenada** ${q}$", en=f"**Coordinate** ${q}$")
        lines = [rf"\frac{{\partial L}}{{\partial {qd}}} &= {tex(d, term.dL_dqd)}",
                 rf"\frac{{d}}{{dt}}\frac{{\partial L}}{{\partial {qd}}} &= {tex(d, term.ddt_dL_dqd)}",
                 rf"\frac{{\partial L}}{{\partial {q}}} &= {tex(d, term.dL_dq)}"]
        if lag.dissipation_terms:
            lines.append(rf"\frac{{\partial D}}{{\partial {qd}}} &= {tex(d, term.dD_dqd)}")
        lines.append(rf"Q_{{{q}}} &= {tex(d, term.Q)}")
        md("$$ \\begin{aligned} " + r" \\ ".join(lines) + " \\end{aligned} $$")
        md(equation(d, term.lhs))
    lin = d.linear
    say(es="Linealizadas alrededor del equilibrio y en forma matricial (matrices simétricas):",
        en="Linearised about the equilibrium and in matrix form (symmetric matrices):")
    md(matrix_eq(d, lin.M, lin.C, lin.K, lin.F))


def agreement_section(d):
    a = d.agreement
    assert a.holds, a.message
    rows = {lang: [] for lang in LANG}
    names = {"es": {"accelerations at numeric point": "aceleraciones en el punto numérico",
                    "M and f equal after expand (T = I)": "M y f idénticas tras expand (T = I)",
                    "each free-body row is a combination of the Lagrange rows (exact determinant test)":
                        "cada fila del DCL es combinación de las de Lagrange (prueba exacta por determinantes)"},
             "en": {}}
    for check, ok, detail in a.checks:
        for lang in LANG:
            label = check
            for k, v in names[lang].items():
                label = label.replace(k, v)
            rows[lang].append([label, "✔" if ok else "✘"])
    say(es="### Concordancia de los dos métodos\n\nLas dos rutas dan las mismas aceleraciones. Comprobaciones, "
           "de la más barata a la exacta:\n\n" + table(rows["es"], ["comprobación", ""]),
        en="### Agreement of the two methods\n\nBoth routes give the same accelerations. Checks, cheapest "
           "first, exact last:\n\n" + table(rows["en"], ["check", ""]))
    if a.identity:
        say(es="Cada ecuación del diagrama de cuerpo libre es exactamente la ecuación de Lagrange de su "
               "coordenada: $T = I$.",
            en="Each free-body equation is exactly the Lagrange equation of its coordinate: $T = I$.")
    else:
        say(es="Las ecuaciones del diagrama de cuerpo libre son combinaciones de las de Lagrange, "
               "$\\mathbf{M}_\\text{DCL} = T\\,\\mathbf{M}_\\text{Lag}$; en el equilibrio",
            en="The free-body equations are combinations of Lagrange's, "
               "$\\mathbf{M}_\\text{FBD} = T\\,\\mathbf{M}_\\text{Lag}$; at equilibrium")
        md(f"$$ T(0) = {tex(d, a.relation_at_rest)} $$")


def results_section(d, values: dict, q0, *, force_on: int = 0, duration: float = 2.0,
                    forced_note: dict | None = None):
    m = d.model
    lin = d.linear
    labels = [f"${c.latex}$" for c in m.coordinates]
    rows = [[f"${p.latex}$", f"{values[p.name]:g}"] for p in m.parameters if p.name in values]
    say(es="Valores numéricos usados (SI):\n\n" + table(rows, ["parámetro", "valor"]),
        en="Numeric values used (SI):\n\n" + table(rows, ["parameter", "value"]))
    ω, Φ = lin.modes(values)
    sym = lin.symbolic_frequencies()
    if sym is not None:
        md("$$ " + r",\quad ".join(rf"\omega_{i + 1}^2 = {tex(d, r)}" for i, r in enumerate(sorted(sym, key=lambda r: float(r.subs({p.symbol: values.get(p.name, 1) for p in m.parameters}))))) + " $$")
    else:
        w2 = sp.Symbol(r"omega^2")
        say(es="Ecuación característica $\\det(\\mathbf{K} - \\omega^2 \\mathbf{M}) = 0$:",
            en="Characteristic equation $\\det(\\mathbf{K} - \\omega^2 \\mathbf{M}) = 0$:")
        md(f"$$ {tex(d, lin.characteristic_polynomial(w2))} = 0 $$")
    head = {"es": ["modo", "ω (rad/s)", "f (Hz)"] + labels, "en": ["mode", "ω (rad/s)", "f (Hz)"] + labels}
    body = [[str(r + 1), f"{ω[r]:.4g}", f"{ω[r] / (2 * np.pi):.4g}"] + [f"{x:.4g}" for x in Φ[:, r]]
            for r in range(len(ω))]
    say(es="Frecuencias naturales y formas modales (componente mayor = 1):\n\n" + table(body, head["es"]),
        en="Natural frequencies and mode shapes (largest entry = 1):\n\n" + table(body, head["en"]))
    figure("modos", lambda lang: draw.plot_modes(ω, Φ, labels, lang=lang).figure,
           caption={"es": "Formas modales.", "en": "Mode shapes."})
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
           lambda lang: draw.plot_response(time, {("superposición modal" if lang == "es" else "modal superposition"): modal,
                                                  "solve_ivp": ivp}, labels, lang=lang).figure,
           caption={"es": f"Vibración libre desde ${ic}$ y velocidades nulas: superposición modal (línea) y "
                          f"integración numérica (marcas); diferencia máxima {err:.1e}.",
                    "en": f"Free vibration from ${ic}$ and zero velocities: modal superposition (line) and "
                          f"numerical integration (markers); largest difference {err:.1e}."})
    force = np.zeros(len(ω))
    force[force_on] = 1.0
    w = np.linspace(0.05 * ω[0], 1.5 * ω[-1], 1500)
    amp = frequency_response(Mn, Cn, Kn, force, w)
    note = forced_note or {
        "es": f"Fuerza armónica añadida para esta figura: $F_0 \\cos \\omega t$ con $F_0 = 1$ N sobre {labels[force_on]}.",
        "en": f"Harmonic force added for this figure: $F_0 \\cos \\omega t$ with $F_0 = 1$ N on {labels[force_on]}."}
    figure("respuesta_frecuencia",
           lambda lang: draw.plot_frequency_response(w, amp, labels, lang=lang, natural=ω).figure,
           caption={"es": "Respuesta en frecuencia (amplitudes estacionarias, sin amortiguamiento). " + note["es"],
                    "en": "Frequency response (steady-state amplitudes, no damping). " + note["en"]})
    return ω, Φ


# -- printed versus derived -------------------------------------------------------------------------

_STATUS = {
    "es": {"equal": "coincide", "multiple": "coincide (múltiplo {f})", "combination": "combinación de filas",
           "differs": "no coincide"},
    "en": {"equal": "matches", "multiple": "matches (multiple {f})", "combination": "combination of rows",
           "differs": "differs"},
}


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
    for lang in LANG:
        rows = []
        for item, printed, derived, status, factor, bad in results:
            word = _STATUS[lang][status].format(f=f"${tex(d, factor)}$" if factor is not None else "")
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
        head = (["ecuación", "impreso en el capítulo", "derivado por el motor", "resultado"] if lang == "es"
                else ["equation", "printed in the chapter", "derived by the engine", "result"])
        tables[lang] = table(rows, head)
    say(es="### Impreso frente a derivado\n\nLo que el capítulo imprime está transcrito como datos en esta "
           "fuente; la tabla se calcula al construir el informe (las ecuaciones se comparan como "
           "«lado izquierdo − lado derecho», admitiendo un factor constante):\n\n" + tables["es"],
        en="### Printed versus derived\n\nWhat the chapter prints is transcribed as data in this source; "
           "the table is computed when the report is built (equations are compared as "
           "\"left side − right side\", allowing a constant factor):\n\n" + tables["en"])
    unexpected = [item["label"] for item, _, _, status, _, _ in results if (status == "differs") != ("why" in item)]
    assert not unexpected, f"printed and derived disagree where no explanation expects it (or agree where one does): {unexpected}"
    for item, printed, derived, status, factor, bad in results:
        if status == "differs":
            say(es=f"!!! warning \"{item['label']}\"\n    " + item["why"]["es"],
                en=f"!!! warning \"{item['label']}\"\n    " + item["why"]["en"])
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
    say(es="La matriz de rigidez de los coeficientes de influencia es idéntica a la de Lagrange (y a la "
           "del diagrama de cuerpo libre), y $\\mathbf{A}\\mathbf{K} = \\mathbf{I}$: comprobado al "
           "construir esta página.",
        en="The stiffness matrix from influence coefficients is identical to Lagrange's (and to the "
           "free-body one), and $\\mathbf{A}\\mathbf{K} = \\mathbf{I}$: checked when this page is built.")
    return K, A
