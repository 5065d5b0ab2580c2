"""Numbered equations and figures: the builder numbers the labels of each page in order, the text's
references get those numbers, and a page never shows a marker or a number that points nowhere."""
from __future__ import annotations

import re

import pytest

from mdof.i18n import LANGUAGES
from mdof.report.numbering import LabelError, label, ref, refs, resolve

TAG = re.compile(r"\\tag\{(\d+)\}")
CAPTION = re.compile(r"<figcaption[^>]*>\*\*(?:Figura|Figure) (\d+)\.\*\*")


def test_labels_are_numbered_in_order_and_references_get_the_numbers():
    text = (f"$$ a = 0 {label('a')} $$\n$$ b = 0 {label('b')} $$\n$$ c = 0 $$\n"
            f"From {refs('a', 'b')} and {ref('b')}; @@fig:one caption; see figure @fig:one, @@fig:two.")
    out = resolve(text, "es")
    assert out.count(r"\tag{1}") == 1 and out.count(r"\tag{2}") == 1 and r"\tag{3}" not in out
    assert "From (1)–(2) and (2);" in out
    assert "**Figura 1.** caption; see figure 1, **Figura 2.**" in out
    assert "**Figure 1.**" in resolve(text, "en")
    assert "@" not in out


def test_a_reference_to_a_missing_label_or_a_label_defined_twice_is_an_error():
    with pytest.raises(LabelError, match="'nowhere'"):
        resolve(f"$$ a {label('a')} $$ see {ref('nowhere')}", "en")
    with pytest.raises(LabelError, match="defined twice"):
        resolve(f"$$ a {label('a')} $$ $$ b {label('a')} $$", "en")
    with pytest.raises(LabelError, match="figure 'sketch'"):
        resolve("see figure @fig:sketch", "en")
    with pytest.raises(ValueError):
        label("no spaces")


def test_the_figure_links_placeholder_is_not_a_reference():
    assert resolve("![x](@figures/s/a.es.svg)", "es") == "![x](@figures/s/a.es.svg)"


def staged_pages(real_build):
    docs = real_build / "build" / "docs"
    out = {}
    for path in sorted(docs.rglob(f"*.{LANGUAGES[0]}.md")):
        name = path.relative_to(docs).as_posix()[: -len(f".{LANGUAGES[0]}.md")]
        if name == "print":
            continue
        out[name] = {lang: (docs / f"{name}.{lang}.md").read_text(encoding="utf-8") for lang in LANGUAGES}
    return out


def test_every_page_numbers_its_equations_and_figures_from_one_in_both_languages(real_build):
    pages = staged_pages(real_build)
    numbered = 0
    for name, texts in pages.items():
        seen = {}
        for lang, text in texts.items():
            assert "@@" not in text and "@eq:" not in text and "@fig:" not in text, (name, lang)
            tags = [int(n) for n in TAG.findall(text)]
            figures = [int(n) for n in CAPTION.findall(text)]
            assert tags == list(range(1, len(tags) + 1)), (name, lang, tags)
            assert figures == list(range(1, len(figures) + 1)), (name, lang, figures)
            assert text.count("<figcaption") == len(figures), (name, lang)  # every figure has its number
            seen[lang] = (tags, figures)
        assert len(set(map(repr, seen.values()))) == 1, (name, seen)  # the same numbers in every language
        numbered += bool(seen[LANGUAGES[0]][0])
    assert numbered >= 3 * 2 + 3  # free-body, Lagrange and results pages of both systems, one page per example


def test_the_lagrange_pages_refer_to_the_equation_they_fill_in(real_build):
    """'the terms of (n)': equation n is Lagrange's equation itself; 'equations (a)–(b),
    linearised': a … b are the equations of motion just derived, one per coordinate."""
    pages = staged_pages(real_build)
    lagrange = [name for name in pages if name.startswith("lagrange/") and not name.endswith("index")]
    assert len(lagrange) >= 2
    for name in lagrange:
        text = pages[name]["en"]
        blocks = {int(n): body for body, n in re.findall(r"\$\$(.*?)\\tag\{(\d+)\}\s*\$\$", text, re.S)}
        general = {int(n) for n in re.findall(r"the terms of \((\d+)\)", text)}
        assert len(general) == 1, name
        assert blocks[general.pop()].strip().endswith("= Q_i"), name
        coordinates = len(re.findall(r"\*\*Coordinate\*\*", text))
        first, last = map(int, re.search(r"Equations \((\d+)\)–\((\d+)\) (?:are linear already|in matrix form)", text).groups())
        assert last - first + 1 == coordinates, name
        assert all(re.search(r"= 0\s*(\\end\{aligned\})?\s*$", blocks[n].strip()) for n in range(first, last + 1)), name


def test_the_reactions_table_names_the_balance_each_reaction_comes_from(real_build):
    text = staged_pages(real_build)["fbd/sistema_2"]["es"]
    blocks = {int(n): body for body, n in re.findall(r"\$\$(.*?)\\tag\{(\d+)\}\s*\$\$", text, re.S)}
    rows = re.findall(r"^\| \$(O_x|O_y|N_\{b1\}|N_\{b2\})\$ \| \$\\sum F_(x|y)\$ \((\d+)\)", text, re.M)
    assert len(rows) == 4
    for reaction, axis, n in rows:
        assert rf"\sum F_{axis}" in blocks[int(n)] and reaction in blocks[int(n)], (reaction, n)


def test_the_downloaded_notebook_shows_the_numbers_of_the_pages(real_build):
    import json

    notebooks = sorted((real_build / "site" / "downloads").glob("*/*.ipynb"))
    assert len(notebooks) >= 2
    pages = staged_pages(real_build)
    for path in notebooks:
        raw = path.read_text(encoding="utf-8")
        assert "@@" not in raw and "@eq:" not in raw and "@fig:" not in raw, path.name
        outputs = [o for c in json.loads(raw)["cells"] for o in c.get("outputs", [])
                   if o.get("metadata", {}).get("lang") == "es"]
        captions = [int(n) for o in outputs for n in CAPTION.findall("".join(o["data"]["text/markdown"]))]
        on_pages = [int(n) for name, texts in pages.items() if path.stem in name for n in CAPTION.findall(texts["es"])]
        assert captions == on_pages and captions, path.name


def test_a_source_run_by_hand_numbers_as_it_goes():
    from mdof.report.numbering import Running

    run = Running()
    assert run(f"$$ a {label('a')} $$", None) == r"$$ a \tag{1} $$"
    assert run(f"see {ref('a')} and figure @fig:later", "en") == "see (1) and figure ?"
    assert run("@@fig:later caption", "en") == "**Figure 1.** caption"
