"""The site: staging ``build/docs``, the print page, the site engine's build, and the swap of ``site/``.

``build/docs`` is made fresh on every build from the handwritten pages (``docs/``, one file per
language, ``page.<lang>.md``), the report's assets, the pages the sources produced, their
figures and MathJax (vendored in ``docs/assets``, served from the site itself, so that it works offline). Every page must
exist in every language of :mod:`mdof.i18n`.

The configuration (``mkdocs.yml``) is read by the site engine (:mod:`mdof.report.engine`:
MkDocs, or its fork ProperDocs; :func:`load_config`, ``INHERIT:`` included; :func:`config_files`
names the files it reads): the navigation it validated gives the order of the print page
(:func:`print_page`, the whole report on one page per language, for ``make pdf``), the i18n
plugin's languages give the titles. ``mkdocs.yml`` takes its languages from
:mod:`mdof.report.hooks`, which also holds the post-build fixes. The site is built into a
temporary folder and swapped for ``site/`` in one rename (:func:`swap`), so a failure leaves the
previous site in place.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import html
import functools
import os
import re
import shutil
from pathlib import Path
from typing import Any

from mdof.i18n import LANGUAGES
from mdof.report import cache, numbering
from mdof.report.messages import BuildError, rel, say
from mdof.report.sources import figure_targets, rewrite_figures

SOURCE_DATE_EPOCH = "946684800"  # 2000-01-01T00:00:00Z: the "build date" mkdocs writes
#: MathJax 4, vendored in docs/assets (its SOURCE.txt says which files, from where, their sums).
MATHJAX_DEST = "assets/javascripts/mathjax"
PRINT_PAGE = "print"
_LINK = re.compile(r"(!?)\[([^\]\n]*)\]\(([^)\s]+)\)")


# --------------------------------------------------------------------------- assembling build/docs


def copy_tree(src: Path, dst: Path) -> None:
    shutil.copytree(src, dst, dirs_exist_ok=True, ignore=shutil.ignore_patterns("__pycache__", ".*"))


def page_files(docs: Path) -> dict[str, set[str]]:
    """Markdown pages under ``docs`` as ``{page name: {languages}}`` (no suffix = all languages)."""
    pages: dict[str, set[str]] = {}
    for path in docs.rglob("*.md"):
        name = path.relative_to(docs).with_suffix("").as_posix()
        lang = Path(name).suffix.lstrip(".")
        if lang in LANGUAGES:
            pages.setdefault(name[: -len(lang) - 1], set()).add(lang)
        else:
            pages.setdefault(name, set()).update(LANGUAGES)
    return pages


def stage_docs(docs: Path, assets: Path, staged: Path) -> dict[str, str]:
    """A fresh ``staged`` from ``docs`` and the report's ``assets``; ``{page: "docs"}`` of its pages."""
    shutil.rmtree(staged, ignore_errors=True)
    copy_tree(docs, staged)
    copy_tree(assets, staged / "assets")  # the report's css/js, whatever --docs is
    return {name: "docs" for name in page_files(staged)}


def document_numbers(generated: dict[str, dict[str, str]], config: Any, origin: dict[str, str] | None = None
                     ) -> dict[str, dict[str, dict]]:
    """``{lang: {page: numbers}}``: the equation and figure labels of the pages the sources
    produced (``{page: {lang: text}}``), numbered by chapter through the document, in the order
    and with the chapters of the loaded configuration's navigation (:func:`nav_pages`,
    :func:`mdof.report.systems.chapters`; :func:`mdof.report.numbering.document`)."""
    from mdof.report.systems import chapters

    order, labels = nav_pages(config), chapters(config["nav"])
    out = {}
    for lang in LANGUAGES:
        texts = {name: pages[lang] for name, pages in generated.items()}
        try:
            out[lang] = numbering.document(order, labels, texts)
        except numbering.LabelError as exc:
            raise BuildError(f"{(origin or {}).get(exc.page, 'the sources')}: page {exc.page!r} ({lang}): {exc}") from None
    return out


