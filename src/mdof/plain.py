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

    >>> print(markdown("Block <img src=x onerror=alert(1)> [x](javascript:alert(1))"))
    Block &lt;img src=x onerror=alert(1)&gt; &#91;x&#93;(javascript:alert(1))
    >>> print(markdown("# Bloque\n%%\n!touch F *x* $y$"))
    \# Bloque %% !touch F \*x\* &#36;y&#36;
    >>> print(mathtext("a $x$ b"))
    a \$x\$ b
"""
from __future__ import annotations

import re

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


def _line(text: str) -> str:
    return _BLOCK.sub(r"\1\\\2", _words(text).translate(_MARKDOWN), count=1)


def markdown(text, *, paragraphs: bool = False) -> str:
    """``text`` as Markdown that shows exactly these characters and nothing else: no element,
    no link, no emphasis, no formula; one line (or paragraphs separated by a blank line)."""
    if paragraphs:
        return "\n\n".join(_line(p) for p in re.split(r"\n\s*\n", str(text)) if p.strip())
    return _line(text)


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
