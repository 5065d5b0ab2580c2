"""The real report: every literate source of derivations/ executes (its agreement
assertions hold) and the site builds with --strict in both languages; a source with a
deliberately flipped sign stops the build."""
from __future__ import annotations

import re

import pytest

from test_site import FIXTURES, ROOT, html_pages, refs, resolve, run_builder

DERIVATIONS = ROOT / "derivations"


@pytest.fixture(scope="module")
def report(real_build):
    return real_build / "site"


def test_every_source_runs_and_the_site_builds(report):
    from mdof.report import sources as literate_sources

    sources = [p.stem for p in literate_sources.find(DERIVATIONS)]
    assert {"sistema_1", "sistema_2"} <= set(sources)
    for stem in ("sistema_1", "sistema_2"):
        for part in ("fbd", "lagrange", "results"):
            assert (report / part / f"{stem}.html").is_file()
            assert (report / "en" / part / f"{stem}.html").is_file()


def test_both_languages_have_the_same_pages(report):
    es = {p.relative_to(report).as_posix() for p in html_pages(report) if p.relative_to(report).parts[0] != "en"}
    en = {p.relative_to(report / "en").as_posix() for p in html_pages(report / "en")}
    assert es - {"404.html"} == en


def test_every_figure_a_page_references_exists(report):
    count = 0
    for page in html_pages(report):
        for tag, attrs in refs(page):
            if tag == "img":
                assert resolve(page, attrs["src"], report).is_file(), (page, attrs["src"])
                count += 1
    # schematic, free-body diagrams, modes, free response, frequency response, per system and language
    assert count >= 2 * 2 * 5


def test_a_figure_s_alternative_text_reads_its_formulas_as_words(report):
    """A screen reader reads a figure's ``alt``: its caption with each formula as plain text
    (x₁(0) = 0,01 m), never the names of the TeX commands the caption typesets (``mathrm``,
    ``mathbf``, ``omega``) or their braces and backslashes."""
    from mdof.report.tex_plain import _OPERATORS

    formula = re.compile(r'<span class="arithmatex">\\\((.*?)\\\)</span>', re.S)
    checked = 0
    for page in html_pages(report):
        text = page.read_text(encoding="utf-8")
        captions = "".join(re.findall(r"<figcaption>(.*?)</figcaption>", text, re.S))
        names = {name for tex in formula.findall(captions) for name in re.findall(r"\\([A-Za-z]{2,})", tex)}
        names -= _OPERATORS  # \cos is read "cos"
        for alt in re.findall(r'<img [^>]*alt="([^"]*)"[^>]*src="[^"]*figures/', text):
            assert not re.search(r"[\\${}]", alt), (page, alt)
            assert not [name for name in names if name in alt], (page, alt, names)
            checked += 1
    assert checked >= 2 * 2 * 5


def test_tapping_a_figure_enlarges_it_alone(report):
    """Every figure opens in the tap-to-enlarge view (glightbox) as a gallery of its own: one
    gallery per page swiped through the arrangements the screen hides (a figure wide on a
    phone came twice, once in each arrangement)."""
    anchors = 0
    for page in html_pages(report):
        text = page.read_text(encoding="utf-8")
        images = len(re.findall(r'<img [^>]*src="[^"]*figures/', text))
        galleries = re.findall(r'<a [^>]*class="glightbox"[^>]*data-gallery="([^"]+)"', text)
        assert len(galleries) == images, page
        assert len(set(galleries)) == len(galleries), (page, galleries)
        anchors += len(galleries)
    assert anchors >= 2 * 2 * 5


def test_pages_show_the_agreement_and_the_equations(report):
    es = (report / "lagrange" / "sistema_2.html").read_text(encoding="utf-8")
    en = (report / "en" / "lagrange" / "sistema_2.html").read_text(encoding="utf-8")
    assert "Concordancia de los dos métodos" in es and "Agreement of the two methods" in en
    assert r"\frac{\partial \mathcal{L}}" in es and "\\ddot{\\theta}" in en


def test_a_flipped_sign_fails_the_build(tmp_path):
    result = run_builder(tmp_path, FIXTURES / "flipped")
    assert result.returncode != 0
    message = result.stdout + result.stderr
    assert "flipped_sign.py" in message and "cell" in message
    assert "the methods disagree" in message and "equation of x2" in message
    assert not (tmp_path / "site").exists()


