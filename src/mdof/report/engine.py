"""The site engine: the static-site generator that turns ``build/docs`` into ``site/``, chosen by
one switch.

Two engines read the same ``mkdocs.yml`` with the same theme (Material), plugins
(mkdocs-static-i18n, search, offline) and hooks (:mod:`mdof.report.hooks`,
:mod:`mdof.report.search_split`), and give the same pages:

* ``mkdocs`` -- MkDocs 1.6, the default;
* ``properdocs`` -- ProperDocs 1.6, the drop-in fork of MkDocs 1.6 that is still released
  (MkDocs has had no release since 2024, and its 2.0 drops plugins). Its package redirects
  every ``mkdocs.*`` import to its own modules (``properdocs.replacement``), so that the theme
  and the plugins, written for MkDocs, run on it unchanged.

The switch is ``--engine NAME`` of the builder (``make report SITE_ENGINE=properdocs``; the
environment variable :data:`ENV` is its default). The one engine of a process is the first one
it activates (:meth:`Engine.activate`): once one has been imported the other cannot take its
modules' names. Everything of the builder that touches the engine goes through here: its name,
its configuration (:meth:`Engine.load_config`), the YAML reader of its configuration
(:meth:`Engine.yaml_load`), its build (:meth:`Engine.build`), its log (:meth:`Engine.log`) and
what the hooks take from it (:meth:`Engine.plugins`).

A build of the engine installs, for its span only, what makes it faster without changing a
byte (:func:`theme_listed_once`: the theme's files listed once per process; :func:`rendered_once`:
a page whose Markdown and surroundings did not change since the last build of the process is not
converted again, nor, :func:`indexed_once`, parsed again for the search index, which the live
preview's long-lived builder gains from); their tests check that the pinned engine and theme
still have what the patches rely on.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import logging
import os
import sys
from dataclasses import dataclass
from typing import Any, Iterator

from mdof.report.messages import BuildError

#: The environment variable that names the engine when ``--engine`` is not given.
ENV = "SITE_ENGINE"
#: The engine used when nothing names one.
DEFAULT = "mkdocs"


@dataclass(frozen=True)
class Engine:
    """One site engine: ``name`` as the switch spells it, ``package`` the module it is."""

    name: str
    package: str
    #: The loggers its messages (and its plugins') come through; the first is its own.
    loggers: tuple[str, ...]
    #: What to import first, before any module of the theme and plugins (``None``: nothing).
    redirect: str | None = None

    def installed(self) -> bool:
        return importlib.util.find_spec(self.package) is not None

    def activate(self) -> "Engine":
        """Make this the engine of the process (once); a :class:`BuildError` when it is not
        installed or another engine already runs here."""
        global _active
        if _active is self:
            return self
        if _active is not None:
            raise BuildError(f"the site engine {_active.name} already runs in this process; "
                             f"{self.name} cannot run beside it")
        if not self.installed():
            raise BuildError(f"the site engine {self.name} is not installed (make venv installs "
                             f"requirements.txt)")
        if self.redirect:
            real = sys.modules.get("mkdocs")
            if real is not None and getattr(real, "__name__", "") != self.package:
                raise BuildError(f"the site engine {self.name} cannot run in a process that imported mkdocs")
            importlib.import_module(self.redirect)
            own, *others = (logging.getLogger(name) for name in self.loggers)
            for logger in others:  # what its command line does: the plugins' messages reach it
                logger.parent, logger.propagate = own, True
                logger.setLevel(logging.NOTSET)
        _active = self
        return self

    def module(self, name: str) -> Any:
        """One of the engine's modules (``"config"``, ``"commands.build"`` …)."""
        self.activate()
        return importlib.import_module(f"{self.package}.{name}")

    @property
    def version(self) -> str:
        self.activate()
        return str(importlib.import_module(self.package).__version__)

    @property
    def error(self) -> type:
        """The base class of the engine's own errors."""
        return self.module("exceptions").MkDocsException

    def plugins(self) -> Any:
        """The engine's plugin module (``event_priority`` for the hooks)."""
        return self.module("plugins")

    @contextlib.contextmanager
    def log(self) -> Iterator[list[logging.LogRecord]]:
        """The engine's warnings and errors on stderr as ``report: NAME LEVEL message``; yields
        the list of warnings."""
        logger = logging.getLogger(self.loggers[0])
        handler = logging.StreamHandler(sys.stderr)
        handler.setLevel(logging.WARNING)
        handler.setFormatter(logging.Formatter(f"report: {self.name} %(levelname)s %(message)s"))
        warnings: list[logging.LogRecord] = []

        class Count(logging.Handler):
            def emit(self, record: logging.LogRecord) -> None:
                warnings.append(record)

        counter = Count(logging.WARNING)
        propagate = logger.propagate
        logger.addHandler(handler)
        logger.addHandler(counter)
        logger.propagate = False
        try:
            yield warnings
        finally:
            logger.removeHandler(handler)
            logger.removeHandler(counter)
            logger.propagate = propagate

    def load_config(self, config_file: str, **overrides: Any) -> Any:
        """The configuration, loaded and validated by the engine (``INHERIT:`` included)."""
        return self.module("config").load_config(config_file=config_file, **overrides)

    def yaml_load(self, stream: Any) -> Any:
        """The configuration's YAML as the engine reads it (its tags evaluated)."""
        return self.module("utils.yaml").yaml_load(stream)

    def build(self, config: Any) -> None:
        """The engine's build of a loaded configuration, in this process (every language: the
        i18n plugin builds the others from within it), with :func:`theme_listed_once`."""
        build = self.module("commands.build").build
        with theme_listed_once(config.theme), rendered_once(self.module("structure.pages").Page, self.loggers), \
                indexed_once(_search_index()):
            build(config)


