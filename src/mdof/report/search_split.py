"""A MkDocs hook (named in mkdocs.yml): each language searches its own pages.

mkdocs-static-i18n builds one search index for the whole site, both languages in it, so the
Spanish site found English pages first. After the build this hook splits it: ``search/`` keeps
the default language's pages and ``<lang>/search/`` each other language's, with locations
relative to that language's root; and each page of another language points Material's ``base``
(where the search index is fetched from) at its language's root. Bytes stay reproducible.
"""
from __future__ import annotations

import json
import os
import re
from pathlib import Path

from mkdocs.plugins import event_priority

from mdof.i18n import DEFAULT, LANGUAGES

_BASE = re.compile(r'("base": ")([^"]*)(")')
_DISPLAY = re.compile(r"\\\[.*?\\\]|\$\$.*?\$\$", re.S)
_INLINE = re.compile(r"\\\((.*?)\\\)", re.S)


def plain(text: str) -> str:
    """A search snippet without raw TeX: display formulas dropped, inline ones as bare symbols."""
    def inline(m):
        tex = re.sub(r"\\[,;!: ]", " ", m.group(1))
        tex = re.sub(r"\\(?:mathbf|mathcal|text|mathrm|left|right|tfrac|frac|dot|ddot)\b", "", tex)
        tex = re.sub(r"\\([A-Za-z]+)", lambda g: _GREEK.get(g.group(1), ""), tex)
        return re.sub(r"[{}^_\\]", "", tex)
    return " ".join(_INLINE.sub(inline, _DISPLAY.sub(" ", text)).split())


_GREEK = {"theta": "θ", "omega": "ω", "alpha": "α", "delta": "δ", "phi": "φ", "Delta": "Δ", "sum": "Σ",
          "partial": "∂", "approx": "≈", "cdot": "·", "quad": " "}


@event_priority(-100)  # after the search plugin and mkdocs-static-i18n have written the index
def on_post_build(config, **kwargs):
    site = Path(config["site_dir"])
    index = site / "search" / "search_index.json"
    if not index.is_file():
        return
    data = json.loads(index.read_text(encoding="utf-8"))
    others = [lang for lang in LANGUAGES if lang != DEFAULT]
    parts = {lang: [] for lang in LANGUAGES}
    for doc in data["docs"]:
        lang = next((x for x in others if doc["location"].startswith(f"{x}/")), DEFAULT)
        if lang != DEFAULT:
            doc = dict(doc, location=doc["location"][len(lang) + 1:])
        parts[lang].append(dict(doc, text=plain(doc.get("text", ""))))
    for lang in LANGUAGES:
        folder = site / "search" if lang == DEFAULT else site / lang / "search"
        folder.mkdir(parents=True, exist_ok=True)
        out = dict(data, docs=parts[lang], config=dict(data["config"], lang=[lang]))
        (folder / "search_index.json").write_text(json.dumps(out, ensure_ascii=False, separators=(",", ":")),
                                                 encoding="utf-8")
        if lang == DEFAULT:
            continue
        root = site / lang
        for page in root.rglob("*.html"):
            text = page.read_text(encoding="utf-8")
            rel = os.path.relpath(root, page.parent).replace(os.sep, "/")
            new = _BASE.sub(lambda m: m.group(1) + rel + m.group(3), text, count=1)
            if new != text:
                page.write_text(new, encoding="utf-8")