def test_each_page_says_the_same_in_both_languages(report):
    """Same headings, formulas and figures on the Spanish page and its English twin."""
    import re
    for es in html_pages(report):
        rel = es.relative_to(report)
        if rel.parts[0] == "en" or rel.name == "404.html":
            continue
        en = report / "en" / rel
        counts = []
        for page in (es, en):
            text = page.read_text(encoding="utf-8")
            article = text[text.index("<article"):text.index("</article>")]
            counts.append((len(re.findall(r"<h[1-6]", article)), article.count('class="arithmatex"'),
                           article.count("<img")))
        assert counts[0] == counts[1], (rel, counts)


@pytest.mark.parametrize("stem", ["example_7_1", "example_7_2", "example_7_3"])
def test_chapter_examples_are_pages_with_their_printed_tables(report, stem):
    es = (report / "examples" / f"{stem}.html").read_text(encoding="utf-8")
    en = (report / "en" / "examples" / f"{stem}.html").read_text(encoding="utf-8")
    assert "Impreso frente a derivado" in es and "Printed versus derived" in en
    assert es.count("✘") == en.count("✘") >= 1          # every example has an explained mismatch
    assert es.count("admonition warning") == en.count("admonition warning") == es.count("✘")


def test_nonlinear_example_has_its_figures(report):
    for page in (report / "examples" / "example_7_3.html", report / "en" / "examples" / "example_7_3.html"):
        images = [attrs["src"] for tag, attrs in refs(page) if tag == "img"]
        for name in ("no_lineal", "error_lineal", "esquema", "dcl"):
            src = next(s for s in images if name in s)
            assert resolve(page, src, report).is_file()


def test_two_clean_builds_give_the_same_bytes_with_and_without_the_zygote(request, tmp_path):
    """The second build launches every kernel from nothing (``MDOF_ZYGOTE=0``); the shared one
    forks them from a zygote (mdof.report.zygote): every page, figure and notebook the same."""
    from test_site import tree
    again = run_builder(tmp_path, DERIVATIONS, "--config", str(ROOT / "mkdocs.yml"), "--force", docs=ROOT / "docs",
                        env={"MDOF_ZYGOTE": "0"})
    assert again.returncode == 0, again.stdout + again.stderr
    # The shared build only now: under pytest-xdist it is built meanwhile by another process.
    real_build = request.getfixturevalue("real_build")
    for part in ("site", "figures"):
        first, second = tree(real_build / part), tree(tmp_path / part)
        assert first.keys() == second.keys()
        changed = [name for name in first if first[name] != second[name]]
        assert not changed, changed[:5]


