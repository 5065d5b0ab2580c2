# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="comparison" tags=["es"]
# # 4. Comparación de los métodos
#
# Los dos métodos parten del mismo modelo y llegan a las mismas ecuaciones; lo que cambia es el
# camino y lo que se obtiene por el camino.
#
# | | Diagrama de cuerpo libre | Ecuaciones de Lagrange |
# | --- | --- | --- |
# | Qué se escribe | Todas las fuerzas de cada cuerpo, también las reacciones | Dos escalares, $T$ y $V$ (y $D$), y el trabajo virtual de las cargas |
# | Cinemática | Aceleraciones $a_G$ y $\alpha$ | Solo velocidades |
# | Reacciones | Aparecen y hay que eliminarlas; se obtienen como resultado | No aparecen (no trabajan) |
# | Ecuaciones | Una por dirección y por cuerpo; luego se combinan | Una por coordenada, directamente |
# | Matrices lineales | Pueden salir no simétricas si se toman momentos en un punto móvil | Siempre simétricas |
# | Errores típicos | Signos de las fuerzas de resorte, momentos en un punto móvil | Olvidar términos de energía, derivar mal $T$ |
#
# El diagrama de cuerpo libre es más directo en cadenas de bloques y da las fuerzas en los
# apoyos; Lagrange escala mejor con el número de cuerpos y con la geometría (barras, péndulos).
#
# ## Resultados de la concordancia
#
# Para cada sistema, los dos métodos dan las mismas aceleraciones para cualquier estado
# (posiciones y velocidades): se comprueba en estados elegidos al azar y después en forma exacta.
# $\mathbf{R}$ es la matriz que relaciona las ecuaciones de los dos métodos,
# $\mathbf{M}_\text{DCL} = \mathbf{R}\,\mathbf{M}_\text{Lag}$:

# %% [markdown] tags=["en"]
# # 4. Comparison of the methods
#
# Both methods start from the same model and reach the same equations; what changes is the path
# and what is obtained along the way.
#
# | | Free-body diagrams | Lagrange's equations |
# | --- | --- | --- |
# | What is written | Every force on every body, reactions included | Two scalars, $T$ and $V$ (and $D$), and the virtual work of the loads |
# | Kinematics | Accelerations $a_G$ and $\alpha$ | Velocities only |
# | Reactions | They appear and must be eliminated; they come out as results | They do not appear (they do no work) |
# | Equations | One per direction and body, combined afterwards | One per coordinate, directly |
# | Linear matrices | May come out non-symmetric if moments are taken about a moving point | Always symmetric |
# | Typical mistakes | Signs of spring forces, moments about a moving point | Forgetting energy terms, differentiating $T$ wrongly |
#
# Free-body diagrams are more direct for chains of blocks and give the support forces; Lagrange
# scales better with the number of bodies and with geometry (rods, pendulums).
#
# ## Agreement results
#
# For each system, both methods give the same accelerations for every state (positions and
# velocities): this is checked at randomly chosen states, then exactly. $\mathbf{R}$ is the
# matrix relating the two methods' equations, $\mathbf{M}_\text{FBD} = \mathbf{R}\,\mathbf{M}_\text{Lag}$:

# %%
from mdof import plain
from mdof.report import chapter as C
from mdof.report.cache import derived  # mdof.derive, kept between builds (one edit derives one model)
from mdof.report.literate import say, table

rows = {"es": [], "en": []}
for system in C.systems():  # every model file of systems/, in the report's order
    d = derived(system.model)
    assert d.agreement.holds, (system.model, d.agreement.message)
    page = C.link(system.page("lagrange"), "comparison")
    n_checks = sum(ok for _, ok, _ in d.agreement.checks)
    # In the order the free-body page eliminates them (its table), not the order they were solved back.
    reactions = ", ".join(f"${d.model.symbol_names.get(s.reaction, str(s.reaction))}$" for s in d.fbd.steps)
    for lang in rows:
        relation = ("$\\mathbf{R} = \\mathbf{I}$" if d.agreement.identity else
                    ("combinación $\\mathbf{R}(q)$" if lang == "es" else "combination $\\mathbf{R}(q)$"))
        rows[lang].append([f"[{plain.markdown(d.model.title[lang])}]({page})", str(len(d.model.coordinates)), reactions, relation,
                           f"{n_checks}/{len(d.agreement.checks)} ✔"])
say(es=table(rows["es"], ["sistema", "n", "reacciones eliminadas", "relación", "comprobaciones"]),
    en=table(rows["en"], ["system", "n", "reactions eliminated", "relation", "checks"]))

# %% [markdown] page="about/checks" tags=["es"]
# # Las comprobaciones de la concordancia, sistema por sistema
#
# Lo que la construcción del informe comprobó en cada sistema para afirmar que los dos métodos
# dan las mismas aceleraciones: primero en estados de prueba (posiciones y velocidades elegidas
# al azar), después en forma exacta.

# %% [markdown] tags=["en"]
# # The agreement checks, system by system
#
# What the build of the report checked on each system before saying that both methods give the
# same accelerations: first at test states (positions and velocities chosen at random), then
# exactly.

# %%
from mdof.i18n import LANGUAGES
from mdof.report import narration as R

for system in C.systems():
    d = derived(system.model)
    say(**{lang: f"## {plain.markdown(d.model.title[lang])}\n\n" + R.agreement_checks(d, lang) for lang in LANGUAGES})
