"""The screen form of a display formula that the narration broke into lines by hand for paper.

The narration breaks a long formula into the rows of an ``aligned`` block
(:func:`mdof.report.literate.broken`): the first row ``& …`` or ``lhs &= …``, each continuation
``&\\quad …``, a last ``&= rhs``; a balance may open with a head row ``& \\sum F_x = m\\,a_{Gx}:``.
The rows fit the column of the print page (A4) and of a wide screen, but a phone's column is
about 20 em: there the rows ran past its edge and the reader scrolled sideways. MathJax 4 breaks
a display formula at the column (``output.displayOverflow: "linebreak"``,
``docs/assets/javascripts/mathjax-config.js``), but not inside the cells of an ``aligned`` block.
So the site's pages carry the screen form of each such formula (:func:`screen_page`): the
continuation rows joined to the row they continue, the ``&`` dropped, and each row that remains
(a balance's head, the next reaction of a list) a display formula of its own — MathJax then
breaks each at the column of whatever screen reads it. The print page keeps the rows broken by hand
(:mod:`mdof.report.site` writes it before the pages are given their screen form).
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

#: A display formula of a page: ``$$ … $$`` (pymdownx.arithmatex).
_DISPLAY = re.compile(r"\$\$(.+?)\$\$", re.S)
#: A display body that is one ``aligned`` block, with what follows it (a ``\tag``).
_ALIGNED = re.compile(r"^\s*\\begin\{aligned\}(.*)\\end\{aligned\}(\s*(?:\\tag\{[^{}]*\})?\s*)$", re.S)
_CONTINUED = re.compile(r"^\s*&\s*\\quad\b\s*")
#: A row that goes on with ``= …``: ``&= rhs``, or ``\\qquad &= …`` under a left side of its own.
_EQUALS = re.compile(r"^\s*(?:\\qquad\s*)?&\s*=")


def _top_level(body: str):
    """Yield ``(index, token)`` for each ``\\\\`` and ``&`` of ``body`` outside braces and nested
    environments (a matrix keeps its own rows and columns)."""
    depth, i = 0, 0
    while i < len(body):
        if body.startswith(r"\begin{", i) or body.startswith(r"\end{", i):
            close = body.find("}", i)
            depth += 1 if body.startswith(r"\begin{", i) else -1
            i = close + 1 if close >= 0 else len(body)
            continue
        ch = body[i]
        if ch == "\\":
            if depth == 0 and body.startswith("\\\\", i):
                yield i, "\\\\"
            i += 2  # a command's first character, or an escaped one (\{, \&, \\)
            continue
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "&" and depth == 0:
            yield i, "&"
        i += 1


def _rows(body: str) -> list[str]:
    rows, start = [], 0
    for i, token in _top_level(body):
        if token == "\\\\":
            rows.append(body[start:i])
            start = i + 2
    rows.append(body[start:])
    return rows


def _without_ampersands(row: str) -> str:
    cuts = [i for i, token in _top_level(row) if token == "&"]
    for i in reversed(cuts):
        row = row[:i] + row[i + 1:]
    return " ".join(row.split())


def screen_lines(tex: str) -> list[str] | None:
    """The lines of the screen form of a display formula's body: an ``aligned`` block of rows
    broken by hand becomes its equations, each on one line (a continuation row joined to the row it
    continues, the ``&`` dropped), the ``\\tag`` on the last; ``None`` for any other body."""
    match = _ALIGNED.match(tex)
    if not match:
        return None
    body, after = match.groups()
    lines: list[str] = []
    for row in _rows(body):
        if lines and _CONTINUED.match(row):
            lines[-1] += " " + _without_ampersands(_CONTINUED.sub("", row, count=1))
        elif lines and _EQUALS.match(row):
            lines[-1] += " " + _without_ampersands(re.sub(r"^\s*\\qquad", "", row, count=1))
        elif row.strip():
            lines.append(_without_ampersands(row))
    if not lines:
        return None
    lines[-1] += after.rstrip()
    return lines


def _matrix_sides(line: str) -> list[str]:
    """A numbered matrix equation in two lines, its left side and ``= …`` with the number: MathJax
    breaks a line between matrices but not inside one, so on a phone the widest matrix (example
    7.2's K, 3 × 3 with sums in its cells) stayed wider than the column and the number, set to the
    right of the widest line, ended off the screen. Any other line is returned as it is.

    >>> _matrix_sides(r"\\left[\\begin{matrix}m\\end{matrix}\\right] \\ddot x = F \\tag{2.3}")
    ['\\\\left[\\\\begin{matrix}m\\\\end{matrix}\\\\right] \\\\ddot x', '= F \\\\tag{2.3}']
    """
    if r"\begin{matrix}" not in line or r"\tag{" not in line:
        return [line]
    depth, cut = 0, None
    for i, ch in enumerate(line):
        if line.startswith(r"\begin{", i):
            depth += 1
        elif line.startswith(r"\end{", i):
            depth -= 1
        elif ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "=" and depth == 0 and line[i - 1] != "\\":
            cut = i
    if cut is None:
        return [line]
    return [line[:cut].strip(), line[cut:].strip()]


def screen_form(tex: str) -> str:
    """The body of a display formula as one body for the screen: its :func:`screen_lines` set one
    under the other (``\\\\``); any other body is returned as it is."""
    lines = screen_lines(tex)
    return tex if lines is None else " " + r" \\ ".join(lines) + " "


#: A display formula that is a block of its own (a paragraph of the page: blank lines around it).
_BLOCK = re.compile(r"(?:(?<=\n\n)|\A)\$\$((?:(?!\$\$).)+)\$\$(?=\n\n|\n?\Z)", re.S)


def screen_page(text: str) -> str:
    """A page's Markdown with each display formula in its screen form: a formula that is a block
    of its own becomes one display formula per line (MathJax 4 breaks each one at the column; it
    breaks no line of a body set in several with ``\\\\``), one inside a paragraph its
    :func:`screen_form`."""

    def blocks(m: re.Match) -> str:
        lines = screen_lines(m.group(1))
        if lines is None:
            return m.group(0)
        return "\n\n".join(f"$$ {line} $$" for whole in lines for line in _matrix_sides(whole))

    text = _BLOCK.sub(blocks, text)
    return _DISPLAY.sub(lambda m: "$$" + screen_form(m.group(1)) + "$$", text)


#: :func:`screen_page` with its last results kept, in this process: the live preview stages every
#: page at each build, and a page whose text did not change is given its screen form once.
_screen_page_once = functools.lru_cache(maxsize=512)(screen_page)


def write_screen_forms(staged: Path, skip: set[str]) -> None:
    """Give every staged page but those named in ``skip`` (the print pages: paper keeps the
    rows broken by hand) its screen form, in place."""
    for path in sorted(staged.rglob("*.md")):
        name = path.relative_to(staged).as_posix()
        if name in skip:
            continue
        text = path.read_text(encoding="utf-8")
        shown = _screen_page_once(text)
        if shown != text:
            path.write_text(shown, encoding="utf-8")
