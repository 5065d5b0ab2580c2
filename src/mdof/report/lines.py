"""Display formulas laid out in the width of the text column: an estimate of the typeset width
of TeX (:func:`width`, in em), the budget a formula may take (:data:`BUDGET`), signed pieces of a
sum (:func:`signed`) packed into lines (:func:`pack`) and a long formula broken at its terms
into an ``aligned`` block (:func:`broken`, :func:`aligned`), as a student writes it by hand.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

# Rough widths of typeset TeX, in em, to break long formulas before they reach the margin.
_GLYPH = {r"\sin": 1.35, r"\cos": 1.6, r"\tan": 1.5, r"\quad": 1.0, r"\qquad": 2.0, r"\,": 0.17,
          r"\;": 0.28, r"\sum": 1.1, r"\partial": 0.6, r"\omega": 0.65, r"\alpha": 0.65, r"\theta": 0.5}


def width(tex: str) -> float:
    """An estimate of the typeset width of ``tex`` in em (MathJax's TeX fonts), generous on purpose."""
    tex = re.sub(r"\\(left|right|big|Big|displaystyle|mathbf|mathrm|text|mathcal|operatorname)\b", "", tex)
    return _width(tex)


def _group(tex: str, i: int) -> tuple[str, int]:
    """The braced group starting at ``tex[i] == '{'`` (without braces) and the index after it."""
    depth, j = 0, i
    while j < len(tex):
        if tex[j] == "{":
            depth += 1
        elif tex[j] == "}":
            depth -= 1
            if depth == 0:
                return tex[i + 1:j], j + 1
        j += 1
    return tex[i + 1:], len(tex)


def _width(tex: str) -> float:
    total, i = 0.0, 0
    while i < len(tex):
        ch = tex[i]
        if tex.startswith(r"\frac", i) or tex.startswith(r"\tfrac", i) or tex.startswith(r"\dfrac", i):
            i = tex.index("{", i)
            a, i = _group(tex, i)
            b, i = _group(tex, i) if i < len(tex) and tex[i] == "{" else ("", i)
            total += max(_width(a), _width(b)) + 0.3
        elif tex.startswith(r"\begin{matrix}", i) or tex.startswith(r"\begin{bmatrix}", i):
            kind = tex[i + 7:tex.index("}", i)]
            end = tex.find(rf"\end{{{kind}}}", i)
            inner = tex[tex.index("}", i) + 1:end if end >= 0 else len(tex)]
            rows = [row.split("&") for row in re.split(r"\\\\", inner)]
            cols = max(len(r) for r in rows)
            widths = [max(_width(r[c]) if c < len(r) else 0 for r in rows) for c in range(cols)]
            total += sum(widths) + 1.0 * (cols - 1) + 0.8
            i = end + len(rf"\end{{{kind}}}") if end >= 0 else len(tex)
        elif ch == "\\":
            m = re.match(r"\\([A-Za-z]+|.)", tex[i:])
            word = m.group(0)
            i += len(word)
            if word in (r"\dot", r"\ddot", r"\hat", r"\bar", r"\tilde", r"\vec"):
                continue  # the accent sits on the next group
            total += _GLYPH.get(word, 0.6 if len(word) > 2 else 0.3)
        elif ch in "^_":
            i += 1
            if i < len(tex) and tex[i] == "{":
                g, i = _group(tex, i)
            else:
                g, i = tex[i:i + 1], i + 1
            total += 0.72 * _width(g)
        elif ch in "{}":
            i += 1
        elif ch in "+-=<>":
            total += 1.45
            i += 1
        elif ch in "()[]|":
            total += 0.4
            i += 1
        elif ch in " &~":
            i += 1
        else:
            total += 0.55
            i += 1
    return total


def aligned(rows: Sequence[str]) -> str:
    """Rows of an ``aligned`` block, each already holding its ``&``; one row is returned as is."""
    if len(rows) == 1:
        return rows[0].replace("&", "")
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


#: The width, in em, that a display formula may take: the text column at 1280 px and on A4.
BUDGET = 31.0


def signed(pieces: Sequence[tuple[bool, str]], first: bool = True) -> list[str]:
    """``(negative?, tex)`` pieces as the strings a sum is written with: ``a``, ``+ b``, ``- c``."""
    out = []
    for i, (negative, tex) in enumerate(pieces):
        if i == 0 and first:
            out.append(f"- {tex}" if negative else tex)
        else:
            out.append(f"- {tex}" if negative else f"+ {tex}")
    return out


def pack(pieces: Sequence[str], groups: Sequence[Any] | None = None, budget: float = BUDGET,
         first_line: float = 0.0) -> list[str]:
    """Signed pieces packed into lines no wider than ``budget`` em, breaking between groups when
    it can (a group: the terms of one coordinate) and between terms when a group is too long.
    ``first_line`` is what the first line already holds (e.g. a left side)."""
    groups = list(groups) if groups is not None else list(range(len(pieces)))
    runs: list[list[str]] = []
    for piece, group in zip(pieces, groups):
        if runs and runs[-1][0] == group:
            runs[-1][1].append(piece)
        else:
            runs.append([group, [piece]])
    lines: list[list[str]] = [[]]
    used = first_line
    for _, run in runs:
        run_width = sum(width(p) for p in run)
        if lines[-1] and used + run_width > budget and run_width <= budget - 1.5:
            lines.append([])
            used = 1.5
        for piece in run:
            w = width(piece)
            if lines[-1] and used + w > budget:
                lines.append([])
                used = 1.5
            lines[-1].append(piece)
            used += w
    return [" ".join(line) for line in lines if line]


def broken(pieces: Sequence[str], *, lhs: str | None = None, rhs: str | None = None,
           groups: Sequence[Any] | None = None, head: str | None = None, budget: float = BUDGET) -> str:
    """A display formula ``[head] [lhs =] pieces [= rhs]`` broken at term boundaries when it is
    wider than ``budget``: an ``aligned`` block, aligned at ``=`` (``lhs`` given) or on the left,
    continuation lines indented, as a student writes a long equation. Returns the TeX body."""
    body = " ".join(pieces) or "0"
    one = (f"{head} " if head else "") + (f"{lhs} = " if lhs else "") + body + (f" = {rhs}" if rhs else "")
    if width(one) <= budget:
        return one
    rows = [f"& {head}"] if head else []
    if lhs:
        lines = pack(pieces, groups, budget, width(lhs) + 1.5)
        rows.append(f"{lhs} &= {lines[0]}")
        rows += [rf"&\quad {line}" for line in lines[1:]]
        if rhs:
            rows.append(f"&= {rhs}")
    else:
        lines = pack(pieces, groups, budget)
        rows.append(f"& {lines[0]}")
        rows += [rf"&\quad {line}" for line in lines[1:]]
        if rhs:
            if width(lines[-1]) + width(rhs) + 1.5 <= budget:
                rows[-1] += f" = {rhs}"
            else:
                rows.append(rf"&= {rhs}")
    return aligned(rows)