def write_generated(staged: Path, generated: dict[str, dict[str, str]], origin: dict[str, str],
                    figures: set[str], numbers: dict[str, dict[str, dict]] | None = None) -> None:
    """Write the pages the sources produced (``{page: {lang: text}}``) into ``staged``.

    ``origin`` names the source of each page (for messages); ``figures`` are the figures the
    sources drew (``<stem>/<name>.<lang>.svg``): a page showing another one is an error, and so
    is a figure no sentence of its page cites (:func:`mdof.report.numbering.uncited`). Equation
    and figure labels get their numbers here: the document's (``numbers``,
    :func:`document_numbers`), or each page's alone when not given.
    """
    for name, texts in generated.items():
        for lang in LANGUAGES:
            for target in figure_targets(texts[lang]):
                if target not in figures:
                    raise BuildError(f"{origin[name]}: page {name!r} ({lang}) shows the figure {target}, which no source drew")
            missing = numbering.uncited(texts[lang])
            if missing:
                raise BuildError(f"{origin[name]}: page {name!r} ({lang}): no sentence cites the figure {missing[0]!r} "
                                 f"(write @fig:{missing[0]} where the text speaks of it)")
            try:
                found = numbers[lang].get(name) if numbers is not None else None
                text = numbering.resolve(texts[lang], lang, found)
            except numbering.LabelError as exc:
                raise BuildError(f"{origin[name]}: page {name!r} ({lang}): {exc}") from None
            out = staged / f"{name}.{lang}.md"
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(rewrite_figures(text, name), encoding="utf-8")


def check_languages(staged: Path, docs: Path) -> None:
    """Every page of ``staged`` in every language."""
    for name, langs in sorted(page_files(staged).items()):
        if set(langs) != set(LANGUAGES):
            missing = ", ".join(sorted(set(LANGUAGES) - set(langs)))
            raise BuildError(f"{rel(docs)}: page {name!r} has no {missing} version ({name}.{missing}.md)")


def stage_figures(entries: list[Path], staged: Path) -> None:
    """The figures the cache ``entries`` hold, copied into ``staged/figures`` for the site engine."""
    for entry in entries:
        produced = cache.figures(entry) / entry.name
        if produced.is_dir():
            copy_tree(produced, staged / "figures" / entry.name)


def update_figures(figures_dir: Path, entries: list[Path]) -> None:
    """``figures/<stem>/`` as the cache ``entries`` hold them (a folder changes only when its
    figures did; a source that is gone loses its folder). Done once the site is in place, so
    that a failed build leaves ``figures/`` as it was, with ``site/``."""
    figures_dir.mkdir(parents=True, exist_ok=True)
    stems = {entry.name for entry in entries}
    for old in figures_dir.iterdir():
        if old.is_dir() and old.name not in stems:
            shutil.rmtree(old)  # a source that is gone
    for entry in entries:
        produced = cache.figures(entry) / entry.name
        target = figures_dir / entry.name
        if produced.is_dir():
            if not target.is_dir() or cache.hash_tree(produced).digest() != cache.hash_tree(target).digest():
                shutil.rmtree(target, ignore_errors=True)
                shutil.copytree(produced, target)
        else:
            shutil.rmtree(target, ignore_errors=True)


# --------------------------------------------------------------------------- the print page


def nav_pages(config: Any) -> list[str]:
    """The pages of the loaded configuration's ``nav``, in order, without the ``.md``."""
    out: list[str] = []

    def walk(items):
        for item in items:
            value = next(iter(item.values())) if isinstance(item, dict) else item
            if isinstance(value, list):
                walk(value)
            elif isinstance(value, str) and value.endswith(".md"):
                out.append(value[:-3])

    walk(config["nav"] or [])
    return out


def site_names(config: Any) -> dict[str, str]:
    """The site's title in each language: the i18n plugin's per-language ``site_name``, else the site's."""
    names = {lang: config["site_name"] for lang in LANGUAGES}
    plugin = config["plugins"].get("i18n")
    for language in plugin.config.languages if plugin is not None else []:
        if language.site_name and language.locale in LANGUAGES:
            names[language.locale] = language.site_name
    return names


