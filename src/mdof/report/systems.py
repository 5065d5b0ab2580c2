"""The systems of the report, discovered from the model files, and what follows from them: the
chapters generated for a model file alone, the order of the systems and the navigation.

A system is a model file ``<sources>/systems/<stem>.yaml``. Its *chapter* is

* the literate source ``<sources>/<stem>.py`` when there is one (its own prose and cells; it
  *replaces* the generated chapter: the assigned systems and the chapter's examples are written
  that way), or
* a source generated from the model file alone (:func:`generated_source`): the pages
  ``fbd/<stem>``, ``lagrange/<stem>`` and ``results/<stem>``, told by the shared narration
  (:mod:`mdof.report.narration`) and :mod:`mdof.report.chapter`. The builder writes it into
  ``build/generated/<stem>.py`` and runs it like any source (same kernel, same cache).

Discovery (:func:`find_models`) names what it cannot take instead of skipping it: a file with
another YAML suffix (``.yml``), a stem that is not a system name (:data:`STEM`: it names pages
and files) and a stem the report itself uses (:func:`reserved_names`: its sections, its folders,
the pages of ``docs/`` and of the sources) stop the build with one line saying what to rename.
Before any source runs, every model file is read as its chapter will read it
(:func:`check_models`): a mistake in one is one line naming the file, the entry and the field.

The order of the systems, everywhere (navigation, comparison, results summary), is
:func:`order_key`: the assigned systems (``sistema_*``) first, then the chapter's examples
(``example_*``), then every other system alphabetically; numbers inside a name count as numbers
(``sistema_2`` before ``sistema_10``).

The navigation (:func:`navigation`) is built in every language from the catalogue ``chapter``
(``nav_*``: the fixed titles) and the systems' titles (the part of the model's ``title`` before
``:``, e.g. "Sistema 1", as a label with no character HTML reads: :func:`mdof.plain.label`); an
explicit ``nav:`` in the MkDocs configuration still wins.
"""
from __future__ import annotations

import json
import re
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mdof import i18n, plain
from mdof.i18n import LANGUAGES
from mdof.report.messages import BuildError, rel

#: Where each kind of page of a system goes, in the navigation's sections.
SECTIONS = ("fbd", "lagrange", "results", "examples")
#: The catalogue keys of each generated page's title and of the words under it (the chapter's
#: headings, :func:`mdof.report.chapter.heading`; a page still computed in the live preview,
#: :func:`mdof.report.first_pages.pending_page`).
HEADINGS = {"fbd": ("fbd_title", "fbd_intro"), "lagrange": ("lagrange_title", "lagrange_intro"),
            "results": ("results_title", None)}
#: The first page of a section (``fbd/index``) and of the site.
INDEX = "index"
#: The suffix of a model file; a file with another YAML suffix is named, not skipped.
SUFFIX = ".yaml"
#: A system's name, the stem of its model file: it names its pages (``fbd/<stem>``), its
#: downloads and its figures, so it is ASCII letters, digits, ``_`` and ``-`` (not first).
STEM = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")
GENERATED_HEADER = """\
# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---
"""


def words(key: str, lang: str, **values) -> str:
    return i18n.word("chapter", key, lang).format(**values)


def order_key(stem: str) -> tuple:
    """Assigned systems, chapter examples, the others; natural order of the names within each."""
    group = 0 if stem.startswith("sistema_") else 1 if stem.startswith("example_") else 2
    return (group, [int(p) if p.isdigit() else p.lower() for p in re.split(r"(\d+)", stem)])


def model_files(sources: Path, docs: Path | None = None, parsed: Any = None) -> list[Path]:
    """The model files of ``sources/systems/``, in the order of :func:`order_key`, checked by
    :func:`find_models` against the names the report uses (:func:`reserved_names`; ``parsed``
    as there)."""
    files = find_models(Path(sources) / "systems", reserved_names(sources, docs, parsed))
    return sorted(files, key=lambda p: order_key(p.stem))


