"""A model file's words are text (issue #17, part 1): never code in a generated source, never
markup on a page.

* The literate source generated for a model file without one holds no word of the file (its
  title, description, meanings, body names): cell markers and shell escapes in them (``%%``,
  ``!cmd`` …) open no cell and run nothing; the source is the same bytes as for a harmless
  model of the same stem.
* A site built from a model whose every word is hostile (HTML, a ``<script>``, Markdown links
  to ``javascript:``, emphasis, headings, formulas, numbering labels, cell markers with a
  ``!touch``) shows each word as text on every page, in the navigation, the search index and
  the print page, creates no file, and in Chromium fires no dialog and holds no injected
  element.
"""
from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import jupytext
import pytest

from conftest import ROOT, tool
from mdof import plain
from mdof.i18n import LANGUAGES
from mdof.report.systems import System, discover, generated_source
from test_site import html_pages, run_builder

#: Every cell marker Jupytext knows (percent, light, the notebook's ``In[ ]``, magics, shell
#: escapes, strings, HTML comments), each as a line of its own.
MARKERS = ["%%", "# %%", "# %% [markdown]", "# In[ ]:", "# In[1]:", "%%bash", "!touch {target}", "# !touch {target}",
           '"""', "'''", "", "# +", "# -", "<!-- -->", "# <codecell>", "#%%"]
#: The words of a model file that reach a page or a source.
FIELDS = ["title", "description", "parameter", "coordinate", "input", "body"]

#: A pendulum on a pin and a block on a spring pushed by F(t), with WORD in every text field.
MODEL = """\
name: words
title: {es: WORD, en: WORD}
description: {es: WORD, en: WORD}
parameters:
  m: {latex: m, es: WORD, en: WORD}
  k: {latex: k, es: harmless, en: harmless}
  L: {latex: L, es: harmless, en: harmless}
  g: {latex: g, es: harmless, en: harmless}
coordinates:
  theta: {latex: \\theta, es: WORD, en: WORD}
  x: {latex: x, es: harmless, en: harmless}
inputs: {F: {latex: F, es: WORD, en: WORD}}
gravity: g
bodies:
  bar: {mass: m, rod: {length: L, pin: O, angle: theta}, es: WORD, en: WORD}
  b: {mass: m, block: {coordinate: x, at: [3, 0]}, es: harmless, en: harmless}
points:
  O: {at: [0, 0]}
  W: {at: [5, 0]}
springs: {k1: {between: [b, W], stiffness: k}}
forces: {P: {point: b, magnitude: F(t)}}
"""


def model_text(words: dict[str, str]) -> str:
    """:data:`MODEL` with each field's word (a YAML string; a field not given stays harmless)."""
    text = MODEL
    places = {"title": "title:", "description": "description:", "parameter": "  m:", "coordinate": "  theta:",
              "input": "inputs: {F:", "body": "  bar:"}
    lines = []
    for line in text.splitlines():
        field = next((f for f, start in places.items() if line.startswith(start)), None)
        word = words.get(field, "harmless") if field else None
        lines.append(line.replace("WORD", json.dumps(word)) if field else line)
    return "\n".join(lines) + "\n"


def source_for(tmp: Path, words: dict[str, str], stem: str = "words") -> str:
    folder = tmp / stem / "systems"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{stem}.yaml").write_text(model_text(words), encoding="utf-8")
    [system] = discover(folder.parent)
    return generated_source(system)


@pytest.mark.parametrize("field", FIELDS)
def test_cell_markers_in_a_model_never_reach_the_generated_source(tmp_path, field):
    target = tmp_path / "pwned"
    word = "Bloque\n" + "\n".join(m.format(target=target) for m in MARKERS) + "\nfin"
    hostile = source_for(tmp_path / "hostile", {field: word})
    clean = source_for(tmp_path / "clean", {})
    assert hostile == clean  # not a byte of the model's words in it
    for marker in ("Bloque", "!touch", "pwned", "In[", "<!--", "%%bash"):
        assert marker not in hostile
    nb = jupytext.reads(hostile, fmt="py:percent")
    kinds = [c.cell_type for c in nb.cells]
    assert kinds == ["code", "markdown", "markdown", "code", "code", "code"]
    code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
    assert "touch" not in code and "!" not in code and "%%" not in code
    assert [c.metadata.get("page") for c in nb.cells if "page" in c.metadata] == ["fbd/words", "lagrange/words",
                                                                                   "results/words"]


def test_a_stem_that_is_not_a_page_name_is_refused(tmp_path):
    from mdof.report.messages import BuildError
    folder = tmp_path / "systems"
    folder.mkdir()
    path = folder / 'x"); import os; os.system("touch pwned").yaml'
    path.write_text(model_text({}), encoding="utf-8")
    with pytest.raises(BuildError, match="cannot name a system's pages"):
        discover(tmp_path)  # refused where the files are found …
    system = System(path.stem, path, None)
    with pytest.raises(BuildError, match="cannot name a system's pages"):
        generated_source(system)  # … and by the writer of the source, for a System made by hand


