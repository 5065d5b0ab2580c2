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
byte (:func:`theme_listed_once`: the theme's files listed once per process); its test checks
that the pinned engine still has what the patch relies on.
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
        with theme_listed_once(config.theme):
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
