# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="examples/example_7_2" tags=["es"]
# # A.2 Ejemplos 7.2 y 7.5: carrocería, asiento y pasajero
#
# Modelo de tres grados de libertad de un vehículo: la carrocería sube, baja y cabecea sobre dos
# suspensiones, y el asiento con el pasajero oscila sobre su propio resorte. Las ruedas siguen
# el perfil de la carretera, $y_1(t)$ delante e $y_2(t)$ detrás. El capítulo lo deriva por
# diagramas de cuerpo libre (7.2) y por Lagrange (7.5).

# %% [markdown] tags=["en"]
# # A.2 Examples 7.2 and 7.5: vehicle body, seat and passenger
#
# A three-degree-of-freedom model of a vehicle: the body bounces and pitches on two
# suspensions, and the seat with its passenger oscillates on its own spring. The wheels follow
# the road profile, $y_1(t)$ at the front and $y_2(t)$ at the rear. The chapter derives it by
# free-body diagrams (7.2) and by Lagrange (7.5).

# %%
import numpy as np
import sympy as sp

import mdof
from mdof.report import narration as R
from mdof import draw
from mdof.linear import integrate_forced_response, quadratic_part, rows
from mdof.i18n import LANGUAGES, RESULT, number
from mdof.report.literate import figure, say, table
from mdof.report.numbering import figure_ref

d = mdof.derive("systems/example_7_2.yaml")
R.model_section(d)

# %% [markdown] tags=["es"]
# !!! note "Hipótesis"
#     Las fuerzas estáticas de los resortes equilibran los pesos y no aparecen (coordenadas desde el
#     equilibrio, modelo sin gravedad). La carrocería solo sube, baja y cabecea: una guía absorbe
#     cualquier fuerza horizontal (su reacción resulta nula). Los resortes actúan en vertical. Las
#     ecuaciones exactas contienen $\sin\theta$; el capítulo, como las matrices de abajo, usa giros
#     pequeños. Sin amortiguadores, como en el capítulo.
#
# ## Diagramas de cuerpo libre (ejemplo 7.2)
#
# Los resortes sujetan la carrocería en tres puntos de su eje, marcados en el esquema (figura
# @fig:esquema) con sus distancias al centro de masa $G$: $A$, donde actúa la suspensión
# delantera, a la distancia $a$ por delante de $G$; $B$, la trasera, a $b$ por detrás; y $C$, el
# resorte del asiento, a $c$ por delante.

# %% [markdown] tags=["en"]
# !!! note "Assumptions"
#     The springs' static forces balance the weights and are left out (coordinates from equilibrium,
#     a model without gravity). The body only bounces and pitches: a guide takes any horizontal
#     force (its reaction comes out zero). The springs act vertically. The exact equations hold
#     $\sin\theta$; the chapter, like the matrices below, uses small rotations. No dampers, as in
#     the chapter.
#
# ## Free-body diagrams (example 7.2)
#
# The springs hold the body at three points of its axis, marked in the sketch (Figure
# @fig:esquema) with their distances from the mass centre $G$: $A$, where the front suspension
# acts, a distance $a$ ahead of $G$; $B$, the rear one, $b$ behind it; and $C$, the seat
# spring, $c$ ahead.

# %%
R.fbd_section(d)

# %% [markdown] tags=["es"]
# ## Ecuaciones de Lagrange (ejemplo 7.5)

# %% [markdown] tags=["en"]
# ## Lagrange's equations (example 7.5)

# %%
R.lagrange_section(d)
R.agreement_section(d)

# %%
lin_fbd = rows(d.linear_fbd)
lag_lin = rows(d.linear)
K33 = {"es": "El ejemplo 7.5 imprime $k_1a - k_2b + k_3b$ en la fila 2, columna 1 de $\\mathbf{K}$. El "
             "resorte del asiento está a la distancia $c$ de $G$, no $b$: lo correcto es "
             "$k_1a - k_2b + k_3c$, como en el ejemplo 7.2 y en la fila 1, columna 2 del mismo "
             "7.5 (una matriz de Lagrange es simétrica). Es una errata.",
       "en": "Example 7.5 prints $k_1a - k_2b + k_3b$ in row 2, column 1 of $\\mathbf{K}$. The seat spring "
             "sits a distance $c$ from $G$, not $b$: the right entry is $k_1a - k_2b + k_3c$, as in "
             "example 7.2 and in row 1, column 2 of 7.5 itself (a Lagrange matrix is symmetric). It is "
             "a misprint."}