def suggested_stem(stem: str) -> str:
    """A system name close to ``stem``: accents dropped, every other character an ``_``.

    >>> suggested_stem("Péndulo doble (v2)")
    'Pendulo_doble_v2'
    """
    ascii_ = unicodedata.normalize("NFKD", stem).encode("ascii", "ignore").decode()
    return re.sub(r"_+", "_", re.sub(r"[^A-Za-z0-9_-]", "_", ascii_)).strip("_-") or "my_system"


def find_models(folder: Path, reserved: dict[str, str] | None = None) -> list[Path]:
    """The model files ``*.yaml`` of ``folder`` (sorted by name); a :class:`BuildError` naming
    the file and what to do for a file with another YAML suffix, a stem that is not a system
    name (:data:`STEM`), two stems that differ only in case (one file on a case-blind disk), and
    a stem in ``reserved`` (``{name: what of the report uses it}``, compared in lower case)."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    found: dict[str, Path] = {}
    for path in sorted(folder.iterdir()):
        if not path.is_file() or not path.name.lower().endswith((".yaml", ".yml")):
            continue
        stem = path.name[:path.name.rfind(".")]
        if not path.name.endswith(SUFFIX):
            raise BuildError(f"{rel(path)}: a model file ends in {SUFFIX}: rename it {stem}{SUFFIX}")
        if not STEM.fullmatch(stem):
            raise BuildError(f"{rel(path)}: {stem!r} cannot name a system's pages (ASCII letters, digits, "
                             f"'_' and '-'): rename it {suggested_stem(stem)}{SUFFIX}")
        if (reserved or {}).get(stem.lower()):
            raise BuildError(f"{rel(path)}: {stem!r} is {reserved[stem.lower()]}: rename the model file "
                             f"(e.g. {stem}_system{SUFFIX})")
        if stem.lower() in found:
            raise BuildError(f"{rel(path)}: {stem!r} and {found[stem.lower()].stem!r} differ only in case "
                             "(one page on a case-blind disk): rename one")
        found[stem.lower()] = path
    return sorted(found.values())


def reserved_names(sources: Path | None = None, docs: Path | None = None, parsed: Any = None) -> dict[str, str]:
    """The names a system cannot take, each with what of the report uses it (lower case): the
    sections, the first pages, the builder's folders and print page, the top-level names of
    ``docs`` and the top-level pages and stems of the sources that are no system's chapter.
    ``parsed`` (:class:`mdof.report.cache.ParsedSources`) gives a source's pages from the
    cache; without it each source is read (:class:`mdof.report.sources.Source`)."""
    from mdof.report import downloads, site
    from mdof.report import sources as literate_sources
    from mdof.report.literate import FIGURE_PREFIX

    out = {name: f"a section of the report ({name}/)" for name in SECTIONS}
    out[INDEX] = f"the first page of each section ({SECTIONS[0]}/{INDEX})"
    out[downloads.FOLDER] = f"the report's folder of downloads ({downloads.FOLDER}/)"
    figures = FIGURE_PREFIX.strip("@/")
    out[figures] = f"the report's folder of figures ({figures}/)"
    out[site.PRINT_PAGE] = f"the report's print page ({site.PRINT_PAGE})"
    assets = site.MATHJAX_DEST.split("/")[0]
    out[assets] = f"the report's folder of assets ({assets}/)"
    if docs is not None and Path(docs).is_dir():
        for path in sorted(Path(docs).iterdir()):
            out.setdefault(path.name.split(".")[0], f"a page or folder of {rel(docs)} ({rel(path)})")
    if sources is not None and Path(sources).is_dir():
        for path in literate_sources.find(Path(sources)):
            pages = source_pages(path, parsed)
            if not any(page == f"{kind}/{path.stem}" for page in pages for kind in SECTIONS):
                out.setdefault(path.stem, f"the stem of {rel(path)}, which is no system's chapter")
            for page in pages:
                out.setdefault(page.split("/")[0], f"a page of {rel(path)} ({page})")
    return {name.lower(): what for name, what in out.items()}


@dataclass
class System:
    """One system: its model file, its chapter's source (``None``: generated) and its pages."""
    stem: str
    model: Path
    source: Path | None
    pages: list[str] = field(default_factory=list)
    _titles: dict[str, str] | None = field(default=None, repr=False)
    _parsed: Any = field(default=None, repr=False, compare=False)  # the cache of what discovery read

    @property
    def titles(self) -> dict[str, str]:
        """The model's title in each language (:func:`titles_of`), read from the model file when
        first asked (a build that finds nothing changed reads no model file), or from the
        cache discovery was given (:class:`mdof.report.cache.ParsedSources`: the model reader
        is not imported)."""
        if self._titles is None:
            self._titles = self._parsed.titles(self.model) if self._parsed is not None else titles_of(self.model)
        return self._titles

    @property
    def generated(self) -> bool:
        return self.source is None

    def nav_title(self, lang: str) -> str:
        """The short title (before ``:``), as a label no template reads as HTML (:func:`mdof.plain.label`)."""
        return plain.label(self.titles.get(lang, self.stem).split(":")[0].strip() or self.stem)

    def page(self, kind: str) -> str | None:
        """The page of ``kind`` (fbd, lagrange, results); a chapter example's single page otherwise."""
        for prefix in (f"{kind}/", "examples/"):
            found = [p for p in self.pages if p.startswith(prefix)]
            if found:
                return found[0]
        return self.pages[0] if self.pages else None