def write_print_pages(staged: Path, config: Any) -> None:
    """The whole report on one page per language, for `make pdf` (not in the navigation)."""
    from mdof.report.systems import chapters

    if nav_pages(config):
        titles = site_names(config)
        labels = chapters(config["nav"])
        report = (config["extra"] or {}).get("report") or {}  # the cover: mkdocs.yml, extra.report
        where = Path(config["config_file_path"]).name if config.get("config_file_path") else "mkdocs.yml"
        for lang in LANGUAGES:
            cover = cover_lines(report, lang, where)
            outline = print_outline(language_nav(config, lang), labels, lang)
            (staged / f"{PRINT_PAGE}.{lang}.md").write_text(
                print_page(staged, outline, lang, titles.get(lang, ""), cover), encoding="utf-8")


def language_nav(config: Any, lang: str) -> list:
    """The navigation of ``lang``: the i18n plugin's for that language, else the site's with its
    titles translated (``nav_translations``: an explicit ``nav:``)."""
    plugin = config["plugins"].get("i18n")
    for language in (plugin.config.languages if plugin is not None else []):
        if language.locale == lang and language.nav:
            return language.nav
        if language.locale == lang and language.nav_translations:
            words = dict(language.nav_translations)

            def translate(items):
                return [{words.get(k, k): translate(v) if isinstance(v, list) else v for k, v in item.items()}
                        if isinstance(item, dict) else item for item in items]
            return translate(config["nav"] or [])
    return config["nav"] or []


def print_outline(nav: list, labels: dict[str, str], lang: str) -> list[tuple[str, str, int]]:
    """The parts of the print page in the navigation's order, each ``(kind, value, depth)``: a
    ``"page"`` (its name) or a ``"heading"`` (its Markdown) at a depth of the outline. A section
    whose first page is its index (``fbd/index``) is that page, its other pages one level down
    (2.b.1 under 2); a section without one (the chapter's examples) gets a heading of its own,
    with its chapter's number or letter (``labels``: :func:`mdof.report.systems.chapters`), over
    its pages."""
    from mdof import i18n, plain

    out: list[tuple[str, str, int]] = []

    def walk(items, depth: int) -> None:
        for item in items:
            title, value = next(iter(item.items())) if isinstance(item, dict) else (None, item)
            if isinstance(value, list):
                first = value[0] if value else None
                first = next(iter(first.values())) if isinstance(first, dict) else first
                if isinstance(first, str) and first.endswith("/index.md"):
                    out.append(("page", first[:-3], depth))
                    walk(value[1:], depth + 1)
                    continue
                pages = nav_pages({"nav": value})
                label = labels.get(pages[0]) if pages else None
                if title:
                    key = "print_appendix" if label and not label.isdigit() else "print_chapter" if label else None
                    words = plain.markdown(str(title))
                    out.append(("heading", i18n.word("chapter", key, lang).format(label=label, title=words)
                                if key else words, depth))
                walk(value, depth + 1)
            elif isinstance(value, str) and value.endswith(".md"):
                out.append(("page", value[:-3], depth))

    walk(nav or [], 0)
    return out


#: A title the report numbers by hand: "2.b.1 Sistema 1 …", "1. Introducción", "A.1 Ejemplos …"
#: (a dot at least: "A mass …" is no number).
_TITLE_NUMBER = re.compile(r"^((?:[0-9]+|[A-Z])(?:\.[0-9a-z]+)+|[0-9]+(?=\.)|[A-Z](?=\.))\.?\s")


def anchor(page: str) -> str:
    """The id of a page's title on the print page (what a link to the page points to there)."""
    return "p-" + re.sub(r"[^A-Za-z0-9_-]", "-", page)


#: The cover's fields (``extra.report`` of ``mkdocs.yml``), in the order they are printed.
COVER_FIELDS = ("course", "author", "professor", "date")


