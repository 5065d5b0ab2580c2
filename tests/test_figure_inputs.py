"""A figure keyed on its inputs before it is drawn (mdof.report.figure_inputs): a changed input
draws it again, an unchanged one copies every file of the call (same bytes as a fresh draw),
what the key cannot see gives no key, and the check mode catches a draw that reads what the key
does not see."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import mdof
from mdof import draw
from mdof.model import load_model
from mdof.report import figures, literate
from mdof.report.checks import CheckFailed
from mdof.report.figure_inputs import ENV_FIGURE_INPUTS, ENV_FIGURE_INPUTS_LOG, inputs_key

ROOT = Path(__file__).resolve().parents[1]
SISTEMA_1 = ROOT / "derivations" / "systems" / "sistema_1.yaml"


@pytest.fixture
def build(tmp_path, monkeypatch):
    """The environment of a build's kernel: a store, a figures folder, a stem; ``run(name, draw)``
    calls figure() and says what it did (hit, drawn, nokey, checked)."""
    from mdof.draw import svg

    log = tmp_path / "log"
    monkeypatch.setenv(literate.ENV_SVG_STORE, str(tmp_path / "store"))
    monkeypatch.setenv(literate.ENV_FIGURES, str(tmp_path / "figures"))
    monkeypatch.setenv(literate.ENV_STEM, "sistema_1")
    monkeypatch.setenv(ENV_FIGURE_INPUTS_LOG, str(log))
    monkeypatch.delenv(ENV_FIGURE_INPUTS, raising=False)

    def run(name, drawn):
        figures._saved.discard(("sistema_1", name))  # each call is a build of its own
        before = log.read_text().splitlines() if log.exists() else []
        literate.figure(name, drawn, caption="x")
        return log.read_text().splitlines()[len(before)].split()[-1]

    def files(name):
        return {p.name: p.read_bytes() for p in sorted((tmp_path / "figures" / "sistema_1").glob(f"{name}.*svg"))}

    run.files = files
    try:
        yield run
    finally:
        svg.unshare_mathtext()


def model(tmp_path, old="", new=""):
    path = tmp_path / "sistema_1.yaml"
    path.write_text(SISTEMA_1.read_text(encoding="utf-8").replace(old, new), encoding="utf-8")
    return load_model(path)


def schematic(m):
    return lambda lang: draw.plot_schematic(m, lang=lang).figure


def test_sistema_1_schematic_is_drawn_again_when_a_spring_changes_and_copied_when_only_its_analysis_does(
        tmp_path, build, monkeypatch):
    spring = ("k2: {between: [b1, b2], stiffness: 2*k}", "k2: {between: [b1, b2], stiffness: 3*k}")
    analysis = ("k: {value: 800, unit: N/m}", "k: {value: 900, unit: N/m}")
    assert build("esquema", schematic(model(tmp_path))) == "drawn"
    first = build.files("esquema")
    assert build("esquema", schematic(model(tmp_path))) == "hit"  # the same model, read again
    assert build.files("esquema") == first
    # the analysis: section is not the model's: the schematic does not read it
    assert build("esquema", schematic(model(tmp_path, *analysis))) == "hit"
    assert build("esquema", schematic(model(tmp_path, *spring))) == "drawn"
    changed = build.files("esquema")
    assert changed != first
    # a hit gives the bytes a fresh draw gives, every file of the call (narrow ones too)
    assert build("esquema", schematic(model(tmp_path, *spring))) == "hit"
    assert build.files("esquema") == changed
    monkeypatch.setenv(ENV_FIGURE_INPUTS, "off")
    assert build("esquema", schematic(model(tmp_path, *spring))) == "nokey"
    assert build.files("esquema") == changed
    assert any(".narrow." in name for name in changed)  # the call's narrow decision was kept too


def test_a_value_closed_over_changes_the_key_and_a_caption_does_not():
    m = load_model(SISTEMA_1)

    def response(k):
        return lambda lang: draw.plot_modes([k], [[1.0]], ["$x_1$"], lang=lang)

    assert inputs_key(response(20.0), "modos", "sistema_1") == inputs_key(response(20.0), "modos", "sistema_1")
    assert inputs_key(response(20.0), "modos", "sistema_1") != inputs_key(response(21.0), "modos", "sistema_1")
    assert inputs_key(schematic(m), "esquema", "sistema_1") != inputs_key(schematic(m), "esquema", "sistema_2")
    assert inputs_key(schematic(m), "esquema", "sistema_1", "engine 1") != \
        inputs_key(schematic(m), "esquema", "sistema_1", "engine 2")


SCALE = [1.0]  # a global of this module that a draw reads: keyed by its value


def test_a_function_a_draw_calls_is_keyed_by_its_code_and_what_it_reads():
    def height():
        return 2 * SCALE[0]

    drawn = lambda lang: height()  # noqa: E731
    before = inputs_key(drawn, "f", "s")
    SCALE[0] = 3.0
    try:
        assert inputs_key(drawn, "f", "s") != before
    finally:
        SCALE[0] = 1.0
    assert inputs_key(drawn, "f", "s") == before

    def other():
        return 3 * SCALE[0]

    assert inputs_key(lambda lang: other(), "f", "s") != before


class Local:
    """A class of this module (not a trusted one's): its methods are code no key sees."""


def test_what_the_key_cannot_see_gives_no_key():
    import random

    assert inputs_key(lambda lang: Local(), "f", "s") is None
    thing = Local()
    assert inputs_key(lambda lang: thing, "f", "s") is None
    assert inputs_key(lambda lang: random.random(), "f", "s") is None
    assert inputs_key(lambda lang: os.environ["X"], "f", "s") is None
    assert inputs_key(lambda lang: open("data"), "f", "s") is None
    assert inputs_key(lambda lang: globals()["SCALE"], "f", "s") is None
    lock = __import__("threading").Lock()
    assert inputs_key(lambda lang: lock, "f", "s") is None
    # a source's draw that writes a model's title or description (left out of a model's key)
    m = {"k": 1.0}
    assert inputs_key(lambda lang: m.title[lang], "f", "s") is None
    assert inputs_key(lambda lang: getattr(m, "description"), "f", "s") is None
    assert inputs_key(lambda lang: m, "f", "s") is not None


def test_the_check_mode_fails_a_figure_whose_draw_reads_what_its_key_does_not_see(build, monkeypatch):
    from matplotlib.figure import Figure

    # A trusted module's state is named, not keyed: changing it is what the key cannot see.
    monkeypatch.setattr(mdof, "_figure_height", 1.0, raising=False)

    def drawn(lang):
        fig = Figure(figsize=(2, 1 + mdof._figure_height))
        fig.add_subplot().plot([0, 1], [0, 1])
        return fig

    assert build("hidden", drawn) == "drawn"
    mdof._figure_height = 2.0
    assert build("hidden", drawn) == "hit"  # a false hit: the stored figure is the old one
    monkeypatch.setenv(ENV_FIGURE_INPUTS, "check")
    with pytest.raises(CheckFailed) as caught:
        build("hidden", drawn)
    message = str(caught.value)
    assert "\n" not in message and message.startswith("sistema_1: ") and "'hidden'" in message
    mdof._figure_height = 1.0  # as stored: the check draws it and passes
    assert build("hidden", drawn) == "checked"


KEY_OF_THE_SCHEMATIC = """
import sys
from mdof import draw
from mdof.model import load_model
from mdof.report.figure_inputs import inputs_key
m = load_model(sys.argv[1])
print(inputs_key(lambda lang: draw.plot_schematic(m, lang=lang).figure, "esquema", "sistema_1"))
"""


def test_sistema_1_schematic_has_the_same_key_in_another_process():
    keys = set()
    for seed in ("0", "1"):
        env = {**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": str(ROOT / "src")}
        out = subprocess.run([sys.executable, "-c", KEY_OF_THE_SCHEMATIC, str(SISTEMA_1)], env=env,
                             capture_output=True, text=True, check=True)
        keys.add(out.stdout.strip())
    assert len(keys) == 1 and keys != {"None"}


def test_no_figure_reads_a_models_title_or_description():
    """The key leaves out a model's words that only the pages show (PAGE_WORDS): sound while no
    code a figure can run reads them, by attribute or by name (``getattr(m, "title")``),
    nor a model's fields wholesale (``asdict``, ``fields``). The engine's code outside the
    pages (mdof.report) and the command line (mdof.cli) is read here, every function of it."""
    import types

    from mdof.report.figure_inputs import PAGE_WORDS

    def codes(code):
        yield code
        for const in code.co_consts:
            if isinstance(const, types.CodeType):
                yield from codes(const)

    wholesale = {"asdict", "astuple", "fields"}
    readers = []
    package = ROOT / "src" / "mdof"
    for path in sorted(package.rglob("*.py")):
        if path.relative_to(package).parts[0] in ("report", "cli.py"):
            continue
        for code in codes(compile(path.read_text(encoding="utf-8"), str(path), "exec")):
            if set(PAGE_WORDS) & set(code.co_names) or set(PAGE_WORDS) & set(c for c in code.co_consts if isinstance(c, str)) \
                    or wholesale & set(code.co_names):
                readers.append(f"{path.relative_to(package)}:{code.co_qualname}")
    # where a model is made: its class, the reading of its file, its declared keys, a new file
    makers = ["keys.py:<module>", "keys.py:Entry.object_schema", "keys.py:json_schema", "model.py:Model",
              "new.py:<module>", "new.py:<dictcomp>", "reader.py:_Reader.read"]
    assert [r for r in readers if r not in makers] == [], \
        "these read a model's words: drop them from figure_inputs.PAGE_WORDS, or the reading from there"


def test_sistema_1_schematic_is_copied_after_an_edit_of_its_title(tmp_path, build):
    title = ('es: "Sistema 1: cadena de tres masas"', 'es: "Sistema 1: cadena de tres bloques"')
    assert build("esquema", schematic(model(tmp_path))) == "drawn"
    assert build("esquema", schematic(model(tmp_path, *title))) == "hit"


def test_a_copied_figure_keeps_its_labels_in_the_record_for_the_next_kernels(build, tmp_path):
    import json

    from matplotlib.figure import Figure

    from mdof.draw import svg

    def drawn(lang):
        fig = Figure(figsize=(2, 1.5))
        fig.add_subplot().set_xlabel(r"$\ddot{x}_{7}$ (m/s²)")
        return fig

    record = tmp_path / "store" / "mathtext" / "sistema_1.json"

    def labels():
        return {call[1] for call in json.loads(record.read_text(encoding="utf-8"))}

    assert build("labelled", drawn) == "drawn"
    assert r"$\ddot{x}_{7}$ (m/s²)" in labels()
    svg.unshare_mathtext()  # a new kernel: nothing parsed yet
    assert build("labelled", drawn) == "hit"
    assert svg._parsed == {}  # nothing drawn, nothing parsed
    assert r"$\ddot{x}_{7}$ (m/s²)" in labels()  # and yet in the record, as when it was drawn


def test_a_mode_of_the_figure_inputs_that_is_none_is_refused_in_one_line(build, monkeypatch):
    from matplotlib.figure import Figure

    monkeypatch.setenv(ENV_FIGURE_INPUTS, "chek")
    with pytest.raises(ValueError, match=r"^MDOF_FIGURE_INPUTS=chek: use on, off or check$"):
        build("any", lambda lang: Figure())
