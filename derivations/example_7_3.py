# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="examples/example_7_3" tags=["es"]
# # A.3 Ejemplos 7.3 y 7.6: carro con péndulo doble
#
# El único sistema no lineal del capítulo. El ejemplo 7.3 lo resuelve con diagramas de cuerpo
# libre (fuerzas externas y efectivas de cada barra) y el 7.6 con Lagrange; ambos linealizan al
# final para ángulos pequeños.

# %% [markdown] tags=["en"]
# # A.3 Examples 7.3 and 7.6: cart carrying a double pendulum
#
# The chapter's only nonlinear system. Example 7.3 solves it with free-body diagrams (external and
# effective forces of each bar) and 7.6 with Lagrange; both linearise at the end for small angles.

# %%
import numpy as np

import mdof
from mdof.report import narration as R
from mdof import draw
from mdof.linear import integrate_free_response, rows
from mdof.i18n import RESULT, number
from mdof.report.literate import figure, say
from mdof.report.numbering import figure_ref
from mdof.simulate import first_crossing, integrate_nonlinear

d = mdof.derive("systems/example_7_3.yaml")
R.model_section(d)

# %% [markdown] tags=["es"]
# !!! note "Hipótesis"
#     Carro sin fricción, pasadores sin fricción en A y B, barras esbeltas uniformes que cuelgan
#     del carro. Las ecuaciones se derivan exactas; la linealización supone $\theta_1$, $\theta_2$
#     pequeños y desprecia productos de coordenadas y velocidades.
#
# ## Diagramas de cuerpo libre (ejemplo 7.3)
#
# Los pasadores entre cuerpos dan reacciones iguales y opuestas en cada lado. Como ningún
# pasador de las barras está fijo, los momentos se toman respecto del centro de masa de cada
# barra: $G_1$, en el punto medio de AB, y $G_2$, en el de BC (figura @fig:esquema). Con esos
# nombres aparecen también en la cinemática, en el diagrama de cada barra y en sus balances.

# %% [markdown] tags=["en"]
# !!! note "Assumptions"
#     Frictionless cart, frictionless pins at A and B, uniform slender bars hanging from the cart.
#     The equations are derived exactly; the linearisation assumes small $\theta_1$, $\theta_2$
#     and drops products of coordinates and rates.
#
# ## Free-body diagrams (example 7.3)
#
# Pins between bodies give equal and opposite reactions on each side. Since no pin of the bars is
# fixed, moments are taken about each bar's mass centre: $G_1$, at the middle of AB, and $G_2$,
# at the middle of BC (figure @fig:esquema). They keep those names in the kinematics, on each
# bar's diagram and in its balances.

# %%
R.fbd_section(d)

# %% [markdown] tags=["es"]
# ## Ecuaciones de Lagrange (ejemplo 7.6)

# %% [markdown] tags=["en"]
# ## Lagrange's equations (example 7.6)

# %%
R.lagrange_section(d)
R.agreement_section(d)
say(es="Las ecuaciones no lineales de las dos rutas coinciden como sistema: las del diagrama de cuerpo "
       "libre son combinaciones, con coeficientes que dependen de los ángulos, de las de Lagrange. Así "
       "lo anuncia también el capítulo al decir que sus ecuaciones (l) y (m) son múltiplos de (o) y (p).",
    en="The nonlinear equations of both routes agree as a system: the free-body ones are combinations, "
       "with angle-dependent coefficients, of Lagrange's. The chapter says as much when it calls its "
       "equations (l) and (m) multiples of (o) and (p).")

