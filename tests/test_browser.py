"""The site in a real browser: Debian's Chromium driven by Playwright, over a local server.

For every page of both languages: no console error, every formula typeset by MathJax (no raw
TeX left, no MathJax error), every image loaded, the language switcher leading to the same page
in the other language, and no request leaving the local server. The navigation reaches every
page; search finds a Spanish and an English term. Two screenshots per language are kept in
build/test-artifacts/. Without Chromium these tests skip, except in CI (CI=true), where a missing
browser is a failure: .ci/run installs it.

One Chromium serves every browser test of a worker (the ``browser`` fixture of
tests/conftest.py), and each page is loaded and typeset once per language and width for all of
them (the census, tests/census.py; the print page, whose formulas do not depend on the width,
once on screen and read at each width, and once in print media): the tests here, in
test_legibility and in test_figure_legibility assert on what it saw. A test that acts on a page (searching, opening it
from disk) opens its own.
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

from mdof.i18n import LANGUAGES

from census import seen
from conftest import ROOT, tool

CHROMIUM = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
ARTIFACTS = ROOT / "build" / "test-artifacts"
#: ``--js-flags=--max-opt=1``: V8 runs the pages' scripts in its interpreter and its baseline
#: compiler (Sparkplug) only, without its optimizing compilers (Maglev, TurboFan). A page of the
#: census lives about a second and its code is thrown away with it: the optimizing compilers'
#: work (a tenth of Chromium's CPU in a unit, on background threads) did not pay for itself. What
#: a script computes is the same in every tier (the census' records of a unit are the same with
#: and without it); only how fast it runs changes.
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--js-flags=--max-opt=1"]


def pages_of(site: Path, lang: str) -> list[str]:
    """Site-relative paths of the HTML pages of one language (404 left out)."""
    root = site / "en" if lang == "en" else site
    out = []
    for p in sorted(root.rglob("*.html")):
        rel = p.relative_to(site).as_posix()
        if "assets/" in rel or rel.endswith("404.html") or (lang == "es" and rel.startswith("en/")):
            continue
        out.append(rel)
    return out


def need_chromium() -> None:
    """Skip without Chromium on a user's machine; fail in CI, where .ci/run installs it."""
    if CHROMIUM is None:
        if os.environ.get("CI"):
            pytest.fail("Chromium is missing in CI: .ci/run must install Debian's chromium")
        pytest.skip("Debian's chromium is not installed (apt-get install chromium); browser tests skipped")


#: How long a page may take to load (ms). The print pages hold every figure and formula of the
#: report and take 8–15 s to load on a busy 2-core machine; Playwright's default of 30 s made
#: the browser tests fail under load (they measure what a reader sees, not how fast).
PAGE_TIMEOUT = 120_000


class _Browser:
    """The browser, whose pages wait up to :data:`PAGE_TIMEOUT` for a navigation or an action,
    with what it has seen of the site (tests/census.py): ``folder`` is the run's folder, where
    the census is shared by the pytest-xdist workers, and ``census`` the visits this worker has
    read."""

    def __init__(self, browser, folder: Path):
        self._browser = browser
        self.folder = folder
        self.census: dict = {}

    def new_page(self, **options):
        page = self._browser.new_page(**options)
        page.set_default_timeout(PAGE_TIMEOUT)
        page.set_default_navigation_timeout(PAGE_TIMEOUT)
        return page

    def new_context(self, **options):
        context = self._browser.new_context(**options)
        context.set_default_timeout(PAGE_TIMEOUT)
        context.set_default_navigation_timeout(PAGE_TIMEOUT)
        return context

    def __getattr__(self, name):
        return getattr(self._browser, name)


def launched(folder: Path):
    """Chromium, launched once for the whole run by each pytest-xdist worker (the ``browser``
    fixture of tests/conftest.py): every browser test of every module shares it."""
    need_chromium()
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        try:
            yield _Browser(b, folder)
        finally:
            b.close()


def served(real_build: Path):
    """The real site served on 127.0.0.1 (the ``server`` fixture of tests/conftest.py, once per
    worker); yields ``(base, site)``."""
    make_pdf = tool("make_pdf")
    site = real_build / "site"
    with make_pdf.serve(site) as base:
        yield base, site


def visit(browser, url: str):
    """Open a page, wait for MathJax, and return the page with its console errors and requests."""
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    errors, requests = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(url, wait_until="load")
    page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=20000)
    page.evaluate("MathJax.startup.promise")
    return page, errors, requests


