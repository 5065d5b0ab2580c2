"""A new system is one file (issue #11): the README's example model file dropped into a copy of
derivations/ becomes its chapter in both languages, in the navigation, the comparison and the
results summary, with downloads whose notebook reruns; removing it removes its pages; the file
`mdof new` writes builds the first time; the `analysis:` section is checked like a model file."""
from __future__ import annotations

import re
import shutil
import textwrap
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT, run_cli
from test_site import html_pages, run_builder

#: A model with dampers and an analysis: section, built with the others (issue #17, 5).
DAMPED = ROOT / "tests" / "fixtures" / "systems" / "damped_chain.yaml"
#: Torsional systems (issue #18: twist paths), each with an analysis: section, built with the others.
TORSIONAL = [ROOT / "tests" / "fixtures" / "systems" / f"{stem}.yaml"
             for stem in ("two_disks_on_a_shaft", "pinned_bar_torsional_spring")]
#: A rotating unbalance (amplitude "me*w**2") and a base motion (forcing: base:), issue #18, 5.
FORCINGS = [ROOT / "tests" / "fixtures" / "systems" / f"{stem}.yaml" for stem in ("unbalanced_machine", "vehicle_on_moving_base")]
#: A gear pair on elastic shafts with an analysis: section (issue #18, 2): its Lagrange page
#: gives the equivalent shaft.
GEARS = ROOT / "tests" / "fixtures" / "systems" / "gear_pair.yaml"
#: Gravity carried by preloaded springs (issue #18, 3): a block hung from a spring carrying a
#: pendulum, a horizontal bar held up by a spring; their free-body pages state the static balance.
PRELOADED = [ROOT / "tests" / "fixtures" / "systems" / f"{stem}.yaml"
             for stem in ("hanging_block_pendulum", "bar_held_by_a_spring")]
README_EXAMPLE = re.search(r"```yaml\n((?:   )?name: my_system\n.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"), re.S)
EXAMPLE = textwrap.dedent(README_EXAMPLE.group(1)) if README_EXAMPLE else ""


def build(tmp: Path, sources: Path):
    result = run_builder(tmp, sources, "--config", str(ROOT / "mkdocs.yml"), docs=ROOT / "docs")
    assert result.returncode == 0, result.stdout + result.stderr
    return result


def article(page: Path) -> str:
    text = page.read_text(encoding="utf-8")
    return text[text.index("<article"):text.index("</article>")]


def nav_links(page: Path) -> list[str]:
    text = page.read_text(encoding="utf-8")
    nav = text[text.index('md-nav--primary'):]
    return re.findall(r'href="([^"#]+\.html)"', nav)


@pytest.fixture(scope="module")
def project(tmp_path_factory, real_build):
    """A copy of derivations/ with the README's example, an `mdof new` file (with its damper), the
    damped chain, the torsional systems, the two new forcings and the gear pair of the fixtures,
    built; then built again without the first two. The build starts from the real site's cache,
    as a student's next `make report` does: the shipped chapters are cached (their results do not
    depend on the new files), the new ones run, and so do the summaries that list every system.

    The copy is the assignment's part without the annex (the book's examples, their sources and
    model files): the new chapters come after the assigned systems, whose pages, navigation and
    summaries the tests read, and the examples' pages, the largest of the site, were converted
    in both builds (and listed by both summaries) for no test. Every other shipped system is
    cached and built as in the real project."""
    assert README_EXAMPLE, "README.md lost its example model file"
    tmp = tmp_path_factory.mktemp("chapters")
    sources = tmp / "derivations"
    shutil.copytree(ROOT / "derivations", sources, ignore=shutil.ignore_patterns("__pycache__", "figures", "example_*"))
    assert {p.stem for p in sources.glob("*.py")} >= {"sistema_1", "sistema_2", "comparison", "results"}
    shutil.copytree(real_build / "build" / "cache", tmp / "build" / "cache")
    (sources / "systems" / "my_system.yaml").write_text(EXAMPLE, encoding="utf-8")
    for path in [DAMPED, *TORSIONAL, *FORCINGS, GEARS, *PRELOADED]:
        shutil.copy(path, sources / "systems" / path.name)
    made = run_cli("new", "fresh_start", "--dir", sources / "systems", "--lang", "en")
    assert made.returncode == 0, made.stderr
    first = build(tmp, sources)
    said = first.stdout + first.stderr
    assert re.search(r"sistema_1\.py: cached", said) and re.search(r"comparison\.py: running", said), said
    kept = tmp / "first"
    shutil.copytree(tmp / "site", kept / "site")
    return tmp, sources, kept / "site", first