def read_models_ahead(sources: Path | None = None) -> None:
    """Import what :func:`titles_of` and :func:`read_model` read a model file with (the
    engine's model reader, and with it SymPy; the reader of its ``analysis:``, and NumPy), and
    read one model file of ``sources`` once, for a long-lived builder (``make serve``) ahead of
    its first edit of a model file: a build that found every file in the cache of parsed sources
    imported none of it, and the first edited model file then waited for these imports (0.4 s
    for the title's alone, between the sources' run and the site engine's) and for the reader's
    first read (its expressions' parser and SymPy's caches: 0.1-0.4 s before any source ran)."""
    import mdof.analysis  # noqa: F401 - imported for its cost (mdof.reader, mdof.model, SymPy, NumPy)

    global _read_ahead
    if sources is None or _read_ahead:
        return
    first = min((Path(sources) / "systems").glob(f"*{SUFFIX}"), default=None)
    if first is not None:
        _read_ahead = True
        try:
            read_model(first)
        except Exception:  # noqa: BLE001 - only a warm-up: the next build says what is wrong with it
            pass


_read_ahead = False


def read_model(model: Path) -> bool:
    """Read the model file ``model`` as its chapter will, without deriving: the model (the
    engine's reader, :func:`mdof.reader.load_model`) and its ``analysis:`` section
    (:func:`mdof.analysis.load_analysis`). ``True``, or the :class:`~mdof.model.ModelError` of
    the first mistake, naming the entry and the field."""
    from mdof.analysis import load_analysis
    from mdof.reader import load_model

    load_analysis(model, load_model(model))
    return True


def check_models(systems: list[System], parsed: Any = None) -> None:
    """Read every system's model file (:func:`read_model`) before any source runs. A file
    with a mistake stops the build with one line for it (the file, the entry, the field and
    what is wrong), one line per such file, and no kernel started: otherwise each source that
    reads the file (its chapter, the comparison, the results summary) would fail on it in turn,
    each saying the same, after every other source had run. ``parsed``
    (:class:`mdof.report.cache.ParsedSources`) keeps what passed under the file's bytes, so
    a build reads again only the model files that changed."""
    from mdof.errors import ModelError  # not mdof.model: SymPy only for a file to read

    problems = []
    for system in systems:
        try:
            if parsed is not None:
                parsed.checked(system.model)
            else:
                read_model(system.model)
        except ModelError as exc:
            problems.append(str(ModelError(exc.message, file=rel(system.model), entry=exc.entry, field=exc.field)))
    if problems:
        raise BuildError("\n".join(problems))