def test_sistema_1_with_a_new_initial_condition_renders_only_its_free_response(real_build, tmp_path):
    """The kept figures (mdof.report.figure_inputs): after an edit of sistema_1.yaml's initial
    condition, its schematic, free-body diagrams, modes and frequency response are copied from
    the store without being drawn (the keys of their inputs, taken in another process, are
    found) and only the free response is drawn and rendered again; the copies are the bytes of
    the clean build.

    The project is sistema_1 alone (its source and model file, a home page and the page its
    agreement section links to): what is asserted is sistema_1's figures, and the sources that
    list every system (comparison, results) would run again after the edit, in two kernels of
    their own, to draw none of them."""
    import shutil

    from test_site import tree

    shutil.copytree(DERIVATIONS, tmp_path / "derivations", ignore=shutil.ignore_patterns("__pycache__"))
    for path in [*(tmp_path / "derivations").glob("*.py"), *(tmp_path / "derivations" / "systems").glob("*.yaml")]:
        if path.stem != "sistema_1":
            path.unlink()
    docs = tmp_path / "docs"  # the project's docs/ link to the comparison and the results
    (docs / "about").mkdir(parents=True)
    for name, es, en in [("index", "Informe", "Report"), ("about/checks", "Comprobaciones", "Checks")]:
        (docs / f"{name}.es.md").write_text(f"# {es}\n", encoding="utf-8")  # checks: the agreement's link
        (docs / f"{name}.en.md").write_text(f"# {en}\n", encoding="utf-8")
    shutil.copytree(real_build / "build", tmp_path / "build")
    shutil.copytree(real_build / "figures", tmp_path / "figures")
    store = tmp_path / "build" / "cache" / "_svg"
    before = {p.name for p in store.glob("sistema_1-*.svg")}
    # five figures, two languages, and the narrow arrangement (for a phone) of each wider one
    assert len(before) == len(list((real_build / "figures" / "sistema_1").glob("*.svg"))) > 10
    model = tmp_path / "derivations" / "systems" / "sistema_1.yaml"
    text = model.read_text(encoding="utf-8")
    assert "initial: {x1: 0.01}" in text
    model.write_text(text.replace("initial: {x1: 0.01}", "initial: {x1: 0.02}"), encoding="utf-8")
    log = tmp_path / "figure-calls.log"
    result = run_builder(tmp_path, tmp_path / "derivations", "--config", str(ROOT / "mkdocs.yml"), docs=docs,
                         env={"MDOF_FIGURE_INPUTS": "on", "MDOF_FIGURE_INPUTS_LOG": str(log)})
    assert result.returncode == 0, result.stdout + result.stderr
    assert "sistema_1.py: ran in" in result.stdout + result.stderr
    # keyed by their inputs in the real build's kernel, found in this one: not even drawn
    calls = dict(line.split()[1:] for line in log.read_text(encoding="utf-8").splitlines() if line.startswith("sistema_1 "))
    assert calls == {"esquema": "hit", "dcl": "hit", "modos": "hit", "respuesta_frecuencia": "hit",
                     "respuesta_libre": "drawn"}, calls
    after = {p.name for p in store.glob("sistema_1-*.svg")}
    assert {n.rsplit("-", 1)[0] for n in before - after} == {"sistema_1-respuesta_libre-es", "sistema_1-respuesta_libre-en",
                                                           "sistema_1-respuesta_libre-es-narrow",
                                                           "sistema_1-respuesta_libre-en-narrow"}
    assert len(after) == len(before)
    old, new = tree(real_build / "figures" / "sistema_1"), tree(tmp_path / "figures" / "sistema_1")
    assert old.keys() == new.keys()
    assert sorted(name for name in old if old[name] != new[name]) == ["respuesta_libre.en.svg", "respuesta_libre.es.svg",
                                                                      "respuesta_libre.narrow.en.svg",
                                                                      "respuesta_libre.narrow.es.svg"]


def test_no_broken_internal_link_or_anchor(report):
    import html.parser
    from urllib.parse import unquote, urlsplit

    class Links(html.parser.HTMLParser):
        def __init__(self):
            super().__init__()
            self.hrefs, self.ids = [], set()

        def handle_starttag(self, tag, attrs):
            attrs = dict(attrs)
            if attrs.get("id"):
                self.ids.add(attrs["id"])
            if tag == "a" and attrs.get("href"):
                self.hrefs.append(attrs["href"])

    parsed = {}

    def parse(page):
        if page not in parsed:
            p = Links()
            p.feed(page.read_text(encoding="utf-8"))
            parsed[page] = p
        return parsed[page]

    broken, checked = [], 0
    for page in html_pages(report):
        for href in parse(page).hrefs:
            parts = urlsplit(href)
            if parts.scheme or parts.netloc or href.startswith(("mailto:", "javascript:")):
                continue
            target = resolve(page, parts.path, report) if parts.path else page
            if target.is_dir():
                target = target / "index.html"
            checked += 1
            if not target.exists():
                broken.append((page.relative_to(report).as_posix(), href))
            elif parts.fragment and target.suffix == ".html" and unquote(parts.fragment) not in parse(target).ids:
                broken.append((page.relative_to(report).as_posix(), href))
    assert checked > 200
    assert not broken, broken[:10]


def test_narration_words_are_templates_with_the_same_fields_in_every_language():
    """Each word of the narration formats in every language with the same placeholders."""
    import string

    from mdof import i18n

    keys = set(i18n.catalogue("report", i18n.DEFAULT))
    assert len(keys) > 40
    for key in keys:
        fields = []
        for lang in i18n.LANGUAGES:
            text = i18n.word("report", key, lang)
            fields.append(sorted({f for _, f, _, _ in string.Formatter().parse(text) if f}))
        assert all(f == fields[0] for f in fields), (key, fields)


def test_sources_use_the_package_not_sys_path():
    """The sources import the narration and the helpers from mdof.report, with no sys.path games."""
    for path in DERIVATIONS.glob("*.py"):
        if path.name.startswith("_"):
            continue
        text = path.read_text(encoding="utf-8")
        assert "sys.path" not in text and "import _report" not in text, path.name
        assert "mdof.literate" not in text, path.name