@pytest.mark.parametrize("stem", ["my_system", "fresh_start", "damped_chain", "two_disks_on_a_shaft",
                                  "pinned_bar_torsional_spring", "unbalanced_machine", "vehicle_on_moving_base",
                                  "gear_pair", "hanging_block_pendulum", "bar_held_by_a_spring"])
def test_a_model_file_alone_is_a_chapter_in_both_languages(project, stem):
    _, _, site, first = project
    assert f"build/generated/{stem}.py: running" in first.stdout or f"generated/{stem}.py: running" in first.stdout
    for part in ("fbd", "lagrange", "results"):
        for page in (site / part / f"{stem}.html", site / "en" / part / f"{stem}.html"):
            assert page.is_file(), page
    es, en = article(site / "lagrange" / f"{stem}.html"), article(site / "en" / "lagrange" / f"{stem}.html")
    assert "Concordancia de los dos métodos" in es and "Agreement of the two methods" in en
    assert "diagrama de cuerpo libre" in article(site / "fbd" / f"{stem}.html")
    assert "Natural frequencies" in article(site / "en" / "results" / f"{stem}.html")
    # in the navigation of both languages, after the assigned systems
    for root in (site, site / "en"):
        links = nav_links(root / "index.html")
        assert f"fbd/{stem}.html" in links and f"results/{stem}.html" in links
        assert links.index("fbd/sistema_2.html") < links.index(f"fbd/{stem}.html")
    # in the summaries
    assert f"{stem}.html" in article(site / "results" / "index.html")
    assert f"lagrange/{stem}.html" in article(site / "en" / "comparison.html")


def test_the_readme_example_forced_response_is_drawn(project):
    _, _, site, _ = project
    images = re.findall(r'src="([^"]+)"', article(site / "results" / "my_system.html"))
    assert any("respuesta_armonica" in s for s in images)


def test_a_damped_system_results_page_gives_zeta_and_the_damped_frequency(project):
    """The damped chain (a damper between the blocks, its second mode overdamped at the file's
    values) builds: its results page gives each mode's ζ and ω_d from the state-space form, in
    both languages, the overdamped mode said so; the harmonic forcing's caption gives F₀ and its
    unit. The `mdof new` template, which has a damper, gives ζ too."""
    import mdof
    from mdof.analysis import load_analysis
    from mdof.linear import damped_modes
    from mdof.report.narration import num

    _, _, site, _ = project
    d = mdof.derive(DAMPED)
    values = dict(load_analysis(DAMPED, d.model).values)
    modes = damped_modes(*d.linear.numeric(values))
    assert list(modes.oscillates) == [True, False] and modes.overdamped[1]
    pages = {"es": article(site / "results" / "damped_chain.html"),
             "en": article(site / "en" / "results" / "damped_chain.html")}
    said = {"es": ("razón de amortiguamiento", "frecuencia natural amortiguada", "sobreamortiguado",
                   "forma de estado", "no es proporcional"),
            "en": ("damping ratio", "damped natural frequency", "overdamped", "state-space form",
                   "not proportional")}
    for lang, page in pages.items():
        for words in said[lang]:
            assert words in page, (lang, words)
        cells = re.findall(r"<td[^>]*>(.*?)</td>", page)
        for shown in (num(modes.ζ[0], lang), num(modes.ω_d[0], lang), num(modes.ζ[1], lang)):
            assert shown in cells, (lang, shown)
        assert ("sobreamortiguado" if lang == "es" else "overdamped") in cells
        assert re.search(r"F_0 = 50\\\)</span> N (sobre|on)", page), lang
    fresh = article(site / "en" / "results" / "fresh_start.html")
    assert "damping ratio" in fresh and "damped natural frequency" in fresh