MATH_STATE = """() => {
  const blocks = [...document.querySelectorAll('article .arithmatex')];
  const text = document.querySelector('article').innerText;
  return {
    blocks: blocks.length,
    typeset: blocks.filter(b => b.querySelector('mjx-container')).length,
    errors: document.querySelectorAll('mjx-merror, [data-mjx-error]').length,
    raw: /\\$\\$|\\\\frac|\\\\begin\\{/.test(text),
  };
}"""

IMAGES = """() => [...document.querySelectorAll('article img')].map(i => [i.getAttribute('src'), i.complete && i.naturalWidth > 0])"""

SWITCHER = """() => [...document.querySelectorAll('a[hreflang]')].map(a => [a.getAttribute('hreflang'), a.href])"""


@pytest.mark.parametrize("lang", LANGUAGES)
def test_every_page_in_the_browser(browser, server, lang):
    """Every page of ``lang`` at 1280 px, as the census saw it (loaded, every formula typeset)."""
    _, site = server
    census = seen(browser, server, [(lang, 1280)])[(lang, 1280)]
    other = "en" if lang == "es" else "es"
    pages = pages_of(site, lang)
    assert len(pages) >= 14
    assert [r["page"] for r in census["pages"]] == pages
    shots = []
    for record in census["pages"]:
        rel, errors, requests, math = record["page"], record["errors"], record["requests"], record["math"]
        base = record["base"]  # the server of the worker that saw it
        assert not errors, (rel, errors)
        assert math["typeset"] == math["blocks"] and math["errors"] == 0 and not math["raw"], (rel, math)
        images = record["images"]
        assert all(ok for _, ok in images), (rel, [s for s, ok in images if not ok])
        links = dict(record["switcher"])
        same = rel[3:] if lang == "en" else rel
        expected = base + (same if other == "es" else "en/" + same)
        assert links.get(other) == expected, (rel, links)
        outside = [u for u in requests if not u.startswith((base, "data:", "blob:", "about:"))]
        assert not outside, (rel, outside)
        shots += record["shots"]
    assert len(shots) == 2 and all(Path(s).is_file() for s in shots), shots  # the home page and a derivation


@pytest.mark.parametrize("lang", LANGUAGES)
def test_navigation_reaches_every_page(browser, server, lang):
    _, site = server
    census = seen(browser, server, [(lang, 1280)])[(lang, 1280)]
    base = census["base"]
    home = "index.html" if lang == "es" else "en/index.html"
    hrefs = next(r["nav"] for r in census["pages"] if r["page"] == home)
    reached = {h.split("#")[0][len(base):] for h in hrefs if h.startswith(base)}
    printable = {"print.html", "en/print.html"}  # the whole report on one page, for make pdf: not in the nav
    assert set(pages_of(site, lang)) - printable <= reached


@pytest.mark.parametrize("lang, term", [("es", "rigidez"), ("en", "stiffness")])
def test_search_finds_a_term(browser, server, lang, term):
    base, _ = server
    page, errors, requests = visit(browser, base + ("index.html" if lang == "es" else "en/index.html"))
    page.click("input.md-search__input")
    page.keyboard.type(term)  # key events, as a reader types: the search box listens to them
    page.wait_for_selector(".md-search-result__item", timeout=15000)
    results = page.locator(".md-search-result__item").count()
    outside = [u for u in requests if not u.startswith((base, "data:", "blob:", "about:"))]
    page.close()
    assert results > 0 and not outside and not errors


#: At 390 px (a phone): each display formula's drawn width against the text column, whether its
#: equation number (MathJax's ``svg[data-labels]``) lies inside the formula's own visible box
#: (its block clips what scrolls) and the window, and whether the page itself scrolls sideways.
PHONE_FORMULAS = """() => {
  const column = document.querySelector('article');
  const style = getComputedStyle(column), box = column.getBoundingClientRect();
  const left = box.left + parseFloat(style.paddingLeft), right = box.right - parseFloat(style.paddingRight);
  const out = {column: right - left, blocks: 0, wide: [], numbers: 0, hidden: [], scrolls: false};
  document.querySelectorAll('article div.arithmatex').forEach((block, i) => {
    out.blocks += 1;
    let lo = Infinity, hi = -Infinity;
    for (const svg of block.querySelectorAll('mjx-container svg')) {
      const r = svg.getBoundingClientRect();
      if (r.width > 0) { lo = Math.min(lo, r.left); hi = Math.max(hi, r.right); }
    }
    if (hi - lo > right - left + 1 || block.scrollWidth > block.clientWidth + 1)
      out.wide.push([i, Math.round(hi - lo)]);
    const shown = block.getBoundingClientRect();
    for (const label of block.querySelectorAll('svg[data-labels]')) {
      const r = label.getBoundingClientRect();
      out.numbers += 1;
      // on screen: inside the formula's block (which clips what scrolls) and the window
      if (r.right > Math.min(shown.right, innerWidth) + 1 || r.left < Math.max(shown.left, 0) - 1)
        out.hidden.push([i, Math.round(r.left), Math.round(r.right)]);
    }
  });
  const root = document.scrollingElement;
  out.scrolls = Math.max(root.scrollWidth, document.body.scrollWidth) > innerWidth + 1;
  return out;
}"""