def titles_of(model: Path) -> dict[str, str]:
    """The model's ``title`` in each language, read from the file's raw mapping (no derivation)."""
    from mdof.model import ModelError
    from mdof.reader import load_data

    try:
        data = load_data(model)
    except ModelError:  # the builder's reading of the model files says it (check_models)
        data = None
    title = data.get("title") if isinstance(data, dict) else None
    if isinstance(title, str):
        return {lang: title for lang in LANGUAGES}
    if isinstance(title, dict):
        return {lang: str(title.get(lang) or next(iter(title.values()), model.stem)) for lang in LANGUAGES}
    return {lang: model.stem for lang in LANGUAGES}


def source_pages(path: Path, parsed: Any = None) -> list[str]:
    """The page of each cell of the literate source ``path``: from ``parsed`` (the cache of
    parsed sources, :class:`mdof.report.cache.ParsedSources`) when given, else read now."""
    if parsed is not None:
        return parsed.pages(path)
    from mdof.report.sources import Source

    return Source(path).pages


def discover(sources: Path, docs: Path | None = None, parsed: Any = None) -> list[System]:
    """Every system of ``sources`` (ordered), with the pages its chapter produces; a
    :class:`BuildError` for a model file it cannot take (:func:`model_files`). ``parsed``: the
    cache of parsed sources (:func:`source_pages`)."""
    sources = Path(sources)
    out = []
    for model in model_files(sources, docs, parsed):
        own = sources / f"{model.stem}.py"
        system = System(model.stem, model, own if own.is_file() else None, _parsed=parsed)
        if system.source is not None:
            system.pages = list(dict.fromkeys(source_pages(own, parsed)))
        else:
            system.pages = [f"{kind}/{model.stem}" for kind in ("fbd", "lagrange", "results")]
        out.append(system)
    return out


def plan_text(systems: list[System]) -> str:
    """What the sources that list every system depend on besides the model files' bytes."""
    return "\n".join(f"{s.stem} {'generated' if s.generated else 'own'} {' '.join(s.pages)}" for s in systems)


# --------------------------------------------------------------------------- generated chapters


#: A stem the generated source may name: one part of a page name (``mdof.report.sources.PAGE_NAME``),
#: so that it is never more than a word in the cell markers and the code.


def generated_source(system: System) -> str:
    """The literate source of a chapter generated from a model file alone.

    A short script that calls the shared narration: a starting point to copy to
    ``derivations/<stem>.py`` and write prose into. No word of the model file is written into
    it (its title, description, names and meanings could hold a cell marker, ``!cmd`` or code):
    the cells read the model file when they run, and the pages' titles are said by
    :func:`mdof.report.chapter.heading` from the file, as text. Only the file's stem appears,
    checked to be a page name (:data:`STEM`, as at discovery), as a JSON string in the code.
    """
    from mdof.report.messages import BuildError, rel

    stem = system.stem
    if not STEM.fullmatch(stem):  # discovery refuses such a file; this holds for a System made by hand
        raise BuildError(f"{rel(system.model)}: {stem!r} cannot name a system's pages (ASCII letters, digits, "
                         f"'_' and '-'): rename it {suggested_stem(stem)}{SUFFIX}")
    name = json.dumps(stem)
    cells = [GENERATED_HEADER.rstrip("\n")]
    cells.append(
        f'# %% page="fbd/{stem}"\n'
        "import mdof\n"
        "from mdof.report import chapter as C\n"
        "from mdof.report import narration as R\n"
        "\n"
        f"model = C.model_path({name})  # systems/{stem}.yaml, or {stem}.yaml beside this notebook\n"
        "d = mdof.derive(model)\n"
        'C.heading(d, "fbd")\n'
        "R.model_section(d)")
    for lang in LANGUAGES:
        cells.append(f'# %% [markdown] tags=["{lang}"]\n' + _markdown(words("fbd_heading", lang)))
    cells.append("# %%\nR.fbd_section(d)")
    cells.append(f'# %% page="lagrange/{stem}"\nC.heading(d, "lagrange")\nR.lagrange_section(d)\nR.agreement_section(d)')
    cells.append(f'# %% page="results/{stem}"\nC.heading(d, "results")\nC.results_section(d, model)')
    return "\n\n".join(cells) + "\n"


