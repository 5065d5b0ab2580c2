"""Finding and reading the literate sources, and the source↔builder contract.

A literate source is ``<sources>/<stem>.py``, a Jupytext percent script; a file whose name starts
with ``_`` is a helper, not a source (:func:`find`). Reading one (:class:`Source`) checks its page
markers (``page="fbd/sistema_1"`` in a cell's metadata: that cell and the following ones go to
that page) and its language tags (``tags=["es"]`` on a Markdown cell) without running it; after
it has run (:mod:`mdof.report.execute`), :func:`convert` turns its cells and displayed Markdown
into one Markdown text per page and language.

The contract with the helpers the sources call is defined once, in :mod:`mdof.report.literate`
(environment variables, the figure placeholder), and imported here; the languages are those of
:mod:`mdof.i18n`.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from mdof.i18n import LANGUAGES
from mdof.report.literate import ENV_FIGURES, ENV_STEM, ENV_SVG_STORE, FIGURE_PREFIX
from mdof.report.messages import BuildError, rel

__all__ = ["ENV_FIGURES", "ENV_STEM", "ENV_SVG_STORE", "FIGURE_PREFIX", "LANGUAGES", "Source", "convert", "find",
           "rewrite_figures"]

PAGE_NAME = re.compile(r"[A-Za-z0-9_-]+(/[A-Za-z0-9_-]+)*")
CELL_MARKER = re.compile(r"^#\s*%%(?:\s|$)")
#: The first line of every generated page (names the source to edit).
GENERATED = "<!-- Generated from {name} by tools/build_report.py: edit the source, not this page. -->"


def find(sources: Path) -> list[Path]:
    """The literate sources of a folder, in name order (helpers ``_*.py`` left out)."""
    return sorted(p for p in sources.glob("*.py") if not p.name.startswith("_"))


def cell_lines(text: str, count: int) -> list[int | None]:
    """The line number where each of ``count`` cells starts in a percent script."""
    markers = [n for n, line in enumerate(text.splitlines(), 1) if CELL_MARKER.match(line)]
    if len(markers) == count:
        return markers
    if len(markers) == count - 1:  # content before the first marker forms a cell
        return [1, *markers]
    return [None] * count


def first_line(source: str) -> str:
    for line in source.splitlines():
        if line.strip():
            line = line.strip()
            return line if len(line) <= 70 else line[:67] + "..."
    return ""


class Source:
    """A literate source, read and checked (without running it)."""

    def __init__(self, path: Path):
        import jupytext

        self.path = path
        self.name = rel(path)
        self.stem = path.stem
        text = path.read_text(encoding="utf-8")
        try:
            self.nb = jupytext.reads(text, fmt="py:percent")
        except Exception as exc:  # noqa: BLE001 - any reader failure is the source's fault
            raise BuildError(f"{self.name}: cannot be read as a Jupytext percent script: {exc}") from None
        self.lines = cell_lines(text, len(self.nb.cells))
        self.pages: list[str] = []  # page of each cell
        self.langs: list[tuple[str, ...]] = []  # languages of each Markdown cell
        page = None
        for number, cell in enumerate(self.nb.cells, 1):
            meta = cell.metadata
            if "page" in meta:
                page = meta["page"]
                if not isinstance(page, str) or not PAGE_NAME.fullmatch(page):
                    raise self.error(
                        number,
                        f'page={json.dumps(page)} is not a page name like "fbd/sistema_1" '
                        "(letters, digits, '_', '-', folders separated by '/', no .md)",
                    )
            if page is None:
                raise self.error(number, 'comes before any page= marker; put page="..." on the first cell')
            self.pages.append(page)
            tags = [t for t in meta.get("tags", []) if isinstance(t, str)]
            langs = tuple(lang for lang in LANGUAGES if lang in tags)
            unknown = [t for t in tags if re.fullmatch(r"[a-z]{2}(-[A-Za-z]+)?", t) and t not in LANGUAGES]
            if unknown:
                raise self.error(number, f"has the language tag {unknown[0]!r}; the languages are {', '.join(LANGUAGES)}")
            if cell.cell_type == "code" and langs:
                raise self.error(number, "is a code cell with a language tag; use say(es=..., en=...) instead")
            self.langs.append(langs or LANGUAGES)

    def where(self, number: int) -> str:
        line = self.lines[number - 1]
        first = first_line(self.nb.cells[number - 1].source)
        at = f"line {line}" if line else "line ?"
        return f"cell {number} ({at}: {first})" if first else f"cell {number} ({at})"

    def error(self, number: int, message: str) -> BuildError:
        return BuildError(f"{self.name}: {self.where(number)} {message}")


def convert(source: Source, only: set[str] | None = None) -> dict[str, dict[str, str]]:
    """The Markdown of each page produced by an executed ``source``: ``{page: {lang: text}}``
    (``only``: of these pages alone, the live preview's first pages of a source still running)."""
    chunks: dict[str, dict[str, list[str]]] = {}
    for number, cell in enumerate(source.nb.cells, 1):
        if only is not None and source.pages[number - 1] not in only:
            continue
        page = chunks.setdefault(source.pages[number - 1], {lang: [] for lang in LANGUAGES})
        if cell.cell_type == "markdown":
            if cell.source.strip():
                for lang in source.langs[number - 1]:
                    page[lang].append(cell.source.strip("\n"))
        elif cell.cell_type == "code":
            for output in cell.get("outputs", []):
                if output.output_type != "display_data" or "text/markdown" not in output.get("data", {}):
                    continue
                lang = output.get("metadata", {}).get("lang")
                if lang is not None and lang not in LANGUAGES:
                    raise source.error(number, f"displayed Markdown for the unknown language {lang!r}")
                text = output.data["text/markdown"]
                if isinstance(text, list):
                    text = "".join(text)
                for target in [lang] if lang else LANGUAGES:
                    page[target].append(text.strip("\n"))
    pages: dict[str, dict[str, str]] = {}
    for name, texts in chunks.items():
        for lang in LANGUAGES:
            if not any(t.strip() for t in texts[lang]):
                raise BuildError(f"{source.name}: page {name!r} has no content in {lang!r}")
        pages[name] = {
            lang: GENERATED.format(name=source.path.name) + "\n\n"
            + "\n\n".join(texts[lang])
            + "\n"
            for lang in LANGUAGES
        }
    return pages


def rewrite_figures(text: str, page: str) -> str:
    """Replace the ``@figures/`` placeholder with the path to figures/ relative to ``page``."""
    return text.replace(FIGURE_PREFIX, "../" * page.count("/") + "figures/")


def figure_targets(text: str) -> list[str]:
    """The figures (``<stem>/<name>.<lang>.svg``) a generated page shows, before rewriting."""
    return re.findall(re.escape(FIGURE_PREFIX) + r"([^)\s\"']+)", text)
