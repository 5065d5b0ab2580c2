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

What is loaded is a *visit* (:data:`VISITS`): a language's pages but its print page at one
width, or its print page, which holds the whole report (every formula of every page: 5 s of a
unit's 20 on a quiet machine). The print page is loaded twice per language, not at every
width: once on screen at 1280 px and then resized to 768 and 390 px, as its formulas do not
depend on the width (MathJax breaks none on it and the site's fitting of wide formulas skips
it, :func:`_fixed_width`; measured: every value the tests read the same as when it is loaded
at each width), and once in print media at A4's text width, where it is loaded afresh (a
numbered formula's glyph scale is fixed when it is typeset: typeset on screen, it measures the
screen's). A unit at a screen width is its language's visit at that width with the print page's
record at that width put in its place.

The print page's screen visit is also where the PDFs are printed (tests/test_pdf.py): the page
``make pdf`` prints is the print page loaded on screen at 1280 px, and that tab, set back to
make_pdf's window once its records are read, is printed by make_pdf's own code
(``make_pdf._print_page``: the same two passes, the same bytes of every sheet's content as
``print_pdfs`` gives). The report's largest page was loaded and typeset once more per language
for the PDF alone.

Under pytest-xdist a visit is seen by the first worker that asks for it, under a lock in the
run's folder (as ``real_build`` is built), and written there as JSON for the others; a worker
asking for several visits sees first those no one is seeing (so that two workers share the work
rather than wait for each other). Each record keeps the ``base`` of the server that served it:
each worker serves the site on a port of its own.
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
#: What is loaded, a visit per unit: ``(lang, width)`` is every page of ``lang`` but its print
#: page; ``(lang, "print")`` its print page, on screen at every width and in print media.
VISITS = UNITS


def seen(browser, server, units) -> dict[tuple[str, object], dict]:
    """The census of each unit ``(lang, width)`` (``width`` in :data:`WIDTHS` or ``"print"``):
    ``{"lang", "width", "base", "pages": [record, …]}``, one record per page (see :func:`look`),
    in the order of ``pages_of``.

    A unit at a screen width needs two visits: its own and the print page's."""
    from test_browser import pages_of

    _, site = server
    needed = [visit for lang, width in units for visit in ((lang, width), (lang, "print"))]
    visits = _visits(browser, server, needed)
    out = {}
    for lang, width in dict.fromkeys(units):
        if width == "print":
            out[(lang, width)] = visits[(lang, width)]
            continue
        own, paper = visits[(lang, width)], visits[(lang, "print")]
        order = {rel: k for k, rel in enumerate(pages_of(site, lang))}
        pages = sorted([*own["pages"], paper["screens"][str(width)]], key=lambda r: order.get(r["page"], len(order)))
        out[(lang, width)] = dict(own, pages=pages)
    return out


def _visits(browser, server, visits) -> dict[tuple[str, object], dict]:
    """What each visit saw (:data:`VISITS`). A visit another worker is seeing is waited for;
    while it waits, this worker sees a visit no one has seen yet (a full run needs them all), so
    that neither idles."""
    visits = list(dict.fromkeys(visits))
    out: dict = {}
    while True:
        for visit in visits:
            if visit not in out:
                record = _visit(browser, server, visit, blocking=False)
                if record is not None:
                    out[visit] = record
        waiting = [visit for visit in visits if visit not in out]
        if not waiting:
            return {visit: out[visit] for visit in visits}
        if not any(_visit(browser, server, other, blocking=False, stolen=True) is not None
                   for other in VISITS if other not in browser.census and other not in waiting):
            out[waiting[0]] = _visit(browser, server, waiting[0], blocking=True)


def _visit(browser, server, unit, blocking: bool, stolen: bool = False):
    """What the visit ``unit`` saw, seen now or read; None when another worker holds it (not
    ``blocking``). A visit ``stolen`` (seen while waiting for another) that fails fails no test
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
                    record = look(browser, server, lang, width, folder)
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


#: Resolves once the page has drawn two frames (after a resize: what reacts to it has run).
FRAMES = "() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))"
#: Whether the page's formulas are laid out the same at every width: on the print page MathJax
#: breaks no formula (mathjax-config.js: displayOverflow) and fitWideFormulas fits none.
FIXED_WIDTH = ("() => !!document.querySelector('.print-page')"
               " && MathJax.config.output.displayOverflow !== 'linebreak'")


def look(browser, server, lang: str, width, folder: Path) -> dict:
    """Open every page of the visit ``(lang, width)`` (:data:`VISITS`) in one browser tab, one
    after the other, as a reader follows links (a page a tab of its own cost a renderer process
    each: twice the CPU), and collect, once every image is loaded and every formula typeset, what
    the tests read. A page is a document of its own: its scripts run afresh, and what the site
    serves is cached as a reader's browser caches it. The print page's visit also prints the
    language's PDF into ``folder`` (its record's ``"pdf"``: :func:`printed_pdf`)."""
    from test_browser import ARTIFACTS, pages_of

    base, site = server
    paper = width == "print"
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / "figures").mkdir(parents=True, exist_ok=True)
    if paper:
        screen = _tab(browser, {"width": WIDTHS[-1], "height": HEIGHTS.get(WIDTHS[-1], 900)})
        try:
            record = _open(screen, base, print_page(lang))
            if not screen.evaluate(FIXED_WIDTH):
                raise AssertionError(f"{print_page(lang)}: its formulas now depend on the width, and the census "
                                     "resizes it instead of loading it at each width (tests/census.py)")
            screens = {}
            for w in sorted(WIDTHS, reverse=True):  # the widest first: it was loaded at that width
                screen.set_viewport_size({"width": w, "height": HEIGHTS.get(w, 900)})
                screen.evaluate(FRAMES)
                screens[str(w)] = dict(record, **_read(screen, lang, w, print_page(lang)), base=base)
            pdf = printed_pdf(screen, lang, folder)
        finally:
            screen.context.close()
        printed = _tab(browser, {"width": PRINT_WIDTH, "height": 1000}, media="print")
        try:
            record = _open(printed, base, print_page(lang))
            record.update(_read(printed, lang, width, print_page(lang)), base=base)
            printed.screenshot(path=str(ARTIFACTS / f"print-{lang}-a4.png"))
            for k, handle in enumerate(printed.query_selector_all("article figure")[:PRINT_SHOTS]):
                handle.screenshot(path=str(ARTIFACTS / "figures" / f"{lang}-print-{k + 1}.png"))
        finally:
            printed.context.close()
        return {"lang": lang, "width": width, "base": base, "pages": [record], "screens": screens, "pdf": str(pdf)}
    pages, shots = [], 0
    tab = _tab(browser, {"width": width, "height": HEIGHTS.get(width, 900)})
    try:
        for rel in pages_of(site, lang):
            if rel == print_page(lang):  # the print page's own visit
                continue
            record = _open(tab, base, rel)
            record.update(_read(tab, lang, width, rel), base=base)
            same = rel[len(lang) + 1:] if lang != "es" else rel
            if same == "lagrange/sistema_1.html":
                tab.screenshot(path=str(ARTIFACTS / f"legible-{lang}-{width}.png"), full_page=False)
            if width == 1280 and same in ("index.html", "fbd/sistema_2.html"):  # the home page and a derivation
                shots += 1
                shot = ARTIFACTS / f"{lang}-{shots}-{rel.replace('/', '_')}.png"
                tab.screenshot(path=str(shot), full_page=False)
                record["shots"].append(str(shot))
            if width == 390 and rel in ("lagrange/sistema_2.html", "en/examples/example_7_3.html"):
                tab.screenshot(path=str(ARTIFACTS / f"phone-{rel.replace('/', '_')}.png"), full_page=True)
            if same in FIGURE_PAGES:  # last: it scrolls the page
                for k, handle in enumerate(tab.query_selector_all("article figure")[:FIGURE_SHOTS]):
                    handle.scroll_into_view_if_needed()
                    handle.screenshot(path=str(ARTIFACTS / "figures" / f"{lang}-{width}-{same.replace('/', '_')}-{k + 1}.png"))
            pages.append(record)
    finally:
        tab.context.close()
    return {"lang": lang, "width": width, "base": base, "pages": pages}


#: The window of the page make_pdf prints (Playwright's default for a new page).
PDF_WINDOW = {"width": 1280, "height": 720}


def printed_pdf(screen, lang: str, folder: Path) -> Path:
    """``folder``/report-LANG.pdf, printed by make_pdf from ``screen``, the print page loaded
    on screen and typeset (at :data:`PDF_WINDOW`'s width, then read at the narrower ones): the
    tab is set back to make_pdf's window and handed to the code that prints a page make_pdf
    loaded (it switches the tab to print media; nothing of the census is read from it after)."""
    import time

    from conftest import tool

    make_pdf = tool("make_pdf")
    screen.set_viewport_size(PDF_WINDOW)
    screen.evaluate(FRAMES)
    return make_pdf._print_page(screen, lang, folder, time.monotonic())


def _tab(browser, viewport: dict, media: str | None = None):
    """A tab of a browser context of its own at ``viewport``, which records the console errors
    and the requests of the page it shows in ``tab.log`` (emptied by :func:`_open`)."""
    context = browser.new_context(viewport=viewport)
    tab = context.new_page()
    if media:
        tab.emulate_media(media=media)
    tab.log = {"errors": [], "requests": []}
    tab.on("console", lambda m: tab.log["errors"].append(m.text) if m.type == "error" else None)
    tab.on("pageerror", lambda e: tab.log["errors"].append(str(e)))
    tab.on("request", lambda r: tab.log["requests"].append(r.url))
    return tab


def _open(tab, base: str, rel: str) -> dict:
    """Load ``rel`` in ``tab`` and wait for MathJax; its record, with the console errors and the
    requests of the load (lists the tab goes on filling: read once the page is seen)."""
    tab.log = {"errors": [], "requests": []}
    tab.goto(base + rel, wait_until="load")
    # Every measure is taken on the typeset page. The figures' rendered widths do not depend on
    # it (an <img>'s width is set by the column, and no page scrolls sideways, which
    # test_legibility asserts), but the formulas' do.
    tab.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30000)
    tab.evaluate("MathJax.startup.promise")
    return {"page": rel, "errors": tab.log["errors"], "requests": tab.log["requests"], "shots": []}


def _read(tab, lang: str, width, rel: str) -> dict:
    """What the tests read of the page ``tab`` shows, as laid out at ``width`` now."""
    from test_browser import IMAGES, MATH_STATE, PHONE_FORMULAS, SWITCHER
    from test_figure_legibility import PLACED
    from test_legibility import MEASURE

    out = {"math": tab.evaluate(MATH_STATE), "images": tab.evaluate(IMAGES),
           "switcher": tab.evaluate(SWITCHER), "measure": tab.evaluate(MEASURE),
           "placed": tab.evaluate(PLACED)}
    same = rel[len(lang) + 1:] if lang != "es" else rel
    if same == "index.html":
        out["nav"] = tab.evaluate(NAV)
    if width == 390 and not rel.endswith("print.html"):
        out["phone"] = tab.evaluate(PHONE_FORMULAS)
    return out