PRINTED = [
    dict(label="7.2 (a)", printed="k1*(y1(t) - (x1 + a*theta)) + k2*(y2(t) - (x1 - b*theta)) - k3*(x1 + c*theta - x2) = m1*x1_ddot",
         derived=lin_fbd[0]),
    dict(label="7.2 (b)", printed="k1*(y1(t) - (x1 + a*theta))*a - k2*(y2(t) - (x1 - b*theta))*b - k3*(x1 + c*theta - x2)*c = I*theta_ddot",
         derived=lin_fbd[1]),
    dict(label="7.2 (c)", printed="k3*(x1 + c*theta - x2) = m2*x2_ddot", derived=lin_fbd[2]),
    dict(label="7.2 (d) M", printed="Matrix([[m1, 0, 0], [0, I, 0], [0, 0, m2]])", derived=d.linear_fbd.M),
    dict(label="7.2 (d) K", printed="Matrix([[k1 + k2 + k3, k1*a - k2*b + k3*c, -k3], [k1*a - k2*b + k3*c, k1*a**2 + k2*b**2 + k3*c**2, -k3*c], [-k3, -k3*c, k3]])",
         derived=d.linear_fbd.K),
    dict(label="7.2 (d) F", printed="Matrix([k1*y1(t) + k2*y2(t), k1*a*y1(t) - k2*b*y2(t), 0])", derived=d.linear_fbd.F),
    dict(label="7.5 (a) T", printed="m1*x1_dot**2/2 + I*theta_dot**2/2 + m2*x2_dot**2/2", derived=d.lagrange.kinetic_energy),
    dict(label="7.5 (b) V", printed="k1*(y1(t) - (x1 + a*theta))**2/2 + k2*(y2(t) - (x1 - b*theta))**2/2 + k3*(x1 + c*theta - x2)**2/2",
         derived=R.termwise(d.lagrange.potential_terms, lambda e: quadratic_part(d.model, e))),
    dict(label="7.5 (g) M", printed="Matrix([[m1, 0, 0], [0, I, 0], [0, 0, m2]])", derived=d.linear.M),
    dict(label="7.5 (g) K", printed="Matrix([[k1 + k2 + k3, k1*a - k2*b + k3*c, -k3], [k1*a - k2*b + k3*b, k1*a**2 + k2*b**2 + k3*c**2, -k3*c], [-k3, -k3*c, k3]])",
         derived=d.linear.K, why=K33),
    dict(label="7.5 (g) F", printed="Matrix([k1*y1(t) + k2*y2(t), k1*a*y1(t) - k2*b*y2(t), 0])", derived=d.linear.F),
]
R.printed_section(d, PRINTED)
say(es="La energía potencial derivada contiene $\\sin\\theta$; la fila 7.5 (b) la compara con su forma "
       "para giros pequeños (desarrollo de Taylor de orden 2), que es lo que imprime el capítulo.",
    en="The derived potential energy holds $\\sin\\theta$; row 7.5 (b) compares its small-rotation form "
       "(order-2 Taylor polynomial), which is what the chapter prints.")

# %% [markdown] tags=["es"]
# ## Un badén en la carretera
#
# Valores típicos de un turismo (SI): carrocería de 1200 kg con $I = 1500$ kg·m², asiento y
# pasajero de 100 kg, suspensiones de 40 y 45 kN/m, cojín del asiento de 15 kN/m, eje delantero a
# 1,2 m y trasero a 1,5 m de $G$ (batalla de 2,7 m), asiento 0,3 m por delante de $G$. El coche
# pasa a 10 m/s sobre un badén de medio seno, de 5 cm de alto y 0,6 m de largo: la rueda
# delantera lo encuentra en $t = 0$ y la trasera una batalla después, $t = 2{,}7/10 = 0{,}27$ s.

