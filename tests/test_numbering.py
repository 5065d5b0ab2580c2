"""Numbered equations and figures: the builder numbers the labels by chapter through the whole
report (2.3, A.5: the chapters and their order are the navigation's), the text's references get
those numbers, each number names one formula or figure of the document (on the site as on paper),
every figure is cited by a sentence of its page, and a page never shows a marker or a number that
points nowhere."""
from __future__ import annotations

import json

import re

import pytest

from mdof.i18n import LANGUAGES
from mdof.report.numbering import LabelError, document, label, ref, refs, resolve, uncited
from mdof.report.systems import chapters

#: A number of the document: a chapter's (2, A) and the count in it.
NUMBER = r"([0-9]+|[A-Z]+)\.(\d+)"
TAG = re.compile(r"\\tag\{" + NUMBER + r"\}")
CAPTION = re.compile(r"<figcaption[^>]*>\*\*(?:Figura|Figure) " + NUMBER + r"\.\*\*")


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


def test_chapters_are_the_top_entries_of_the_navigation_in_order_the_annex_lettered():
    nav = [{"Intro": "index.md"},
           {"FBD": [{"Procedure": "fbd/index.md"}, {"System 1": "fbd/sistema_1.md"}]},
           {"Lagrange": [{"Procedure": "lagrange/index.md"}, {"System 1": "lagrange/sistema_1.md"}]},
           {"Comparison": "comparison.md"},
           {"Examples": [{"7.1": "examples/example_7_1.md"}, {"7.2": "examples/example_7_2.md"}]},
           {"About": "about.md"}, {"Checks": "about/checks.md"}]
    assert chapters(nav) == {"index": "1", "fbd/index": "2", "fbd/sistema_1": "2", "lagrange/index": "3",
                             "lagrange/sistema_1": "3", "comparison": "4", "examples/example_7_1": "A",
                             "examples/example_7_2": "A", "about": "B", "about/checks": "C"}
    # The numbers follow the navigation: Lagrange's method first makes it chapter 2.
    swapped = [nav[0], nav[2], nav[1], *nav[3:]]
    assert chapters(swapped)["lagrange/sistema_1"] == "2" and chapters(swapped)["fbd/sistema_1"] == "3"
    assert chapters(None) == {} and chapters([{"Empty": []}, {"Intro": "index.md"}]) == {"index": "1"}


def test_the_document_numbers_each_label_by_chapter_through_the_chapters_pages():
    a = f"$$ x {label('x')} $$ $$ y {label('y')} $$ @@fig:s A, figure @fig:s; {ref('y')}"
    b = f"@@fig:s B (figure @fig:s) @@fig:t C (figure @fig:t) $$ z {label('z')} $$ as {ref('z')}"
    c = f"$$ x {label('x')} $$ {ref('x')}"
    texts = {"fbd/b": b, "fbd/a": a, "lagrange/a": c, "examples/e": c, "hidden": a}
    order = ["fbd/a", "fbd/b", "lagrange/a", "examples/e"]
    found = document(order, {"fbd/a": "2", "fbd/b": "2", "lagrange/a": "3", "examples/e": "A"}, texts)
    assert found["fbd/a"] == {("eq", "x"): "2.1", ("eq", "y"): "2.2", ("fig", "s"): "2.1"}
    # the second page of the chapter goes on counting; its label s is its own figure
    assert found["fbd/b"] == {("fig", "s"): "2.2", ("fig", "t"): "2.3", ("eq", "z"): "2.3"}
    assert found["lagrange/a"] == {("eq", "x"): "3.1"} and found["examples/e"] == {("eq", "x"): "A.1"}
    assert found["hidden"] == {("eq", "x"): 1, ("eq", "y"): 2, ("fig", "s"): 1}  # no chapter: on its own
    out = resolve(b, "es", found["fbd/b"])
    assert out == r"**Figura 2.2.** B (figure 2.2) **Figura 2.3.** C (figure 2.3) $$ z \tag{2.3} $$ as (2.3)"
    assert resolve(a, "en", found["fbd/a"]).endswith("**Figure 2.1.** A, figure 2.1; (2.2)")
    # the order is the navigation's, not the order the pages come in
    backwards = document(list(reversed(order[:2])), {"fbd/a": "2", "fbd/b": "2"}, texts)
    assert backwards["fbd/b"][("fig", "s")] == "2.1" and backwards["fbd/a"][("fig", "s")] == "2.3"


def test_a_label_defined_twice_on_a_page_names_the_page():
    with pytest.raises(LabelError, match="defined twice") as caught:
        document(["p"], {"p": "1"}, {"p": f"$$ a {label('a')} $$ $$ b {label('a')} $$"})
    assert caught.value.page == "p"


