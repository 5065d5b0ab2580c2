"""A MkDocs hook (named in mkdocs.yml): each language searches its own pages, online and from disk.

mkdocs-static-i18n builds one search index for the whole site, both languages in it, so the
Spanish site found English pages first. After the build this hook splits it: ``search/`` keeps
the default language's pages and ``<lang>/search/`` each other language's, with locations
relative to that language's root; and each page of another language points Material's ``base``
(where the search index is fetched from) at its language's root.

Opened from disk (``file://``) a browser fetches no JSON and starts no web worker, so Material's
``offline`` plugin (enabled in mkdocs.yml) makes the page load ``search/search_index.js``
(``var __index = …``, the index as a script) instead, and runs the search worker in an iframe
through the ``iframe-worker`` shim (vendored in ``docs/assets/javascripts/iframe-worker/``,
named in ``extra.polyfills``). The plugin writes that script from the whole-site index only;
this hook writes one per language, from the same split data as the JSON, and therefore runs
after the plugin (priority -150, below the plugin's and mkdocs-static-i18n's -100).

Snippets are the pages' text with TeX turned into plain Unicode (:func:`plain`): ``\\mathcal{L}``
is ℒ, not the rod's length L, ``\\dot\\theta`` is θ̇, ``\\tfrac L2`` is L/2. Bytes stay
reproducible.
"""
from __future__ import annotations

import json
import os
import re
from pathlib import Path

from mdof.report.hooks import event_priority, outermost
from mdof.report.tex_plain import tex_text

from mdof.i18n import DEFAULT, LANGUAGES

_BASE = re.compile(r'("base": ")([^"]*)(")')
_DISPLAY = re.compile(r"\\\[.*?\\\]|\$\$.*?\$\$", re.S)
_INLINE = re.compile(r"\\\((.*?)\\\)", re.S)


def plain(text: str) -> str:
    """A search snippet without raw TeX: display formulas dropped, inline ones as plain Unicode."""
    return " ".join(_INLINE.sub(lambda m: tex_text(m.group(1)), _DISPLAY.sub(" ", text)).split())


# --------------------------------------------------------------------------- the split


def split(data: dict) -> dict[str, dict]:
    """The whole-site index as one index per language: ``{lang: index}``, locations relative to
    the language's root, each with its own ``lang`` (so that lunr stems its words)."""
    others = [lang for lang in LANGUAGES if lang != DEFAULT]
    parts: dict[str, list] = {lang: [] for lang in LANGUAGES}
    for doc in data["docs"]:
        lang = next((x for x in others if doc["location"].startswith(f"{x}/")), DEFAULT)
        if lang != DEFAULT:
            doc = dict(doc, location=doc["location"][len(lang) + 1:])
        parts[lang].append(dict(doc, text=plain(doc.get("text", ""))))
    return {lang: dict(data, docs=parts[lang], config=dict(data["config"], lang=[lang])) for lang in LANGUAGES}


def _offline(config) -> bool:
    """Whether Material's offline plugin is on (then each language gets its index as a script)."""
    plugin = config["plugins"].get("material/offline") or config["plugins"].get("offline")
    return plugin is not None and plugin.config.enabled


@event_priority(-150)  # after mkdocs-static-i18n merged the index and the offline plugin wrote it (both -100)
def on_post_build(config, **kwargs):
    if not outermost(config):  # an inner language's build: the index is still partial
        return
    site = Path(config["site_dir"])
    index = site / "search" / "search_index.json"
    if not index.is_file():
        return
    offline = _offline(config)
    for lang, out in split(json.loads(index.read_text(encoding="utf-8"))).items():
        folder = site / "search" if lang == DEFAULT else site / lang / "search"
        folder.mkdir(parents=True, exist_ok=True)
        index_text = json.dumps(out, ensure_ascii=False, separators=(",", ":"))
        (folder / "search_index.json").write_text(index_text, encoding="utf-8")
        if offline:  # the same line the offline plugin writes, for this language's index only
            (folder / "search_index.js").write_text(f"var __index = {index_text}", encoding="utf-8")
        if lang == DEFAULT:
            continue
        root = site / lang
        for page in root.rglob("*.html"):
            text = page.read_text(encoding="utf-8")
            rel = os.path.relpath(root, page.parent).replace(os.sep, "/")
            new = _BASE.sub(lambda m: m.group(1) + rel + m.group(3), text, count=1)
            if new != text:
                page.write_text(new, encoding="utf-8")
