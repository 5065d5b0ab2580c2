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
# y respuestas, está en su página: [sistema 1](sistema_1.md), [sistema 2](sistema_2.md). Los
# ejemplos del capítulo tienen página propia: [7.1 y 7.4](../examples/example_7_1.md),
# [7.2 y 7.5](../examples/example_7_2.md), [7.3 y 7.6](../examples/example_7_3.md).

# %% [markdown] tags=["en"]
# # 5. Results
#
# Mass and stiffness matrices of every system (Lagrange route, linearised about equilibrium).
# Each system's details, with numeric values, natural frequencies, modes and responses, are on
# its page: [system 1](sistema_1.md), [system 2](sistema_2.md). The chapter's examples have
# pages of their own: [7.1 and 7.4](../examples/example_7_1.md),
# [7.2 and 7.5](../examples/example_7_2.md), [7.3 and 7.6](../examples/example_7_3.md).

# %%
from pathlib import Path

import sympy as sp

import mdof
from mdof.report.literate import md, say

for path in sorted(Path("systems").glob("*.yaml"), key=lambda p: (not p.stem.startswith("sistema"), p.stem)):  # the assignment first
    d = mdof.derive(path)
    assert d.agreement.holds
    names = d.model.symbol_names
    lin = d.linear
    say(es=f"## {d.model.title['es']}", en=f"## {d.model.title['en']}")
    md(f"$$ \\mathbf{{M}} = {sp.latex(lin.M, symbol_names=names)}, \\qquad "
       f"\\mathbf{{K}} = {sp.latex(lin.K, symbol_names=names)} $$")
    if lin.F != sp.zeros(*lin.F.shape):
        md(f"$$ \\mathbf{{F}}(t) = {sp.latex(lin.F, symbol_names=names)} $$")