# %%
lag_lin = rows(d.linear)
O = {"es": "La extracción del texto de (o) está desordenada; se lee como "
           "$\\tfrac{3}{2}mL\\ddot{x} + \\tfrac{13}{12}mL^2\\ddot{\\theta}_1 + \\tfrac{1}{4}mL^2\\ddot{\\theta}_2 "
           "+ \\tfrac{5}{2}mgL\\theta_1 = 0$. Ninguna combinación de las tres ecuaciones correctas da esa "
           "fila: el término de gravedad fija en $5/3$ el múltiplo de la ecuación de $\\theta_1$, y "
           "entonces el coeficiente de $\\ddot{x}$ sería $5/2$, no $3/2$. Tomando momentos respecto de B "
           "en la barra AB, con la fuerza del pasador A sacada de los balances de fuerzas de las dos "
           "barras, resulta la ecuación de Lagrange de $\\theta_1$: coeficientes $\\tfrac{4}{3}$, "
           "$\\tfrac{1}{2}$ y $\\tfrac{3}{2}$. Lo impreso es una errata o un error de extracción.",
     "en": "The text extraction of (o) is scrambled; it reads as "
           "$\\tfrac{3}{2}mL\\ddot{x} + \\tfrac{13}{12}mL^2\\ddot{\\theta}_1 + \\tfrac{1}{4}mL^2\\ddot{\\theta}_2 "
           "+ \\tfrac{5}{2}mgL\\theta_1 = 0$. No combination of the three correct equations gives that row: "
           "the gravity term fixes the multiple of the $\\theta_1$ equation at $5/3$, and the coefficient of "
           "$\\ddot{x}$ would then be $5/2$, not $3/2$. Taking moments about B on bar AB, with the pin force "
           "at A from the force balances of both bars, gives Lagrange's $\\theta_1$ equation: coefficients "
           "$\\tfrac{4}{3}$, $\\tfrac{1}{2}$ and $\\tfrac{3}{2}$. The print is a misprint or an extraction error."}
VE = {"es": "El ejemplo 7.6 escribe $V$ con $+mg\\tfrac{L}{2}\\cos\\theta_1 + mg(L\\cos\\theta_1 + \\tfrac{L}{2}\\cos\\theta_2)$, "
            "tomando el plano del carro como referencia. Con las barras colgando por debajo del carro las "
            "alturas de sus centros son negativas, $-\\tfrac{L}{2}\\cos\\theta_1$ y "
            "$-(L\\cos\\theta_1 + \\tfrac{L}{2}\\cos\\theta_2)$: con el signo impreso, $\\theta = 0$ sería un "
            "máximo de $V$ (péndulo invertido, inestable), y la propia ecuación (j) del ejemplo termina en "
            "$+\\tfrac{3}{2}mgL\\sin\\theta_1$, un momento restaurador. Aquí $V$ se mide desde el equilibrio, "
            "así que además difiere en una constante, que no afecta a las ecuaciones.",
      "en": "Example 7.6 writes $V$ with $+mg\\tfrac{L}{2}\\cos\\theta_1 + mg(L\\cos\\theta_1 + \\tfrac{L}{2}\\cos\\theta_2)$, "
            "taking the cart's plane as datum. With the bars hanging below the cart the heights of their "
            "centres are negative, $-\\tfrac{L}{2}\\cos\\theta_1$ and $-(L\\cos\\theta_1 + \\tfrac{L}{2}\\cos\\theta_2)$: "
            "with the printed sign, $\\theta = 0$ would be a maximum of $V$ (an inverted, unstable pendulum), and "
            "the example's own equation (j) ends in $+\\tfrac{3}{2}mgL\\sin\\theta_1$, a restoring moment. Here $V$ "
            "is measured from equilibrium, so it also differs by a constant, which does not change "
            "the equations."}
PRINTED = [
    dict(label="7.3 (k)", printed="3*m*x_ddot + 3*m*L/2*theta1_ddot*cos(theta1) - 3*m*L/2*theta1_dot**2*sin(theta1)"
                                  " + m*L/2*theta2_ddot*cos(theta2) - m*L/2*theta2_dot**2*sin(theta2) + k*x = 0",
         derived=d.lagrange.equations[0]),
    dict(label="7.3 (n)", printed="3*m*x_ddot + 3*m*L/2*theta1_ddot + m*L/2*theta2_ddot + k*x = 0", derived=lag_lin[0]),
    dict(label="7.3 (o)", printed="3*m*L/2*x_ddot + 13*m*L**2/12*theta1_ddot + m*L**2/4*theta2_ddot + 5*m*g*L/2*theta1 = 0",
         derived=lag_lin[1], rows=lag_lin, why=O),
    dict(label="7.3 (p)", printed="m*L/2*x_ddot + m*L**2/2*theta1_ddot + m*L**2/3*theta2_ddot + m*g*L/2*theta2 = 0",
         derived=lag_lin[2], rows=lag_lin),
    dict(label="7.6 (e) V", printed="k*x**2/2 + m*g*L/2*cos(theta1) + m*g*(L*cos(theta1) + L/2*cos(theta2))",
         derived=R.termwise(d.lagrange.potential_terms), why=VE),
    dict(label="7.6 M", printed="Matrix([[3*m, 3*m*L/2, m*L/2], [3*m*L/2, 4*m*L**2/3, m*L**2/2], [m*L/2, m*L**2/2, m*L**2/3]])",
         derived=d.linear.M),
]
R.printed_section(d, PRINTED)
say(es="La fila «7.6 M» es la matriz de masa que se lee de (n), de la ecuación (j) linealizada y de (p); el "
       "capítulo no la imprime como matriz.",
    en="The row \"7.6 M\" is the mass matrix read off (n), linearised equation (j) and (p); the chapter "
       "does not print it as a matrix.")