class ThemeFiles:
    """The theme's static files (its CSS, scripts, images), listed once per process.

    For every build (and again for every language) the engine walks the theme's folders and
    matches each of its files against its exclusion patterns (``Files.add_files_from_theme``,
    through the Jinja environment's ``list_templates(filter_func=...)``); Material holds some
    14 000 files (its icons), a tenth of a build of this site. A theme installed in the virtual
    environment does not change while a process lives (the live preview's build server is
    restarted when the dependencies change), so the list the engine made is kept, per theme
    folders and exclusion patterns (``static_templates``); a theme folder outside the
    environment (a ``custom_dir`` in the project) is walked every time.
    """

    listed: dict[tuple, list[str]] = {}


@contextlib.contextmanager
def theme_listed_once(theme: Any) -> Iterator[bool]:
    """A block within which ``theme.get_env()`` gives environments whose listing of the theme's
    files is :class:`ThemeFiles`'s (the instance's ``get_env`` is replaced, and put back after
    the block); yields whether it was installed (not for a theme folder outside the
    environment, nor twice)."""
    prefix = os.path.realpath(sys.prefix)
    dirs = tuple(str(d) for d in theme.dirs)
    inside = all(os.path.realpath(d).startswith(prefix + os.sep) for d in dirs)
    if "get_env" in vars(theme) or not inside:
        yield False
        return
    key = (dirs, tuple(sorted(theme.static_templates)))
    get_env = theme.get_env

    def get_env_listing_once():
        env = get_env()
        real = env.list_templates

        def list_templates(extensions=None, filter_func=None):
            if extensions is not None or filter_func is None:  # not the engine's theme files
                return real(extensions, filter_func)
            if key not in ThemeFiles.listed:
                ThemeFiles.listed[key] = real(extensions, filter_func)
            return list(ThemeFiles.listed[key])

        env.list_templates = list_templates
        return env

    theme.get_env = get_env_listing_once
    try:
        yield True
    finally:
        del theme.get_env


class RenderedPages:
    """The pages the engine converted from Markdown in this process, kept for the next build.

    A page's conversion (``Page.render``: Markdown and its extensions, then the engine's own
    treeprocessors, which resolve the links to other files and collect the anchors) is about
    half of a build of this site; in the live preview an edit changes a few pages, and the
    others are converted again from the same text. The conversion is a function of the page's
    Markdown (as the plugins and hooks left it), its file's place (``src_uri``, ``dest_uri``,
    ``url``), every file of the build and its place (the links' targets), and the configuration's
    Markdown extensions, their settings, ``use_directory_urls`` and ``validation``; its result
    is the page's ``content``, ``toc``, title and anchors (and the links to other pages' anchors,
    checked after every page was converted). A conversion that logged anything (a warning about
    a link, which strict mode turns into a failure) is not kept: it runs, and says it, again.
    Only the pages of the last build are kept (:func:`rendered_once`)."""

    kept: dict[str, dict[str, Any]] = {}