def test_a_figure_is_cited_only_by_a_sentence_not_by_its_own_caption():
    caption = '<figcaption markdown="span">@@fig:{} {}</figcaption>'
    assert uncited(caption.format("a", "A (figure @fig:a).")) == ["a"]
    assert uncited("As figure @fig:a shows: " + caption.format("a", "A.")) == []
    assert uncited(caption.format("a", "A.") + " then figure @fig:a.") == []  # after the figure counts too
    assert uncited(caption.format("a", "A.") + caption.format("b", "B, beside figure @fig:a.")) == ["a", "b"]
    assert uncited("no figure here, see @eq:a") == []


def test_the_builder_refuses_a_page_with_a_figure_no_sentence_cites(tmp_path):
    from mdof.report.messages import BuildError
    from mdof.report.site import write_generated

    caption = '<figure markdown="span">\n<figcaption markdown="span">@@fig:plot A plot.</figcaption>\n</figure>'
    pages = {"results/x": {lang: caption for lang in LANGUAGES}}
    with pytest.raises(BuildError, match=r"x\.py: page 'results/x' \(es\): no sentence cites the figure 'plot' "
                                         r"\(write @fig:plot"):
        write_generated(tmp_path, pages, {"results/x": "x.py"}, set())
    assert not list(tmp_path.rglob("*.md"))  # nothing half-written
    cited = {"results/x": {lang: f"See figure @fig:plot.\n\n{caption}" for lang in LANGUAGES}}
    write_generated(tmp_path, cited, {"results/x": "x.py"}, set(),
                    {lang: {"results/x": {("fig", "plot"): "5.4"}} for lang in LANGUAGES})
    text = (tmp_path / "results" / "x.en.md").read_text(encoding="utf-8")
    assert "See figure 5.4." in text and "**Figure 5.4.** A plot." in text


def staged_order(real_build, pages):
    """The pages of the real build in the order of its navigation, and each page's chapter
    (the navigation the builder makes: mkdocs.yml has no nav of its own)."""
    from conftest import ROOT
    from mdof.report import systems
    from mdof.report.site import nav_pages

    nav = systems.navigation(systems.discover(ROOT / "derivations"), set(pages) | {"print"})[LANGUAGES[0]]
    return [p for p in nav_pages({"nav": nav}) if p in pages], chapters(nav)


def test_each_number_names_one_equation_or_figure_of_the_whole_report_in_both_languages(real_build):
    """By chapter, in the navigation's order: the equations and the figures of a chapter are
    counted 1, 2, … through its pages; the same numbers in every language."""
    pages = staged_pages(real_build)
    order, labels = staged_order(real_build, pages)
    seen = {}
    for lang in LANGUAGES:
        counts: dict[tuple[str, str], int] = {}
        seen[lang] = []
        for name in order:
            text = pages[name][lang]
            assert "@@" not in text and "@eq:" not in text and "@fig:" not in text, (name, lang)
            numbered = {"eq": TAG.findall(text), "fig": CAPTION.findall(text)}
            for kind, found in numbered.items():
                for chapter, n in found:
                    assert chapter == labels[name], (name, lang, kind, chapter)
                    counts[chapter, kind] = counts.get((chapter, kind), 0) + 1
                    assert int(n) == counts[chapter, kind], (name, lang, kind, f"{chapter}.{n}")
            assert text.count("<figcaption") == len(numbered["fig"]), (name, lang)  # every figure has its number
            seen[lang].append((name, numbered))
        assert {k for k, kind in counts if kind == "fig"} >= {"2", "5", "A"}, counts
        assert sum(n for (k, kind), n in counts.items() if kind == "fig") >= 20, counts
    assert len({repr(v) for v in seen.values()}) == 1  # the same numbers in every language
    assert set(pages) <= set(order)  # every page is in a chapter of the navigation


def test_the_print_page_numbers_as_the_site_each_number_once(real_build):
    pages = staged_pages(real_build)
    order, _ = staged_order(real_build, pages)
    for lang in LANGUAGES:
        text = (real_build / "build" / "docs" / f"print.{lang}.md").read_text(encoding="utf-8")
        for pattern in (TAG, CAPTION):
            printed = pattern.findall(text)
            assert printed == [n for name in order for n in pattern.findall(pages[name][lang])], lang
            assert len(printed) == len(set(printed)), lang  # no "Figura 1" seven times
        assert len(CAPTION.findall(text)) >= 20


def test_every_figure_is_cited_by_a_sentence_of_its_page(real_build):
    """Its number in the text of the page, outside every caption ("la figura 2.1", "Figure 5.3",
    "figures 2.1 and 2.2")."""
    for name, texts in staged_pages(real_build).items():
        for lang, text in texts.items():
            sentences = re.sub(r"<figcaption.*?</figcaption>", "", text, flags=re.S)
            for chapter, n in CAPTION.findall(text):
                number = re.escape(f"{chapter}.{n}")
                cited = rf"(?i)\bfigur(?:a|e|as|es)\s+(?:{NUMBER}\s*(?:,|y|and|–)\s*)*{number}(?!\d)"
                assert re.search(cited, sentences), (name, lang, f"{chapter}.{n}")


