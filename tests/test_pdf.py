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


def test_one_pdf_per_language_with_the_whole_report(pdfs):
    from pypdf import PdfReader

    assert [p.name for p in pdfs] == ["report-es.pdf", "report-en.pdf"]
    readers = [PdfReader(p) for p in pdfs]
    counts = [len(r.pages) for r in readers]
    assert min(counts) >= 25 and abs(counts[0] - counts[1]) <= 3, counts
    texts = ["\n".join(page.extract_text() or "" for page in r.pages) for r in readers]
    for text, words in zip(texts, (("Introducción", "Ejemplos 7.3 y 7.6", "Impreso frente a derivado"),
                                   ("Introduction", "Examples 7.3 and 7.6", "Printed versus derived"))):
        for w in words:
            assert w in text
        for raw in ("$$", "\\frac", "\\begin{", "\\left"):
            assert raw not in text, raw          # every formula was typeset before printing
    # Page numbers in the footer: "n / total" on the last page.
    assert f"{counts[0]} / {counts[0]}" in (readers[0].pages[-1].extract_text() or "")
