"""Search per language, served and opened from disk (file://), with snippets in plain Unicode.

mdof.report.search_split splits the whole-site index into one per language (search/ for Spanish,
en/search/ for English), as JSON for a served site and as a script (search_index.js, Material's
offline plugin) for a site opened from disk, where the search worker runs in an iframe through
the iframe-worker shim the site serves itself (docs/assets/javascripts/iframe-worker/). The
snippets' TeX is plain text (ℒ for \\mathcal{L}, θ̇ for \\dot\\theta). The browser tests
search "Lagrange", a word of both languages, from a top page and a nested one of each language,
over file:// and over the local server, and check that no request leaves the site; one
screenshot per language from file:// lands in build/test-artifacts/.
"""
from __future__ import annotations

import hashlib
import json
import re
import time
from pathlib import Path

import pytest

from mdof.i18n import DEFAULT, LANGUAGES
from mdof.report.search_split import plain, split
from mdof.report.tex_plain import tex_text

from conftest import ROOT
from test_browser import ARTIFACTS

SHIM = "assets/javascripts/iframe-worker/shim.js"
RAW_TEX = re.compile(r"\\[A-Za-z(\[]|\$\$")


# --------------------------------------------------------------------------- snippets


@pytest.mark.parametrize("tex, text", [
    (r"\mathcal{L} = T - V", "ℒ = T - V"),                     # the Lagrangian, not the length L
    (r"\dot x", "ẋ"), (r"\ddot{x}_1", "ẍ₁"), (r"(L/2)\,\dot\theta^2", "(L/2) θ̇²"),
    (r"a\sin\theta", "a sin θ"), (r"\sin\theta \approx \theta", "sin θ ≈ θ"),
    (r"I_O = \tfrac1{12} m L^2 + m\left(\tfrac L2\right)^2", "I_O = 1/12 m L² + m(L/2)²"),
    (r"k\left(x_1 - \frac{2}{3} L\right)", "k(x₁ - 2/3 L)"), (r"\frac{x+1}{2}", "(x+1)/2"),
    (r"\mathbf{M}_\text{DCL} = \mathbf{R}\,\mathbf{M}_\text{Lag}", "M_DCL = R M_Lag"),
    (r"\det(\mathbf{K} - \omega^2 \mathbf{M}) = 0", "det(K - ω² M) = 0"),
    (r"\mathbf q = [q_1, \dots, q_n]^T", "q = [q₁, …, qₙ]ᵀ"), (r"k\,\Delta_{st} = m g", "k Δₛₜ = m g"),
    (r"\mathbf v_G = \boldsymbol\omega \times \mathbf r_{G/O}", "v_G = ω × r_G/O"), (r"90^\circ", "90°"),
    (r"\frac{1}{2} m L \ddot{\theta} \cos{\left(\theta \right)}", "1/2 m L θ̈ cos(θ)"),  # as SymPy writes it
    (r"\tfrac12 I_O\dot\theta^2", "1/2 I_O θ̇²"), (r"x_G^2", "x_G²"),
])
def test_inline_tex_becomes_plain_unicode(tex, text):
    assert tex_text(tex) == text


def test_snippet_drops_display_formulas_and_keeps_no_backslash():
    text = r"<p>El lagrangiano es \(\mathcal{L} = T - V\), con \(\foo{y}\) y \[\frac{d}{dt} x\] fin \(x\\)</p>"
    out = plain(text)
    assert out.startswith("<p>El lagrangiano es ℒ = T - V, con ") and "fin" in out and "\\" not in out


def test_split_moves_each_language_to_its_root():
    data = {"config": {"lang": ["es", "en"], "separator": "x"}, "docs": [
        {"location": "index.html", "title": "Inicio", "text": r"\(\dot x\)"},
        {"location": "en/index.html", "title": "Home", "text": "home"}]}
    parts = split(data)
    assert set(parts) == set(LANGUAGES)
    assert [d["location"] for d in parts[DEFAULT]["docs"]] == ["index.html"] and parts[DEFAULT]["docs"][0]["text"] == "ẋ"
    assert [d["location"] for d in parts["en"]["docs"]] == ["index.html"] and parts["en"]["config"]["lang"] == ["en"]


# --------------------------------------------------------------------------- the built site


def index_folder(site: Path, lang: str) -> Path:
    return site / "search" if lang == DEFAULT else site / lang / "search"


@pytest.mark.parametrize("lang", LANGUAGES)
def test_each_language_has_its_index_as_json_and_as_script(real_build, lang):
    """The script is the JSON, for this language only: written after the offline plugin's, which
    would hold the whole site (hook order: search_split at -150, the plugin at -100)."""
    site = real_build / "site"
    folder = index_folder(site, lang)
    text = (folder / "search_index.json").read_text(encoding="utf-8")
    assert (folder / "search_index.js").read_text(encoding="utf-8") == "var __index = " + text
    index = json.loads(text)
    root = site if lang == DEFAULT else site / lang
    assert index["config"]["lang"] == [lang] and len(index["docs"]) > 50
    for doc in index["docs"]:
        page = doc["location"].split("#")[0]
        assert (root / page).is_file() and not page.startswith(tuple(f"{x}/" for x in LANGUAGES)), doc["location"]
        assert not RAW_TEX.search(doc["text"]), (doc["location"], RAW_TEX.search(doc["text"]).group())
    texts = " ".join(d["text"] for d in index["docs"])
    assert "ℒ = T - V" in texts and "θ̇" in texts  # the Lagrangian and a rate, as on the pages