def test_the_torsional_chapters_show_their_couples_and_units(project):
    """The disks' free-body page tabulates each shaft's couple as k_t times the twist, with its
    sense (↺), in both languages; the results page gives the modes from the analysis: values."""
    _, _, site, _ = project
    for lang, root in (("es", site), ("en", site / "en")):
        page = article(root / "fbd" / "two_disks_on_a_shaft.html")
        assert "k_{t2}" in page and "\\varphi_2 - \\varphi_1" in page and "↺" in page, lang
        assert ("resorte torsional" if lang == "es" else "torsional spring") in page, lang
        results = article(root / "results" / "two_disks_on_a_shaft.html")
        assert ("Frecuencias naturales" if lang == "es" else "Natural frequencies") in results


def test_the_unbalanced_machine_and_the_vehicle_results_pages_draw_their_forcings(project):
    """The rotating unbalance's figure gives the amplitude law F₀(ω) = m₀e ω² in its caption; the
    vehicle's page draws the transmissibility |X/Y| against ω/ω₁ with the base R and its Y; in
    both languages. The machine (one mode) is said proportionally damped, the quarter-car not."""
    _, _, site, _ = project
    said = {"unbalanced_machine": {"es": ("F_0(\\omega) = m_0 e \\omega^{2}", "desbalance rotatorio",
                                          "El amortiguamiento es proporcional"),
                                   "en": ("F_0(\\omega) = m_0 e \\omega^{2}", "rotating unbalance",
                                          "The damping is proportional")},
            "vehicle_on_moving_base": {"es": ("Transmisibilidad del movimiento de la base", "punto R del suelo",
                                              "Y = 0{,}01", "no es proporcional"),
                                       "en": ("Transmissibility of the base motion", "ground point R",
                                              "Y = 0.01", "not proportional")}}
    figures = {"unbalanced_machine": "respuesta_armonica", "vehicle_on_moving_base": "transmisibilidad"}
    for stem, langs in said.items():
        for lang, phrases in langs.items():
            page = article(site / ("en/" if lang == "en" else "") / "results" / f"{stem}.html")
            for phrase in phrases:
                assert phrase in page, (stem, lang, phrase)
            assert any(figures[stem] in src for src in re.findall(r'src="([^"]+)"', page)), (stem, lang)


def pages_saying(site: Path, rel: str, said: dict[str, tuple[str, ...]]):
    """Yield ``(lang, root, article)`` for the page ``rel`` of each language, after asserting
    that it holds that language's words of ``said``."""
    for lang, root in (("es", site), ("en", site / "en")):
        page = article(root / rel)
        for words in said[lang]:
            assert words in page, (lang, words)
        yield lang, root, page


def test_a_gear_pair_lagrange_page_gives_the_equivalent_shaft(project):
    """The gear pair's generated chapter says, in both languages, what its one-coordinate M and K
    are: the equivalent inertia and stiffness referred to shaft 1, J_eq = J₁ + J₂ (r₁/r₂)²; its
    free-body page has the mesh force F_P among the reactions."""
    _, _, site, _ = project
    said = {"es": ("Eje equivalente", "relación de transmisión"), "en": ("Equivalent shaft", "gear ratio")}
    for lang, root, page in pages_saying(site, "lagrange/gear_pair.html", said):
        # the site's screen form (mdof.report.screen) sets each row of the aligned block alone
        assert r"J_{eq} = M_{11} = J_1 + J_2 \left(\frac{r_1}{r_2}\right)^{2}" in page, lang
        assert "F_{P}" in article(root / "fbd" / "gear_pair.html"), lang


