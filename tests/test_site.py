"""The report build pipeline (tools/build_report.py, the package mdof.report, mkdocs.yml).

The builds run on the fixture sources of tests/fixtures/report/ (the real derivations are not
needed): a source with Spanish and English cells, three pages, Markdown displayed for one
language only, a table and a figure; and failing sources (a failing assert, stderr output, a
warning). The fixture's mkdocs.yml inherits the project's and only replaces the navigation.
"""

from __future__ import annotations

import gzip
import hashlib
import html.parser
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path, PurePosixPath
from types import SimpleNamespace

import pytest

from mdof.i18n import LANGUAGES

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "report"
BUILDER = ROOT / "tools" / "build_report.py"
MATHJAX = "assets/javascripts/mathjax/tex-svg.js"


def run_builder(tmp: Path, sources: Path, *extra: str, docs: Path = FIXTURES / "docs", site: str = "site",
                env: dict[str, str] | None = None):
    """The builder on ``sources`` into ``tmp`` (site, build, figures); ``env``: variables added
    to this process' environment for it."""
    command = [
        sys.executable, str(BUILDER),
        "--sources", str(sources),
        "--docs", str(docs),
        "--config", str(FIXTURES / "mkdocs.yml"),
        "--site", str(tmp / site),
        "--build", str(tmp / "build"),
        "--figures", str(tmp / "figures"),
        *extra,
    ]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, cwd=ROOT, timeout=600,
                          env={**os.environ, **env} if env else None)


def tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def html_pages(site: Path) -> list[Path]:
    return sorted(p for p in site.rglob("*.html") if "assets" not in p.relative_to(site).parts)


class Refs(html.parser.HTMLParser):
    """The src/href of <script>, <link> and <img> elements, with their attributes."""

    def __init__(self):
        super().__init__()
        self.refs: list[tuple[str, dict[str, str]]] = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag in ("script", "img") and attrs.get("src"):
            self.refs.append((tag, attrs))
        elif tag == "link" and attrs.get("href"):
            self.refs.append((tag, attrs))


def refs(page: Path) -> list[tuple[str, dict[str, str]]]:
    parser = Refs()
    parser.feed(page.read_text(encoding="utf-8"))
    return parser.refs


def resolve(page: Path, url: str, site: Path | None = None) -> Path:
    """The file ``url`` points at from ``page``; an absolute path (404.html) starts at ``site``."""
    url = url.split("#")[0].split("?")[0]
    if url.startswith("/") and site is not None:
        return (site / url.lstrip("/")).resolve()
    return (page.parent / url).resolve()


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    first = run_builder(tmp, FIXTURES / "sources")
    assert first.returncode == 0, first.stdout + first.stderr
    site, figures = tree(tmp / "site"), tree(tmp / "figures")
    second = run_builder(tmp, FIXTURES / "sources")
    assert second.returncode == 0, second.stdout + second.stderr
    return SimpleNamespace(tmp=tmp, site_dir=tmp / "site", first=first, second=second, site=site, figures=figures)


# --------------------------------------------------------------------------- pages


def test_both_languages_get_their_own_text(built):
    es = (built.site_dir / "fbd" / "sistema_1.html").read_text(encoding="utf-8")
    en = (built.site_dir / "en" / "fbd" / "sistema_1.html").read_text(encoding="utf-8")
    assert "Sistema de prueba" in es and "Test system" not in es
    assert "Test system" in en and "Sistema de prueba" not in en
    assert "Párrafo solo en español." in es and "Paragraph in English only." not in es
    assert "Paragraph in English only." in en and "Párrafo solo en español." not in en
    for page in (es, en):  # untagged cells and md() go to both
        assert r"\omega_n = \sqrt{\frac{k}{m}}" in page
        assert 'class="arithmatex"' in page
        assert "plain stdout is not shown" not in page  # print() output is not on the page
    assert "La ecuación de movimiento es:" in es and "The equation of motion is:" in en
    results = (built.site_dir / "en" / "results" / "index.html").read_text(encoding="utf-8")
    assert "<table>" in results and "Results" in results


