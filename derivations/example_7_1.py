# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="examples/example_7_1" tags=["es"]
# # A.1 Ejemplos 7.1 y 7.4: tres bloques con una fuerza F(t)
#
# El capítulo de referencia deriva este sistema dos veces: por diagramas de cuerpo libre en el
# ejemplo 7.1 y por las ecuaciones de Lagrange en el 7.4. Aquí se hacen ambas cosas y se
# compara cada resultado con lo impreso.

# %% [markdown] tags=["en"]
# # A.1 Examples 7.1 and 7.4: three blocks driven by a force F(t)
#
# The reference chapter derives this system twice: by free-body diagrams in example 7.1 and by
# Lagrange's equations in example 7.4. Here both are done and every
# result is compared with what is printed.

# %%
import sympy as sp

import mdof
from mdof.report import narration as R

d = mdof.derive("systems/example_7_1.yaml")
R.model_section(d)

# %% [markdown] tags=["es"]
# !!! note "Hipótesis"
#     Superficie sin fricción, resortes lineales sin masa, coordenadas desde el equilibrio. La
#     fuerza $F(t)$ actúa horizontalmente sobre el tercer bloque.
#
# ## Diagramas de cuerpo libre (ejemplo 7.1)

# %% [markdown] tags=["en"]
# !!! note "Assumptions"
#     Frictionless surface, massless linear springs, coordinates from equilibrium. The force
#     $F(t)$ acts horizontally on the third block.
#
# ## Free-body diagrams (example 7.1)

# %%
R.fbd_section(d)

# %% [markdown] tags=["es"]
# ## Ecuaciones de Lagrange (ejemplo 7.4)

# %% [markdown] tags=["en"]
# ## Lagrange's equations (example 7.4)

# %%
R.lagrange_section(d)
R.agreement_section(d)

# %%
fbd_rows = [e.lhs for e in d.fbd.equations]
lag = d.lagrange
F3 = {"es": "El ejemplo 7.4 aplica la forma conservativa de las ecuaciones de Lagrange (7.10), sin "
            "fuerzas generalizadas, e imprime $m\\ddot{x}_3 - kx_2 + 4kx_3 = 0$. Pero la fuerza $F(t)$ "
            "del ejemplo 7.1 realiza el trabajo virtual $F\\,\\delta x_3$, así que $Q_{x_3} = F(t)$ y "
            "la ecuación correcta es $m\\ddot{x}_3 - kx_2 + 4kx_3 = F(t)$. Solo con ese término es "
            "cierta la conclusión del propio ejemplo: que coincide con el 7.1.",
      "en": "Example 7.4 applies the conservative form of Lagrange's equations (7.10), with no "
            "generalised forces, and prints $m\\ddot{x}_3 - kx_2 + 4kx_3 = 0$. But the force $F(t)$ of "
            "example 7.1 does the virtual work $F\\,\\delta x_3$, so $Q_{x_3} = F(t)$ and the right "
            "equation is $m\\ddot{x}_3 - kx_2 + 4kx_3 = F(t)$. Only with that term does the example's "
            "own conclusion hold: that it matches 7.1."}
PRINTED = [
    dict(label="7.1 (a)", printed="-k*x1 + 2*k*(x2 - x1) = m*x1_ddot", derived=fbd_rows[0]),
    dict(label="7.1 (b)", printed="-2*k*(x2 - x1) + k*(x3 - x2) = 2*m*x2_ddot", derived=fbd_rows[1]),
    dict(label="7.1 (c)", printed="-k*(x3 - x2) - 3*k*x3 + F(t) = m*x3_ddot", derived=fbd_rows[2]),
    dict(label="7.1 (d) M", printed="Matrix([[m, 0, 0], [0, 2*m, 0], [0, 0, m]])", derived=d.linear_fbd.M),
    dict(label="7.1 (d) K", printed="Matrix([[3*k, -2*k, 0], [-2*k, 3*k, -k], [0, -k, 4*k]])", derived=d.linear_fbd.K),
    dict(label="7.1 (d) F", printed="Matrix([0, 0, F(t)])", derived=d.linear_fbd.F),
    dict(label="7.4 (a) T", printed="m*x1_dot**2/2 + 2*m*x2_dot**2/2 + m*x3_dot**2/2", derived=lag.kinetic_energy),
    dict(label="7.4 (b) V", printed="k*x1**2/2 + 2*k*(x2 - x1)**2/2 + k*(x3 - x2)**2/2 + 3*k*x3**2/2",
         derived=R.termwise(lag.potential_terms)),
    dict(label="7.4 (f)", printed="m*x1_ddot + 3*k*x1 - 2*k*x2 = 0", derived=lag.equations[0]),
    dict(label="7.4 (i)", printed="2*m*x2_ddot - 2*k*x1 + 3*k*x2 - k*x3 = 0", derived=lag.equations[1]),
    dict(label="7.4 (l)", printed="m*x3_ddot - k*x2 + 4*k*x3 = 0", derived=lag.equations[2], why=F3),
]
R.printed_section(d, PRINTED)

# %% [markdown] tags=["es"]
# ## Coeficientes de influencia
#
# Una tercera ruta, solo para modelos lineales: la columna $j$ de $\mathbf{K}$ son las fuerzas
# que mantienen en equilibrio el estado $q_j = 1$ (las demás coordenadas en cero), y la columna
# $j$ de la matriz de flexibilidad $\mathbf{A}$ son los desplazamientos que produce una fuerza
# unitaria en $q_j$.

# %% [markdown] tags=["en"]
# ## Influence coefficients
#
# A third route, for linear models only: column $j$ of $\mathbf{K}$ lists the forces that hold
# the state $q_j = 1$ (every other coordinate at zero) in equilibrium, and column $j$ of the
# flexibility matrix $\mathbf{A}$ lists the displacements that a unit force at $q_j$ causes.

# %%
R.influence_section(d)

# %% [markdown] tags=["es"]
# ## Análisis lineal

# %% [markdown] tags=["en"]
# ## Linear analysis

# %%
ω, Φ = R.results_section(d, {"m": 2.0, "k": 800.0, "g": 9.81}, [0.01, 0.0, 0.0], force_on=2, duration=1.5,
                         forced_note={"es": "La fuerza es la $F(t) = F_0 \\cos \\omega t$ del ejemplo, con $F_0 = 1$ N sobre $x_3$.",
                                      "en": "The force is the example's $F(t) = F_0 \\cos \\omega t$, with $F_0 = 1$ N on $x_3$."})
