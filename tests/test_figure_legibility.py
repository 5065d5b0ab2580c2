"""What a reader sees of the figures, measured: every word of every figure at least 9 px on a
phone (390 px), a tablet (768 px) and a laptop (1280 px), and at least 7 pt on paper.

A figure's words are paths in its SVG (``mdof.draw.save_svg``: text as paths): each is a group
``translate(…) scale(s -s)`` whose font size, in the SVG's units, is 100 × s (matplotlib's
``TextToPath`` draws glyphs at 100 units per em). As rendered, that size is multiplied by the
image's width on the page over its viewBox width. The smallest word of each figure placement is
measured in the browser, on every page of both languages, at the three widths (screen media) and
on the print page laid out at A4's text width (182 mm = 688 CSS px, print media; a CSS px on
paper is 0.75 pt). Screenshots of a page with free-body diagrams and plots at each width, and of
the print page, are kept in build/test-artifacts/figures/ to look at. The pages are seen
once for every browser test, in the census (tests/census.py): these tests read it.
"""
from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

from mdof.i18n import LANGUAGES

from census import PRINT_SHOTS, WIDTHS, seen
from test_browser import pages_of

#: The goal of issue 19: the smallest word of a figure, as rendered.
SCREEN_PX = 9.0
PAPER_PT = 7.0

_VIEWBOX = re.compile(r'<svg[^>]*\bviewBox="([-0-9.e ]+)"')
_TEXT = re.compile(r'<!-- (.*?) -->\s*<g (?:style="[^"]*" )?transform="[^"]*?scale\(([0-9.e-]+) -[0-9.e-]+\)"', re.S)


@lru_cache(maxsize=None)
def words_of(path: Path) -> tuple[float, tuple[tuple[float, str], ...]]:
    """The viewBox width of an SVG figure and each of its words: (font size in SVG units, text)."""
    text = path.read_text(encoding="utf-8")
    box = _VIEWBOX.search(text)
    width = float(box.group(1).split()[2])
    return width, tuple((100 * float(s), w) for w, s in _TEXT.findall(text))


PLACED = """() => [...document.querySelectorAll('article img')].map(i => {
  const r = i.getBoundingClientRect();
  return {src: i.currentSrc || i.src, width: r.width, shown: r.width > 0 && r.height > 0};
})"""


def _file(site: Path, base: str, url: str) -> Path:
    return site / unquote(urlparse(url).path)[len(urlparse(base).path):]


def smallest_words(placed: list[dict], site: Path, base: str, rel: str) -> list[dict]:
    """Each figure shown on the page (SVG images with words, as :data:`PLACED` found them): its
    file, the px of its smallest word."""
    out = []
    for img in placed:
        if not img["shown"] or not img["src"].endswith(".svg"):
            continue
        path = _file(site, base, img["src"])
        width, words = words_of(path)
        if not words:
            continue
        size, word = min(words)
        out.append({"page": rel, "figure": path.relative_to(site).as_posix(),
                    "px": size * img["width"] / width, "word": word})
    return out


def measure_screens(browser, server, widths=WIDTHS, langs=LANGUAGES) -> dict[int, list[dict]]:
    """Every figure placement of every page of ``langs`` at each width: its smallest word (px).
    The pages are the census's (tests/census.py), which also keeps the screenshots of a page with
    free-body diagrams and plots at each width."""
    _, site = server
    census = seen(browser, server, [(lang, width) for width in widths for lang in langs])
    found = {}
    for width in widths:
        found[width] = []
        for lang in langs:
            unit = census[(lang, width)]
            assert [r["page"] for r in unit["pages"]] == pages_of(site, lang)
            for record in unit["pages"]:
                if not record["page"].endswith("print.html"):
                    found[width] += smallest_words(record["placed"], site, record["base"], record["page"])
    return found


def measure_print(browser, server, lang: str, shots: int = 0) -> list[dict]:
    """Every figure of the print page of ``lang`` laid out at A4's text width (print media), as
    the census saw it (once its formulas were typeset, as make pdf prints it); the census keeps
    its first ``census.PRINT_SHOTS`` figures as screenshots."""
    _, site = server
    assert shots <= PRINT_SHOTS, (shots, PRINT_SHOTS)
    unit = seen(browser, server, [(lang, "print")])[(lang, "print")]
    [record] = unit["pages"]
    return smallest_words(record["placed"], site, unit["base"], record["page"])


@pytest.mark.parametrize("width", WIDTHS)
def test_every_figure_word_is_legible_on_screen(browser, server, width):
    found = measure_screens(browser, server, widths=(width,))[width]
    assert len(found) > 20, found  # every system page has its figures
    small = sorted((f for f in found if f["px"] < SCREEN_PX), key=lambda f: f["px"])
    assert not small, (f"{len(small)} of {len(found)} figure placements at {width} px have words under "
                       f"{SCREEN_PX} px, the smallest {small[0]['px']:.1f} px: "
                       + "; ".join(f"{f['page']} {f['figure']} {f['px']:.1f} px {f['word']!r}" for f in small[:6]))