def cover_lines(report: dict, lang: str, where: str = "mkdocs.yml") -> dict[str, str]:
    """The cover's lines in ``lang`` from ``extra.report``: a field is one text for every language
    or one per language; a field left out, empty or without a text in ``lang`` is left off the
    cover (never a placeholder). The professor's name is introduced by the catalogue's word; the
    date, written ``2025-06-13``, is printed as a date of ``lang`` (``13 de junio de 2025``): what
    is written, never the build's clock, so that two builds give the same bytes."""
    import datetime

    from mdof import i18n

    unknown = sorted(set(report) - set(COVER_FIELDS))
    if unknown:
        raise BuildError(f"{where}: extra.report.{unknown[0]}: not a field of the cover "
                         f"(the cover takes {', '.join(COVER_FIELDS)})")
    lines: dict[str, str] = {}
    for key in COVER_FIELDS:
        value = report.get(key)
        if isinstance(value, dict):
            value = value.get(lang)
        if value is None or (isinstance(value, str) and not value.strip()):
            continue
        if key == "date":
            if isinstance(value, datetime.datetime):
                value = value.date()
            if not isinstance(value, datetime.date):
                try:
                    value = datetime.date.fromisoformat(str(value).strip())
                except ValueError:
                    raise BuildError(f"{where}: extra.report.date: {str(value)!r} is not a date "
                                     f"(write it as year-month-day: 2025-06-13)") from None
            months = i18n.word("chapter", "cover_months", lang).split()
            lines[key] = i18n.word("chapter", "cover_date", lang).format(
                day=value.day, month=months[value.month - 1], year=value.year)
        elif key == "professor":
            lines[key] = i18n.word("chapter", "cover_professor", lang).format(name=str(value).strip())
        else:
            lines[key] = str(value).strip()
    return lines


def print_page(staged: Path, outline: list, lang: str, title: str, cover: dict | None = None) -> str:
    """The whole report in one Markdown page, in the order of the navigation, for printing.

    ``outline`` (:func:`print_outline`; or page names, all at the first level) gives the pages
    and the headings of the sections without a page, with their depth: a page's headings move
    down by its depth plus one, so that the document's title is the only level-1 heading and the
    table of contents is the navigation's outline (1 a–c, 2 a–b, 2.b.1 …, the annex). Each page
    starts on a new sheet; images are re-pointed from the page's folder to the root. A link to
    another page becomes a reference to its section on paper: its text, then the section's
    number and its page (``sección 2.b.1, p. 12``: the page number is written by ``make pdf``
    into the ``print-ref-page`` span, from where the PDF puts the section's title); a link to a
    page outside the report, or to an anchor alone, becomes its text.
    """
    from mdof import i18n

    outline = [(("page", item, 0) if isinstance(item, str) else item) for item in outline]
    names = [value for kind, value, _ in outline if kind == "page" and (staged / f"{value}.{lang}.md").is_file()]
    numbers = {}
    for name in names:
        heading = re.search(r"(?m)^# (.+)$", (staged / f"{name}.{lang}.md").read_text(encoding="utf-8"))
        number = _TITLE_NUMBER.match(heading.group(1)) if heading else None
        numbers[name] = number.group(1) if number else None
    section = i18n.word("chapter", "print_section_ref", lang)
    lines = "".join(f'<p class="cover-{key}">{html.escape(value)}</p>\n' for key, value in (cover or {}).items() if value)
    contents = html.escape(i18n.word("chapter", "print_contents", lang))
    parts = ["---\nsearch:\n  exclude: true\n---\n", f'<div class="cover" markdown>\n\n# {title}\n\n{lines}\n</div>\n',
             f'<div class="print-toc" markdown>\n\n<p class="print-toc-title">{contents}</p>\n\n[TOC]\n\n</div>\n']
    pending = []  # a section's heading, printed on the sheet of its first page
    for kind, name, depth in outline:
        if kind == "heading":
            pending.append(f'{"#" * min(6, depth + 2)} {name}\n\n')
            continue
        if name not in names:
            continue
        folder = Path(name).parent

        def repoint(match: re.Match) -> str:
            bang, text, target = match.groups()
            if bang:
                if "://" in target:
                    return match.group(0)
                return f"![{text}]({os.path.normpath(folder / target).replace(os.sep, '/')})"
            if "://" in target or target.startswith("mailto:"):
                return match.group(0)
            path = target.split("#")[0]
            page = os.path.normpath(folder / path).replace(os.sep, "/")[:-3] if path.endswith(".md") else None
            if page not in numbers:
                return text  # an anchor of the page, or a file: the reader has the text
            if page == name and numbers[page]:
                # "this page", on paper: the section it is, and its page
                return (f'[{section.format(number=numbers[page])}](#{anchor(page)})<span class="print-ref print-ref-bare"> ('
                        f'<span class="print-ref-page" data-target="{anchor(page)}" data-sep=""></span>)</span>')
            if numbers[page]:
                return (f'[{text}](#{anchor(page)})<span class="print-ref"> ({section.format(number=numbers[page])}'
                        f'<span class="print-ref-page" data-target="{anchor(page)}" data-sep=", "></span>)</span>')
            # No number to name it by: only its page, once make pdf knows it.
            return (f'[{text}](#{anchor(page)})<span class="print-ref print-ref-bare"> ('
                    f'<span class="print-ref-page" data-target="{anchor(page)}" data-sep=""></span>)</span>')

        body = _LINK.sub(repoint, (staged / f"{name}.{lang}.md").read_text(encoding="utf-8"))
        # The title gets the id the references point to.
        body = re.sub(r"(?m)^# (.+?)[ \t]*$", lambda m: f"# {m.group(1)} {{#{anchor(name)}}}", body, count=1)
        # Down by the depth in the outline: the document's title is the only level-1 heading.
        body = re.sub(r"^(#{1,6}) ", lambda m: "#" * min(6, len(m.group(1)) + depth + 1) + " ", body, flags=re.M)
        parts.append(f'<div class="print-page" markdown>\n\n{"".join(pending)}{body}\n\n</div>\n')
        pending = []
    return "\n".join(parts)


