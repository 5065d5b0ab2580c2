# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="fbd/sistema_2" tags=["es"]
# # Sistema 2: barra articulada con dos bloques — diagrama de cuerpo libre
#
# Segundo sistema del trabajo. El motor lo deriva desde `derivations/systems/sistema_2.yaml`.
#
# !!! info "Lectura de la figura"
#     El enunciado perdió su figura; sólo quedan las etiquetas «L/3», «L/3», «k», «θ», «barra
#     esbelta de masa m», «m», «x1», «2k», «2m», «x2». Este informe la lee así: la barra cuelga de
#     un pasador O en su extremo superior; el punto P está a 2L/3 por debajo de O (las dos cotas
#     L/3 medidas desde O); un resorte horizontal k une P con el bloque m y un resorte 2k une ese
#     bloque con el bloque 2m. Otra lectura (el resorte a L/3) es un cambio de una línea en el
#     archivo del modelo (`along: L/3` y la altura de los bloques).

# %% [markdown] tags=["en"]
# # System 2: pinned rod with two blocks — free-body diagrams
#
# Second system of the assignment. The engine derives it from `derivations/systems/sistema_2.yaml`.
#
# !!! info "Reading of the figure"
#     The assignment lost its figure; only the labels "L/3", "L/3", "k", "θ", "slender rod of
#     mass m", "m", "x1", "2k", "2m", "x2" survive. This report reads it as follows: the rod hangs
#     from a pin O at its upper end; point P lies 2L/3 below O (the two L/3 dimensions measured
#     from O); a horizontal spring k joins P to the block m and a spring 2k joins that block to the
#     block 2m. Another reading (the spring at L/3) is a one-line change in the model file
#     (`along: L/3` and the blocks' height).

# %%
import mdof
from mdof.report import chapter as C
from mdof.report import narration as R

d = mdof.derive("systems/sistema_2.yaml")
R.model_section(d)

# %% [markdown] tags=["es"]
# !!! note "Hipótesis"
#     Pasador y piso sin fricción, resortes lineales sin masa que actúan a lo largo de su línea
#     horizontal de equilibrio. Coordenadas desde el equilibrio, con la barra vertical. Las
#     ecuaciones se escriben primero exactas (no lineales en θ) y después se linealizan para
#     movimientos pequeños; la gravedad sobre la barra sí entra, porque la altura de su centro de
#     masa cambia con θ.
#
# ## Diagramas de cuerpo libre

# %% [markdown] tags=["en"]
# !!! note "Assumptions"
#     Frictionless pin and floor; massless linear springs acting along their horizontal line at
#     equilibrium. Coordinates from equilibrium, with the rod vertical. The equations are first
#     written exactly (nonlinear in θ), then linearised for small motions; gravity on the rod does
#     enter, because the height of its mass centre changes with θ.
#
# ## Free-body diagrams

# %%
R.fbd_section(d)

# %% [markdown] page="lagrange/sistema_2" tags=["es"]
# # Sistema 2: barra articulada con dos bloques — ecuaciones de Lagrange
#
# El mismo modelo ([descripción, lectura de la figura y esquema](../fbd/sistema_2.md)). La
# energía potencial incluye la gravitatoria de la barra, medida desde el equilibrio.

# %% [markdown] tags=["en"]
# # System 2: pinned rod with two blocks — Lagrange's equations
#
# The same model ([description, reading of the figure and sketch](../fbd/sistema_2.md)). The
# potential energy includes the rod's gravitational energy, measured from equilibrium.

# %%
R.lagrange_section(d)
R.agreement_section(d)

# %% [markdown] page="results/sistema_2" tags=["es"]
# # Sistema 2: resultados
#
# Análisis lineal (oscilaciones pequeñas) del sistema 2 con valores numéricos.

# %% [markdown] tags=["en"]
# # System 2: results
#
# Linear analysis (small oscillations) of system 2 with numeric values.

# %%
ω, Φ = C.results_section(d, "systems/sistema_2.yaml", intro=False)  # values: its analysis: section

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