# %% [markdown] tags=["es"]
# ## Lineal frente a no lineal
#
# Valores (SI): $m = 1$ kg, $k = 50$ N/m, $L = 0{,}5$ m, $g = 9{,}81$ m/s². El sistema parte del
# reposo con la barra AB girada $\theta_0$ y todo lo demás en cero. La respuesta no lineal se
# integra numéricamente desde las ecuaciones exactas de Lagrange; la lineal, por superposición
# modal y por integración (deben coincidir entre sí).

# %% [markdown] tags=["en"]
# ## Linear versus nonlinear
#
# Values (SI): $m = 1$ kg, $k = 50$ N/m, $L = 0.5$ m, $g = 9.81$ m/s². The system starts at rest
# with bar AB turned by $\theta_0$ and everything else at zero. The nonlinear response is integrated
# numerically from the exact Lagrange equations; the linear one by modal superposition and by
# integration (they must agree with each other).

# %%
values = {"m": 1.0, "k": 50.0, "L": 0.5, "g": 9.81}
ω, Φ = d.linear.modes(values)
Mn, Cn, Kn = d.linear.numeric(values)
period = 2 * np.pi / ω[0]
time = np.linspace(0, 2 * period, 801)
zero = np.zeros(3)


def responses(θ0):
    q0 = np.array([0.0, θ0, 0.0])
    nl = integrate_nonlinear(d.lagrange, values, q0, zero, time)
    lin = integrate_free_response(Mn, Cn, Kn, q0, zero, time)
    return nl, lin


def error(θ0):
    nl, lin = responses(θ0)
    return float(np.abs(nl[1] - lin[1]).max() / np.abs(nl[1]).max())


small, large = np.radians(5), np.radians(45)
cases = {θ0: responses(θ0) for θ0 in (small, large)}
# The nonlinear model itself must agree with the linear one for a tiny amplitude.
assert error(np.radians(0.1)) < 1e-3


def draw_cases(lang):
    from matplotlib.figure import Figure
    fig = Figure(figsize=(min(7.5, draw.page_width() - 0.4), 6.4))  # narrower on a phone (draw.narrow_page)
    axes = fig.subplots(2, 1, sharex=True)
    for ax, (θ0, (nl, lin)) in zip(axes, cases.items()):
        name = {"es": ("no lineal", "lineal"), "en": ("nonlinear", "linear")}[lang]
        # Two models, each a whole line (models=True): the linear one seen all along, not as markers.
        draw.plot_response(time, {name[0]: nl[1:2] / θ0, name[1]: lin[1:2] / θ0}, ["$\\theta_1/\\theta_0$"],
                           ax=ax, lang=lang, units=["1"], models=True)  # a ratio of angles: dimensionless
        ax.set_title(f"$\\theta_0 = {np.degrees(θ0):.0f}°$", fontsize=10)
    axes[0].set_xlabel("")
    fig.subplots_adjust(hspace=0.75)
    return fig


e_small, e_large = error(small), error(large)


def closeness(e, lang):
    """How the two curves look, read from the computed error (the caption follows the plot): under
    5 % they overlap; up to 50 % they keep together while a phase drift piles up; past that they
    part."""
    words_ = {"es": ("casi se superponen", "siguen juntas, aunque se desfasan poco a poco", "se separan claramente"),
              "en": ("nearly overlap", "keep together while they slowly drift out of phase", "clearly part")}
    return words_[lang][0 if e < 0.05 else 1 if e < 0.5 else 2]