# --------------------------------------------------------------------------- the site engine and site/


def load_config(config: Path, docs: Path, site: Path, strict: bool, navs: dict[str, list] | None = None,
                engine: Any = None) -> Any:
    """The configuration, loaded and validated by the site ``engine`` (:mod:`mdof.report.engine`,
    default :func:`~mdof.report.engine.current`), with ``docs_dir`` and ``site_dir`` replaced; a
    :class:`BuildError` when it is invalid (or, strict, has warnings).

    ``navs`` is the navigation in each language (:func:`mdof.report.systems.navigation`): when
    the configuration has no ``nav:`` of its own it becomes the site's (the default language's)
    and each language's ``nav`` in the i18n plugin. An explicit ``nav:`` is kept, in the default
    language, and its fixed titles are translated from the catalogue ``chapter``."""
    from mdof.report import engine as engines

    engine = engine or engines.current()
    with engine.log() as warnings:
        try:
            cfg = engine.load_config(str(config), docs_dir=str(docs), site_dir=str(site), strict=strict)
        except engine.error as exc:
            raise BuildError(f"{engine.name}: the configuration {rel(config)} is invalid: {exc.format_message()}") from None
    if strict and warnings:  # configuration warnings count in strict mode too
        raise BuildError(f"{engine.name}: {len(warnings)} warning(s) in the configuration {rel(config)} (strict)")
    set_navigation(cfg, navs)
    return cfg


def set_navigation(cfg: Any, navs: dict[str, list] | None) -> None:
    """The navigation of every language into a loaded configuration (see :func:`load_config`)."""
    from mdof import i18n
    from mdof.report.systems import fixed_translations

    plugin = cfg["plugins"].get("i18n")
    languages = list(plugin.config.languages) if plugin is not None else []
    if cfg["nav"] is None and navs:
        cfg["nav"] = navs[i18n.DEFAULT]
        for language in languages:
            if language.locale in navs:
                language["nav"] = navs[language.locale]
    elif cfg["nav"] is not None:
        translations = fixed_translations()
        for language in languages:
            if language.locale in translations and language.locale != i18n.DEFAULT:
                language["nav_translations"] = {**translations[language.locale], **(language.nav_translations or {})}


