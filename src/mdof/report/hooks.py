"""What ``mkdocs.yml`` takes from the package: the languages, and the hooks run after the build.

The languages are declared once, in :mod:`mdof.i18n` (a folder each). ``mkdocs.yml`` names the
values below with YAML tags that MkDocs' own loader resolves when it reads the file
(``!!python/name:mdof.report.hooks.I18N_LANGUAGES``, the mechanism Material documents for its
emoji functions), so the i18n plugin's ``languages:`` (locale, name, titles, navigation
translations from ``i18n/<code>/language.yaml``'s ``nav:``) exist before mkdocs-static-i18n
validates its configuration, which it does while the configuration loads — before any event, so
an ``on_config`` hook would come too late (the plugin refuses a configuration without a default
language to build).

``hooks:`` in ``mkdocs.yml`` names this file (``!!python/name:mdof.report.hooks.__file__``, so
that a configuration inheriting it, in any folder, finds it too); the site engine
(:mod:`mdof.report.engine`) calls its ``on_*`` functions like a plugin's:

* :func:`on_post_build` puts a copy of the sitemap in every folder that holds pages
  (:func:`share_sitemap`), once every language is built;
* :func:`on_env` keeps Material's compiled templates between builds (:class:`_Templates`).

The theme's static files are listed once per process by the builder itself, for the span of a
build (:func:`mdof.report.engine.theme_listed_once`), not by a hook.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from mdof import i18n
from mdof.report.engine import current

event_priority = current().plugins().event_priority


def _plugin_language(code: str) -> dict[str, Any]:
    about = i18n.language(code)
    entry: dict[str, Any] = {"locale": code, "name": about["name"], "build": True}
    if code == i18n.DEFAULT:
        entry["default"] = True
    for key in ("site_name", "site_description"):
        if about.get(key):
            entry[key] = about[key]
    if about.get("nav"):
        entry["nav_translations"] = dict(about["nav"])
    return entry


#: The i18n plugin's ``languages:``, one entry per language of :data:`mdof.i18n.LANGUAGES`.
I18N_LANGUAGES: list[dict[str, Any]] = [_plugin_language(code) for code in i18n.LANGUAGES]
#: The default language's code, title and description (the site's own, and its theme's language).
DEFAULT: str = i18n.DEFAULT
SITE_NAME: str = i18n.language(i18n.DEFAULT)["site_name"]
SITE_DESCRIPTION: str = i18n.language(i18n.DEFAULT).get("site_description", "")


def share_sitemap(site: Path) -> None:
    """Put a copy of the sitemap in every folder that holds pages.

    Material's language selector fetches ``sitemap.xml`` relative to each
    ``<link rel="alternate">`` of a page. mkdocs-static-i18n points those links at the same page
    in the other language (``../en/fbd/sistema_1.html``), so the browser asks for
    ``en/fbd/sitemap.xml``; mkdocs writes one sitemap, at the root. Without the copies every page
    logs a 404 in the console; with them the lookup succeeds (the sitemap lists every page of
    every language).
    """
    sitemap = site / "sitemap.xml"
    if not sitemap.is_file():
        return
    folders = {p.parent for p in site.rglob("*.html")} - {site}
    for folder in sorted(folders):
        if "assets" not in folder.relative_to(site).parts:
            shutil.copyfile(sitemap, folder / "sitemap.xml")


def outermost(config: Any) -> bool:
    """Whether a post-build hook runs once every language is built: mkdocs-static-i18n builds
    the other languages from its own ``on_post_build``, each build calling the hooks again."""
    plugin = config.plugins.get("i18n")
    return plugin is None or not getattr(plugin, "building", False)


@event_priority(-200)  # after mkdocs-static-i18n's on_post_build (priority -100)
def on_post_build(config: Any) -> None:
    if outermost(config):  # the sitemap of every language
        share_sitemap(Path(config.site_dir))


class _Templates:
    """Compiled Jinja templates kept between builds: MkDocs makes a new environment per build and
    compiles Material's templates again (about a third of its time). In memory for the builds of
    one process (the live preview's build server), on disk (``build/cache/_jinja``, beside the
    staged ``build/docs``) for the next ``make report``. Jinja keys each entry by the template's
    name and a checksum of its source, so an edited template is compiled afresh."""

    memory: dict[str, Any] = {}

    @classmethod
    def cache(cls, config: Any):
        import jinja2

        from mdof.report.cache import JINJA

        folder = Path(config["docs_dir"]).parent / "cache" / JINJA

        class Cache(jinja2.FileSystemBytecodeCache):
            def load_bytecode(self, bucket):
                code = cls.memory.get(bucket.key)
                if code is not None and bucket.checksum == code[0]:
                    bucket.code = code[1]
                    return
                super().load_bytecode(bucket)
                if bucket.code is not None:
                    cls.memory[bucket.key] = (bucket.checksum, bucket.code)

            def dump_bytecode(self, bucket):
                cls.memory[bucket.key] = (bucket.checksum, bucket.code)
                super().dump_bytecode(bucket)

        folder.mkdir(parents=True, exist_ok=True)
        return Cache(str(folder))


def on_env(env: Any, config: Any, files: Any) -> Any:
    env.bytecode_cache = _Templates.cache(config)
    return env