def _markdown(lines: str) -> str:
    """Catalogue words (never a model file's) as the lines of a Markdown cell."""
    return "\n".join(f"# {line}".rstrip() for line in lines.splitlines())


def write_generated(systems: list[System], folder: Path) -> list[Path]:
    """Write the generated chapters' sources into ``folder`` (only when their bytes change, so
    that file times stay put); remove the ones whose model file is gone."""
    folder.mkdir(parents=True, exist_ok=True)
    wanted = {}
    for system in systems:
        if system.generated:
            wanted[folder / f"{system.stem}.py"] = generated_source(system)
    for old in folder.glob("*.py"):
        if old not in wanted:
            old.unlink()
    for path, text in wanted.items():
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")
    return sorted(wanted)


# --------------------------------------------------------------------------- the navigation


def navigation(systems: list[System], pages: set[str]) -> dict[str, list]:
    """The navigation in every language: ``{lang: nav}``, only with the ``pages`` that exist."""
    navs = {}
    for lang in LANGUAGES:
        def entry(key: str, page: str):
            return {words(key, lang): f"{page}.md"} if page in pages else None

        def section(key: str, kind: str, first: tuple[str, str] | None = None):
            items = [e for e in [entry(*first) if first else None] if e]
            for s in systems:
                for page in s.pages:
                    if page.startswith(f"{kind}/") and page in pages:
                        items.append({s.nav_title(lang): f"{page}.md"})
            return {words(key, lang): items} if items else None

        nav = [
            entry("nav_intro", INDEX),
            section("nav_fbd", "fbd", ("nav_procedure", f"fbd/{INDEX}")),
            section("nav_lagrange", "lagrange", ("nav_procedure", f"lagrange/{INDEX}")),
            entry("nav_comparison", "comparison"),
            section("nav_results", "results", ("nav_summary", f"results/{INDEX}")),
            section("nav_examples", "examples"),
            entry("nav_about", "about"),  # how the report was made: last, apart from the physics
            entry("nav_checks", "about/checks"),  # the agreement checks of every system, for a grader
        ]
        navs[lang] = [item for item in nav if item]
    return navs


#: The first part of the page names of the annex (the chapter's examples, how the report was
#: made and its checks): a top-level entry of the navigation whose pages are there is lettered
#: (A, B …), every other one numbered (1, 2 …), each in the order of the navigation.
APPENDICES = ("examples", "about")
_LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"


def chapters(nav: list | None) -> dict[str, str]:
    """``{page: chapter label}`` of a navigation (the loaded configuration's ``nav``, the same
    pages in every language): each top-level entry is a chapter, numbered in order ("1", "2" …)
    or, in the annex (:data:`APPENDICES`), lettered ("A", "B" …); a page is in the chapter of the
    entry it is listed under. The numbers the report writes in its titles (2.b.1, A.1) and the
    numbers of its equations and figures (2.3, A.5: :func:`mdof.report.numbering.document`)
    are these."""
    out: dict[str, str] = {}
    numbered = lettered = 0

    def pages(value) -> list[str]:
        if isinstance(value, dict):
            return [p for v in value.values() for p in pages(v)]
        if isinstance(value, list):
            return [p for v in value for p in pages(v)]
        return [value[:-3]] if isinstance(value, str) and value.endswith(".md") else []

    for item in nav or []:
        listed = pages(item)
        if not listed:
            continue
        if all(p.split("/")[0] in APPENDICES for p in listed):
            label = _LETTERS[lettered % len(_LETTERS)] * (1 + lettered // len(_LETTERS))
            lettered += 1
        else:
            numbered += 1
            label = str(numbered)
        for page in listed:
            out.setdefault(page, label)
    return out


def fixed_translations() -> dict[str, dict[str, str]]:
    """``{lang: {default-language title: title}}`` of the fixed titles, for an explicit ``nav:``."""
    keys = [k for k in i18n.catalogue("chapter", i18n.DEFAULT) if k.startswith("nav_")]
    return {lang: {words(k, i18n.DEFAULT): words(k, lang) for k in keys} for lang in LANGUAGES}