def start(lang):
    """The initial state of both cases, each value with its unit: θ₁(0) = θ₀ (5° or 45°, in rad
    too), x(0) = 0 m, θ₂(0) = 0 rad."""
    cases_ = f" {'o' if lang == 'es' else 'or'} ".join(
        f"${np.degrees(θ0):.0f}^\\circ = {number(θ0, lang, RESULT, math=True)}\\,\\mathrm{{rad}}$" for θ0 in (small, large))
    return (f"$\\theta_1(0) = \\theta_0$ ({cases_}), $x(0) = 0\\,\\mathrm{{m}}$, "
            f"$\\theta_2(0) = 0\\,\\mathrm{{rad}}$")


def pct(e, lang):
    text = f"{100 * e:.0f} %"
    return text


say(es=f"La figura {figure_ref('no_lineal')} compara las dos respuestas, no lineal y lineal, del giro de la "
       "barra AB para una amplitud inicial pequeña, 5°, y una grande, 45°.",
    en=f"Figure {figure_ref('no_lineal')} compares both responses, nonlinear and linear, of bar AB's rotation "
       "for a small initial amplitude, 5°, and a large one, 45°.")
figure("no_lineal", draw_cases,
       caption={"es": f"Giro de la barra AB, normalizado por la amplitud inicial, durante dos periodos del modo "
                      f"más lento, desde el reposo con {start('es')}: modelo no lineal (línea continua) y lineal "
                      f"(discontinua). Con 5° las respuestas no lineal y lineal {closeness(e_small, 'es')} (diferencia "
                      f"máxima del {pct(e_small, 'es')} de la amplitud, acumulada en el desfase); con 45° "
                      f"{closeness(e_large, 'es')} (del {pct(e_large, 'es')}): la no lineal se retrasa y cambia de forma.",
                "en": f"Rotation of bar AB, normalised by the initial amplitude, over two periods of the slowest "
                      f"mode, from rest with {start('en')}: nonlinear model (solid line) and linear one (dashed). "
                      f"At 5° the nonlinear and linear responses {closeness(e_small, 'en')} (largest "
                      f"difference {pct(e_small, 'en')} of the amplitude, piled up as phase drift); at 45° they "
                      f"{closeness(e_large, 'en')} ({pct(e_large, 'en')}): the nonlinear one lags and changes shape."})

amplitudes = np.arange(0.5, 15.01, 0.5)
errors = np.array([error(np.radians(a)) for a in amplitudes])
crossing = first_crossing(amplitudes, errors, 0.05)
crossing_es, crossing_en = number(crossing, "es", ".1f"), number(crossing, "en", ".1f")
figure("error_lineal", lambda lang: draw.plot_linearity_error(amplitudes, errors, 0.05, lang=lang,
                                                              quantity="$\\theta_0$").figure,
       caption={"es": f"Error relativo del modelo lineal, $\\max|\\theta_1^{{NL}} - \\theta_1^{{L}}| / "
                      f"\\max|\\theta_1^{{NL}}|$ en dos periodos, frente a la amplitud inicial. Supera el 5 % "
                      f"a partir de {crossing_es}°. El error se debe sobre todo al desfase de los modos rápidos, "
                      f"que dan varias oscilaciones en dos periodos del modo lento.",
                "en": f"Relative error of the linear model, $\\max|\\theta_1^{{NL}} - \\theta_1^{{L}}| / "
                      f"\\max|\\theta_1^{{NL}}|$ over two periods, against the initial amplitude. It exceeds 5 % "
                      f"from {crossing_en}° on. The error comes mostly from the phase drift of the fast modes, "
                      f"which go through several oscillations in two periods of the slow one."})
say(es=f"Con estos valores, el modelo lineal se equivoca en más de un 5 % cuando la barra AB parte de más "
       f"de **{crossing_es}°** (figura {figure_ref('error_lineal')}).",
    en=f"With these values, the linear model is off by more than 5 % once bar AB starts beyond "
       f"**{crossing_en}°** (figure {figure_ref('error_lineal')}).")