# -- a site built from hostile words -------------------------------------------------------------

IMG = "Block <img src=x onerror=alert(1)>"
SCRIPT = "<script>alert(1)</script>"
LINK = "[x](javascript:alert(1))"
#: Each field's hostile words: HTML, a script, Markdown links, emphasis and headings, formulas,
#: numbering labels, and cell markers with a shell escape (TARGET: a file that must not appear).
HOSTILE = {
    "title": IMG + " " + LINK + ": *emph* $x$\n%%\n!touch TARGET\n# %%\nfin",
    "description": SCRIPT + "\n\n# Heading\n\n" + LINK + " **bold** `code` @eq:nothing \\(x\\) <!-- c -->\n%%\n!touch TARGET",
    "parameter": IMG + " | cell | " + LINK,
    "coordinate": "<b onmouseover=alert(1)>x</b> _u_ {: onclick=alert(1)}",
    "input": "$\\href{javascript:alert(1)}{x}$ " + LINK,
    "body": "bar " + IMG + " $\\alpha$ $\\frac{$",  # the last one is no formula mathtext could draw
}
LIVE = ["<img src=x", '<img src="x"', "<script>alert", 'href="javascript:', "onerror=alert(1)>", "<b onmouseover", "onclick=\"alert",
        "<em>emph", "<strong>bold", "<code>code", "<h1 id=\"heading", "<h2 id=\"heading"]


def docs_folder(tmp: Path) -> Path:
    docs = tmp / "docs"
    docs.mkdir()
    (docs / "index.es.md").write_text("# Informe\n\nUn sistema.\n", encoding="utf-8")
    (docs / "index.en.md").write_text("# Report\n\nOne system.\n", encoding="utf-8")
    return docs


@pytest.fixture(scope="module")
def hostile_site(tmp_path_factory):
    """One small site (the hostile model alone, with the comparison and results sources that
    list every system), built once for the module's tests; ``(tmp, site, target, words)``."""
    tmp = tmp_path_factory.mktemp("words")
    target = tmp / "pwned"
    sources = tmp / "derivations"
    (sources / "systems").mkdir(parents=True)
    for name in ("comparison.py", "results.py"):
        shutil.copy(ROOT / "derivations" / name, sources / name)
    words = {f: w.replace("TARGET", str(target)) for f, w in HOSTILE.items()}
    (sources / "systems" / "words.yaml").write_text(model_text(words), encoding="utf-8")
    result = run_builder(tmp, sources, "--config", str(ROOT / "mkdocs.yml"), docs=docs_folder(tmp))
    assert result.returncode == 0, result.stdout + result.stderr
    return tmp, tmp / "site", target, words


def test_the_hostile_build_creates_no_file(hostile_site):
    tmp, _, target, _ = hostile_site
    assert not target.exists()
    assert not (tmp / "derivations" / "F").exists() and not (ROOT / "F").exists()


def built_texts(site: Path) -> dict[str, str]:
    """Every page (print pages included) and every search index of the site."""
    files = html_pages(site) + sorted(site.rglob("search_index.json")) + sorted(site.rglob("search_index.js"))
    return {p.relative_to(site).as_posix(): p.read_text(encoding="utf-8") for p in files}


def test_no_live_markup_anywhere_in_the_site(hostile_site):
    _, site, _, _ = hostile_site
    texts = built_texts(site)
    assert {"print.html", "en/print.html", "fbd/words.html", "results/index.html", "comparison.html",
            "search/search_index.json", "en/search/search_index.json"} <= set(texts)
    for name, text in texts.items():
        if name.endswith((".json", ".js")):
            text = json.loads(text[text.index("{"):].rstrip().rstrip(";"))
            text = json.dumps(text, ensure_ascii=False)
            # The index holds HTML the search shows: a word's markup is text there too.
            text = text.replace('\\"', '"')
        found = [live for live in LIVE if live in text]
        assert not found, (name, found)


def article(page: Path) -> str:
    text = page.read_text(encoding="utf-8")
    return text[text.index("<article"):text.index("</article>")]


def unescaped_text(html_text: str) -> str:
    """The text a reader reads: tags dropped, entities read, and a formula that is one of the
    model's one-letter symbols (a word that spells it is written as the symbol: ``x`` → $x$,
    mdof.plain.markdown's ``symbols``) read as that letter, as MathJax shows it."""
    import html
    html_text = re.sub(r'<span class="arithmatex">\\\(([A-Za-z])\\\)</span>', r"\1", html_text)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", html_text)).split())


