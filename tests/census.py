"""What a reader's browser shows of the real site, seen once per run: the census the browser
tests read.

A unit of the census is one language at one width (390, 768 or 1280 px, screen media) or that
language's print page at A4's text width (``"print"``: print media). For a unit, every page is
loaded once in Chromium, as a reader opens it (``wait_until="load"``: every image in), MathJax
is waited for (its startup promise settles once every formula is typeset), and everything any
browser test reads of that page is collected in that one visit: console errors and requests,
the state of the formulas, the images and the language switcher (tests/test_browser.py), each
display formula's box and glyph size (tests/test_legibility.py), each figure's rendered width
(tests/test_figure_legibility.py), the formulas against a phone's column at 390 px, and the
screenshots they keep in build/test-artifacts/. The tests then assert on it, each with its own
message: the same page at the same width is no longer loaded and typeset by four tests.

Under pytest-xdist a unit is seen by the first worker that asks for it, under a lock in the
run's folder (as ``real_build`` is built), and written there as JSON for the others; a worker
asking for several units sees first those no one is seeing (so that two workers share the work
rather than wait for each other). URLs are kept with the ``base`` of the server that served
them: each worker serves the site on a port of its own.
"""
from __future__ import annotations

import fcntl
import hashlib
import json
import os
from pathlib import Path

import pytest

from mdof.i18n import LANGUAGES

#: The widths of the screens the tests read: a phone, a tablet, a laptop.
WIDTHS = (390, 768, 1280)
#: The viewport's height at each width (the phone's is a phone's; a height changes no width).
HEIGHTS = {390: 844}
#: A4's text width between make_pdf's margins (210 − 2 × 14 mm), in CSS px (96 per inch).
PRINT_WIDTH = round((210 - 28) / 25.4 * 96)
#: Pages whose figures are kept as screenshots at every width (the first FIGURE_SHOTS of each).
FIGURE_PAGES = ("fbd/sistema_2.html", "results/sistema_2.html", "examples/example_7_3.html")
FIGURE_SHOTS = 4
#: Figures of the print page kept as screenshots.
PRINT_SHOTS = 8

NAV = "() => [...document.querySelectorAll('nav.md-nav--primary a.md-nav__link[href]')].map(a => a.href)"


def print_page(lang: str) -> str:
    return "print.html" if lang == "es" else f"{lang}/print.html"


#: Every unit of the census: each language at each width, and its print page.
UNITS = [(lang, width) for width in (*WIDTHS, "print") for lang in LANGUAGES]


def seen(browser, server, units) -> dict[tuple[str, object], dict]:
    """The census of each unit ``(lang, width)`` (``width`` in :data:`WIDTHS` or ``"print"``):
    ``{"lang", "width", "base", "pages": [record, …]}``, one record per page (see :func:`look`).

    A unit another worker is seeing is waited for; while it waits, this worker sees a unit of
    :data:`UNITS` no one has seen yet (a full run needs them all), so that neither idles."""
    units = list(dict.fromkeys(units))
    out: dict = {}
    while True:
        for unit in units:
            if unit not in out:
                record = _unit(browser, server, unit, blocking=False)
                if record is not None:
                    out[unit] = record
        waiting = [unit for unit in units if unit not in out]
        if not waiting:
            return {unit: out[unit] for unit in units}
        if not any(_unit(browser, server, other, blocking=False, stolen=True) is not None
                   for other in UNITS if other not in browser.census and other not in waiting):
            out[waiting[0]] = _unit(browser, server, waiting[0], blocking=True)


def _unit(browser, server, unit, blocking: bool, stolen: bool = False):
    """The census of ``unit``, seen now or read; None when another worker holds it (not
    ``blocking``). A unit ``stolen`` (seen while waiting for another) that fails fails no test
    of this one: its failure is written for the tests that read it."""
    memo = browser.census
    if unit in memo:
        return memo[unit]
    base, site = server
    lang, width = unit
    key = hashlib.sha256(str(Path(site).resolve()).encode()).hexdigest()[:12]
    folder = browser.folder / f"census-{key}"
    folder.mkdir(parents=True, exist_ok=True)
    done, failed = folder / f"{lang}-{width}.json", folder / f"{lang}-{width}.failed"
    with open(folder / f"{lang}-{width}.lock", "a") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        except BlockingIOError:  # another worker is seeing it: first see what no one is seeing
            return None
        try:
            if failed.exists():
                if stolen:
                    return None
                pytest.fail(failed.read_text(encoding="utf-8"), pytrace=False)
            if not done.exists():
                try:
                    record = look(browser, server, lang, width)
                except Exception as exc:
                    failed.write_text(f"the census of {lang} at {width} failed: {type(exc).__name__}: {exc}",
                                      encoding="utf-8")
                    if stolen:
                        return None
                    raise
                partial = done.with_suffix(f".{os.getpid()}.part")
                partial.write_text(json.dumps(record), encoding="utf-8")
                partial.replace(done)
            memo[unit] = json.loads(done.read_text(encoding="utf-8"))
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
    return memo[unit]