def test_the_preloaded_chapters_state_the_static_balance(project):
    """The hanging block's free-body page states, in both languages, the static balance
    k δ_st = g (m₁ + m₂) and δ_st, and tabulates the spring's force k (δ_st − y); the bar's its
    balance k a δ_st = m g L/2; both results pages give the modes from the analysis: values."""
    _, _, site, _ = project
    said = {"es": ("Equilibrio estático", "cancela los pesos"), "en": ("Static equilibrium", "cancels the weights")}
    for lang, root, page in pages_saying(site, "fbd/hanging_block_pendulum.html", said):
        assert r"k \delta_{\mathrm{st}} = g \left(m_1 + m_2\right)" in page, lang
        assert r"k \left(\delta_{\mathrm{st}} - y\right)" in page, lang
        bar = article(root / "fbd" / "bar_held_by_a_spring.html")
        assert r"k a \delta_{\mathrm{st}} = \frac{1}{2} m g L" in bar, lang
        for stem in ("hanging_block_pendulum", "bar_held_by_a_spring"):
            results = article(root / "results" / f"{stem}.html")
            assert ("Frecuencias naturales" if lang == "es" else "Natural frequencies") in results, (stem, lang)


def test_downloads_and_the_notebook_reruns(project, tmp_path):
    _, _, site, _ = project
    folder = site / "downloads" / "my_system"
    assert {p.name for p in folder.iterdir()} == {"my_system.yaml", "my_system.py", "my_system.ipynb", "my_system.zip"}
    assert "downloads/my_system/my_system.ipynb" in article(site / "en" / "fbd" / "my_system.html")
    assert (folder / "my_system.yaml").read_text(encoding="utf-8") == EXAMPLE
    with zipfile.ZipFile(folder / "my_system.zip") as bundle:
        bundle.extractall(tmp_path)
    # The schema the model's first line may name travels with it, the same bytes as the project's.
    assert (tmp_path / "my_system" / "systems" / "model.schema.json").read_bytes() == \
        (ROOT / "derivations" / "systems" / "model.schema.json").read_bytes()
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(tmp_path / "my_system" / "my_system.ipynb", as_version=4)
    assert all(c.metadata.get("execution") is None for c in nb.cells)
    assert [c["id"] for c in nb.cells] == [f"cell-{i}" for i in range(1, len(nb.cells) + 1)]
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path / "my_system")}}).execute()
    shown = "".join(o.get("data", {}).get("text/markdown", "") for c in nb.cells if c.cell_type == "code"
                    for o in c.outputs)
    assert "Natural frequencies" in shown or "Frecuencias naturales" in shown


def test_removing_the_file_removes_its_pages(project):
    tmp, sources, _, _ = project
    (sources / "systems" / "my_system.yaml").unlink()
    (sources / "systems" / "fresh_start.yaml").unlink()
    build(tmp, sources)
    site = tmp / "site"
    left = [p for p in site.rglob("*") if "my_system" in p.name or "fresh_start" in p.name]
    assert not left, left
    for page in html_pages(site):
        text = page.read_text(encoding="utf-8")
        assert "my_system" not in text and "fresh_start" not in text, page
    assert not (tmp / "build" / "generated" / "my_system.py").exists()


def test_mdof_new_refuses_to_overwrite(tmp_path):
    first = run_cli("new", "twice", "--dir", tmp_path)
    assert first.returncode == 0
    before = (tmp_path / "twice.yaml").read_bytes()
    again = run_cli("new", "twice", "--dir", tmp_path, "--lang", "en")
    assert again.returncode == 2 and "already exists" in again.stderr
    assert (tmp_path / "twice.yaml").read_bytes() == before
    assert run_cli("new", "no good", "--dir", tmp_path).returncode == 2
    import mdof
    from mdof.analysis import load_analysis

    d = mdof.derive(tmp_path / "twice.yaml")
    assert d.agreement.holds and load_analysis(tmp_path / "twice.yaml", d.model) is not None
    text = before.decode()
    for section in ("parameters", "coordinates", "inputs", "gravity", "bodies", "points", "springs",
                    "dampers", "forces", "moments", "joints", "drawing", "analysis"):
        assert re.search(rf"^{section}:", text, re.M), section