def _files_signature(files: Any) -> str:
    import hashlib

    digest = hashlib.sha256()
    for f in sorted(files, key=lambda f: f.src_uri):
        digest.update(f"{f.src_uri}\0{f.dest_uri}\0{f.url}\0{f.inclusion}\n".encode())
    return digest.hexdigest()


#: The Markdown extensions whose output is a function of the page's text and the files' places
#: alone. One that reads something else (``pymdownx.snippets`` includes other files, whose edit
#: leaves the page's text as it was) makes every page be converted at every build.
PURE_EXTENSIONS = frozenset({
    # Python-Markdown's own (the engine adds toc, tables and fenced_code to every configuration)
    "abbr", "admonition", "attr_list", "codehilite", "def_list", "fenced_code", "footnotes", "md_in_html",
    "meta", "nl2br", "sane_lists", "smarty", "tables", "toc", "wikilinks",
    "pymdownx.arithmatex", "pymdownx.details", "pymdownx.highlight", "pymdownx.inlinehilite",
    "pymdownx.superfences", "pymdownx.tabbed"})


def _pure(config: Any) -> bool:
    """Whether every Markdown extension of ``config`` is one of :data:`PURE_EXTENSIONS`."""
    return all(isinstance(e, str) and e in PURE_EXTENSIONS for e in config["markdown_extensions"])


@contextlib.contextmanager
def rendered_once(page_class: Any, loggers: tuple[str, ...] = ()) -> Iterator[bool]:
    """A block within which ``page_class.render`` (the engine's ``Page``) reuses the conversion
    of a page that :class:`RenderedPages` holds under the same key, and keeps the new ones
    (``render`` is put back after the block); yields whether it was installed (not twice). The
    pages not converted or reused in the block are dropped from the store. ``loggers`` are the
    engine's (:attr:`Engine.loggers`): its build stops their records from reaching the root, so
    a conversion is listened to on each of them as well."""
    import copy
    import hashlib

    if "render" not in vars(page_class) or getattr(page_class.render, "_rendered_once", False):
        yield False
        return
    render = page_class.render
    # The logger whose level decides whether render collects the links to anchors.
    pages = getattr(sys.modules.get(page_class.__module__), "log", None) or logging.getLogger(page_class.__module__)
    listened = {id(lg): lg for lg in [logging.getLogger(), *(logging.getLogger(n) for n in loggers)]}
    chain = pages
    while chain is not None:
        listened[id(chain)] = chain
        chain = chain.parent
    signatures: dict[int, tuple[Any, str]] = {}  # id(files) -> (files, signature): one per language's build
    used: dict[str, dict[str, Any]] = {}

    def key(page: Any, config: Any, files: Any) -> str:
        held = signatures.get(id(files))
        if held is None or held[0] is not files:
            held = signatures[id(files)] = (files, _files_signature(files))
        settings = repr((config["markdown_extensions"], config["mdx_configs"], config["use_directory_urls"],
                         config["validation"], pages.getEffectiveLevel() > logging.DEBUG))
        head = f"{page.file.src_uri}\0{page.file.dest_uri}\0{page.file.url}\0{held[1]}\0{settings}\0"
        return hashlib.sha256(head.encode() + page.markdown.encode()).hexdigest()

    def render_once(self: Any, config: Any, files: Any) -> None:
        if self.markdown is None or not _pure(config):
            return render(self, config, files)
        name = key(self, config, files)
        kept = RenderedPages.kept.get(name)
        if kept is not None:
            self.content = kept["content"]
            self.toc = copy.deepcopy(kept["toc"])
            self._title_from_render = kept["title"]
            self.present_anchor_ids = set(kept["anchors"])
            if kept["links"] is not None:
                self.links_to_anchors = {files.get_file_from_path(src): dict(links)
                                         for src, links in kept["links"].items()}
            used[name] = kept
            return None
        said: list[logging.LogRecord] = []

        class Heard(logging.Handler):
            def emit(self, record: logging.LogRecord) -> None:
                said.append(record)

        heard = Heard(logging.DEBUG)
        for logger in listened.values():
            logger.addHandler(heard)
        try:
            render(self, config, files)
        finally:
            for logger in listened.values():
                logger.removeHandler(heard)
        links = getattr(self, "links_to_anchors", None)
        if not said and (links is None or all(f is not None and files.get_file_from_path(f.src_uri) is f for f in links)):
            used[name] = {"content": self.content, "toc": copy.deepcopy(self.toc), "title": self._title_from_render,
                          "anchors": frozenset(self.present_anchor_ids or ()),
                          "links": None if links is None else {f.src_uri: dict(v) for f, v in links.items()}}
        return None

    render_once._rendered_once = True
    page_class.render = render_once
    try:
        yield True
    finally:
        page_class.render = render
        RenderedPages.kept = used