def test_every_page_exists_in_both_languages(built):
    site = built.site_dir
    es = {p.relative_to(site).as_posix() for p in html_pages(site) if p.relative_to(site).parts[0] != "en"}
    en = {p.relative_to(site / "en").as_posix() for p in html_pages(site / "en")}
    es.discard("404.html")
    assert es == en == {"index.html", "fbd/sistema_1.html", "results/index.html", "comparison.html", "print.html"}
    staged = built.tmp / "build" / "docs"
    assert {p.name for p in staged.rglob("*.es.md")} == {p.name.replace(".en.", ".es.") for p in staged.rglob("*.en.md")}


def test_language_switcher_leads_to_the_same_page(built):
    es_page = built.site_dir / "fbd" / "sistema_1.html"
    en_page = built.site_dir / "en" / "fbd" / "sistema_1.html"
    for page, other, lang in [(es_page, en_page, "en"), (en_page, es_page, "es")]:
        text = page.read_text(encoding="utf-8")
        assert "md-select" in text  # Material's language selector
        links = re.findall(rf'<a href="([^"]+)" hreflang="{lang}" class="md-select__link">', text)
        assert links and all(resolve(page, link) == other.resolve() for link in links)
    en_index = (built.site_dir / "en" / "index.html").read_text(encoding="utf-8")
    assert "Introduction" in en_index and "Free-body diagram method" in en_index  # nav_translations
    assert "Introducción" in (built.site_dir / "index.html").read_text(encoding="utf-8")


def test_every_referenced_figure_exists(built):
    images = 0
    for page in html_pages(built.site_dir):
        for tag, attrs in refs(page):
            if tag == "img":
                images += 1
                assert resolve(page, attrs["src"], built.site_dir).is_file(), f"{page}: missing {attrs['src']}"
    assert images >= 4  # the figure on fbd/sistema_1 and comparison, in both languages
    figures = built.tmp / "figures" / "demo"
    es, en = (figures / "respuesta.es.svg").read_bytes(), (figures / "respuesta.en.svg").read_bytes()
    assert es != en  # the axis label is in each language
    for svg in (es, en):
        assert b"<dc:date>" not in svg and b'id="demo-respuesta-' in svg
    caption = re.search(r"<figcaption>(.*?)</figcaption>", (built.site_dir / "en" / "fbd" / "sistema_1.html").read_text())
    assert caption and "Free response" in caption.group(1) and "arithmatex" in caption.group(1)


# --------------------------------------------------------------------------- cache and reproducibility


def test_second_build_is_cached_and_identical(built):
    assert "running" not in built.second.stdout
    assert "demo.py: cached" in built.second.stdout
    assert "mkdocs skipped" in built.second.stdout
    assert tree(built.site_dir) == built.site
    assert tree(built.tmp / "figures") == built.figures


#: What a build with nothing changed has no use for (tests/test_imports.py holds the same list).
HEAVY = ("sympy", "scipy", "numpy", "matplotlib", "mkdocs", "properdocs", "material", "jupytext", "nbclient",
         "mdof.reader")
PROBE = """import json, runpy, sys
sys.argv = sys.argv[1:]
try:
    runpy.run_path(sys.argv[0], run_name="__main__")
except SystemExit as exc:
    code = exc.code
print("imported: " + json.dumps(sorted(m for m in {heavy!r} if m in sys.modules)))
sys.exit(code)
"""


def probed_builder(tmp: Path, sources: Path, *extra: str, docs: Path = FIXTURES / "docs"):
    """:func:`run_builder` in an interpreter that says, last, which of :data:`HEAVY` the build imported."""
    command = [sys.executable, "-c", PROBE.format(heavy=HEAVY), str(BUILDER), "--sources", str(sources),
               "--docs", str(docs), "--config", str(FIXTURES / "mkdocs.yml"), "--site", str(tmp / "site"),
               "--build", str(tmp / "build"), "--figures", str(tmp / "figures"), *extra]
    result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, timeout=600)
    line = result.stdout.splitlines()[-1] if result.stdout else ""
    assert line.startswith("imported: "), result.stdout + result.stderr
    import json

    return result, json.loads(line.removeprefix("imported: "))


