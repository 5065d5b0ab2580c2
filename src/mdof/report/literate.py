"""The output protocol of the literate sources (``derivations/*.py``): how what they show
reaches the report, and the contract between those sources and the builder
(:mod:`mdof.report.sources` imports it). Only that: the figures are stored by
:mod:`mdof.report.figures`, formulas and tables written by :mod:`mdof.report.markup` (through
the one printer, :mod:`mdof.writing`), long formulas laid out by :mod:`mdof.report.lines`; the
names a source imports from here (``figure``, ``latex``, ``im``, ``eq``, ``table``) are handed on.

A literate source is a Jupytext "percent" script. Its Markdown cells are prose; its code cells
run once per build in a Jupyter kernel, and what they *display* through the functions below
becomes part of the page (plain ``print`` output is not shown). The report is bilingual, so every
piece of content is either for both languages or for one of them:

* :func:`md` -- one Markdown text for both languages (formulas, tables, anything language-free);
* :func:`say` -- one Markdown text per language (``say(es=..., en=...)``: exactly the languages
  of :data:`mdof.i18n.LANGUAGES`, each one required);
* :func:`figure` -- a matplotlib figure drawn once per language, saved as SVG, shown with its caption.

Pure formatting helpers (:mod:`mdof.report.markup`) return strings that you pass to :func:`md`
or :func:`say`: :func:`latex`, :func:`im` (inline math), :func:`eq` (display math) and :func:`table`.

Example (inside a code cell of a literate source)::

    from mdof.report.literate import eq, figure, md, say
    say(es="La ecuación de movimiento es:", en="The equation of motion is:")
    md(eq(M * qdd + K * q, 0))

How the builder (:mod:`mdof.report`, run by ``tools/build_report.py``) and these helpers talk
to each other:

* each output is a ``display_data`` with MIME type ``text/markdown``; the output metadata
  ``{"lang": "es"}`` or ``{"lang": "en"}`` restricts it to one language (no ``lang`` = all);
* the builder passes the source's stem and the folder for figures through the environment
  variables ``MDOF_SOURCE_STEM`` and ``MDOF_FIGURES_DIR``; :func:`figure` writes
  ``<MDOF_FIGURES_DIR>/<stem>/<name>.<lang>.svg`` and links it as ``@figures/<stem>/<name>.<lang>.svg``,
  a placeholder the builder rewrites into the right relative path for the page.

Run outside a kernel (``python derivations/x.py``) the helpers print the Markdown to stdout, each
block preceded by an HTML comment naming its language, and save figures under ``./figures``
unless ``MDOF_FIGURES_DIR`` says otherwise; handy for a quick look, not used by the build.

This module is glue only: it imports matplotlib and sympy lazily, when a helper needs them
(the handed-on names are imported when first asked for).
"""

from __future__ import annotations

import os
import sys
import textwrap
from typing import Any

from mdof.i18n import LANGUAGES

__all__ = ["md", "say", "figure", "latex", "im", "eq", "table", "mathtext_record"]

#: Environment variable holding the folder where figures are saved (set by the builder).
ENV_FIGURES = "MDOF_FIGURES_DIR"
#: Environment variable holding the stem of the literate source being run (set by the builder).
ENV_STEM = "MDOF_SOURCE_STEM"
#: Environment variable holding the folder of saved SVGs kept between builds (set by the
#: builder; :func:`mdof.draw.save_svg` copies a figure saved before instead of rendering it).
ENV_SVG_STORE = "MDOF_SVG_STORE"
#: Prefix of figure links in the emitted Markdown; the builder rewrites it per page depth.
FIGURE_PREFIX = "@figures/"


# --------------------------------------------------------------------------- output


def _clean(text: str) -> str:
    """Dedent ``text`` (so triple-quoted strings may be indented) and strip blank edges."""
    if not isinstance(text, str):
        raise TypeError(f"expected Markdown text (str), got {type(text).__name__}")
    return textwrap.dedent(text).strip("\n")


def _in_kernel() -> bool:
    shell = sys.modules.get("IPython")
    if shell is None:
        return False
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython half-imported
        return False
    ip = get_ipython()
    return ip is not None and hasattr(ip, "kernel")


def _emit(text: str, lang: str | None) -> None:
    """Display one Markdown block, for ``lang`` only or (``None``) for every language."""
    if lang is not None and lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r}; expected one of {', '.join(LANGUAGES)}")
    if not os.environ.get(ENV_STEM):  # run by hand: numbers now (the builder numbers each page)
        text = _running()(text, lang)
    if _in_kernel():
        from IPython.display import display

        display({"text/markdown": text}, raw=True, metadata={"lang": lang} if lang else {})
    else:
        print(f"<!-- {lang or '+'.join(LANGUAGES)} -->\n{text}\n")


_RUNNING = None


def _running():
    global _RUNNING
    if _RUNNING is None:
        from mdof.report.numbering import Running

        _RUNNING = Running()
    return _RUNNING


def md(text: str) -> None:
    """Show the Markdown ``text`` on the page, in both languages.

    Use it for language-free content: equations, matrices, tables of numbers. The text is
    dedented first, so an indented triple-quoted string is fine.
    """
    _emit(_clean(text), None)


def say(**texts: str) -> None:
    """Show one Markdown text per language: ``say(es=..., en=...)``, ``es`` on the Spanish page,
    ``en`` on the English one. The keywords must be exactly :data:`mdof.i18n.LANGUAGES`."""
    missing = [lang for lang in LANGUAGES if lang not in texts]
    unknown = [lang for lang in texts if lang not in LANGUAGES]
    if missing or unknown:
        problems = ([f"missing {', '.join(missing)}"] if missing else []) + (
            [f"unknown {', '.join(unknown)}"] if unknown else [])
        raise TypeError(f"say() takes one text per language ({', '.join(LANGUAGES)}): {'; '.join(problems)}")
    for lang in LANGUAGES:
        _emit(_clean(texts[lang]), lang)


# --------------------------------------------------------------------------- handed on

#: The names a literate source imports from here that other modules own: the figure store
#: (:mod:`mdof.report.figures`) and the Markdown of formulas and tables (:mod:`mdof.report.markup`),
#: imported when first asked for (the builder imports this module without SymPy or matplotlib).
_HANDED_ON = {"figure": "mdof.report.figures", "mathtext_record": "mdof.report.figures",
              "latex": "mdof.report.markup", "im": "mdof.report.markup", "eq": "mdof.report.markup",
              "table": "mdof.report.markup"}


def __getattr__(name: str) -> Any:
    if name in _HANDED_ON:
        import importlib

        return getattr(importlib.import_module(_HANDED_ON[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
