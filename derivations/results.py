# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown] page="results/index" tags=["es"]
# # 5. Resultados
#
# Matrices de masa y de rigidez de cada sistema (ruta de Lagrange, linealizadas alrededor del
# equilibrio). El detalle de cada sistema, con valores numéricos, frecuencias naturales, modos
# y respuestas, está en su sección:

# %% [markdown] tags=["en"]
# # 5. Results
#
# Mass and stiffness matrices of every system (Lagrange route, linearised about equilibrium).
# Each system's details, with numeric values, natural frequencies, modes and responses, are in
# its own section:

# %%
import sympy as sp

from mdof import plain
from mdof.i18n import LANGUAGES
from mdof.report import chapter as C
from mdof.report import narration as R
from mdof.report.cache import derived  # mdof.derive, kept between builds (one edit derives one model)
from mdof.report.literate import md, say

found = C.systems()  # every model file of systems/, in the report's order
say(**{lang: "\n".join(f"- [{plain.markdown(s.titles[lang])}]({C.link(s.page('results'), 'results/index')})" for s in found)
       for lang in LANGUAGES})

# %%
for system in found:
    d = derived(system.model)
    assert d.agreement.holds
    lin = d.linear
    say(**{lang: f"## {plain.markdown(d.model.title[lang])}" for lang in LANGUAGES})  # a model's words as text
    # Written as on the system's pages (coefficients first, m g L): the narration's printer.
    md(f"$$ \\mathbf{{M}} = {R.tex(d, lin.M)}, \\qquad "
       f"\\mathbf{{K}} = {R.tex(d, lin.K)} $$")
    if lin.F != sp.zeros(*lin.F.shape):
        md(f"$$ \\mathbf{{F}}(t) = {R.tex(d, lin.F)} $$")
