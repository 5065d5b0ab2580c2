r"""Numbered equations and figures: labels where the sources write them, numbers in the document.

A source does not know which page its output lands on, nor what comes before it there, so it
writes labels and the builder numbers them, in the order of the document (the same numbers in
every language: the pages hold the same formulas and figures):

* ``\tag{@@eq:NAME}`` in a display formula defines equation ``NAME`` (:func:`label`); the
  formula gets its number, ``(n)``, at the right margin;
* ``@@fig:NAME`` at the start of a figure's caption defines figure ``NAME`` (written by
  :func:`mdof.report.figures.figure` for every figure); it becomes "Figura n." / "Figure n.";
* ``@eq:NAME`` in the text is replaced by ``(n)``, ``@fig:NAME`` by ``n``, so a sentence reads
  "las ecuaciones @eq:a–@eq:b" → "las ecuaciones (1)–(4)", "la figura @fig:dcl" → "la figura 2".

A label names a formula or a figure of its own page (two pages may use the same name), but its
number names one in the whole report, on the site as on paper: :func:`document` numbers them by
chapter, ``2.3`` for the third equation of chapter 2 counted over the chapter's pages in their
order, ``A.5`` in the annex (the chapters and their order are the navigation's,
:func:`mdof.report.systems.chapters`). A page outside the chapters (not in the navigation) is
numbered alone, from 1.

A reference to a label its page does not define, or a label defined twice, is a
:class:`LabelError` naming it: a page never shows a marker or a wrong number. A figure no
sentence of its page cites (:func:`uncited`) is named by the builder.

>>> resolve("$$ x = 1 \\tag{@@eq:one} $$ so @eq:one; @@fig:sketch A sketch (figure @fig:sketch).", "en")
'$$ x = 1 \\tag{1} $$ so (1); **Figure 1.** A sketch (figure 1).'
>>> pages = {"fbd/a": "@@fig:s A. See figure @fig:s.", "fbd/b": "$$ y \\tag{@@eq:y} $$ @@fig:s B, figure @fig:s."}
>>> found = document(["fbd/a", "fbd/b"], {"fbd/a": "2", "fbd/b": "2"}, pages)
>>> resolve(pages["fbd/b"], "en", found["fbd/b"])
'$$ y \\tag{2.1} $$ **Figure 2.2.** B, figure 2.2.'
"""
from __future__ import annotations

import re

from mdof import i18n

NAME = r"[A-Za-z0-9_][A-Za-z0-9_-]*"
_DEFINED = re.compile(rf"\\tag\{{@@eq:({NAME})\}}|@@fig:({NAME})")
_EQUATION = re.compile(rf"\\tag\{{@@eq:({NAME})\}}")
_FIGURE = re.compile(rf"@@fig:({NAME})")
_REFERENCE = re.compile(rf"(?<!@)@(eq|fig):({NAME})")


class LabelError(ValueError):
    """A reference to an undefined label, or a label defined twice, on one page (``page``, when
    the numbering of several pages found it)."""

    def __init__(self, message: str, page: str | None = None) -> None:
        super().__init__(message)
        self.page = page


def label(name: str) -> str:
    """The TeX that numbers a display formula as equation ``name``: put it before the closing ``$$``."""
    if not re.fullmatch(NAME, name):
        raise ValueError(f"equation label {name!r}: use letters, digits, '_' and '-' only")
    return rf"\tag{{@@eq:{name}}}"


def ref(name: str) -> str:
    """The reference to equation ``name`` in a text: ``(n)`` on the page."""
    return f"@eq:{name}"


def refs(first: str, last: str) -> str:
    """``(m)–(n)``, or ``(m)`` when both are the same equation."""
    return ref(first) if first == last else f"{ref(first)}–{ref(last)}"


def figure_ref(name: str) -> str:
    """The reference to figure ``name`` in a text: its number on the page."""
    return f"@fig:{name}"


def numbers(text: str, out: dict | None = None, again: bool = False) -> dict[tuple[str, str], int]:
    """``{("eq"|"fig", name): n}``: each label of ``text`` numbered in order of appearance,
    equations and figures counted apart, after those already in ``out`` (extended in place);
    a label met ``again`` keeps its number instead of being an error."""
    out = {} if out is None else out
    for m in _DEFINED.finditer(text):
        kind, name = ("eq", m.group(1)) if m.group(1) else ("fig", m.group(2))
        if (kind, name) in out:
            if again:
                continue
            raise LabelError(f"{'equation' if kind == 'eq' else 'figure'} label {name!r} is defined twice")
        out[kind, name] = sum(k == kind for k, _ in out) + 1
    return out