def look(browser, server, lang: str, width) -> dict:
    """Open every page of ``lang`` at ``width`` (each in a page of its own, in one browser
    context, so the site's scripts and fonts are cached as a reader's browser caches them) and
    collect, once every image is loaded and every formula typeset, what the tests read."""
    from test_browser import ARTIFACTS, IMAGES, MATH_STATE, PHONE_FORMULAS, SWITCHER, pages_of
    from test_figure_legibility import PLACED
    from test_legibility import MEASURE

    base, site = server
    paper = width == "print"
    rels = [print_page(lang)] if paper else pages_of(site, lang)
    viewport = {"width": PRINT_WIDTH, "height": 1000} if paper else {"width": width, "height": HEIGHTS.get(width, 900)}
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / "figures").mkdir(parents=True, exist_ok=True)
    context = browser.new_context(viewport=viewport)
    pages, shots = [], 0
    try:
        for rel in rels:
            page = context.new_page()
            errors, requests = [], []
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("request", lambda r: requests.append(r.url))
            try:
                if paper:
                    page.emulate_media(media="print")
                page.goto(base + rel, wait_until="load")
                # Every measure below is taken on the typeset page. The figures' rendered widths
                # do not depend on it (an <img>'s width is set by the column, and no page
                # scrolls sideways, which test_legibility asserts), but the formulas' do.
                page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30000)
                page.evaluate("MathJax.startup.promise")
                record = {"page": rel, "math": page.evaluate(MATH_STATE), "images": page.evaluate(IMAGES),
                          "switcher": page.evaluate(SWITCHER), "measure": page.evaluate(MEASURE),
                          "placed": page.evaluate(PLACED)}
                same = rel[len(lang) + 1:] if lang != "es" else rel
                if same == "index.html":
                    record["nav"] = page.evaluate(NAV)
                if width == 390 and not rel.endswith("print.html"):
                    record["phone"] = page.evaluate(PHONE_FORMULAS)
                record["shots"] = []
                if paper:
                    page.screenshot(path=str(ARTIFACTS / f"print-{lang}-a4.png"))
                    for k, handle in enumerate(page.query_selector_all("article figure")[:PRINT_SHOTS]):
                        handle.screenshot(path=str(ARTIFACTS / "figures" / f"{lang}-print-{k + 1}.png"))
                if same == "lagrange/sistema_1.html":
                    page.screenshot(path=str(ARTIFACTS / f"legible-{lang}-{width}.png"), full_page=False)
                if width == 1280 and same in ("index.html", "fbd/sistema_2.html"):  # the home page and a derivation
                    shots += 1
                    shot = ARTIFACTS / f"{lang}-{shots}-{rel.replace('/', '_')}.png"
                    page.screenshot(path=str(shot), full_page=False)
                    record["shots"].append(str(shot))
                if width == 390 and rel in ("lagrange/sistema_2.html", "en/examples/example_7_3.html"):
                    page.screenshot(path=str(ARTIFACTS / f"phone-{rel.replace('/', '_')}.png"), full_page=True)
                if not paper and same in FIGURE_PAGES:  # last: it scrolls the page
                    for k, handle in enumerate(page.query_selector_all("article figure")[:FIGURE_SHOTS]):
                        handle.scroll_into_view_if_needed()
                        handle.screenshot(path=str(ARTIFACTS / "figures" / f"{lang}-{width}-{same.replace('/', '_')}-{k + 1}.png"))
                record["errors"], record["requests"] = list(errors), list(requests)
            finally:
                page.close()
            pages.append(record)
    finally:
        context.close()
    return {"lang": lang, "width": width, "base": base, "pages": pages}
