# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="fbd/sistema_1" tags=["es"]
# # 2.b.1 Sistema 1: cadena de tres masas — diagrama de cuerpo libre
#
# Primer sistema del trabajo, resuelto por el método del diagrama de cuerpo libre (punto 2.b
# del enunciado).

# %% [markdown] tags=["en"]
# # 2.b.1 System 1: three-mass chain — free-body diagrams
#
# The assignment's first system, solved by the free-body diagram method (item 2.b of the
# assignment).

# %%
import mdof
from mdof.report import chapter as C
from mdof.report import narration as R

d = mdof.derive("systems/sistema_1.yaml")
R.model_section(d)

# %% [markdown] tags=["es"]
# !!! note "Hipótesis"
#     Superficie horizontal sin fricción, resortes lineales sin masa, vibración libre (sin
#     amortiguamiento ni fuerzas aplicadas). Las coordenadas se miden desde el equilibrio
#     estático, donde ningún resorte está precargado. El peso de cada bloque lo equilibra la
#     reacción normal del piso, que el método entrega como resultado.
#
# ## Diagramas de cuerpo libre
#
# Cada bloque se aísla en un instante arbitrario con todas las fuerzas que actúan sobre él. La
# fuerza de un resorte es su rigidez por su alargamiento, el desplazamiento de su extremo
# derecho menos el de su extremo izquierdo.

# %% [markdown] tags=["en"]
# !!! note "Assumptions"
#     Frictionless horizontal surface, massless linear springs, free vibration (no damping, no
#     applied force). Coordinates are measured from static equilibrium, where no spring is
#     preloaded. Each block's weight is carried by the floor's normal reaction, which the method
#     returns as a result.
#
# ## Free-body diagrams
#
# Each block is isolated at an arbitrary instant with every force acting on it. A spring's force
# is its stiffness times its elongation, the displacement of its right end minus that of its
# left end.

# %%
R.fbd_section(d)

# %% [markdown] page="lagrange/sistema_1" tags=["es"]
# # 3.b.1 Sistema 1: cadena de tres masas — ecuaciones de Lagrange
#
# El mismo modelo ([descripción y esquema](../fbd/sistema_1.md)), ahora por energías. No hacen
# falta reacciones: la normal del piso no trabaja en ningún desplazamiento virtual horizontal.

# %% [markdown] tags=["en"]
# # 3.b.1 System 1: three-mass chain — Lagrange's equations
#
# The same model ([description and sketch](../fbd/sistema_1.md)), now by energies. No reactions
# are needed: the floor's normal force does no work in any horizontal virtual displacement.

# %%
R.lagrange_section(d)
R.agreement_section(d)

# %% [markdown] page="results/sistema_1" tags=["es"]
# # 5.1 Sistema 1: resultados
#
# Análisis lineal del sistema 1 con valores numéricos: frecuencias naturales, formas modales,
# vibración libre y respuesta en frecuencia. Las matrices vienen de la ruta de Lagrange y
# coinciden con las del diagrama de cuerpo libre.

# %% [markdown] tags=["en"]
# # 5.1 System 1: results
#
# Linear analysis of system 1 with numeric values: natural frequencies, mode shapes, free
# vibration and frequency response. The matrices come from the Lagrange route and match those of
# the free-body diagrams.

# %%
ω, Φ = C.results_section(d, "systems/sistema_1.yaml", intro=False)  # values: its analysis: section

# %% [markdown] tags=["es"]
# ## Coeficientes de influencia
#
# Una tercera ruta para el modelo lineal: la columna $j$ de $\mathbf{K}$ son las fuerzas que
# mantienen en equilibrio el estado $q_j = 1$ (las demás coordenadas en cero); la columna $j$ de
# la matriz de flexibilidad $\mathbf{A}$ son los desplazamientos que causa una fuerza unitaria
# en $q_j$.

# %% [markdown] tags=["en"]
# ## Influence coefficients
#
# A third route for the linear model: column $j$ of $\mathbf{K}$ lists the forces that hold the
# state $q_j = 1$ (every other coordinate at zero) in equilibrium; column $j$ of the flexibility
# matrix $\mathbf{A}$ lists the displacements that a unit force at $q_j$ causes.

# %%
R.influence_section(d)
