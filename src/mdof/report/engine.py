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
byte (:func:`theme_listed_once`: the theme's files listed, and its templates compiled
(:func:`compiled_templates`), once per process; :func:`rendered_once`: a page whose Markdown and
surroundings did not change since the last build of the process is not converted again, a page
made of closed parts (the print pages) is converted part by part and only its changed parts
again (:func:`by_parts`), nor, :func:`indexed_once`, is a page parsed again for the search index,
nor, :func:`localized_once`, a file of each language made again by the i18n plugin, which the
live preview's long-lived builder gains from); their tests check that the pinned
engine, theme, Python-Markdown and Jinja still have what the patches rely on.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import logging
import os
import re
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
        global builds
        build = self.module("commands.build").build
        builds += 1
        with theme_listed_once(config.theme), rendered_once(self.module("structure.pages").Page, self.loggers), \
                indexed_once(_search_index()), localized_once(_i18n_suffix()):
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
        if env.bytecode_cache is None:
            env.bytecode_cache = compiled_templates(env)
        return env

    theme.get_env = get_env_listing_once
    try:
        yield True
    finally:
        del theme.get_env


def compiled_templates(env: Any) -> Any:
    """A bytecode cache for ``env`` (a theme's Jinja environment) that keeps, for the process,
    the code Jinja compiled from each template (:class:`CompiledTemplates`)."""
    import jinja2

    class Held(jinja2.BytecodeCache):
        # What the compiled code depends on besides the template's text (which Jinja's bucket
        # checks itself, by its checksum): the environment's syntax and compiler settings.
        settings = repr((env.block_start_string, env.block_end_string, env.variable_start_string,
                         env.variable_end_string, env.comment_start_string, env.comment_end_string,
                         env.line_statement_prefix, env.line_comment_prefix, env.trim_blocks, env.lstrip_blocks,
                         env.newline_sequence, env.keep_trailing_newline, sorted(env.extensions), env.optimized,
                         env.autoescape, env.finalize, env.is_async, getattr(env, "newstyle_gettext", None),
                         jinja2.__version__))

        def load_bytecode(self, bucket: Any) -> None:
            code = CompiledTemplates.held.get((self.settings, bucket.key))
            if code is not None:
                bucket.bytecode_from_string(code)

        def dump_bytecode(self, bucket: Any) -> None:
            CompiledTemplates.held[(self.settings, bucket.key)] = bucket.bytecode_to_string()

    return Held()


class CompiledTemplates:
    """The theme's templates as Jinja compiled them, kept for the process.

    The engine makes a Jinja environment for the theme at every build (and for every language,
    and the theme's search makes its own), and each compiles the templates it renders again:
    a tenth of a build of this site in the live preview. Jinja's own bytecode cache
    (``Environment.bytecode_cache``) keeps the compiled code by template name and file and
    checks it against the template's text; it is installed on the environments the theme's
    ``get_env`` gives within a build (:func:`theme_listed_once`), keyed besides by the
    environment's settings, so that a template edited, or another setting, compiles anew."""

    held: dict[tuple[str, str], bytes] = {}


class RenderedPages:
    """The pages the engine converted from Markdown in this process, kept for the next build.

    A page's conversion (``Page.render``: Markdown and its extensions, then the engine's own
    treeprocessors, which resolve the links to other files and collect the anchors) is about
    half of a build of this site; in the live preview an edit changes a few pages, and the
    others are converted again from the same text. The conversion is a function of the page's
    Markdown (as the plugins and hooks left it), its file's place (``src_uri``, ``dest_uri``,
    ``url``, ``inclusion``), what its links and images resolve to among the build's files (the
    lookups it made, :class:`Looked`), and the configuration's Markdown extensions, their
    settings, ``use_directory_urls`` and ``validation``; its result
    is the page's ``content``, ``toc``, title and anchors (and the links to other pages' anchors,
    checked after every page was converted). A conversion that logged anything (a warning about
    a link, which strict mode turns into a failure) is not kept: it runs, and says it, again.
    Only the pages of the last build are kept (:func:`rendered_once`)."""

    kept: dict[str, dict[str, Any]] = {}


class Looked:
    """The build's ``files`` as a conversion reads them, with a record of what it read: the
    answer (the file's place, or ``None``) to each path it looked up. The engine's conversion
    reads ``files`` only by ``get_file_from_path`` (its links' and images' targets, and the
    guesses it suggests for a missing one), so a conversion is reused while each of its lookups
    gives the same answer (:func:`_still`), not only while the whole list of files is the same:
    a new model file adds pages and figures, and the pages whose links resolve as before (all
    but those that list the systems, whose Markdown changes too) are not converted again. Any
    other read (a version that lists the files) makes the record incomplete, and the
    conversion is not kept."""

    def __init__(self, files: Any) -> None:
        self.files, self.answers, self.complete = files, {}, True

    def get_file_from_path(self, path: str) -> Any:
        found = self.files.get_file_from_path(path)
        self.answers[path] = _answer(found)
        return found

    def __getattr__(self, name: str) -> Any:
        self.complete = False
        return getattr(self.files, name)

    def __iter__(self) -> Iterator[Any]:
        self.complete = False
        return iter(self.files)

    def __len__(self) -> int:
        self.complete = False
        return len(self.files)

    def __contains__(self, path: str) -> bool:
        self.complete = False
        return path in self.files


def _answer(found: Any) -> tuple | None:
    """What a conversion can read of a file it looked up (its place; the engine reads ``url``
    and ``inclusion``), or ``None`` for a path that is not among the files."""
    return None if found is None else (found.src_uri, found.dest_uri, found.url, found.inclusion)


def _still(answers: dict[str, tuple | None], files: Any) -> bool:
    """Whether every lookup of ``answers`` (:attr:`Looked.answers`) gives the same answer in ``files``."""
    return all(_answer(files.get_file_from_path(path)) == answer for path, answer in answers.items())


#: The Markdown extensions whose output is a function of the page's text and the places of the
#: files it links to alone. One that reads something else (``pymdownx.snippets`` includes other
#: files, whose edit leaves the page's text as it was) makes every page be converted at every build.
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
def heard(loggers: dict) -> Iterator[list[logging.LogRecord]]:
    """The records the ``loggers`` (``{id: logger}``) emit within the block, at every level: a
    conversion that said anything (a warning, even one below the engine's level) is not kept."""
    said: list[logging.LogRecord] = []

    class Heard(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            said.append(record)

    handler = Heard(logging.DEBUG)
    for logger in loggers.values():
        logger.addHandler(handler)
    try:
        yield said
    finally:
        for logger in loggers.values():
            logger.removeHandler(handler)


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
    ConvertedParts.used = {}
    # The logger whose level decides whether render collects the links to anchors.
    pages = getattr(sys.modules.get(page_class.__module__), "log", None) or logging.getLogger(page_class.__module__)
    listened = {id(lg): lg for lg in [logging.getLogger(), *(logging.getLogger(n) for n in loggers)]}
    chain = pages
    while chain is not None:
        listened[id(chain)] = chain
        chain = chain.parent
    used: dict[str, dict[str, Any]] = {}

    def key(page: Any, config: Any) -> str:
        settings = repr((config["markdown_extensions"], config["mdx_configs"], config["use_directory_urls"],
                         config["validation"], pages.getEffectiveLevel() > logging.DEBUG))
        head = f"{page.file.src_uri}\0{page.file.dest_uri}\0{page.file.url}\0{page.file.inclusion}\0{settings}\0"
        return hashlib.sha256(head.encode() + page.markdown.encode()).hexdigest()

    def render_once(self: Any, config: Any, files: Any) -> None:
        if self.markdown is None or not _pure(config):
            return render(self, config, files)
        name = key(self, config)
        kept = RenderedPages.kept.get(name)
        if kept is not None and _still(kept["looked"], files):
            self.content = kept["content"]
            self.toc = copy.deepcopy(kept["toc"])
            self._title_from_render = kept["title"]
            self.present_anchor_ids = set(kept["anchors"])
            if kept["links"] is not None:
                self.links_to_anchors = {files.get_file_from_path(src): dict(links)
                                         for src, links in kept["links"].items()}
            used[name] = kept
            for part in kept.get("parts", ()):  # the parts of a page kept whole are kept too
                if part in ConvertedParts.kept:
                    ConvertedParts.used[part] = ConvertedParts.kept[part]
            return None
        looked = Looked(files)
        with heard(listened) as said:
            parts = by_parts(self, config, looked, render, listened, pages)
            if parts is None:
                render(self, config, looked)
        links = getattr(self, "links_to_anchors", None)
        if not said and looked.complete \
                and (links is None or all(f is not None and files.get_file_from_path(f.src_uri) is f for f in links)):
            used[name] = {"content": self.content, "toc": copy.deepcopy(self.toc), "title": self._title_from_render,
                          "anchors": frozenset(self.present_anchor_ids or ()),
                          "links": None if links is None else {f.src_uri: dict(v) for f, v in links.items()},
                          "parts": parts or (), "looked": looked.answers}
        return None

    render_once._rendered_once = True
    page_class.render = render_once
    try:
        yield True
    finally:
        page_class.render = render
        RenderedPages.kept = used
        ConvertedParts.kept, ConvertedParts.used = ConvertedParts.used, {}


class ConvertedParts:
    """The parts of the pages converted part by part in this process (:func:`by_parts`), kept for
    the next build: ``{digest of the part's Markdown: [record, ...]}``, a record for each
    neighbourhood of ids the part was converted in. Only the parts of the last build are kept."""

    kept: dict[str, list[dict[str, Any]]] = {}
    used: dict[str, list[dict[str, Any]]] = {}


#: A part of a page converted on its own: a block ``<div class="..." markdown>`` … ``</div>`` at
#: the start of a line, after a blank line (what :func:`mdof.report.site.print_page` joins).
_PART_START = re.compile(r'\n\n(?=<div class="[\w -]+" markdown>\n)')
#: The Markdown extensions whose output for a page made of closed parts is the parts' outputs
#: joined, but for the ids the ``toc`` extension gives the headings (unique across the page) and
#: its ``[TOC]`` marker (the page's outline): :func:`by_parts` gives each part both from the
#: others. ``footnotes`` and ``abbr`` (collected over the page), and reference-style links
#: (``md.references``, checked) are not of them.
PART_EXTENSIONS = frozenset({"admonition", "attr_list", "md_in_html", "tables", "toc", "fenced_code",
                             "pymdownx.arithmatex"})
#: Parts smaller than this many are not worth it (a page of a few parts is converted whole).
PARTS_AT_LEAST = 4
_BLOCK_TAGS = re.compile(r"<(/?)(div|details|table|section|figure|blockquote|ul|ol|dl|pre|p|form|fieldset)\b", re.I)
_IDCOUNT = re.compile(r"^(.*)_([0-9]+)$")


def _closed(part: str) -> bool:
    """Whether a part cannot reach into the next one: its block tags, its ``$$`` and
    ``\\begin``/``\\end`` of maths are balanced, it has no fenced code (kept whole for safety)
    and it ends with the closing tag of its block."""
    if "```" in part or "~~~" in part or part.count("$$") % 2 or part.count("\\begin{") != part.count("\\end{") \
            or part.count("\\[") != part.count("\\]") or not part.rstrip().endswith("</div>"):
        return False
    depth: dict[str, int] = {}
    for match in _BLOCK_TAGS.finditer(part):
        tag = match.group(2).lower()
        depth[tag] = depth.get(tag, 0) + (-1 if match.group(1) else 1)
    return all(v == 0 for v in depth.values())


def split_parts(markdown_text: str, config: Any) -> list[str] | None:
    """The parts of a page that :func:`by_parts` converts one by one (``"\\n\\n".join`` of
    them is the page), or ``None`` when it is converted whole: fewer than
    :data:`PARTS_AT_LEAST`, an extension outside :data:`PART_EXTENSIONS`, a part that is not
    :func:`_closed`, or the ``[TOC]`` marker in more than one part."""
    if not all(isinstance(e, str) and e in PART_EXTENSIONS for e in config["markdown_extensions"]):
        return None
    parts: list[str] = []
    held = None  # a block opened inside a part (``<div markdown>`` after a blank line) is of it
    for piece in _PART_START.split(markdown_text):
        held = piece if held is None else f"{held}\n\n{piece}"
        if _closed(held):
            parts.append(held)
            held = None
    if held is not None or len(parts) < PARTS_AT_LEAST:
        return None
    marker = ((config["mdx_configs"] or {}).get("toc") or {}).get("marker", "[TOC]")
    if marker and sum(marker in p for p in parts) > 1:
        return None
    return parts


def _near(ids: Any, headings: Any) -> tuple:
    """The ids of ``ids`` that the ``toc`` extension's ``unique`` could have tested for the
    headings that got the ids ``headings``: each heading's slug ``s`` is tried, then
    ``base_1``, ``base_2`` … (``base``: ``s`` less a ``_N`` suffix); its id is one of them."""
    keys = set()
    for x in headings:
        keys.add(x)
        m = _IDCOUNT.match(x)
        keys.add(m.group(1) if m else x)
    near = []
    for y in ids:
        if y in keys:
            near.append(y)
            continue
        m = _IDCOUNT.match(y) if isinstance(y, str) else None
        if m and m.group(1) in keys:
            near.append(y)
    return tuple(sorted(near, key=str))


def _flat(tokens: list) -> list[dict]:
    out = []
    for token in tokens:
        out.append({k: v for k, v in token.items() if k != "children"})
        out.extend(_flat(token.get("children") or []))
    return out


def _part_extension(state: dict[str, Any]) -> Any:
    """A Markdown extension for one part: before ``toc`` it adds, as empty elements of the
    tree, the ids the rest of the page holds (``state["seed"]``: the ``toc`` extension tests a
    heading's slug against every id of the document), and notes the part's own ids; right after
    ``toc`` it takes them out again (before the engine collects the page's anchors) and notes
    the ids the headings got, the outline and whether the part defined references. With
    ``state["outline"]`` (the page's flat outline), the ``[TOC]`` marker of the part is that
    outline's (``TocTreeprocessor.build_toc_div`` of the part's processor)."""
    import copy

    from markdown.extensions import Extension
    from markdown.extensions.toc import nest_toc_tokens
    from markdown.treeprocessors import Treeprocessor

    tag = "mdof-part-seed"

    class Seed(Treeprocessor):
        def run(self, root: Any) -> None:
            state["own"] = {el.attrib["id"] for el in root.iter() if "id" in el.attrib}
            for value in state["seed"]:
                root.append(root.makeelement(tag, {"id": value}))
            outline = state.get("outline")
            if outline is not None:
                toc = self.md.treeprocessors["toc"]
                build = type(toc).build_toc_div
                toc.build_toc_div = lambda _tokens: build(toc, nest_toc_tokens(copy.deepcopy(outline)))

    class Unseed(Treeprocessor):
        def run(self, root: Any) -> None:
            for el in [el for el in root if el.tag == tag]:
                root.remove(el)
            state["ids"] = {el.attrib["id"] for el in root.iter() if "id" in el.attrib}
            state["tokens"] = _flat(getattr(self.md, "toc_tokens", []))
            state["references"] = bool(self.md.references)

    class Part(Extension):
        def extendMarkdown(self, md: Any) -> None:
            md.treeprocessors.register(Seed(md), "mdof_part_seed", 6)
            md.treeprocessors.register(Unseed(md), "mdof_part_unseed", 5)  # after toc, its equal, registered before

    return Part()


def by_parts(page: Any, config: Any, files: Any, render: Any, listened: dict, pages: Any) -> list[str] | None:
    """Convert ``page`` (the engine's ``Page``) part by part (:func:`split_parts`), each part
    by the engine's own ``render``, reusing a part converted in this process from the same
    Markdown among the same neighbouring ids (:class:`ConvertedParts`); the names of the parts in
    the store, or ``None`` (nothing done) when the page is to be converted whole.

    The page's HTML is the parts' joined by a line (each part's top-level elements end in one,
    which the whole's serialisation strips only at its ends); its outline, anchors, links to
    anchors and title are the parts' together (the title: the first part's first heading). What
    the parts share through the ``toc`` extension is given to each: the ids the rest of the
    page holds (every id set by hand, and the ids the headings before it got: a heading's id is
    unique across the page, ``_1``, ``_2`` … in the order of the page) and, to the part with the
    ``[TOC]`` marker (kept by that outline: it has no headings of its own), the page's outline.
    A part is converted again until the ids it was given
    are those the others ended with (a part taken from the store is one converted among the same
    ids near its headings' ids: :func:`_near`); a part that defines a reference-style link (which
    the whole would let other parts use), or a page that does not settle, is converted whole."""
    import copy
    import hashlib

    parts = split_parts(page.markdown, config)
    if parts is None:
        return None
    get_toc = importlib.import_module(f"{type(page).__module__.rsplit('.', 1)[0]}.toc").get_toc
    digests = [hashlib.sha256(p.encode()).hexdigest() for p in parts]
    head = repr((page.file.src_uri, page.file.dest_uri, page.file.url, str(page.file.inclusion),
                 config["markdown_extensions"], config["mdx_configs"], config["use_directory_urls"],
                 config["validation"], pages.getEffectiveLevel() > logging.DEBUG))
    names = [hashlib.sha256(f"{head}\0{d}".encode()).hexdigest() for d in digests]
    marker = ((config["mdx_configs"] or {}).get("toc") or {}).get("marker", "[TOC]")
    with_marker = next((i for i, p in enumerate(parts) if marker and marker in p), None)
    known: dict[str, set] = {}  # a part's own ids (set by hand: not the toc's) by its name
    for name in names:
        for record in [*ConvertedParts.kept.get(name, ()), *ConvertedParts.used.get(name, ())]:
            known[name] = record["own"]
    done: list[dict[str, Any] | None] = [None] * len(parts)
    markdown_text = page.markdown
    extensions = config["markdown_extensions"]

    def convert(i: int, seed: set, outline: list | None) -> dict[str, Any] | None:
        state: dict[str, Any] = {"seed": seed, "outline": outline}
        vars(page).pop("links_to_anchors", None)
        page.markdown = parts[i]
        config["markdown_extensions"] = [*extensions, _part_extension(state)]
        looked = Looked(files)
        try:
            with heard(listened) as said:
                render(page, config, looked)
        finally:
            config["markdown_extensions"] = extensions
            page.markdown = markdown_text
        if state.get("references") or "ids" not in state or not page.content:
            return None
        links = vars(page).get("links_to_anchors")
        return {"html": page.content, "own": state["own"], "ids": state["ids"], "tokens": state["tokens"],
                "headings": state["ids"] - state["own"], "title": page._title_from_render,
                "anchors": set(page.present_anchor_ids or ()), "said": bool(said),
                "links": None if links is None else {f.src_uri: dict(v) for f, v in links.items()},
                "near": _near(seed, state["ids"] - state["own"]), "toc": outline,
                "looked": looked.answers if looked.complete else None}

    def seed_of(i: int) -> set:
        seed: set = set()
        for j, name in enumerate(names):
            if j == i:
                continue
            record = done[j]
            if j < i and record is not None:
                seed |= record["ids"]
            elif record is not None:
                seed |= record["own"]
            elif name in known:
                seed |= known[name]
        return seed

    def outline_of(i: int) -> list | None:
        """The page's outline without part ``i`` (the one with the marker; ``None`` for the others)."""
        if i != with_marker:
            return None
        return [t for j, r in enumerate(done) if j != i and r is not None for t in r["tokens"]]

    def holds(record: dict[str, Any] | None, i: int) -> bool:
        """Whether ``record`` is part ``i`` converted among the ids (and outline) it has now."""
        # the lookups checked through the page's Looked: the page's record gets a kept part's too
        return record is not None and record["toc"] == outline_of(i) \
            and _near(seed_of(i), record["headings"]) == record["near"] and _still(record["looked"] or {}, files)

    order = [*(i for i in range(len(parts)) if i != with_marker), *([with_marker] if with_marker is not None else [])]
    for _ in range(4):
        settled = True
        for i in order:
            if holds(done[i], i):
                continue
            record = next((r for r in ConvertedParts.kept.get(names[i], ()) if holds(r, i)), None)
            if record is None:
                record = convert(i, seed_of(i), outline_of(i))
                if record is None:
                    return None
            if i == with_marker and record["headings"]:
                return None  # the outline would hold its own headings: converted whole
            if done[i] is not None and done[i]["ids"] != record["ids"]:
                settled = False
            done[i] = record
            known[names[i]] = record["own"]
        if settled and all(holds(r, i) for i, r in enumerate(done)):  # every part among the ids the others ended with
            break
    else:
        return None
    from markdown.extensions.toc import nest_toc_tokens

    page.content = "\n".join(r["html"] for r in done)
    page.toc = get_toc(nest_toc_tokens(copy.deepcopy([t for r in done for t in r["tokens"]])))
    page._title_from_render = done[0]["title"]
    page.present_anchor_ids = set().union(*(r["anchors"] for r in done))
    if any(r["links"] is not None for r in done):
        merged: dict[Any, dict[str, str]] = {}
        for r in done:
            for src, links in (r["links"] or {}).items():
                target = merged.setdefault(files.get_file_from_path(src), {})
                for a, u in links.items():
                    target.setdefault(a, u)
        page.links_to_anchors = merged
    for i, r in enumerate(done):
        if not r["said"] and r["looked"] is not None:
            ConvertedParts.used.setdefault(names[i], [])
            if r not in ConvertedParts.used[names[i]]:
                ConvertedParts.used[names[i]].append(r)
    return names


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


def _i18n_suffix() -> Any:
    """mkdocs-static-i18n's module for pages named by a suffix (``page.<lang>.md``), or ``None``."""
    try:
        return importlib.import_module("mkdocs_static_i18n.suffix")
    except ImportError:
        return None


class LocalizedFiles:
    """The files the i18n plugin made for a language's build, kept for the process by what they
    were made from.

    mkdocs-static-i18n makes, at every build and for every language, a new file for each file of
    the site (``suffix.create_i18n_file``: a copy of the engine's ``File`` with the language's
    place, URL, locale and alternates), some 400 of them (MathJax's fonts among them) for each
    language of this site, with a dozen ``pathlib`` operations each. What it makes is a function
    of what it reads of the file it is given (:data:`FILE_READ`: it makes the new file from
    them before anything else), the configuration's ``docs_dir``, ``site_dir`` and
    ``use_directory_urls``, and the languages (current, default, all); a file made from the same
    is made again from the fields it had (:func:`localized_once`), its alternates listing
    itself, as the plugin's do. A file it made with a field that is not a plain value is not
    kept."""

    kept: dict[tuple, tuple[type, dict[str, Any], str]] = {}


#: What ``create_i18n_file`` reads of the file it is given (the test of the patch checks it in
#: the pinned plugin's code).
FILE_READ = ("src_path", "dest_path", "dest_uri", "inclusion")


#: The types of a file's fields that are kept as they are (a value of another type is not kept).
_PLAIN = frozenset({str, int, float, bool, type(None), bytes})


def _plain(fields: dict[str, Any]) -> bool:
    """Whether a file's fields (``vars``) are all plain values (strings, numbers, an enum)."""
    import enum

    return all(type(v) in _PLAIN or isinstance(v, enum.Enum) for v in fields.values())


@contextlib.contextmanager
def localized_once(module: Any) -> Iterator[bool]:
    """A block within which ``module.create_i18n_file`` (mkdocs-static-i18n's ``suffix``) gives,
    for a file and configuration it made one from in this process, a new file with the fields it
    made then (:class:`LocalizedFiles`); put back after the block; yields whether it was
    installed (not for ``None``, nor twice)."""
    if module is None or getattr(getattr(module, "create_i18n_file", None), "_localized_once", False):
        yield False
        return
    create = module.create_i18n_file

    def create_once(file: Any, current_language: str, default_language: str, all_languages: Any, config: Any) -> Any:
        key = (type(file), *(getattr(file, name) for name in FILE_READ), current_language, default_language,
               tuple(all_languages), config.docs_dir, config.site_dir, config.use_directory_urls)
        kept = LocalizedFiles.kept.get(key)
        if kept is not None:
            kind, fields, language = kept
            made = kind.__new__(kind)
            vars(made).update(fields)
            made.alternates = {language: made}
            return made
        made = create(file, current_language, default_language, all_languages, config)
        alternates = vars(made).get("alternates")
        if type(alternates) is dict and len(alternates) == 1 and alternates.get(current_language) is made:
            fields = {k: v for k, v in vars(made).items() if k != "alternates"}
            if _plain(fields):
                LocalizedFiles.kept[key] = (type(made), fields, current_language)
        return made

    create_once._localized_once = True
    module.create_i18n_file = create_once
    try:
        yield True
    finally:
        module.create_i18n_file = create


#: The engines, by the name the switch takes.
ENGINES: dict[str, Engine] = {
    "mkdocs": Engine("mkdocs", "mkdocs", ("mkdocs",)),
    "properdocs": Engine("properdocs", "properdocs", ("properdocs", "mkdocs"), redirect="properdocs.replacement"),
}

_active: Engine | None = None
#: The engine's builds started in this process (the live preview warms a builder that has none).
builds = 0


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