@pytest.mark.parametrize("lang", LANGUAGES)
def test_each_word_is_shown_as_written(hostile_site, lang):
    """The words are not lost either: each one reads on its page exactly as the file wrote it."""
    _, site, _, words = hostile_site
    root = site if lang == "es" else site / "en"
    fbd = unescaped_text(article(root / "fbd" / "words.html"))
    for field in ("description", "parameter", "coordinate", "body"):
        for part in re.split(r"\n\s*\n", words[field]):  # the description's paragraphs
            assert " ".join(part.split()) in fbd, (field, part)
    title = " ".join(words["title"].split())
    assert title in fbd
    assert title in unescaped_text(article(root / "results" / "index.html"))
    assert title in unescaped_text(article(root / "comparison.html"))
    # The navigation's label: the title before ':' with HTML's characters as look-alikes.
    nav = (root / "fbd" / "words.html").read_text(encoding="utf-8")
    assert plain.label(title.split(":")[0]) in nav


def test_the_hostile_page_in_chromium_fires_nothing(browser, hostile_site):
    """Each page that shows the hostile words, in the run's Chromium (one browser context for
    them all, so MathJax is fetched once, as a reader's browser caches it; a page each)."""
    make_pdf = tool("make_pdf")
    _, site, _, _ = hostile_site
    pages = ["fbd/words.html", "lagrange/words.html", "results/words.html", "results/index.html", "comparison.html",
             "print.html", "en/fbd/words.html", "en/print.html"]
    with make_pdf.serve(site) as base:
        context = browser.new_context()
        try:
            for rel in pages:
                page = context.new_page()
                dialogs, errors = [], []
                page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
                page.on("pageerror", lambda e: errors.append(str(e)))
                page.goto(base + rel, wait_until="load")
                page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=20000)
                page.evaluate("MathJax.startup.promise")
                page.mouse.move(400, 300)
                injected = page.evaluate("""() => ({
                  img: [...document.querySelectorAll('img')].filter(i => i.getAttribute('src') === 'x').length,
                  script: [...document.querySelectorAll('script')].filter(s => s.textContent.includes('alert(1)')).length,
                  js: [...document.querySelectorAll('a[href]')].filter(a => a.href.startsWith('javascript:')).length,
                  handlers: document.querySelectorAll('[onerror], [onclick], [onmouseover]').length,
                  bold: document.querySelectorAll('article b').length,
                })""")
                # Type a word of the title into the search: its results show it as text.
                if rel == "fbd/words.html":
                    page.click("input.md-search__input")
                    page.keyboard.type("Block")
                    page.wait_for_selector(".md-search-result__item", timeout=15000)
                    injected["search"] = page.evaluate(
                        "() => document.querySelectorAll('.md-search-result img, .md-search-result script').length")
                    page.wait_for_timeout(300)
                page.close()
                assert not dialogs and not errors, (rel, dialogs, errors)
                assert not any(injected.values()), (rel, injected)
        finally:
            context.close()


# -- symbols of the model written as math (issue 19 §2) -------------------------------------------


def test_a_description_writes_the_models_symbols_as_math():
    """sistema_1's description writes x1, x2, x3, m, k as the formulas do ($x_1$, $m$, $2k$), and
    nothing else becomes a formula: Spanish "a" and "y" stay words, a "2 m" length keeps its unit."""
    from mdof.model import load_model
    from mdof.report.narration import symbol_spellings

    model = load_model(ROOT / "derivations" / "systems" / "sistema_1.yaml")
    es = plain.markdown(model.description["es"], symbols=symbol_spellings(model, "es"))
    for formula in ("$x_1$", "$x_2$", "$x_3$", "$m$", "$2k$"):
        assert formula in es, es
    assert "x1" not in es and " y " in es and " a dos paredes" in es, es
    spelled = symbol_spellings(load_model(ROOT / "derivations" / "systems" / "example_7_2.yaml"), "es")
    assert "a" not in spelled and "k1" in spelled and "θ" in spelled
    text = plain.markdown("a 2 m de la masa m1, y m1(t)", symbols={"m": "m", "m1": "m_1", "y": "y"})
    assert text == "a 2 m de la masa $m_1$, $y$ $m_1(t)$", text


def test_symbols_never_let_a_models_words_become_markup():
    """With symbols, the words around a symbol are escaped as without them: a hostile description
    gets the model's own LaTeX for x and nothing of its own."""
    symbols = {"x": "x", "x1": "x_{1}"}
    for word in (SCRIPT, LINK, IMG, "$x1$ **x** `x1` # x", "\\(x\\) @eq:x x1{: onclick=alert(1)}"):
        text = plain.markdown(word, symbols=symbols)
        without = re.sub(r"\$(x|x_\{1\})\$", "", text)
        assert "$" not in without and "<" not in without and "[" not in without, text
        assert not re.search(r"(?<!\\)[*`]", without), text
