"""What a reader sees, measured: formulas as large as the text around them, at every width.

At 390, 768 and 1280 px, on every page of both languages, every display formula has a
non-zero box and glyphs about the size of the body text (MathJax draws 1 em as 1000 SVG units,
so the rendered em is height × 1000 / viewBox height), and nothing makes the page itself
scroll sideways (a wide formula scrolls inside its own box). A screenshot of the assignment's
first Lagrange page at each width is kept in build/test-artifacts/ to look at.
"""
from __future__ import annotations

import pytest

from mdof.i18n import LANGUAGES

from test_browser import ARTIFACTS, browser, pages_of, server  # noqa: F401  (fixtures)

WIDTHS = (390, 768, 1280)

MEASURE = """() => {
  const body = parseFloat(getComputedStyle(document.querySelector('article p') || document.body).fontSize);
  const out = [];
  for (const d of document.querySelectorAll('article div.arithmatex')) {
    const svg = d.querySelector('mjx-container > svg');
    if (!svg) { out.push({tex: d.textContent.slice(0, 60), missing: true}); continue; }
    const r = svg.getBoundingClientRect();
    const vb = svg.viewBox.baseVal;
    // A numbered formula (\\tag) has no viewBox: its glyphs are scaled by the first group's
    // transform instead, from font units (1000 per em) to pixels.
    const scale = /scale\\(([0-9.e-]+)/.exec((svg.querySelector('g') || svg).getAttribute('transform') || '');
    const em = vb && vb.height ? r.height * 1000 / vb.height : (scale ? 1000 * parseFloat(scale[1]) : 0);
    out.push({tex: (d.querySelector('mjx-assistive-mml') || d).textContent.slice(0, 60),
              width: r.width, height: r.height, em: em, column: d.getBoundingClientRect().width});
  }
  return {body: body, formulas: out,
          overflow: document.documentElement.scrollWidth - document.documentElement.clientWidth};
}"""


@pytest.fixture(scope="module")
def measured(browser, server):
    """``measure(lang, width)``: :data:`MEASURE` on every page of ``lang`` at ``width`` px, as
    ``[(page, measures), …]``, each page loaded and typeset once for the module (a test that asks
    again reads what was measured: the 1280 px pages serve the legibility test and the test of
    the text column). The first Lagrange page is kept as a screenshot at each width."""
    base, site = server
    done: dict[tuple[str, int], list[tuple[str, dict]]] = {}

    def measure(lang: str, width: int) -> list[tuple[str, dict]]:
        if (lang, width) not in done:
            page = browser.new_page(viewport={"width": width, "height": 900})
            out = []
            try:
                for rel in pages_of(site, lang):
                    page.goto(base + rel, wait_until="load")
                    page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=20000)
                    page.evaluate("MathJax.startup.promise")
                    out.append((rel, page.evaluate(MEASURE)))
                    if rel.endswith("lagrange/sistema_1.html"):
                        ARTIFACTS.mkdir(parents=True, exist_ok=True)
                        page.screenshot(path=str(ARTIFACTS / f"legible-{lang}-{width}.png"), full_page=False)
            finally:
                page.close()
            done[(lang, width)] = out
        return done[(lang, width)]

    return measure


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("lang", LANGUAGES)
def test_every_display_formula_is_legible(measured, lang, width):
    bad, seen = [], 0
    for rel, m in measured(lang, width):
        assert m["overflow"] <= 1, (rel, width, "the page scrolls sideways by", m["overflow"])
        for f in m["formulas"]:
            seen += 1
            if f.get("missing") or f["width"] < 4 or f["height"] < 4 or f["em"] < 0.85 * m["body"]:
                bad.append((rel, f))
    assert seen > 100
    assert not bad, f"{len(bad)} of {seen} display formulas illegible at {width} px: {bad[:5]}"


def test_no_formula_is_wider_than_the_text_column_at_1280(measured):
    """Long formulas are broken into lines (mdof.report.lines.broken): none scrolls on a laptop."""
    wide = []
    for lang in LANGUAGES:
        for rel, m in measured(lang, 1280):
            if rel.endswith("print.html"):
                continue
            wide += [(rel, f["tex"], round(f["width"]), round(f["column"]))
                     for f in m["formulas"] if f.get("width", 0) > f.get("column", 1e9) + 1]
    assert not wide, wide[:5]


@pytest.mark.parametrize("lang", LANGUAGES)
def test_on_paper_formulas_fit_the_sheet_at_text_size(browser, server, lang):
    """The print page at A4's text width (182 mm, print media): every formula fits, none shrunk."""
    base, _ = server
    page = browser.new_page(viewport={"width": 688, "height": 1000})
    try:
        page.emulate_media(media="print")
        page.goto(base + ("print.html" if lang == "es" else "en/print.html"), wait_until="load")
        page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30000)
        page.evaluate("MathJax.startup.promise")
        m = page.evaluate(MEASURE)
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / f"print-{lang}-a4.png"))
    finally:
        page.close()
    assert len(m["formulas"]) > 100
    small = [f for f in m["formulas"] if f.get("missing") or f["em"] < 0.85 * m["body"]]
    wide = [f for f in m["formulas"] if f.get("width", 0) > f["column"] + 1]
    assert not small, small[:5]
    assert not wide, wide[:5]