def document(order: list[str], chapters: dict[str, str], texts: dict[str, str]) -> dict[str, dict[tuple[str, str], str | int]]:
    """``{page: {("eq"|"fig", name): number}}`` for every page of ``texts`` (``{page: text}``,
    one language): the labels of a page of ``chapters`` (``{page: chapter label}``: "2", "A")
    get ``"<chapter>.<n>"``, equations and figures counted apart through the chapter's pages in
    the order of ``order`` (the document's), so that each number names one formula or figure
    of the document; a page outside ``chapters`` is numbered alone, from 1 (:func:`numbers`)."""
    counts: dict[tuple[str, str], int] = {}
    out: dict[str, dict[tuple[str, str], str | int]] = {}
    for page in dict.fromkeys([p for p in order if p in texts] + sorted(p for p in texts if p not in order)):
        try:
            local = numbers(texts[page])
        except LabelError as exc:
            raise LabelError(str(exc), page) from None
        chapter = chapters.get(page)
        if chapter is None:
            out[page] = dict(local)
            continue
        found: dict[tuple[str, str], str | int] = {}
        for (kind, name), n in local.items():
            found[kind, name] = f"{chapter}.{counts.get((chapter, kind), 0) + n}"
        for kind in ("eq", "fig"):
            counts[chapter, kind] = counts.get((chapter, kind), 0) + sum(k == kind for k, _ in local)
        out[page] = found
    return out


_CAPTION = re.compile(r"<figcaption\b.*?</figcaption>", re.S)


def uncited(text: str) -> list[str]:
    """The figures ``text`` (one page) defines that no sentence of it cites: a ``@fig:NAME``
    outside every caption (a figure's own caption does not count as citing it), in order.

    >>> uncited('<figcaption>@@fig:a One.</figcaption> <figcaption>@@fig:b Two, as figure @fig:a.</figcaption> See @fig:b.')
    ['a']
    """
    cited = {name for kind, name in _REFERENCE.findall(_CAPTION.sub("", text)) if kind == "fig"}
    return [name for name in _FIGURE.findall(text) if name not in cited]


def resolve(text: str, lang: str, found: dict[tuple[str, str], int | str] | None = None) -> str:
    """``text`` (one page in language ``lang``) with every label and reference replaced by its
    number; ``found`` (:func:`numbers`, or a page's of :func:`document`) when ``text`` is a part
    of the page, not all of it, or when the numbers are the document's."""
    found = numbers(text) if found is None else found
    if not found and "@eq:" not in text and "@fig:" not in text:
        return text
    figure_word = i18n.word("report", "figure_label", lang)

    def reference(m: re.Match) -> str:
        kind, name = m.groups()
        if (kind, name) not in found:
            what = "equation" if kind == "eq" else "figure"
            raise LabelError(f"the text refers to {what} {name!r}, which this page does not number")
        n = found[kind, name]
        return f"({n})" if kind == "eq" else str(n)

    text = _EQUATION.sub(lambda m: rf"\tag{{{found['eq', m.group(1)]}}}", text)
    text = _FIGURE.sub(lambda m: f"**{figure_word.format(n=found['fig', m.group(1)])}**", text)
    return _REFERENCE.sub(reference, text)


def resolve_notebook(cells, found: dict[tuple[str, str], dict] | None = None) -> None:
    """The same numbers in an executed notebook's cells (nbformat cells, changed in place) as on
    the site: page by page (the ``page`` marker of a cell's metadata) and language by language
    (``tags`` of a Markdown cell, ``lang`` of an output's metadata). ``found``
    (``{(page, lang): numbers}``, the site's: :func:`document`) gives the document's numbers;
    without it each page is numbered alone."""
    from mdof.i18n import LANGUAGES

    def text(value) -> str:
        return "".join(value) if isinstance(value, list) else value

    parts: list[tuple[str | None, list[str], dict, str]] = []  # (page, languages, holder, key)
    page = None
    for cell in cells:
        page = cell.get("metadata", {}).get("page", page)
        if cell["cell_type"] == "markdown":
            langs = [x for x in cell.get("metadata", {}).get("tags", []) if x in LANGUAGES] or list(LANGUAGES)
            parts.append((page, langs, cell, "source"))
        for output in cell.get("outputs", []) if cell["cell_type"] == "code" else []:
            if "text/markdown" in output.get("data", {}):
                lang = output.get("metadata", {}).get("lang")
                parts.append((page, [lang] if lang else list(LANGUAGES), output["data"], "text/markdown"))
    found = dict(found or {})
    for key in {(page, lang) for page, langs, _, _ in parts for lang in langs} - set(found):
        found[key] = numbers("\n".join(text(h[k]) for p, langs, h, k in parts if p == key[0] and key[1] in langs))
    for page, langs, holder, key in parts:
        holder[key] = resolve(text(holder[key]), langs[0], found[page, langs[0]])


class Running:
    """Numbers given as the text comes, for a source run by hand (in Jupyter, or ``python x.py``)
    rather than by the builder: one count for the whole run, since the page of an output is not
    known there; a reference to a label not seen yet shows ``?``."""

    def __init__(self) -> None:
        self.found: dict[tuple[str, str], int] = {}

    def __call__(self, text: str, lang: str | None) -> str:
        numbers(text, self.found, again=True)  # a cell run twice keeps its numbers
        known = dict(self.found)
        for m in _REFERENCE.finditer(text):
            known.setdefault((m.group(1), m.group(2)), "?")
        from mdof.i18n import DEFAULT
        return resolve(text, lang or DEFAULT, known)