def test_nothing_changed_stops_before_staging_running_or_importing_the_engine(built):
    before = (built.tmp / "build" / "docs").stat().st_mtime_ns
    result, imported = probed_builder(built.tmp, FIXTURES / "sources")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "demo.py: cached" in result.stdout and "mkdocs skipped" in result.stdout
    assert imported == []  # neither the engine, nor Jupytext, nor SymPy: the page markers are cached
    assert (built.tmp / "build" / "docs").stat().st_mtime_ns == before  # nothing staged again
    assert tree(built.site_dir) == built.site and tree(built.tmp / "figures") == built.figures


def test_an_edit_of_a_page_or_a_lost_figure_is_built_again(built, tmp_path):
    docs = tmp_path / "docs"
    shutil.copytree(FIXTURES / "docs", docs)
    for part in ("build", "site", "figures"):
        shutil.copytree(built.tmp / part, tmp_path / part)
    first, _ = probed_builder(tmp_path, FIXTURES / "sources", docs=docs)  # other docs: the engine runs
    assert first.returncode == 0 and "mkdocs build" in first.stdout, first.stdout + first.stderr
    page = docs / "index.en.md"
    page.write_text(page.read_text(encoding="utf-8") + "\nA sentence added after the build.\n", encoding="utf-8")
    edited, imported = probed_builder(tmp_path, FIXTURES / "sources", docs=docs)
    assert edited.returncode == 0 and "mkdocs build" in edited.stdout and "mkdocs" in imported
    assert "sympy" not in imported and "jupytext" not in imported  # only the engine had to run
    assert "A sentence added after the build." in (tmp_path / "site" / "en" / "index.html").read_text(encoding="utf-8")
    assert "running" not in edited.stdout  # the sources are still cached
    shutil.rmtree(tmp_path / "figures" / "demo")
    again, _ = probed_builder(tmp_path, FIXTURES / "sources", docs=docs)
    assert again.returncode == 0, again.stdout + again.stderr
    assert tree(tmp_path / "figures") == built.figures  # put back; the site itself had not changed
    assert "mkdocs skipped" in again.stdout


def test_parsed_sources_are_kept_under_their_bytes(tmp_path):
    from mdof.report import cache, sources as literate_sources
    from mdof.report.messages import BuildError

    path = tmp_path / "demo.py"
    path.write_text((FIXTURES / "sources" / "demo.py").read_text(encoding="utf-8"), encoding="utf-8")
    parsed = cache.ParsedSources(tmp_path / "parsed", "digest")
    assert parsed.pages(path) == literate_sources.Source(path).pages
    kept = list((tmp_path / "parsed").iterdir())
    assert len(kept) == 1 and kept[0].name.startswith("pages-demo-")
    kept[0].write_text('["from the store"]', encoding="utf-8")
    assert parsed.pages(path) == ["from the store"]  # read from the store, not parsed again
    path.write_text('# %% page="other"\nx = 1\n', encoding="utf-8")
    assert parsed.pages(path) == ["other"]  # new bytes: parsed again
    path.write_text("# %%\nx = 1\n", encoding="utf-8")
    for _ in range(2):  # a source that cannot be read says so at every build
        with pytest.raises(BuildError, match="before any page= marker"):
            parsed.pages(path)
    from mdof.report.systems import titles_of

    model = tmp_path / "sistema_1.yaml"
    model.write_bytes((ROOT / "derivations" / "systems" / "sistema_1.yaml").read_bytes())
    assert parsed.titles(model) == titles_of(model) and parsed.titles(model)["en"].startswith("System 1")


def test_forced_rebuild_gives_the_same_bytes(built):
    again = run_builder(built.tmp, FIXTURES / "sources", "--force")
    assert again.returncode == 0, again.stdout + again.stderr
    assert "demo.py: ran in" in again.stdout and "mkdocs build --strict" in again.stdout
    assert tree(built.site_dir) == built.site  # sitemap.xml.gz included
    assert tree(built.tmp / "figures") == built.figures
    with gzip.open(built.site_dir / "sitemap.xml.gz") as sitemap:
        assert b"<lastmod>2000-01-01</lastmod>" in sitemap.read()


# --------------------------------------------------------------------------- failures


