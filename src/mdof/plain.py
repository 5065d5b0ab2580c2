r"""A model file's words shown as plain text: never markup on a page, never TeX in a figure.

A model file is data from anyone, and its words (the title, the description, the meanings of
parameters, coordinates and inputs, the names of bodies and points) are shown on the pages
(Markdown, then HTML), in the navigation (HTML), in the search index and in the figures
(matplotlib, whose ``$…$`` is mathtext). Each place takes them through one function here:

* :func:`markdown` -- for a Markdown page: every character Markdown or the report's extensions
  give a meaning to escaped (HTML's ``& < > "``, the formulas' ``$``, the numbering's ``@`` and
  the links' ``[ ]`` as entities; ``\ ` * _ { }`` with a backslash; ``# + - !`` and ``1.`` at
  the start of a line), and white space (line breaks too) made one space, so that a word never
  starts a heading, a list, a code block or a table row. Paragraphs (a blank line) are kept
  when asked for;
* :func:`label` -- for a label templates write as it is or unescape (the navigation's titles);
* :func:`mathtext` -- for a figure's text: ``$`` escaped, so that no formula is parsed.

The one exception is the report's own: a word that spells one of the model's symbols (``x1``,
``k1``, ``θ1``) may be written as that symbol's formula, from the LaTeX the model declares
(:func:`symbol_spellings`, ``markdown(…, symbols=…)``): the text itself never becomes markup.

    >>> print(markdown("Block <img src=x onerror=alert(1)> [x](javascript:alert(1))"))
    Block &lt;img src=x onerror=alert(1)&gt; &#91;x&#93;(javascript:alert(1))
    >>> print(markdown("# Bloque\n%%\n!touch F *x* $y$"))
    \# Bloque %% !touch F \*x\* &#36;y&#36;
    >>> print(mathtext("a $x$ b"))
    a \$x\$ b
"""
from __future__ import annotations

import re
from functools import lru_cache
from typing import Mapping

#: Characters written as HTML entities: HTML's own, and those Python-Markdown's backslash does
#: not escape but the report's extensions read (``$`` formulas, ``@`` numbering labels), and the
#: brackets of links, which a backslash would turn into arithmatex's ``\[ … \]`` display math.
_ENTITIES = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "$": "&#36;", "@": "&#64;",
             "[": "&#91;", "]": "&#93;"}
#: Characters that mean something anywhere in a line (emphasis, code, attribute lists, the
#: backslash itself), escaped with a backslash wherever they are. (A table cell's ``|`` is
#: escaped by :func:`mdof.report.markup.table`, which makes every cell.)
_INLINE = "\\`*_{}"
#: What makes a block of the first characters of a line (a heading, a list, an admonition, a
#: numbered list): escaped there only, the one line start a word keeps.
_BLOCK = re.compile(r"^(\d*)([#+\-!]|(?<=\d)[.)])")
_MARKDOWN = str.maketrans({**{c: "\\" + c for c in _INLINE}, **_ENTITIES})


def _words(text) -> str:
    return " ".join(str(text).split())


def _line(text: str, symbols: Mapping[str, str] | None = None) -> str:
    words = _words(text)
    if not symbols:
        return _BLOCK.sub(r"\1\\\2", words.translate(_MARKDOWN), count=1)
    out, last = [], 0
    for m in _symbol_pattern(tuple(sorted(symbols, key=lambda n: (-len(n), n)))).finditer(words):
        out.append(words[last:m.start()].translate(_MARKDOWN))
        out.append(f"${m.group(1)}{symbols[m.group(2)]}{m.group(3) or ''}$")
        last = m.end()
    out.append(words[last:].translate(_MARKDOWN))
    return _BLOCK.sub(r"\1\\\2", "".join(out), count=1)