# %% [markdown] tags=["en"]
# ## A bump in the road
#
# Typical values for a passenger car (SI): a 1200 kg body with $I = 1500$ kg·m², seat and
# passenger of 100 kg, suspensions of 40 and 45 kN/m, a 15 kN/m seat cushion, front axle 1.2 m and
# rear axle 1.5 m from $G$ (a 2.7 m wheelbase), seat 0.3 m ahead of $G$. The car runs at 10 m/s
# over a half-sine bump 5 cm high and 0.6 m long: the front wheel meets it at $t = 0$ and the
# rear wheel a wheelbase later, $t = 2.7/10 = 0.27$ s.

# %%
values = {"m1": 1200.0, "m2": 100.0, "I": 1500.0, "k1": 40e3, "k2": 45e3, "k3": 15e3, "a": 1.2, "b": 1.5, "c": 0.3}
V, h, length = 10.0, 0.05, 0.6
delay = (values["a"] + values["b"]) / V


def bump(t):
    """Height of the road under a wheel that meets the bump at t = 0."""
    s = V * np.asarray(t, float)
    return np.where((s >= 0) & (s <= length), h * np.sin(np.pi * s / length), 0.0)


lin = d.linear
ω, Φ = lin.modes(values)
Mn, Cn, Kn = lin.numeric(values)
names = []
for r in range(3):
    energy = np.diag(Mn) * Φ[:, r] ** 2   # kinetic energy of each coordinate in the mode
    names.append(["bounce", "pitch", "seat"][int(np.argmax(energy))])
word = {"es": {"bounce": "rebote", "pitch": "cabeceo", "seat": "asiento"},
        "en": {"bounce": "bounce", "pitch": "pitch", "seat": "seat"}}
# Numbers as every table of the report writes them: four significant figures, trailing zeros kept
# (mdof.i18n.RESULT), the language's decimal mark.
rows_ = {lang: [[str(r + 1), word[lang][names[r]], number(ω[r], lang, RESULT), number(ω[r] / 2 / np.pi, lang, RESULT),
                 *(number(Φ[i, r], lang, RESULT) for i in range(3))] for r in range(3)] for lang in LANGUAGES}
say(es="Modos naturales (cada uno lleva el nombre de la coordenada que concentra la mayor parte de su "
       f"energía cinética), dibujados en la figura {figure_ref('modos')}:\n\n" +
       table(rows_["es"], ["modo", "tipo", "ω (rad/s)", "f (Hz)", "$x_1$", "$\\theta$", "$x_2$"]),
    en="Natural modes (each named after the coordinate that holds most of its kinetic energy), drawn in "
       f"figure {figure_ref('modos')}:\n\n" +
       table(rows_["en"], ["mode", "kind", "ω (rad/s)", "f (Hz)", "$x_1$", "$\\theta$", "$x_2$"]))
assert sorted(names) == ["bounce", "pitch", "seat"], names

y1s, y2s = sp.symbols("y1s y2s")
model = d.model
inputs = {i.name: i.expr for i in model.inputs}
F = lin.F.subs({p.symbol: values[p.name] for p in model.parameters}).xreplace({inputs["y1"]: y1s, inputs["y2"]: y2s})
force_of = sp.lambdify([y1s, y2s], list(F), "numpy")


def force(t):
    return np.array(force_of(bump(t), bump(t - delay)), dtype=float)


time = np.linspace(0.0, 3.0, 1201)
zero = np.zeros(3)
q = integrate_forced_response(Mn, Cn, Kn, force, zero, zero, time, max_step=0.005)
q_check = integrate_forced_response(Mn, Cn, Kn, force, zero, zero, time, method="Radau", max_step=0.005)
err = float(np.abs(q - q_check).max())
assert err < 1e-5, err
seat_peak = float(np.abs(q[2]).max())


