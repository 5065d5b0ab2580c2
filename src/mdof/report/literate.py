"""The helpers the literate sources (``derivations/*.py``) call to put content on the report,
and the contract between those sources and the builder (:mod:`mdof.report.sources` imports it).

A literate source is a Jupytext "percent" script. Its Markdown cells are prose; its code cells
run once per build in a Jupyter kernel, and what they *display* through the functions below
becomes part of the page (plain ``print`` output is not shown). The report is bilingual, so every
piece of content is either for both languages or for one of them:

* :func:`md` -- one Markdown text for both languages (formulas, tables, anything language-free);
* :func:`say` -- one Markdown text per language (``say(es=..., en=...)``: exactly the languages
  of :data:`mdof.i18n.LANGUAGES`, each one required);
* :func:`figure` -- a matplotlib figure drawn once per language, saved as SVG, shown with its caption.

Pure formatting helpers return strings that you pass to :func:`md` or :func:`say`:
:func:`latex`, :func:`im` (inline math), :func:`eq` (display math) and :func:`table`.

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

This module is glue only: it imports matplotlib and sympy lazily, when a helper needs them.
"""

from __future__ import annotations

import os
import re
import sys
import textwrap
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from mdof.i18n import LANGUAGES

__all__ = ["md", "say", "figure", "latex", "im", "eq", "table"]

#: Environment variable holding the folder where figures are saved (set by the builder).
ENV_FIGURES = "MDOF_FIGURES_DIR"
#: Environment variable holding the stem of the literate source being run (set by the builder).
ENV_STEM = "MDOF_SOURCE_STEM"
#: Prefix of figure links in the emitted Markdown; the builder rewrites it per page depth.
FIGURE_PREFIX = "@figures/"


_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")
_saved: set[tuple[str, str]] = set()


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
    if _in_kernel():
        from IPython.display import display

        display({"text/markdown": text}, raw=True, metadata={"lang": lang} if lang else {})
    else:
        print(f"<!-- {lang or '+'.join(LANGUAGES)} -->\n{text}\n")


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


# --------------------------------------------------------------------------- figures


def _stem() -> str:
    stem = os.environ.get(ENV_STEM)
    if not stem:
        main = sys.modules.get("__main__")
        stem = Path(getattr(main, "__file__", "untitled")).stem
    return stem


def _figures_dir() -> Path:
    return Path(os.environ.get(ENV_FIGURES) or "figures")


def _alt(caption: str) -> str:
    """A plain-text alternative for an image from its (Markdown) caption."""
    text = re.sub(r"\$([^$]*)\$", r"\1", caption)
    text = re.sub(r"[\\*_`\[\]{}]", "", text)
    return " ".join(text.split()).replace('"', "'")


def figure(
    name: str,
    draw: Callable[[str], Any],
    caption: Mapping[str, str] | str,
    *,
    width: str | None = None,
) -> None:
    """Draw, save and show a figure in each language.

    ``draw(lang)`` must return a :class:`matplotlib.figure.Figure` whose words (labels, titles,
    legends) are in the language ``lang`` (one of :data:`mdof.i18n.LANGUAGES`). Each one is saved as
    ``figures/<stem>/<name>.<lang>.svg`` (``stem`` = the source file's stem) reproducibly: fixed
    ``svg.hashsalt`` and ``svg.id``, no date in the metadata, text as paths (no fonts needed
    by the reader). The figure is closed afterwards.

    ``caption`` is one text per language, ``{"es": ..., "en": ...}`` (Markdown, inline math allowed) or one string for
    both languages. ``width`` is an optional CSS width for the image, e.g. ``"60%"``.

    On each language's page, the image appears with its caption under it.
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"figure name {name!r}: use letters, digits, '_' and '-' only")
    if isinstance(caption, str):
        captions = {lang: caption for lang in LANGUAGES}
    else:
        missing = [lang for lang in LANGUAGES if not caption.get(lang)]
        if missing:
            raise ValueError(f"figure {name!r}: caption missing for {', '.join(missing)}")
        captions = {lang: caption[lang] for lang in LANGUAGES}
    stem = _stem()
    if os.environ.get(ENV_STEM) and (stem, name) in _saved:  # within a build, names are unique
        raise ValueError(f"figure {name!r} is drawn twice in {stem}; give each figure its own name")
    _saved.add((stem, name))

    from matplotlib.figure import Figure

    from mdof.draw import save_svg

    folder = _figures_dir() / stem
    folder.mkdir(parents=True, exist_ok=True)
    for lang in LANGUAGES:
        fig = draw(lang)
        if not isinstance(fig, Figure):
            raise TypeError(
                f"figure {name!r}: draw({lang!r}) returned {type(fig).__name__}, "
                "expected a matplotlib Figure"
            )
        # One reproducible way to save: fixed hash salt and ids, no date (mdof.draw.save_svg).
        save_svg(fig, folder / f"{name}.{lang}.svg", svg_id=f"{stem}-{name}-{lang}")
        src = f"{FIGURE_PREFIX}{stem}/{name}.{lang}.svg"
        attrs = f'{{ width="{width}" }}' if width else ""
        _emit(
            f'<figure markdown="span">\n'
            f'![{_alt(captions[lang])}]({src}){attrs}\n'
            f'<figcaption markdown="span">{_clean(captions[lang])}</figcaption>\n'
            f"</figure>",
            lang,
        )


# --------------------------------------------------------------------------- formatting


def latex(expr: Any, **options: Any) -> str:
    """LaTeX of a SymPy expression (or anything ``sympy.latex`` accepts); a ``str`` is returned unchanged.

    ``options`` go to :func:`sympy.latex` (e.g. ``mat_delim="["``).
    """
    if isinstance(expr, str):
        return expr
    import sympy

    return sympy.latex(expr, **options)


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
