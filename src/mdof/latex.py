r"""A model file's ``latex:`` names: TeX from an allowed set only, checked when the file is read.

A ``latex:`` name (of a parameter, a coordinate, an input, an element, a load, a joint, a
block's ``surface_latex``) is written into every formula of the pages (MathJax) and of the
figures (matplotlib's mathtext). It comes from a file anyone may write, so it is a *name*, not
TeX at large: letters (Latin, Greek, any Unicode letter), digits, the characters of
:data:`CHARACTERS` (sub- and superscripts, braces, primes, commas, parentheses …) and the
commands of :data:`COMMANDS` (Greek letters, accents, font changes, a few symbols). Everything
else, in particular ``\href``, ``\url``, ``\html…``, ``\require``, ``\class``, ``\style``,
``\def``, ``\newcommand`` and the characters ``$ % # & < > | ~`` (and ``\\``), is refused, and braces
must balance. Every command listed is one both MathJax and mathtext typeset
(``tests/test_security.py`` checks the list against mathtext).

    >>> print(checked(r"\dot{\theta}_1'"))
    \dot{\theta}_1'
    >>> print(problem(r"\href{javascript:alert(1)}{x}"))
    the command \href is not allowed in a name (allowed: Greek letters, accents, \mathrm, …)
"""
from __future__ import annotations

import re

#: The Greek letters, lower case (with the variants) and the upper case ones TeX has.
GREEK = (
    "alpha beta gamma delta epsilon varepsilon zeta eta theta vartheta iota kappa lambda mu nu xi "
    "pi varpi rho varrho sigma varsigma tau upsilon phi varphi chi psi omega "
    "Gamma Delta Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega"
).split()
#: Accents and font changes (they take one braced argument) and the symbols a name may hold.
ACCENTS = "bar hat tilde dot ddot vec overline".split()
FONTS = "mathrm mathit mathbf mathsf mathcal".split()
SYMBOLS = "prime ell partial infty".split()
#: Every command a ``latex:`` name may use: the one list (the reader and the tests read it).
COMMANDS = frozenset(GREEK + ACCENTS + FONTS + SYMBOLS)
#: The characters besides letters and digits (the space too); ``\,`` (a thin space) is allowed.
CHARACTERS = frozenset("_^{}',.()[]+-/ ")
#: The longest name accepted (a name, not a paragraph).
LIMIT = 100

_TOKEN = re.compile(r"\\([A-Za-z]+|.?)", re.S)


def problem(tex: str) -> str | None:
    """What is wrong with ``tex`` as a ``latex:`` name, in one line; ``None`` when it is allowed."""
    if not isinstance(tex, str):
        return f"expected a TeX name (text), got {tex!r}"
    if not tex.strip():
        return "the name is empty"
    if len(tex) > LIMIT:
        return f"a name of {len(tex)} characters (at most {LIMIT})"
    depth, i = 0, 0
    while i < len(tex):
        ch = tex[i]
        if ch == "\\":
            m = _TOKEN.match(tex, i)
            command = m.group(1)
            if command == ",":
                pass
            elif command[:1].isalpha() and command.isascii():
                if command not in COMMANDS:
                    return (f"the command \\{command} is not allowed in a name (allowed: Greek letters, "
                            "accents, \\mathrm, …)")
            else:
                return f"{m.group(0)!r} is not allowed in a name"
            i = m.end()
            continue
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth < 0:
                return "a '}' closes no '{'"
        elif not (ch.isalnum() or ch in CHARACTERS):
            return (f"the character {ch!r} is not allowed in a name (letters, digits, spaces and "
                    f"{' '.join(sorted(CHARACTERS - {' '}))})")
        i += 1
    if depth:
        return "a '{' is not closed"
    return None


def checked(tex: str) -> str:
    """``tex`` when it is an allowed name; :class:`ValueError` saying why not otherwise."""
    why = problem(tex)
    if why is not None:
        raise ValueError(why)
    return tex
