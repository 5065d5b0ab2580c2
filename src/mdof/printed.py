"""Printed versus derived: how an expression a book prints compares with the engine's.

:func:`match_printed` says whether a printed entry or equation is equal to the derived one, a
constant multiple of it (an equation printed with both sides scaled), a combination of the
derived equations (moments about another point), or differs (and by how much), as a
:class:`PrintedMatch`. The ``example_*`` sources of the report call it on what the chapter
prints.

    >>> import sympy as sp
    >>> m, k, x = sp.symbols("m k x")
    >>> match_printed("K", 2 * k * x, k * x, variables=[x]).status
    'multiple'
    >>> match_printed("K", k * x + 1, k * x).status
    'differs'
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .zero import is_zero as _is_zero

@dataclass
class PrintedMatch:
    """How one printed item compares with the derived one.

    ``status``: ``"equal"``; ``"multiple"`` (a constant non-zero multiple, as an equation
    may be printed with both sides scaled); ``"combination"`` (an equation that is a
    combination of the derived equations, as moments about another point give);
    ``"differs"``. ``difference`` is printed − derived for ``differs``.
    """
    label: str
    printed: sp.Expr
    derived: sp.Expr
    status: str
    factor: sp.Expr | None = None
    difference: sp.Expr | None = None

    @property
    def matches(self) -> bool:
        return self.status != "differs"


def match_printed(label: str, printed: sp.Expr, derived: sp.Expr, *, rows: list[sp.Expr] | None = None,
                  variables: list[sp.Symbol] | None = None) -> PrintedMatch:
    """Compare a printed expression (an entry, or an equation written as lhs − rhs) with the
    derived one. Equations may match up to a constant factor, or — given the derived ``rows``
    and the ``variables`` they are linear in — as a combination of them."""
    printed, derived = sp.sympify(printed), sp.sympify(derived)
    if _is_zero(printed - derived):
        return PrintedMatch(label, printed, derived, "equal", sp.S.One)
    if _is_zero(printed + derived):  # the same equation with its sides exchanged
        return PrintedMatch(label, printed, derived, "equal", sp.S.NegativeOne)
    if derived != 0 and printed != 0:
        ratio = sp.simplify(printed / derived)
        if variables is not None and not (ratio.free_symbols & set(variables)) and ratio != 0:
            return PrintedMatch(label, printed, derived, "multiple", ratio)
    if rows is not None and variables is not None:
        # Is the printed row a combination Σ c_r row_r with coefficients free of the variables?
        cs = sp.symbols(f"c0:{len(rows)}")
        residual = sp.expand(printed - sum(c * r for c, r in zip(cs, rows)))
        eqs = [residual.coeff(v) for v in variables] + [residual.subs({v: 0 for v in variables})]
        solution = sp.solve([e for e in eqs if e != 0], cs, dict=True)
        if solution:
            return PrintedMatch(label, printed, derived, "combination",
                                sp.Matrix([solution[0].get(c, 0) for c in cs]).T)
    return PrintedMatch(label, printed, derived, "differs", difference=sp.expand(printed - derived))