def _search_index() -> Any:
    """The theme's search index (Material's ``SearchIndex``), or ``None`` when it is not there."""
    try:
        return importlib.import_module("material.plugins.search.plugin").SearchIndex
    except (ImportError, AttributeError):
        return None


class IndexedPages:
    """The search entries of the pages indexed in this process, kept for the next build.

    The theme's search (Material's ``SearchIndex.add_entry_from_context``) parses each page's
    HTML into its sections, a sixth of a build of this site; its entries are a function of the
    page's ``content``, ``url``, ``title``, ``meta`` and table of contents, and of the index's
    settings. Only the pages of the last build are kept (:func:`indexed_once`)."""

    kept: dict[str, list[dict[str, Any]]] = {}


def _toc_outline(items: Any) -> list:
    return [(item.title, item.id, item.url, item.level, _toc_outline(item.children)) for item in items or []]


@contextlib.contextmanager
def indexed_once(index_class: Any) -> Iterator[bool]:
    """A block within which ``index_class.add_entry_from_context`` (the theme's search index)
    adds the entries it made for a page under the same key (:class:`IndexedPages`) without
    parsing the page again, and keeps the new ones (put back after the block); yields whether
    it was installed (not for ``None``, nor twice)."""
    import copy
    import hashlib

    if index_class is None or "add_entry_from_context" not in vars(index_class) \
            or getattr(index_class.add_entry_from_context, "_indexed_once", False):
        yield False
        return
    add = index_class.add_entry_from_context
    used: dict[str, list[dict[str, Any]]] = {}

    def add_once(self: Any, page: Any) -> None:
        settings = repr(sorted(self.config.items(), key=lambda kv: kv[0]))
        head = repr((page.url, page.title, sorted(page.meta.items(), key=lambda kv: kv[0]), _toc_outline(page.toc),
                     settings))
        name = hashlib.sha256(head.encode() + b"\0" + (page.content or "").encode()).hexdigest()
        kept = IndexedPages.kept.get(name)
        if kept is None:
            before = len(self.entries)
            add(self, page)
            kept = copy.deepcopy(self.entries[before:])
        else:
            self.entries.extend(copy.deepcopy(kept))
        used[name] = kept

    add_once._indexed_once = True
    index_class.add_entry_from_context = add_once
    try:
        yield True
    finally:
        index_class.add_entry_from_context = add
        IndexedPages.kept = used


#: The engines, by the name the switch takes.
ENGINES: dict[str, Engine] = {
    "mkdocs": Engine("mkdocs", "mkdocs", ("mkdocs",)),
    "properdocs": Engine("properdocs", "properdocs", ("properdocs", "mkdocs"), redirect="properdocs.replacement"),
}

_active: Engine | None = None


def named(name: str | None = None) -> Engine:
    """The engine ``name`` (default: :data:`ENV`, else :data:`DEFAULT`); a :class:`BuildError`
    naming the known ones otherwise."""
    name = name or os.environ.get(ENV) or DEFAULT
    if name not in ENGINES:
        raise BuildError(f"unknown site engine {name!r}; the engines are {', '.join(ENGINES)}")
    return ENGINES[name]


def current() -> Engine:
    """The engine of this process: the one activated, else the one :func:`named` names (a
    configuration loaded by an engine's own command line, which has already redirected the
    names if it is ProperDocs, finds the hooks' imports there)."""
    if _active is not None:
        return _active
    if "properdocs.replacement" in sys.modules:
        return ENGINES["properdocs"]
    return named()
