"""What a reader sees, measured: formulas as large as the text around them, at every width.

At 390, 768 and 1280 px, on every page of both languages, every display formula has a
non-zero box and glyphs about the size of the body text (MathJax draws 1 em as 1000 SVG units,
so the rendered em is height × 1000 / viewBox height), and nothing makes the page itself
scroll sideways (a wide formula scrolls inside its own box). A screenshot of the assignment's
first Lagrange page at each width is kept in build/test-artifacts/ to look at. The pages are
seen once for every browser test, in the census (tests/census.py): these tests read it.
"""
from __future__ import annotations

import pytest

from mdof.i18n import LANGUAGES

from census import WIDTHS, seen
from test_browser import pages_of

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


def measured(browser, server, lang: str, width) -> list[tuple[str, dict]]:
    """:data:`MEASURE` on every page of ``lang`` at ``width`` px (or on its print page, at A4's
    text width in print media: ``width="print"``), as ``[(page, measures), …]``, each page loaded
    and typeset once for the run (the census)."""
    _, site = server
    census = seen(browser, server, [(lang, width)])[(lang, width)]
    if width != "print":  # every page of the language was measured
        assert [r["page"] for r in census["pages"]] == pages_of(site, lang)
    return [(r["page"], r["measure"]) for r in census["pages"]]


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("lang", LANGUAGES)
def test_every_display_formula_is_legible(browser, server, lang, width):
    bad, counted = [], 0
    for rel, m in measured(browser, server, lang, width):
        assert m["overflow"] <= 1, (rel, width, "the page scrolls sideways by", m["overflow"])
        for f in m["formulas"]:
            counted += 1
            if f.get("missing") or f["width"] < 4 or f["height"] < 4 or f["em"] < 0.85 * m["body"]:
                bad.append((rel, f))
    assert counted > 100
    assert not bad, f"{len(bad)} of {counted} display formulas illegible at {width} px: {bad[:5]}"


def test_no_formula_is_wider_than_the_text_column_at_1280(browser, server):
    """Long formulas are broken into lines (mdof.report.lines.broken): none scrolls on a laptop."""
    wide = []
    seen(browser, server, [(lang, 1280) for lang in LANGUAGES])  # both, the unseen one first
    for lang in LANGUAGES:
        for rel, m in measured(browser, server, lang, 1280):
            if rel.endswith("print.html"):
                continue
            wide += [(rel, f["tex"], round(f["width"]), round(f["column"]))
                     for f in m["formulas"] if f.get("width", 0) > f.get("column", 1e9) + 1]
    assert not wide, wide[:5]


@pytest.mark.parametrize("lang", LANGUAGES)
def test_on_paper_formulas_fit_the_sheet_at_text_size(browser, server, lang):
    """The print page at A4's text width (182 mm, print media): every formula fits, none shrunk."""
    [(_, m)] = measured(browser, server, lang, "print")
    assert len(m["formulas"]) > 100
    small = [f for f in m["formulas"] if f.get("missing") or f["em"] < 0.85 * m["body"]]
    wide = [f for f in m["formulas"] if f.get("width", 0) > f["column"] + 1]
    assert not small, small[:5]
    assert not wide, wide[:5]