def test_the_shim_is_served_from_every_page(real_build):
    """Every page names the site's own copy of the shim, relative to where the page is (from any
    depth, in every language; so it also loads from file://), and nothing names unpkg.com."""
    from test_site import html_pages, refs, resolve
    site = real_build / "site"
    shim = (site / SHIM).resolve()
    pages = html_pages(site)
    assert len(pages) >= 30
    for page in pages:
        scripts = [a["src"] for tag, a in refs(page) if tag == "script" and "iframe-worker" in a["src"]]
        assert len(scripts) == 1 and resolve(page, scripts[0], site) == shim, (page, scripts)
        assert "unpkg.com" not in page.read_text(encoding="utf-8"), page
    assert (site / "assets/javascripts/iframe-worker/LICENSE").is_file()


def test_the_vendored_shim_is_the_recorded_release():
    """shim.js is iframe-worker's shim/index.js as SOURCE.txt records it (version and sha256)."""
    folder = ROOT / "docs" / "assets" / "javascripts" / "iframe-worker"
    source = (folder / "SOURCE.txt").read_text(encoding="utf-8")
    recorded = re.search(r"sha256 of shim\.js\s+([0-9a-f]{64})", source).group(1)
    assert hashlib.sha256((folder / "shim.js").read_bytes()).hexdigest() == recorded
    assert "MIT" in source and "Permission is hereby granted" in (folder / "LICENSE").read_text(encoding="utf-8")


# --------------------------------------------------------------------------- in the browser

START = [("es", "index.html"), ("es", "fbd/sistema_1.html"), ("en", "en/index.html"), ("en", "en/fbd/sistema_1.html")]


def search(browser, url: str, term: str):
    """Open ``url``, type ``term`` into the search box; the results, the time to the first one,
    every request, the failed ones and the console errors."""
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    requests, failed, errors = [], [], []
    page.on("request", lambda r: requests.append(r.url))
    page.on("requestfailed", lambda r: failed.append(r.url))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url, wait_until="load")
    page.click("input.md-search__input")
    started = time.monotonic()
    page.keyboard.type(term)  # key events, as a reader types: the search box listens to them
    page.wait_for_selector(".md-search-result__item", timeout=15000)
    elapsed = time.monotonic() - started
    found = page.evaluate("""() => [...document.querySelectorAll('.md-search-result__item a')].map(a =>
        ({href: a.href, text: a.textContent}))""")
    return page, found, elapsed, requests, failed, errors


@pytest.mark.parametrize("how", ["file", "http"])
@pytest.mark.parametrize("lang, start", START)
def test_search_finds_own_language_pages(browser, server, how, lang, start):
    base, site = server
    root = site.resolve().as_uri() + "/" if how == "file" else base
    url = (site / start).resolve().as_uri() if how == "file" else base + start
    page, found, elapsed, requests, failed, errors = search(browser, url, "Lagrange")
    try:
        if how == "file" and start in ("index.html", "en/index.html"):
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / f"search-file-{lang}.png"))
    finally:
        page.close()
    print(f"{how} {start}: {len(found)} results, first after {elapsed:.2f} s")
    assert found and all(f["href"].startswith(root) for f in found), [f["href"] for f in found][:3]
    english = [f["href"][len(root):].startswith("en/") for f in found]
    assert all(english) if lang == "en" else not any(english), [f["href"] for f in found][:5]
    for f in found:
        assert not RAW_TEX.search(f["text"]), f["text"][:120]
    assert any("ℒ = T - V" in f["text"] for f in found)  # the Lagrangian as the page writes it
    outside = [u for u in requests if not u.startswith((root, "data:", "blob:", "about:"))]
    assert not outside, outside
    loaded = {u.split("?")[0][len(root):] for u in requests if u.startswith(root)}
    index = ("search/" if lang == DEFAULT else f"{lang}/search/") + ("search_index.js" if how == "file" else "search_index.json")
    assert SHIM in loaded and index in loaded, sorted(loaded)
    if how == "file":
        # From disk, Material's language switcher cannot read sitemap.xml (no XHR on file://): it
        # then keeps its links, which already lead to the same page in the other language.
        failed = [u for u in failed if not u.endswith("/sitemap.xml")]
        errors = [e for e in errors if "sitemap.xml" not in e and e != "Failed to load resource: net::ERR_FAILED"]
    assert not failed and not errors, (failed, errors)