def test_mdof_new_beside_a_script_that_is_no_literate_source(tmp_path):
    """A folder of one's own beside a plain script takes the file; a `systems/` folder, whose
    parent a build reads as its sources, gets one line naming the script a build would refuse
    (it was a traceback from the sources reader)."""
    (tmp_path / "helper.py").write_text("print('hi')\n", encoding="utf-8")
    own = run_cli("new", "beside", "--dir", tmp_path / "mine")
    assert own.returncode == 0 and (tmp_path / "mine" / "beside.yaml").is_file(), own.stderr
    build = run_cli("new", "beside", "--dir", tmp_path / "systems")
    assert build.returncode == 2 and "Traceback" not in build.stderr
    assert build.stderr.count("\n") == 1 and "helper.py" in build.stderr and "page=" in build.stderr
    assert not (tmp_path / "systems" / "beside.yaml").exists()


def test_the_order_of_the_systems():
    from mdof.report.systems import order_key

    stems = ["zeta", "example_7_2", "sistema_10", "alpha", "sistema_2", "example_7_1", "sistema_1"]
    assert sorted(stems, key=order_key) == ["sistema_1", "sistema_2", "sistema_10", "example_7_1",
                                            "example_7_2", "alpha", "zeta"]


# --------------------------------------------------------------------------- analysis:


@pytest.fixture(scope="module")
def model():
    from mdof.model import load_model
    return load_model(ROOT / "derivations" / "systems" / "sistema_1.yaml")


GOOD = {"values": {"m": {"value": 2, "unit": "kg"}, "k": "800 N/m", "g": "9.81 m/s^2"},
        "initial": {"x1": 0.01}, "forcing": {"harmonic": {"coordinate": "x2", "amplitude": 3, "frequencies": [1, 50]}},
        "duration": "3/2"}


def test_analysis_reads_values_units_state_forcing(model):
    from mdof.analysis import Harmonic, Signal, analysis_from_dict

    a = analysis_from_dict(GOOD, model, "f.yaml")
    assert a.values == {"m": 2.0, "k": 800.0, "g": 9.81} and a.units["g"] == "m/s^2"
    assert a.initial == (0.01, 0.0, 0.0) and a.duration == 1.5
    assert a.forcing == Harmonic(1, 3.0, (1.0, 50.0)) and a.force_on == 1
    s = analysis_from_dict({**GOOD, "forcing": {"signal": {"coordinate": "x1", "force": "10*sin(5*t)"}}}, model, "f.yaml")
    assert isinstance(s.forcing, Signal) and abs(s.forcing(0.1) - 10 * __import__("math").sin(0.5)) < 1e-12