def test_failing_cells_stop_the_build_and_keep_the_site(built):
    before_site, before_figures = tree(built.site_dir), tree(built.tmp / "figures")
    result = run_builder(built.tmp, FIXTURES / "failing")
    assert result.returncode != 0
    errors = result.stderr
    assert re.search(r"failing/bad\.py: cell 2 \(line 4: x = 1\) failed at line 6: assert False: AssertionError", errors), errors
    assert re.search(r"failing/noisy\.py: cell 2 .*wrote to stderr", errors) and "something went sideways" in errors
    assert re.search(r"failing/warns\.py: cell 2 .*UserWarning: this is only a warning", errors), errors
    # Two sources stopped by one model's mistake: the mistake said once, then where each met it.
    lines = errors.splitlines()
    # The file named from the project (the builder's folder), as its own check of the model files
    # names one, not from the sources folder the kernels run in (models/shared.yaml).
    shared = (FIXTURES / "failing" / "models" / "shared.yaml").relative_to(ROOT).as_posix()
    said = [i for i, line in enumerate(lines) if "shared.yaml: bodies: the mass matrix is singular" in line]
    assert len(said) == 1 and lines[said[0]] == f"report: error: {shared}: bodies: the mass matrix is singular", errors
    for line, stem in zip(lines[said[0] + 1:said[0] + 3], ["singular_a", "singular_b"], strict=True):
        assert re.fullmatch(rf"    in \S*failing/{stem}\.py: cell 2 \(line 7: from mdof\.errors import ModelError\) "
                            r"failed at line 10: raise ModelError\(.*\)", line), errors
    assert "Traceback" not in result.stdout + result.stderr  # no traceback of the builder
    assert "left as it was" in errors
    assert tree(built.site_dir) == before_site
    assert tree(built.tmp / "figures") == before_figures