def test_a_title_numbered_by_hand_carries_the_chapter_number_of_the_navigation(real_build):
    """"# 2.b.1 Sistema 1 …" sits in chapter 2, "# A.1 …" in the annex A: the titles and the
    numbers of the equations and figures name the same chapters."""
    pages = staged_pages(real_build)
    order, labels = staged_order(real_build, pages)
    titled = 0
    for name in order:
        for lang, text in pages[name].items():
            number = re.search(r"(?m)^# ([0-9]+|[A-Z])\.", text)
            if number:
                titled += 1
                assert number.group(1) == labels[name], (name, lang, number.group(0))
    assert titled >= 2 * 14


def test_the_lagrange_pages_refer_to_the_equation_they_fill_in(real_build):
    """'the terms of (n)': equation n is Lagrange's equation itself; 'equations (a)–(b),
    linearised': a … b are the equations of motion just derived, one per coordinate."""
    pages = staged_pages(real_build)
    lagrange = [name for name in pages if name.startswith("lagrange/") and not name.endswith("index")]
    assert len(lagrange) >= 2
    for name in lagrange:
        text = pages[name]["en"]
        blocks = {n: body for body, n in re.findall(r"\$\$(.*?)\\tag\{(\d+\.\d+)\}\s*\$\$", text, re.S)}
        general = set(re.findall(r"the terms of \((\d+\.\d+)\)", text))
        assert len(general) == 1, name
        assert blocks[general.pop()].strip().endswith("= Q_i"), name
        coordinates = len(re.findall(r"\*\*Coordinate\*\*", text))
        first, last = re.search(r"Equations \((\d+\.\d+)\)–\((\d+\.\d+)\) (?:are linear already|in matrix form)",
                                text).groups()
        chapter, first = first.split(".")
        last_chapter, last = last.split(".")
        assert chapter == last_chapter and int(last) - int(first) + 1 == coordinates, name
        assert all(re.search(r"= 0\s*(\\end\{aligned\})?\s*$", blocks[f"{chapter}.{n}"].strip())
                   for n in range(int(first), int(last) + 1)), name


def test_the_reactions_table_names_the_balance_each_reaction_comes_from(real_build):
    text = staged_pages(real_build)["fbd/sistema_2"]["es"]
    blocks = {n: body for body, n in re.findall(r"\$\$(.*?)\\tag\{(2\.\d+)\}\s*\$\$", text, re.S)}
    rows = re.findall(r"^\| \$(O_x|O_y|N_\{b1\}|N_\{b2\})\$ \| \$\\sum F_(x|y)\$ \((2\.\d+)\)", text, re.M)
    assert len(rows) == 4
    for reaction, axis, n in rows:
        assert rf"\sum F_{axis}" in blocks[n] and reaction in blocks[n], (reaction, n)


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
        captions = [n for o in outputs for n in CAPTION.findall("".join(o["data"]["text/markdown"]))]
        on_pages = [n for name, texts in pages.items() if path.stem in name for n in CAPTION.findall(texts["es"])]
        assert captions == on_pages and captions, path.name


def test_a_source_run_by_hand_numbers_as_it_goes():
    from mdof.report.numbering import Running

    run = Running()
    assert run(f"$$ a {label('a')} $$", None) == r"$$ a \tag{1} $$"
    assert run(f"see {ref('a')} and figure @fig:later", "en") == "see (1) and figure ?"
    assert run("@@fig:later caption", "en") == "**Figure 1.** caption"


def test_a_notebook_numbered_again_gets_the_numbers_of_its_build(tmp_path):
    """The live preview stages every download at each build; a notebook numbered before
    (downloads._NUMBERED) is kept for the same text and numbers only."""
    import nbformat

    from mdof.report import downloads

    path = tmp_path / "n.ipynb"

    def numbers(n: str) -> dict:
        return {lang: {"p": {("eq", "a"): n}} for lang in ("es", "en")}

    def cell(text: str):
        return nbformat.v4.new_markdown_cell(text, metadata={"page": "p"})

    path.write_text(nbformat.writes(nbformat.v4.new_notebook(cells=[cell(r"$$ x \tag{@@eq:a} $$ (@eq:a)")])))
    first, moved = downloads.numbered_notebook(path, numbers("2.1")), downloads.numbered_notebook(path, numbers("2.7"))
    assert "2.1" in first and "2.7" in moved and "2.1" not in moved
    assert downloads.numbered_notebook(path, numbers("2.1")) == first
    path.write_text(nbformat.writes(nbformat.v4.new_notebook(cells=[cell(r"$$ y \tag{@@eq:a} $$ (@eq:a)")])))
    edited = downloads.numbered_notebook(path, numbers("2.1"))
    assert "".join(json.loads(edited)["cells"][0]["source"]).startswith("$$ y")
