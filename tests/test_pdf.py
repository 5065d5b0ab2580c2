"""make pdf: the whole report printed by headless Chromium, one PDF per language."""
from __future__ import annotations

import importlib.util

import pytest

from conftest import ROOT
from test_browser import need_chromium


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
        assert "Nombre del estudiante" in cover or "Student's name" in cover      # mkdocs.yml, extra.report
        assert "2025" in cover
        line = next(l for l in toc.splitlines() if part in l)
        number = int(re.findall(r"(\d+)\s*$", line)[0])
        assert part in pages[number - 1] and part not in "".join(pages[2:number - 1])   # the number is right
        assert re.search(re.escape(contents) + r".*\d+", toc)
