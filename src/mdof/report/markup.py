"""The Markdown of a page's pieces that are not prose: inline and display math of an expression
(:func:`im`, :func:`eq`, printed by :func:`mdof.writing.latex`, the one printer of pages and
figures) and tables (:func:`table`). They return strings for :func:`mdof.report.literate.md`
and :func:`~mdof.report.literate.say`.

This module imports SymPy only when a formula is printed, so the builder may import the output
protocol without it.
"""
from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from typing import Any


def latex(expr: Any, **options: Any) -> str:
    """LaTeX of a SymPy expression; a ``str`` is returned unchanged (:func:`mdof.writing.latex`:
    with ``coordinates`` or ``parameters`` the terms and factors are ordered as a student writes
    them)."""
    if isinstance(expr, str):
        return expr
    from mdof.writing import latex as print_latex

    return print_latex(expr, **options)


def im(expr: Any, **options: Any) -> str:
    """Inline math: ``$<latex of expr>$``."""
    return f"${latex(expr, **options)}$"


def eq(lhs: Any, rhs: Any = None, *, sep: str = "=", **options: Any) -> str:
    """Display math for ``lhs`` or for the equation ``lhs <sep> rhs``, as a ``$$ ... $$`` block.

    Each side may be a SymPy object or a LaTeX string; ``options`` go to :func:`sympy.latex`.
    """
    body = latex(lhs, **options)
    if rhs is not None:
        body = f"{body} {sep} {latex(rhs, **options)}"
    return f"$$\n{body}\n$$"


def table(
    rows: Iterable[Sequence[Any]],
    header: Sequence[Any],
    *,
    align: str | Sequence[str] | None = None,
) -> str:
    """A Markdown table. ``header`` and each row are sequences of cells (converted with ``str``).

    ``align`` gives one of ``"l"``, ``"c"``, ``"r"`` per column (a string such as ``"lrr"`` or a
    sequence); default: left. A ``|`` in a cell is escaped (``\\|``) in text and becomes
    ``\\vert`` inside ``$...$`` math, so it does not split the row. Returns the table as a string.
    """
    header = [str(cell) for cell in header]
    body = [[str(cell) for cell in row] for row in rows]
    for number, row in enumerate(body, 1):
        if len(row) != len(header):
            raise ValueError(f"table row {number} has {len(row)} cells, the header has {len(header)}")
    align = list(align or "l" * len(header))
    if len(align) != len(header) or any(a not in "lcr" for a in align):
        raise ValueError(f"align must give one of l, c, r per column, got {align!r}")
    rule = {"l": ":--", "c": ":-:", "r": "--:"}

    def escape(cell: str) -> str:
        parts = re.split(r"(\$[^$]*\$)", cell)
        return "".join(
            part.replace("|", r"\vert ") if part.startswith("$") else part.replace("|", r"\|")
            for part in parts
        )

    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(escape(cell) for cell in cells) + " |"

    return "\n".join([line(header), "| " + " | ".join(rule[a] for a in align) + " |", *map(line, body)])