@lru_cache(maxsize=64)
def _symbol_pattern(names: tuple[str, ...]) -> re.Pattern:
    """A whole word that is one of ``names``, after an optional coefficient (``2k``) and before an
    optional ``(t)`` (``y1(t)``) or divisor (``2L/3``): never inside a longer word, nor after a number and a space (in
    ``2 m`` the m is a unit, metres, not the mass m)."""
    return re.compile(r"(?<![\w\\])(?<!\d\s)(\d*)(%s)(\(t\)|/\d+(?![\w.,]\d))?(?![\w])"
                      % "|".join(map(re.escape, names)))


def markdown(text, *, paragraphs: bool = False, symbols: Mapping[str, str] | None = None) -> str:
    """``text`` as Markdown that shows exactly these characters and nothing else: no element,
    no link, no emphasis, no formula; one line (or paragraphs separated by a blank line).

    With ``symbols`` (a spelling of a model's symbol → its LaTeX, checked by :mod:`mdof.latex`
    when the model was read; :func:`symbol_spellings` makes it), a whole word spelled so is
    written as that formula and nothing else is: ``x1`` → ``$x_{1}$``, ``2k`` → ``$2k$``. The
    text's own characters are escaped as without it, so the only formulas are the model's names.

    >>> print(markdown("masses m1 and 2m, $x1$ <b>", symbols={"m1": "m_{1}", "m": "m", "x1": "x_{1}"}))
    masses $m_{1}$ and $2m$, &#36;$x_{1}$&#36; &lt;b&gt;
    """
    if paragraphs:
        return "\n\n".join(_line(p, symbols) for p in re.split(r"\n\s*\n", str(text)) if p.strip())
    return _line(text, symbols)


#: Subscript digits as a keyboard types them: θ₁ is also written θ1.
_PLAIN_DIGITS = str.maketrans("₀₁₂₃₄₅₆₇₈₉", "0123456789")


def symbol_spellings(symbols: Mapping[str, tuple[str, str]], one_letter_words=()) -> dict[str, str]:
    """How a text may spell each of a model's symbols, mapped to its LaTeX, for :func:`markdown`:
    ``symbols`` maps a symbol's name in the file to (its LaTeX, the LaTeX as Unicode text, e.g.
    ``θ₁``). A spelling is taken only where it cannot be a word: with a digit (``x1``, ``θ1``,
    ``k₁``), or a single letter that is not a word of the language (``one_letter_words``: Spanish
    "a", "y", English "a"); ``theta`` or ``me`` stay words.

    >>> sorted(symbol_spellings({"theta1": ("\\theta_1", "θ₁"), "a": ("a", "a"), "k": ("k", "k")}, {"a"}).items())
    [('k', 'k'), ('theta1', '\\theta_1'), ('θ1', '\\theta_1'), ('θ₁', '\\theta_1')]
    """
    out: dict[str, str] = {}
    for name, (tex, text) in symbols.items():
        for spelling in (name, text, text.translate(_PLAIN_DIGITS)):
            if not spelling or re.search(r"[\s$\\{}]", spelling):
                continue
            if any(c.isdigit() for c in spelling) or (len(spelling) == 1 and spelling not in one_letter_words
                                                        and spelling.isalpha()):
                out.setdefault(spelling, tex)
    return out


def mathtext(text) -> str:
    """``text`` for a matplotlib text: its ``$`` shown, never a formula (one line)."""
    return _words(text).replace("$", r"\$")


#: A label's look-alikes of the characters HTML reads: what a template writes as it is.
_LABEL = str.maketrans({"<": "‹", ">": "›", "&": "＆", '"': "”", "'": "’", "`": "‘"})


def label(text) -> str:
    """``text`` for a label a template writes in several ways (the navigation's titles: as it
    is in the menu, unescaped by ``striptags`` in ``<title>``, escaped in an ``aria-label``):
    the one text right in all of them has none of HTML's ``< > & " '``, which become their
    typographic look-alikes (‹ › ＆ ” ’); one line.

    >>> print(label("Block <img src=x onerror=alert(1)>: a & b"))
    Block ‹img src=x onerror=alert(1)›: a ＆ b
    """
    return _words(text).translate(_LABEL)
