# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="fbd/sistema_2" tags=["es"]
# # 2.b.2 Sistema 2: barra articulada con dos bloques — diagrama de cuerpo libre
#
# Segundo sistema del trabajo, resuelto por el método del diagrama de cuerpo libre (punto 2.b
# del enunciado).
#
# !!! info "Supuesto sobre la figura"
#     La figura del enunciado está acotada con «L/3», «L/3», «k», «θ», «barra esbelta de masa
#     m», «m», «x1», «2k», «2m» y «x2». Se supone que la barra cuelga de un pasador O en su
#     extremo superior, que el punto P donde se une el resorte k está a 2L/3 por debajo de O (las
#     dos cotas L/3 medidas desde O), que ese resorte es horizontal y une P con el bloque m, y que
#     un resorte 2k une ese bloque con el bloque 2m. El esquema de abajo dibuja este supuesto.

# %% [markdown] tags=["en"]
# # 2.b.2 System 2: pinned rod with two blocks — free-body diagrams
#
# The assignment's second system, solved by the free-body diagram method (item 2.b of the
# assignment).
#
# !!! info "Assumption about the figure"
#     The assignment's figure is labelled "L/3", "L/3", "k", "θ", "slender rod of mass m", "m",
#     "x1", "2k", "2m" and "x2". We assume that the rod hangs from a pin O at its upper end, that
#     the point P where spring k is attached lies 2L/3 below O (the two L/3 dimensions measured
#     from O), that this spring is horizontal and joins P to the block m, and that a spring 2k
#     joins that block to the block 2m. The sketch below draws this assumption.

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
# # 3.b.2 Sistema 2: barra articulada con dos bloques — ecuaciones de Lagrange
#
# El mismo modelo ([descripción, supuesto sobre la figura y esquema](../fbd/sistema_2.md)). La
# energía potencial incluye la gravitatoria de la barra, medida desde el equilibrio.

# %% [markdown] tags=["en"]
# # 3.b.2 System 2: pinned rod with two blocks — Lagrange's equations
#
# The same model ([description, assumption about the figure and sketch](../fbd/sistema_2.md)). The
# potential energy includes the rod's gravitational energy, measured from equilibrium.

# %%
R.lagrange_section(d)
R.agreement_section(d)

# %% [markdown] page="results/sistema_2" tags=["es"]
# # 5.2 Sistema 2: resultados
#
# Análisis lineal (oscilaciones pequeñas) del sistema 2 con valores numéricos.

# %% [markdown] tags=["en"]
# # 5.2 System 2: results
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