def test_display_formulas_fit_a_phone(browser, server):
    """At 390 px, at most 5 % of the display formulas of the site (both languages) are wider than
    the text column (MathJax 4 breaks them at the column: with 3.2.2 236 of 428 were), every
    equation number is on screen and no page scrolls sideways."""
    _, site = server
    blocks, wide, numbers, hidden, scrolling = 0, {}, 0, {}, []
    pages = [rel for lang in LANGUAGES for rel in pages_of(site, lang) if not rel.endswith("print.html")]
    census = seen(browser, server, [(lang, 390) for lang in LANGUAGES])
    phone = {r["page"]: r["phone"] for c in census.values() for r in c["pages"] if "phone" in r}
    assert sorted(phone) == sorted(pages), sorted(set(pages) ^ set(phone))
    for rel in pages:
        m = phone[rel]
        blocks += m["blocks"]
        numbers += m["numbers"]
        if m["wide"]:
            wide[rel] = m["wide"]
        if m["hidden"]:
            hidden[rel] = m["hidden"]
        if m["scrolls"]:
            scrolling.append(rel)
    too_wide = sum(len(v) for v in wide.values())
    assert blocks >= 300 and numbers >= 200, (blocks, numbers)  # the report's formulas were measured
    assert too_wide <= 0.05 * blocks, f"{too_wide} of {blocks} display formulas wider than the column: {wide}"
    assert not hidden, f"equation numbers off the screen: {hidden}"
    assert not scrolling, f"pages that scroll sideways at 390 px: {scrolling}"


#: Text with the letters of Spanish (and English) words, as a formula may hold them.
ACCENTED_TEX = [r"\text{péndulo, ñandú, Ángel, ¿qué?}", r"\textit{fricción}", r"\textbf{güira}"]
ACCENTED = """async () => {
  let errors = 0, typeset = 0;
  for (const tex of %s) {
    const node = await MathJax.tex2svgPromise(tex, {display: false});
    errors += node.querySelectorAll('mjx-merror, [data-mjx-error]').length;
    typeset += node.querySelector('svg') ? 1 : 0;
  }
  return {errors, typeset};
}""" % json.dumps(ACCENTED_TEX)


def test_the_site_typesets_from_disk_without_network(browser, real_build):
    """Opened from disk (file://) with every request that leaves the site refused, a page's
    formulas are all typeset (MathJax's startup promise settles: the speech worker that would
    block it is off) and nothing outside the site was asked for."""
    site = (real_build / "site").resolve()
    refused = []

    def only_the_site(route):
        url = route.request.url
        if url.startswith(site.as_uri() + "/") or url.startswith(("data:", "blob:", "about:")):
            route.continue_()
        else:
            refused.append(url)
            route.abort()

    for rel in ("lagrange/sistema_2.html", "en/examples/example_7_3.html"):
        page = browser.new_page(viewport={"width": 390, "height": 844})
        errors = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.route("**/*", only_the_site)
        try:
            page.goto((site / rel).as_uri(), wait_until="load")
            page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise")
            page.evaluate("MathJax.startup.promise")
            math = page.evaluate(MATH_STATE)
            version = page.evaluate("MathJax.version")
            # Words a model file may set in a formula (a unit, a label): Spanish letters in
            # upright, italic and bold text need the font's dynamic files, loaded from the site.
            words = page.evaluate(ACCENTED)
        finally:
            page.close()
        assert version.startswith("4."), version
        assert words == {"errors": 0, "typeset": len(ACCENTED_TEX)}, (rel, words)
        assert math["blocks"] > 10 and math["typeset"] == math["blocks"] and math["errors"] == 0, (rel, math)
        # Material's own fetch of sitemap.xml (for its language switcher) is one the browser
        # refuses from file:// whatever the site does: not an error of the formulas.
        errors = [e for e in errors if "sitemap.xml" not in e and e != "Failed to load resource: net::ERR_FAILED"]
        assert not errors, (rel, errors)
    assert not refused, refused