@pytest.mark.parametrize("lang", LANGUAGES)
def test_every_figure_word_is_legible_on_paper(browser, server, lang):
    found = measure_print(browser, server, lang, shots=8)
    assert len(found) > 20, found
    pt = [dict(f, pt=0.75 * f["px"]) for f in found]
    small = sorted((f for f in pt if f["pt"] < PAPER_PT), key=lambda f: f["pt"])
    assert not small, (f"{len(small)} of {len(pt)} figures on paper have words under {PAPER_PT} pt, the "
                       f"smallest {small[0]['pt']:.1f} pt: "
                       + "; ".join(f"{f['figure']} {f['pt']:.1f} pt {f['word']!r}" for f in small[:6]))


# ------------------------------------------------------------------ the figures themselves, no browser


def _smallest_and_width(path: Path) -> tuple[float, float]:
    width, words = words_of(path)
    return min(words)[0], width / 72


@pytest.mark.parametrize("stem", ["sistema_2", "example_7_3"])
def test_free_bodies_of_a_chain_stack_for_a_phone(tmp_path, stem):
    """sistema_2 (a rod and two blocks, one figure) and example_7_3 (a cart and two bars, one
    figure per body, whose effective forces are the longest labels), each figure as the page
    draws it (draw.free_body_groups): one wider than a phone's page, drawn for a narrow page,
    fits 4.9 in with its labels at least 10 pt, the same bytes when drawn again."""
    from conftest import ROOT, drawn, free_body_route
    from mdof import draw
    from mdof.draw.layout import NARROW
    from mdof.draw.style import SMALL

    fbd = free_body_route(ROOT / "derivations" / "systems" / f"{stem}.yaml")  # the process's: read only
    groups = draw.free_body_groups(fbd)
    assert (len(groups) > 1) == (stem == "example_7_3"), groups
    stacked = []
    for g, names in enumerate(groups):
        # the wide figure as the process drew it for the drawing tests (tests/conftest.py)
        wide = draw.save_svg(drawn(fbd, "free bodies", "es", tuple(names)), tmp_path / f"w{g}.svg", svg_id="f")
        if _smallest_and_width(wide)[1] <= NARROW + 0.2:  # it fits a phone as it is: no narrow arrangement
            continue
        saved = []
        for k in range(2):
            with draw.narrow_page():
                saved.append(draw.save_svg(draw.plot_free_bodies(fbd, lang="es", bodies=names),
                                           tmp_path / f"n{g}-{k}.svg", svg_id="f"))
        small, inches = _smallest_and_width(saved[0])
        assert small >= SMALL and inches <= NARROW + 0.2, (names, small, inches)
        assert saved[0].read_bytes() == saved[1].read_bytes(), names
        stacked.append(names)
    assert stacked, "no free-body figure of the page is wider than a phone's: the test tests nothing"


def test_a_plot_of_modes_puts_its_legend_under_the_bars_for_a_phone(tmp_path):
    import numpy as np

    from mdof import draw
    from mdof.draw.layout import NARROW, WIDE

    def modes():
        return draw.plot_modes(np.array([3.2, 7.5, 12.0]), np.eye(3) + 0.3, ["$x_1$", "$\\theta$", "$x_2$"],
                               lang="en", units=["m", "rad", "m"]).figure

    wide = draw.save_svg(modes(), tmp_path / "wide.svg", svg_id="m")
    with draw.narrow_page():
        narrow = draw.save_svg(modes(), tmp_path / "narrow.svg", svg_id="m")
    (small_w, w), (small_n, n) = _smallest_and_width(wide), _smallest_and_width(narrow)
    assert n <= NARROW + 0.2 < w <= WIDE, (n, w)
    assert min(small_w, small_n) >= 10


def test_a_wide_figure_is_emitted_with_its_narrow_arrangement(tmp_path, monkeypatch, capsys):
    """literate.figure: a figure wider than a phone's page gets a narrow arrangement beside it
    (name.narrow.lang.svg, drawn within draw.narrow_page), classes for the stylesheet; a figure
    that fits a phone is one image, as before."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from mdof.draw import page_width
    from mdof.report import literate

    monkeypatch.setenv(literate.ENV_FIGURES, str(tmp_path))
    monkeypatch.setenv(literate.ENV_STEM, "unit")

    def draw(lang):
        fig = Figure(figsize=(min(8.0, page_width() - 0.4), 3))
        fig.add_subplot().plot([0, 1], [1, 0])
        return fig

    def small(lang):
        fig = Figure(figsize=(3, 2))
        fig.add_subplot().plot([0, 1], [1, 0])
        return fig

    literate.figure("wide", draw, caption="A")
    literate.figure("small", small, caption="B")
    out = capsys.readouterr().out
    assert '![A](@figures/unit/wide.en.svg){ .figure-wide data-gallery="unit.wide" }' in out
    assert '![A](@figures/unit/wide.narrow.en.svg){ .figure-narrow data-gallery="unit.wide.narrow" }' in out
    assert '![B](@figures/unit/small.en.svg){ data-gallery="unit.small" }\n' in out and "small.narrow" not in out
    from mdof.draw.svg import width_of
    assert width_of(tmp_path / "unit" / "wide.narrow.es.svg") < 5 < width_of(tmp_path / "unit" / "wide.es.svg")
    assert not (tmp_path / "unit" / "small.narrow.es.svg").exists()
