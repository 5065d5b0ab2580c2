"""make pdf: the whole report printed by headless Chromium, one PDF per language."""
from __future__ import annotations

import importlib.util

import pytest

from conftest import ROOT
from test_browser import need_chromium

from mdof.report.site import cover_lines


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def pdfs(real_build, tmp_path_factory):
    need_chromium()
    out = tmp_path_factory.mktemp("pdf")
    return load("make_pdf").print_pdfs(real_build / "site", out)


@pytest.fixture(scope="module")
def page_texts(pdfs):
    """The text of every page of each PDF, extracted once for the module (pypdf reads a page in
    tenths of a second: the two tests read the same pages)."""
    from pypdf import PdfReader

    return [[page.extract_text() or "" for page in PdfReader(p).pages] for p in pdfs]


def report_config() -> dict:
    """``extra.report`` of the real mkdocs.yml (its ``!!python/name:`` tags read as nothing)."""
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_multi_constructor("tag:yaml.org,2002:python/name:", lambda loader, suffix, node: None)
    config = yaml.load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"), Loader=Loader)
    return (config.get("extra") or {}).get("report") or {}


def test_one_pdf_per_language_with_the_whole_report(pdfs, page_texts):
    assert [p.name for p in pdfs] == ["report-es.pdf", "report-en.pdf"]
    counts = [len(pages) for pages in page_texts]
    assert min(counts) >= 25 and abs(counts[0] - counts[1]) <= 3, counts
    texts = ["\n".join(pages) for pages in page_texts]
    for text, words in zip(texts, (("Introducción", "Ejemplos 7.3 y 7.6", "Impreso frente a derivado"),
                                   ("Introduction", "Examples 7.3 and 7.6", "Printed versus derived"))):
        for w in words:
            assert w in text
        for raw in ("$$", "\\frac", "\\begin{", "\\left"):
            assert raw not in text, raw          # every formula was typeset before printing
    # Page numbers in the footer: "n / total" on the last page.
    assert f"{counts[0]} / {counts[0]}" in page_texts[0][-1]


def test_the_pdf_has_a_cover_and_a_table_of_contents_with_page_numbers(page_texts):
    import re

    for pages, (contents, part) in zip(page_texts, (("Comparación de los métodos", "2.b.1 Sistema 1"),
                                           ("Comparison of the methods", "2.b.1 System 1"))):
        cover, toc = pages[0], pages[1]
        # The cover holds the fields mkdocs.yml's extra.report sets, and no placeholder for the
        # others (it printed "Nombre del estudiante", "Profesor: nombre del profesor", "2025").
        lang = "es" if pages is page_texts[0] else "en"
        for line in cover_lines(report_config(), lang).values():
            assert " ".join(line.split()) in " ".join(cover.split()), line
        assert not re.search(r"(?i)nombre del|student's name|professor's name", cover), cover
        assert not re.search(r"(?m)^\s*(19|20)\d\d\s*$", cover), cover  # a bare year is no date
        line = next(l for l in toc.splitlines() if part in l)
        number = int(re.findall(r"(\d+)\s*$", line)[0])
        assert part in pages[number - 1] and part not in "".join(pages[2:number - 1])   # the number is right
        assert re.search(re.escape(contents) + r".*\d+", toc)


def type_sizes(pdf, first: int = 2) -> dict[float, int]:
    """``{size in pt: characters}`` of the text on the pages from ``first`` (0-based: after the
    cover and the table of contents), each size the font's size times the text and the
    transformation matrices' vertical scale, rounded to 0.1 pt."""
    from pypdf import PdfReader

    sizes: dict[float, int] = {}

    def visit(text, cm, tm, font, size):
        if not text.strip():
            return
        a, b, c, d = (tm[0] * cm[0] + tm[1] * cm[2], tm[0] * cm[1] + tm[1] * cm[3],
                      tm[2] * cm[0] + tm[3] * cm[2], tm[2] * cm[1] + tm[3] * cm[3])
        pt = round(size * (c * c + d * d) ** 0.5, 1)
        sizes[pt] = sizes.get(pt, 0) + len(text.strip())

    for page in PdfReader(pdf).pages[first:]:
        page.extract_text(visitor_text=visit)
    return sizes


def test_the_body_text_is_set_at_10_to_11_pt(pdfs):
    """The size most of the text is set in (the body: paragraphs and lists) is a book's, 10–11 pt
    (it was about 8.6 pt: Material's print size, shrunk to the A4 sheet)."""
    for pdf in pdfs:
        sizes = type_sizes(pdf)
        body = max(sizes, key=sizes.get)
        assert 10.0 <= body <= 11.0, (pdf.name, body, sorted(sizes.items(), key=lambda kv: -kv[1])[:6])


def test_the_pdf_is_titled_as_the_report(pdfs):
    from pypdf import PdfReader

    from mdof.i18n import LANGUAGES, language

    for pdf, lang in zip(pdfs, LANGUAGES):
        title = PdfReader(pdf).metadata.title
        assert title == language(lang)["site_name"], (pdf.name, title)
        assert not title.startswith("Print")