@pytest.mark.parametrize("change, where", [
    ({"values": {"m": "2 kg"}}, "analysis.values: no value for k, g"),
    ({"values": {**GOOD["values"], "m": "2 furlong"}}, "analysis.values.m: field 'unit'"),
    ({"values": {**GOOD["values"], "m": "__import__('os') kg"}}, "analysis.values.m: field 'value'"),
    ({"values": {**GOOD["values"], "q": "1 kg"}}, "analysis.values.q: unknown parameter"),
    ({"initial": {"y": 1}}, "analysis.initial.y: field 'coordinate': unknown coordinate"),
    ({"forcing": {"harmonic": {"coordinate": "x1", "frequencies": [5, 1]}}}, "field 'frequencies'"),
    ({"forcing": {"signal": {"coordinate": "x1", "force": "k*t"}}}, "field 'force': unknown symbol 'k'"),
    ({"forcing": {"signal": {"coordinate": "x1", "force": "t.real"}}}, "attribute access"),
    ({"duration": -1}, "field 'duration'"),
    ({"speed": 3}, "analysis: field 'speed': unknown key"),
    ({"values": {**GOOD["values"], "m": {"value": "sqrt(-1)", "unit": "kg"}}},
     "analysis.values.m: field 'value': expected a real number"),
    ({"forcing": {"signal": {"coordinate": "x1", "force": "tan(t)"}}, "duration": 3},
     "field 'force': the force 'tan(t)' is singular or not real on the interval [0, 3] s (at t = 1.5708 s)"),
    ({"forcing": {"signal": {"coordinate": "x1", "force": "1/t"}}}, "field 'force': the force '1/t' is singular"),
    ({"values": {**GOOD["values"], "m": {"value": 1e-300, "unit": "kg"}}},
     "analysis.values.m: field 'value': 1e-300 is outside [1e-100, 1e+100]"),
    ({"forcing": {"signal": {"coordinate": "x1", "force": "sqrt(t - 1)"}}}, "field 'force': the force 'sqrt(t - 1)'"),
    ({"forcing": {"signal": {"coordinate": "x1", "force": "exp(1000)*t"}}}, "field 'force': the number exp(1000) is too large"),
])
def test_analysis_errors_name_file_entry_and_field(model, change, where):
    from mdof.analysis import analysis_from_dict
    from mdof.model import ModelError

    with pytest.raises(ModelError) as info:
        analysis_from_dict({**GOOD, **change}, model, "f.yaml")
    assert str(info.value).startswith("f.yaml: ") and where in str(info.value), str(info.value)


def test_a_signal_regular_on_its_interval_is_read(model):
    """tan t is singular at π/2 only: over 1.5 s (GOOD's duration) it is a force like any other."""
    from mdof.analysis import Signal, analysis_from_dict

    a = analysis_from_dict({**GOOD, "forcing": {"signal": {"coordinate": "x1", "force": "tan(t)"}}}, model, "f.yaml")
    assert isinstance(a.forcing, Signal) and abs(a.forcing(1.5) - __import__("math").tan(1.5)) < 1e-9


def test_sistema_1_duration_is_bounded_in_periods_of_its_slowest_mode(model):
    """duration: 1e4 s on sistema_1 (ω₁ ≈ 15.6 rad/s) is some 25 000 periods: refused naming the
    field and the longest duration allowed; 100 periods exactly is accepted."""
    import math
    import mdof
    from mdof.analysis import MAX_PERIODS, analysis_from_dict, check_duration
    from mdof.model import ModelError

    d = mdof.derive(model)
    a = analysis_from_dict({**GOOD, "duration": 1e4}, model, "f.yaml")
    ω = d.linear.modes(dict(a.values))[0]
    longest = MAX_PERIODS * 2 * math.pi / min(ω)
    with pytest.raises(ModelError) as info:
        check_duration(a, ω)
    message = str(info.value)
    assert message.startswith("f.yaml: analysis: field 'duration': 10000 s is ")
    assert f"at most {longest:.3g} s" in message and f"{MAX_PERIODS} periods" in message
    check_duration(analysis_from_dict({**GOOD, "duration": longest * 0.999}, model, "f.yaml"), ω)


def test_a_chapter_without_analysis_says_how_to_add_it(tmp_path, monkeypatch, capsys):
    import mdof
    from mdof.report import chapter

    path = tmp_path / "bare.yaml"
    text = (ROOT / "derivations" / "systems" / "sistema_1.yaml").read_text(encoding="utf-8")
    path.write_text(text[:text.index("\n# The numbers of the results page")] + "\n", encoding="utf-8")
    d = mdof.derive(path)
    assert chapter.results_section(d, path) is None
    out = capsys.readouterr().out
    assert "analysis:" in out and "Faltan los valores numéricos" in out and "The numeric values are missing" in out