def test_mkdocs_is_strict_by_default(built, tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    for lang in LANGUAGES:
        text = (FIXTURES / "docs" / f"index.{lang}.md").read_text(encoding="utf-8")
        (docs / f"index.{lang}.md").write_text(text + "\n[roto](no_such_page.md)\n", encoding="utf-8")
    result = run_builder(built.tmp, FIXTURES / "sources", docs=docs, site="strict-site")
    assert result.returncode != 0
    assert "no_such_page.md" in result.stderr and "strict" in result.stderr
    assert not (built.tmp / "strict-site").exists()
    from mdof.report.build import parse_args

    assert parse_args([]).strict is True


def test_a_build_the_site_engine_fails_leaves_figures_as_they_were(built, tmp_path):
    """A source whose figure changed, built with a page the strict site engine refuses: the build
    fails after the figure was drawn, and ``figures/`` keeps the last good build's, as ``site/``
    does (figures/ is updated once the new site is in place)."""
    work = tmp_path / "work"
    for part in ("build", "figures", "site"):
        shutil.copytree(built.tmp / part, work / part)
    sources, docs = tmp_path / "sources", tmp_path / "docs"
    shutil.copytree(FIXTURES / "sources", sources)
    demo = sources / "demo.py"
    demo.write_text(demo.read_text(encoding="utf-8").replace("np.cos(time)", "np.sin(time)"), encoding="utf-8")
    docs.mkdir()
    for lang in LANGUAGES:
        text = (FIXTURES / "docs" / f"index.{lang}.md").read_text(encoding="utf-8")
        (docs / f"index.{lang}.md").write_text(text + "\n[roto](no_such_page.md)\n", encoding="utf-8")
    before_site, before_figures = tree(work / "site"), tree(work / "figures")
    result = run_builder(work, sources, docs=docs)
    assert result.returncode != 0 and "no_such_page.md" in result.stderr, result.stderr
    assert "demo.py: ran in" in result.stdout  # the figure was drawn anew
    assert tree(work / "site") == before_site
    assert tree(work / "figures") == before_figures


def test_cell_before_any_page_marker_is_an_error(tmp_path):
    from mdof.report import sources as builder
    source = tmp_path / "orphan.py"
    source.write_text('# %%\nx = 1\n\n# %% [markdown] page="a"\n# # A\n', encoding="utf-8")
    with pytest.raises(builder.BuildError, match=r"orphan\.py: cell 1 \(line 1: x = 1\) comes before any page= marker"):
        builder.Source(source)
    source.write_text('# %% [markdown] page="a.md"\n# # A\n', encoding="utf-8")
    with pytest.raises(builder.BuildError, match="is not a page name"):
        builder.Source(source)
    source.write_text('# %% [markdown] page="a" tags=["fr"]\n# # A\n', encoding="utf-8")
    with pytest.raises(builder.BuildError, match="language tag 'fr'"):
        builder.Source(source)


def test_a_page_needs_both_languages(tmp_path):
    from mdof.report import sources as builder
    source = tmp_path / "half.py"
    source.write_text('# %% [markdown] page="a" tags=["es"]\n# # Solo español\n', encoding="utf-8")
    with pytest.raises(builder.BuildError, match=r"half\.py: page 'a' has no content in 'en'"):
        builder.convert(builder.Source(source))


# --------------------------------------------------------------------------- offline pages


def test_no_script_link_or_image_from_outside(built):
    for page in html_pages(built.site_dir):
        for tag, attrs in refs(page):
            url = attrs.get("src") or attrs.get("href")
            assert not re.match(r"(https?:)?//", url), f"{page}: <{tag}> loads {url}"
    assert "fonts.googleapis" not in built.site["index.html"].decode()


VENDORED_MATHJAX = ROOT / "docs" / "assets" / "javascripts" / "mathjax"


def test_mathjax_is_served_from_the_site(built):
    assert built.site[MATHJAX] == (VENDORED_MATHJAX / "tex-svg.js").read_bytes()
    fonts = "assets/javascripts/mathjax/fonts/mathjax-newcm-font/svg/dynamic/calligraphic.js"
    assert built.site[fonts] == (VENDORED_MATHJAX / fonts.split("mathjax/", 1)[1]).read_bytes()
    for page in html_pages(built.site_dir):
        scripts = [attrs["src"] for tag, attrs in refs(page) if tag == "script"]
        names = [PurePosixPath(s).name for s in scripts]
        assert "tex-svg.js" in names and names.index("mathjax-config.js") < names.index("tex-svg.js"), page
        for src in scripts:
            assert resolve(page, src, built.site_dir).is_file(), f"{page}: missing {src}"


def test_the_vendored_mathjax_is_the_recorded_release():
    """Every file of the vendored MathJax is one SOURCE.txt records, with its sha256, and every
    file it records is there: MathJax 4.1 and its font, as npm ships them."""
    source = (VENDORED_MATHJAX / "SOURCE.txt").read_text(encoding="utf-8")
    recorded = dict((name, digest) for digest, name in re.findall(r"^  ([0-9a-f]{64})  (\S+)$", source, re.M))
    present = {p.relative_to(VENDORED_MATHJAX).as_posix() for p in VENDORED_MATHJAX.rglob("*") if p.is_file()}
    assert present - {"SOURCE.txt", "LICENSE"} == set(recorded)
    for name, digest in recorded.items():
        assert hashlib.sha256((VENDORED_MATHJAX / name).read_bytes()).hexdigest() == digest, name
    assert re.search(r"^MathJax 4\.1\.\d+ with its font mathjax-newcm 4\.1\.\d+", source)
    assert {"tex-svg.js", "fonts/mathjax-newcm-font/svg/dynamic/calligraphic.js"} <= set(recorded)
    assert "Apache License" in (VENDORED_MATHJAX / "LICENSE").read_text(encoding="utf-8")
    size = sum((VENDORED_MATHJAX / name).stat().st_size for name in present)
    assert size < 5_000_000, f"the vendored MathJax grew to {size / 1e6:.1f} MB: keep only what the site loads"


def test_mathjax_config_breaks_display_formulas_and_stays_on_the_site():
    """The configuration asks MathJax 4 to break wide display formulas, loads its fonts from the
    site (the default path is a CDN) and turns off the enrichment whose worker blocks file://."""
    config = (ROOT / "docs" / "assets" / "javascripts" / "mathjax-config.js").read_text(encoding="utf-8")
    assert re.search(r'displayOverflow:[^,\n]*"linebreak"', config)
    assert re.search(r'fonts:\s*"\[mathjax\]/fonts"', config)
    assert re.search(r"enrich:\s*false", config)
    assert (VENDORED_MATHJAX / "fonts" / "mathjax-newcm-font").is_dir()


# --------------------------------------------------------------------------- configuration and helpers


def loaded_config(config: Path = ROOT / "mkdocs.yml"):
    """The configuration as the builder hands it to mkdocs (loaded and validated by mkdocs), with
    the navigation the builder makes from the systems of derivations/."""
    from mdof.report import site, sources, systems

    found = systems.discover(ROOT / "derivations")
    pages = set(site.page_files(ROOT / "docs")) | {p for s in found for p in s.pages}
    pages |= {p for path in sources.find(ROOT / "derivations") for p in sources.Source(path).pages}
    return site.load_config(config, ROOT / "docs", ROOT / "build" / "unused-site", strict=True,
                            navs=systems.navigation(found, pages))


def nav_titles(items, titles=None):
    titles = set() if titles is None else titles
    for item in items:
        if isinstance(item, dict):
            (title, value), = item.items()
            titles.add(title)
            if isinstance(value, list):
                nav_titles(value, titles)
    return titles


def test_mkdocs_yml_navigation_and_languages():
    config = loaded_config()
    assert config["docs_dir"] == str(ROOT / "docs") and config["theme"]["font"] is False
    assert config["theme"]["language"] == "es" and config["site_name"].startswith("Modelación")
    nav = config["nav"]
    assert [next(iter(item)) for item in nav] == [
        "Introducción",
        "Método del diagrama de cuerpo libre",
        "Método de las ecuaciones de Lagrange",
        "Comparación de los métodos",
        "Resultados",
        "Ejemplos del capítulo",
        "Cómo se hizo este informe",
        "Las comprobaciones de la concordancia, sistema por sistema",
    ]
    assert nav[1]["Método del diagrama de cuerpo libre"] == [
        {"Procedimiento": "fbd/index.md"}, {"Sistema 1": "fbd/sistema_1.md"}, {"Sistema 2": "fbd/sistema_2.md"}
    ]
    assert nav[4]["Resultados"][0] == {"Resumen": "results/index.md"}
    i18n = config["plugins"]["i18n"].config
    assert i18n["docs_structure"] == "suffix"
    es, en = i18n["languages"]
    assert (es["locale"], es["name"], es["default"]) == ("es", "Español", True)
    assert (en["locale"], en["name"], en["default"]) == ("en", "English", False)
    assert en["site_name"] == "Modeling of n-degree-of-freedom systems"
    assert es["nav"] == nav  # each language gets its own navigation, made from the systems
    assert [next(iter(item)) for item in en["nav"]][:2] == ["Introduction", "Free-body diagram method"]
    assert en["nav"][4]["Results"][1:] == [{"System 1": "results/sistema_1.md"}, {"System 2": "results/sistema_2.md"}]
    assert [next(iter(i)) for i in en["nav"][5]["Chapter examples"]] == [
        "Examples 7.1 and 7.4", "Examples 7.2 and 7.5", "Examples 7.3 and 7.6"]


def test_languages_come_from_one_place(built):
    """mdof.i18n declares the languages; the config mkdocs gets and the built site follow it."""
    from mdof import i18n
    from mdof.report import hooks, literate, sources

    for config in (loaded_config(), loaded_config(FIXTURES / "mkdocs.yml")):
        languages = config["plugins"]["i18n"].config.languages
        assert [lang.locale for lang in languages] == list(i18n.LANGUAGES)
        assert [lang.locale for lang in languages if lang.default] == [i18n.DEFAULT]
        for lang in languages:
            about = i18n.language(lang.locale)
            assert (lang.name, lang.site_name) == (about["name"], about["site_name"])
            # an explicit nav: (the fixture's) has its fixed titles translated from the catalogue
            assert set(about.get("nav") or {}) <= set(lang.nav_translations or {})
        assert config["theme"]["language"] == i18n.DEFAULT
        assert hooks.__file__ in config["hooks"] or any(
            Path(h).resolve() == Path(hooks.__file__).resolve() for h in config["hooks"])
    assert sources.LANGUAGES is i18n.LANGUAGES and literate.LANGUAGES is i18n.LANGUAGES
    # The built site: the default language at the root, one folder per other language, no other.
    others = [code for code in i18n.LANGUAGES if code != i18n.DEFAULT]
    folders = {p.name for p in built.site_dir.iterdir() if p.is_dir()} - {"assets", "search", "figures"}
    assert {f for f in folders if len(f) == 2} == set(others)
    for code in others:
        assert (built.site_dir / code / "index.html").is_file()
    html = (built.site_dir / "index.html").read_text(encoding="utf-8")
    assert sorted(re.findall(r'hreflang="([a-z]{2})" class="md-select__link"', html)) == sorted(i18n.LANGUAGES)


def test_say_takes_exactly_the_languages():
    from mdof.report.literate import say

    with pytest.raises(TypeError, match="missing en"):
        say(es="solo")
    with pytest.raises(TypeError, match="unknown fr"):
        say(es="a", en="b", fr="c")


def test_the_sitemap_is_in_every_page_folder(built):
    """The post-build hook (src/mdof/report/hooks.py) copies the sitemap for Material's lookup."""
    root = built.site["sitemap.xml"]
    folders = {p.parent for p in html_pages(built.site_dir)}
    assert len(folders) > 2
    for folder in folders:
        assert (folder / "sitemap.xml").read_bytes() == root, folder


def test_literate_formatting_helpers():
    import sympy as sp

    from mdof.report.literate import eq, im, latex, table

    x = sp.Symbol("x")
    assert latex("\\alpha") == "\\alpha" and latex(x**2) == "x^{2}"
    assert im(x) == "$x$"
    assert eq(x, 1) == "$$\nx = 1\n$$"
    assert table([["$|x|$", "a|b"]], ["v", "w"], align="cr") == (
        "| v | w |\n| :-: | --: |\n| $\\vert x\\vert $ | a\\|b |"
    )
    with pytest.raises(ValueError):
        table([[1]], ["a", "b"])


def test_literate_figure_is_reproducible(tmp_path, monkeypatch, capsys):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from mdof.report import literate

    monkeypatch.setenv(literate.ENV_FIGURES, str(tmp_path))
    monkeypatch.setenv(literate.ENV_STEM, "unit")

    def draw(lang):
        fig = Figure(figsize=(2, 2))
        fig.add_subplot().plot([0, 1], [1, 0], label={"es": "uno", "en": "one"}[lang])
        return fig

    saved = []
    for name in ("a", "b"):
        literate.figure(name, draw, caption={"es": "Caso $1$", "en": "Case $1$"})
        saved.append((tmp_path / "unit" / f"{name}.en.svg").read_bytes().replace(b"unit-b-en", b"unit-a-en"))
    assert saved[0] == saved[1]
    out = capsys.readouterr().out
    # Under the builder the caption starts with the figure's label; the page gets its number.
    assert "![Case 1](@figures/unit/a.en.svg)" in out and "<figcaption markdown=\"span\">@@fig:a Caso $1$</figcaption>" in out
    with pytest.raises(ValueError, match="drawn twice"):
        literate.figure("a", draw, caption="x")
    with pytest.raises(ValueError, match="caption missing for en"):
        literate.figure("c", draw, caption={"es": "solo"})


def test_the_cover_leaves_off_a_field_left_unset_and_prints_the_date_as_a_date():
    from mdof.report.site import cover_lines

    report = {"course": {"es": "Vibraciones mecánicas", "en": "Mechanical vibrations"},
              "author": "Ana Pérez Soto", "professor": {"es": "Luis Gómez"}, "date": "2025-06-13"}
    assert cover_lines(report, "es") == {"course": "Vibraciones mecánicas", "author": "Ana Pérez Soto",
                                         "professor": "Profesor: Luis Gómez", "date": "13 de junio de 2025"}
    # No English professor's name: no line, never "Professor: professor's name".
    assert cover_lines(report, "en") == {"course": "Mechanical vibrations", "author": "Ana Pérez Soto",
                                         "date": "13 June 2025"}
    import datetime
    assert cover_lines({"date": datetime.date(2026, 1, 2)}, "en") == {"date": "2 January 2026"}  # as YAML reads it
    assert cover_lines({"author": "", "date": None}, "es") == {}


@pytest.mark.parametrize("report, message", [
    ({"date": "2025"}, "mkdocs.yml: extra.report.date: '2025' is not a date (write it as year-month-day: 2025-06-13)"),
    ({"autor": "Ana"}, "mkdocs.yml: extra.report.autor: not a field of the cover (the cover takes course, author, professor, date)"),
])
def test_a_cover_field_that_cannot_be_printed_is_named(report, message):
    from mdof.report.messages import BuildError
    from mdof.report.site import cover_lines

    with pytest.raises(BuildError) as caught:
        cover_lines(report, "es")
    assert str(caught.value) == message