def draw_bump(lang):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(min(7.5, draw.page_width() - 0.4), 5.2))  # narrower on a phone (draw.narrow_page)
    road, body = fig.subplots(2, 1, sharex=True, height_ratios=[1, 3])
    road.plot(time, 100 * bump(time), color="0.4", lw=1.4, label="$y_1(t)$")
    road.plot(time, 100 * bump(time - delay), color="0.4", lw=1.4, ls=":", label="$y_2(t)$")
    road.set_ylabel({"es": "carretera (cm)", "en": "road (cm)"}[lang])
    road.legend(fontsize=10, loc="upper right")
    road.grid(alpha=0.3)
    # Named for what a reader tells apart (an explicit and an implicit method), not for scipy's codes.
    methods = {"es": ("método explícito", "método implícito"), "en": ("explicit method", "implicit method")}[lang]
    draw.plot_response(time, {methods[0]: q, methods[1]: q_check}, ["$x_1$", "$\\theta$", "$x_2$"],
                       ax=body, lang=lang, units=draw.coordinate_units(d.model))
    # A fixed layout, the one tight_layout finds for these words in both languages: the plot
    # areas are the same in every language, and no save measures every label twice more.
    fig.subplots_adjust(left=0.129, right=0.871, bottom=0.239, top=0.971, hspace=0.11)
    return fig


err_es, peak_es = number(err, "es", ".1e"), number(100 * seat_peak, "es", RESULT)
err_en, peak_en = number(err, "en", ".1e"), number(100 * seat_peak, "en", RESULT)
say(es=f"La figura {figure_ref('baden')} muestra la respuesta al badén desde el reposo, calculada por dos "
       f"métodos de integración numérica que coinciden: el desplazamiento del asiento llega a {peak_es} cm y, "
       f"sin amortiguamiento en el modelo, la oscilación no decae.",
    en=f"Figure {figure_ref('baden')} shows the response to the bump from rest, computed by two numerical "
       f"integration methods that agree: the seat's displacement reaches {peak_en} cm and, with no damping in "
       f"the model, the oscillation does not decay.")
figure("baden", draw_bump,
       caption={"es": f"Respuesta al badén a 10 m/s: carrocería ($x_1$ en m, $\\theta$ en rad) y asiento ($x_2$ en m); "
                      f"arriba, el perfil bajo cada rueda. Dos métodos de integración numérica, uno explícito (línea) y uno "
                      f"implícito (marcas), difieren en {err_es}. Pico del asiento: {peak_es} cm. Sin amortiguamiento, la "
                      f"oscilación no decae. Parte del reposo en el equilibrio: $x_1(0) = 0\\,\\mathrm{{m}}$, "
                      f"$\\theta(0) = 0\\,\\mathrm{{rad}}$, $x_2(0) = 0\\,\\mathrm{{m}}$, velocidades nulas."
                      + R.twin_note(draw.coordinate_units(d.model), "twin_zero")["es"],
                "en": f"Response to the bump at 10 m/s: body ($x_1$ in m, $\\theta$ in rad) and seat ($x_2$ in m); above, the "
                      f"profile under each wheel. Two numerical integration methods, an explicit one (line) and an "
                      f"implicit one (markers), differ by {err_en}. Seat peak: {peak_en} cm. With no damping, the oscillation does "
                      f"not decay. It starts at rest in equilibrium: $x_1(0) = 0\\,\\mathrm{{m}}$, "
                      f"$\\theta(0) = 0\\,\\mathrm{{rad}}$, $x_2(0) = 0\\,\\mathrm{{m}}$, zero velocities."
                      + R.twin_note(draw.coordinate_units(d.model), "twin_zero")["en"]})
figure("modos", lambda lang: draw.plot_modes(ω, Φ, ["$x_1$", "$\\theta$", "$x_2$"], lang=lang, units=draw.coordinate_units(d.model)).figure,
       caption={"es": "Formas modales (" + ", ".join(word["es"][n] for n in names) + "), cada una escalada para que su "
                      "mayor componente valga 1. " + R.mode_reading(Φ, ["$x_1$", "$\\theta$", "$x_2$"],
                                                                   draw.coordinate_units(d.model), "es"),
                "en": "Mode shapes (" + ", ".join(word["en"][n] for n in names) + "), each scaled so that its largest "
                      "component is 1. " + R.mode_reading(Φ, ["$x_1$", "$\\theta$", "$x_2$"],
                                                          draw.coordinate_units(d.model), "en")})