def effective_navs(cfg: Any) -> dict[str, Any]:
    """The navigation each language gets (for the build's digest and the tests)."""
    plugin = cfg["plugins"].get("i18n")
    out: dict[str, Any] = {"": cfg["nav"]}
    for language in (plugin.config.languages if plugin is not None else []):
        out[language.locale] = {"nav": language.nav, "nav_translations": language.nav_translations}
    return out


def config_digest(config: Path, engine: Any = None) -> str:
    """A digest of the configuration as the site engine reads it (``INHERIT:`` resolved, tags
    evaluated)."""
    from mdof.report import engine as engines

    with open(config, "rb") as fd:
        data = (engine or engines.current()).yaml_load(fd)
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=repr).encode()).hexdigest()


_INHERIT = re.compile(r"^INHERIT:\s*['\"]?([^'\"#\n]+?)['\"]?\s*(?:#.*)?$", re.M)


def config_files(config: Path) -> list[Path] | None:
    """The files the configuration is read from: ``config`` and those it inherits
    (``INHERIT:``, relative to the file that names it), without loading it; ``None`` when what
    it reads cannot be told from its files (an ``!ENV`` tag takes the environment's values):
    such a configuration is loaded at every build."""
    files: list[Path] = []
    path = Path(config).resolve()
    while path not in files:
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            return None
        if "!ENV" in text:
            return None
        files.append(path)
        parent = _INHERIT.search(text)
        if not parent:
            return files
        path = (path.parent / parent.group(1).strip()).resolve()
    return None  # a cycle: the engine says what is wrong


def run_engine(cfg: Any, engine: Any = None) -> None:
    """The site engine's build of a loaded configuration, in this process; a :class:`BuildError`
    on failure (in strict mode a warning is a failure: the engine aborts)."""
    from mdof.report import engine as engines

    engine = engine or engines.current()
    os.environ["SOURCE_DATE_EPOCH"] = SOURCE_DATE_EPOCH
    with engine.log():
        try:
            engine.build(cfg)
        except engine.error as exc:
            raise BuildError(f"{engine.name} build failed: {exc.format_message()}") from None
        except BuildError:
            raise
        except Exception as exc:  # noqa: BLE001 - plugins raise anything
            raise BuildError(f"{engine.name} build failed: {type(exc).__name__}: {exc}") from None


def swap(new: Path, target: Path, discard: Any = None) -> None:
    """Put the folder ``new`` in place of ``target``: one atomic exchange where the OS allows it.
    The previous ``target`` is removed by ``discard(path)`` (default: at once, ``shutil.rmtree``;
    the live preview's builder removes it in the background, :func:`discard_later`)."""
    if discard is None:  # the new site is in place: a file of the old one that resists is no failure
        discard = functools.partial(shutil.rmtree, ignore_errors=True)
    if not target.exists():
        new.rename(target)
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
        AT_FDCWD, RENAME_EXCHANGE = -100, 2
        if renameat2(AT_FDCWD, os.fsencode(new), AT_FDCWD, os.fsencode(target), RENAME_EXCHANGE) != 0:
            raise OSError(ctypes.get_errno(), "renameat2")
        discard(new)  # now holds the previous site
        return
    except (OSError, AttributeError):
        pass
    old = new.with_name(f"{new.name}.old")
    target.rename(old)
    new.rename(target)
    discard(old)


def discard_later(path: Path) -> Any:
    """Remove the folder ``path`` in a thread of its own (returned): renamed first, beside it,
    under a name of its own, so that a build starting meanwhile finds its own names free. The
    thread is not a daemon, so a process that ends waits for it (nothing is left behind)."""
    import itertools
    import threading

    for n in itertools.count():
        gone = path.with_name(f"{path.name}.gone-{n}")
        if not gone.exists():
            break
    path.rename(gone)
    thread = threading.Thread(target=shutil.rmtree, args=(gone,), kwargs={"ignore_errors": True},
                              name="mdof-discard", daemon=False)
    thread.start()
    return thread


@contextlib.contextmanager
def locked(build: Path):
    """One build at a time per build folder."""
    import fcntl

    build.mkdir(parents=True, exist_ok=True)
    with open(build / ".lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            say(f"waiting for another build using {rel(build)} ...")
            fcntl.flock(lock, fcntl.LOCK_EX)
        yield
