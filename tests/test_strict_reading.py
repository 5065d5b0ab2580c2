"""Nothing in a model file is silently ignored: a misspelt key, a key given twice, a parameter
given twice on the command line are refused with one line naming the file, the entry and the
field; and the published JSON Schema (``mdof schema``), generated from the same declarations as
the reader's checks, accepts every shipped model and refuses every key the reader refuses."""
from __future__ import annotations

import copy
import functools
import json
import re

import jsonschema  # installed with nbformat (Jupyter), which the report needs
import pytest
import yaml

from mdof import keys
from mdof.model import ModelError, model_from_dict
from mdof.reader import SCHEMA_FILE, load_data, model_from_text, model_keys, schema, schema_text

from conftest import ROOT, SYSTEMS, run_cli

FIXTURES = ROOT / "tests" / "fixtures" / "systems"
MODELS = sorted(SYSTEMS.glob("*.yaml")) + sorted(FIXTURES.glob("*.yaml"))
VALIDATOR = jsonschema.Draft202012Validator(schema())


def raw(stem: str) -> dict:
    """The data of the model file ``stem``, a copy of its one reading in this process (the
    module's tests read ten files a hundred times: YAML read in Python, 0.7 s)."""
    return copy.deepcopy(_read(stem))


@functools.cache
def _read(stem: str) -> dict:
    folder = SYSTEMS if (SYSTEMS / f"{stem}.yaml").is_file() else FIXTURES
    return load_data(folder / f"{stem}.yaml")


# -- the schema -------------------------------------------------------------------------------------

def test_the_schema_is_a_draft_2020_12_json_schema_and_the_committed_file_is_its_output():
    jsonschema.Draft202012Validator.check_schema(schema())
    result = run_cli("schema")
    assert result.returncode == 0 and result.stderr == ""
    assert json.loads(result.stdout) == schema()
    # The file an editor reads (mdof new's first line names it) is that output, byte for byte:
    # regenerate it with `python -m mdof schema > derivations/systems/model.schema.json`.
    assert (SYSTEMS / SCHEMA_FILE).read_text(encoding="utf-8") == result.stdout == schema_text()


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.stem)
def test_every_shipped_model_validates_against_the_schema(path):
    errors = [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in VALIDATOR.iter_errors(load_data(path))]
    assert errors == []


@pytest.mark.parametrize("lang", ["es", "en"])
def test_the_template_of_mdof_new_validates_and_names_the_schema(lang):
    from mdof.new import template

    text = template("my_system", lang)
    assert text.splitlines()[0] == f"# yaml-language-server: $schema={SCHEMA_FILE}"
    assert list(VALIDATOR.iter_errors(yaml.safe_load(text))) == []


def test_the_readme_example_validates():
    text = re.search(r"```yaml\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    data = yaml.safe_load("\n".join(line[3:] for line in text.splitlines()))
    assert list(VALIDATOR.iter_errors(data)) == []


def test_mdof_new_writes_the_schema_beside_the_file_and_leaves_one_there_alone(tmp_path):
    assert run_cli("new", "block_pendulum", "--dir", tmp_path).returncode == 0
    assert (tmp_path / SCHEMA_FILE).read_text(encoding="utf-8") == schema_text()
    (tmp_path / SCHEMA_FILE).write_text("{}\n", encoding="utf-8")  # a student's own: not touched
    assert run_cli("new", "second_system", "--dir", tmp_path).returncode == 0
    assert (tmp_path / SCHEMA_FILE).read_text(encoding="utf-8") == "{}\n"


@pytest.mark.parametrize("name", ["results", "index", "comparison"])
def test_mdof_new_refuses_a_name_the_report_uses(tmp_path, name):
    import shutil

    shutil.copy(ROOT / "derivations" / "comparison.py", tmp_path)
    result = run_cli("new", name, "--dir", tmp_path / "systems")
    assert result.returncode == 2 and "choose another NAME" in result.stderr
    assert not (tmp_path / "systems" / f"{name}.yaml").exists()


def _variants(spec, seen=None):
    """Every :class:`keys.Variants` in the declarations."""
    seen = [] if seen is None else seen
    if isinstance(spec, keys.Variants):
        seen.append(spec)
        for c in spec.cases:
            _variants(c.entry, seen)
    elif isinstance(spec, keys.Entry):
        for value in spec.keys.values():
            _variants(value, seen)
    elif isinstance(spec, keys.Names):
        _variants(spec.entry, seen)
    return seen


def test_each_kind_of_entry_leaves_out_the_keys_that_choose_the_kinds_before_it():
    """So that the schema's anyOf of the kinds means the reader's first match (a block body
    with an angle is refused by both, not read as a block by one and a rotating body by the other)."""
    found = _variants(model_keys())
    assert len(found) == 5  # bodies, points, springs and dampers (a line or a twist), joints
    for spec in found:
        for i, case in enumerate(spec.cases):
            for before in spec.cases[:i]:
                if not before.equals:
                    assert before.when not in case.entry.keys, (before.when, case.entry.what)


# -- misspelt keys: the reader and the schema refuse them --------------------------------------------

def rename(old, new, value=None):
    """Rename key ``old`` to ``new`` (``old=None``: add ``new: value``)."""
    def edit(entry):
        entry[new] = entry.pop(old) if old is not None else value
    return edit


#: (model, top-level sections added first, path to the entry, its edit, entry, field, message).
MISSPELT = {
    "section": ("sistema_1", {}, (), rename("springs", "sprongs"), "sprongs", None,
                "unknown section 'sprongs' (did you mean 'springs'?)"),
    "title language": ("sistema_1", {}, ("title",), rename(None, "fr", "Trois blocs"), "title", "fr",
                       "unknown language 'fr'"),
    "description language": ("sistema_1", {}, ("description",), rename("en", "eng"), "description", "eng",
                             "did you mean 'en'?"),
    "parameter": ("sistema_1", {}, ("parameters", "m"), rename("latex", "latx"), "parameters.m", "latx",
                  "did you mean 'latex'?"),
    "coordinate": ("sistema_1", {}, ("coordinates", "x1"), rename(None, "unit", "m"), "coordinates.x1", "unit",
                   "unknown key 'unit'"),
    "input": ("support_motion", {}, ("inputs", "u"), rename("latex", "latexx"), "inputs.u", "latexx",
              "did you mean 'latex'?"),
    "block body": ("sistema_1", {}, ("bodies", "b1"), rename(None, "torsional", True), "bodies.b1", "torsional",
                   "unknown key 'torsional' (a block body takes: block, en, es, mass)"),
    "block": ("example_7_2", {}, ("bodies", "seat", "block"), rename("axis", "axes"), "bodies.seat", "block.axes",
              "unknown key 'axes' (did you mean 'axis'?)"),
    "rod": ("sistema_2", {}, ("bodies", "rod", "rod"), rename("length", "lenght"), "bodies.rod", "rod.lenght",
            "did you mean 'length'?"),
    "rod body with its angle outside rod:": ("sistema_2", {}, ("bodies", "rod"), rename(None, "angle", "theta"),
                                            "bodies.rod", "angle", "a rod body takes"),
    "rotating body": ("example_7_2", {}, ("bodies", "car"), rename("inertia", "intertia"), "bodies.car", "intertia",
                      "did you mean 'inertia'?"),
    "shape": ("rolling_disk", {}, ("bodies", "disk", "shape"), rename("radius", "radious"), "bodies.disk",
              "shape.radious", "did you mean 'radius'?"),
    "particle with an inertia": ("simple_pendulum", {}, ("bodies", "bob"), rename(None, "inertia", "m"),
                                 "bodies.bob", "inertia", "a body without an angle (a particle) takes"),
    "ground point": ("support_motion", {}, ("points", "S"), rename("moves", "move"), "points.S", "move",
                     "unknown key 'move' (did you mean 'moves'?)"),
    "moving point on a body": ("example_7_2", {}, ("points", "A"), rename(None, "moves", [0, "y1(t)"]),
                               "points.A", "moves", "a point on a body takes"),
    "point at and along": ("sistema_2", {}, ("points", "P"), rename(None, "at", [0, 0]), "points.P", "along",
                           "give 'at' or 'along', not both"),
    "spring": ("sistema_1", {}, ("springs", "k1"), rename("stiffness", "stiffnes"), "springs.k1", "stiffnes",
               "unknown key 'stiffnes' (did you mean 'stiffness'?)"),
    "damper": ("support_motion", {}, ("dampers", "c1"), rename("coefficient", "coeficient"), "dampers.c1",
               "coeficient", "did you mean 'coefficient'?"),
    "force": ("example_7_1", {}, ("forces", "F"), rename("direction", "directon"), "forces.F", "directon",
              "did you mean 'direction'?"),
    "moment": ("sistema_2", {"moments": {"M0": {"body": "rod", "magnitude": "m*g*L"}}}, ("moments", "M0"),
               rename("magnitude", "magnitud"), "moments.M0", "magnitud", "did you mean 'magnitude'?"),
    "pin": ("pulley_cable", {}, ("joints", "O"), rename(None, "latx", "O"), "joints.O", "latx",
            "did you mean 'latex'?"),
    "surface": ("sistema_1", {"joints": {"N2": {"type": "surface", "body": "b1", "normal": [0, 1]}}},
                ("joints", "N2"), rename("normal", "normals"), "joints.N2", "normals", "did you mean 'normal'?"),
    "guide": ("example_7_2", {}, ("joints", "H"), rename("normal", "norml"), "joints.H", "norml",
              "did you mean 'normal'?"),
    "link": ("simple_pendulum", {}, ("joints", "T"), rename(None, "ends", "bob"), "joints.T", "ends",
             "did you mean 'end'?"),
    "rolling": ("rolling_disk", {}, ("joints", "C"), rename("radius", "radious"), "joints.C", "radious",
                "did you mean 'radius'?"),
    "cable": ("pulley_cable", {}, ("joints", "T"), rename("pulley", "pully"), "joints.T", "pully",
              "did you mean 'pulley'?"),
    "gear": ("gear_pair", {}, ("joints", "P"), rename("radii", "radius"), "joints.P", "radius",
             "did you mean 'radii'?"),
    "gear with a body": ("gear_pair", {}, ("joints", "P"), rename(None, "body", "gear1"), "joints.P", "body",
                         "did you mean 'bodies'?"),
    "drawing": ("sistema_2", {}, ("drawing",), rename("values", "value"), "drawing", "value",
                "did you mean 'values'?"),
    "analysis": ("sistema_1", {}, ("analysis",), rename("duration", "duratoin"), "analysis", "duratoin",
                 "did you mean 'duration'?"),
    "analysis value": ("sistema_1", {}, ("analysis", "values", "m"), rename("unit", "unti"), "analysis.values.m",
                       "unti", "did you mean 'unit'?"),
    "harmonic forcing": ("sistema_1", {}, ("analysis", "forcing", "harmonic"), rename("amplitude", "amplitud"),
                         "analysis", "forcing.harmonic.amplitud", "did you mean 'amplitude'?"),
    "forcing signal": ("sistema_1", {}, ("analysis",), rename(None, "forcing", {"signal": {"coordinate": "x1",
                                                                                           "forse": "sin(t)"}}),
                       "analysis", "forcing.signal.forse", "did you mean 'force'?"),
    "harmonic and signal": ("sistema_1", {}, ("analysis", "forcing"),
                            rename(None, "signal", {"coordinate": "x1", "force": "sin(t)"}), "analysis",
                            "forcing.signal", "give one of 'harmonic', 'signal', 'base', not 'harmonic' and 'signal'"),
}


def misspelt(case: str) -> dict:
    stem, sections, path, edit, *_ = MISSPELT[case]
    data = copy.deepcopy(raw(stem))
    data.update(copy.deepcopy(sections))
    entry = data
    for part in path:
        entry = entry[part]
    edit(entry)
    return data


@pytest.mark.parametrize("case", sorted(MISSPELT))
def test_a_misspelt_key_is_refused_naming_entry_field_and_the_closest_key(case):
    *_, entry, field, message = MISSPELT[case]
    with pytest.raises(ModelError) as info:
        model_from_dict(misspelt(case), source="m.yaml")
    assert (info.value.file, info.value.entry, info.value.field) == ("m.yaml", entry, field), str(info.value)
    assert message in info.value.message


@pytest.mark.parametrize("case", sorted(MISSPELT))
def test_the_schema_refuses_every_key_the_reader_refuses(case):
    assert not VALIDATOR.is_valid(misspelt(case))
    stem, sections, *_ = MISSPELT[case]
    unchanged = {**copy.deepcopy(raw(stem)), **copy.deepcopy(sections)}
    assert VALIDATOR.is_valid(unchanged)  # the edit is what it refuses


def test_a_misspelt_stiffness_is_exit_2_on_one_line_not_a_chain_without_springs(tmp_path):
    """The three-mass chain with k1's stiffness misspelt: the line names the key written and the
    one meant (it said 'missing the stiffness', as if there were none)."""
    path = tmp_path / "chain.yaml"
    path.write_text(yaml.safe_dump(misspelt("spring")), encoding="utf-8")
    result = run_cli("derive", path, "--json")
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.splitlines() == [f"mdof: {path}: springs.k1: field 'stiffnes': unknown key 'stiffnes' "
                                          "(did you mean 'stiffness'?)"]


@pytest.mark.parametrize("section, name, noun", [
    ("drawing", "values", "parameter"), ("drawing", "displaced", "coordinate"),
    ("analysis", "values", "parameter"), ("analysis", "initial", "coordinate")])
def test_numbers_for_an_undeclared_name_are_refused(section, name, noun):
    """sistema_2 (pinned rod and two blocks): a value for 'LL' or a start for 'thetta' would
    otherwise be dropped, and the figure or the response drawn with the defaults."""
    data = copy.deepcopy(raw("sistema_2"))
    wrong = "LL" if noun == "parameter" else "thetta"
    data.setdefault(section, {}).setdefault(name, {})[wrong] = {"value": 1, "unit": "m"} if (
        section, name) == ("analysis", "values") else 1
    with pytest.raises(ModelError) as info:
        model_from_dict(data, source="s2.yaml")
    assert info.value.entry == f"{section}.{name}.{wrong}"
    assert f"unknown {noun} {wrong!r} (did you mean" in info.value.message


def test_a_very_long_unknown_key_is_shown_cut_on_one_line():
    data = copy.deepcopy(raw("sistema_1"))
    data["springs"]["k1"]["s" * 100_000] = 1
    with pytest.raises(ModelError) as info:
        model_from_dict(data)
    assert len(str(info.value)) < 300 and "(100000 characters)" in str(info.value)


def test_a_description_in_one_string_is_read_in_every_language():
    data = copy.deepcopy(raw("sistema_1"))
    data["description"] = "Tres bloques."
    model = model_from_dict(data)
    assert model.description == {"es": "Tres bloques.", "en": "Tres bloques."}


# -- keys given twice ---------------------------------------------------------------------------------

CHAIN = (SYSTEMS / "sistema_1.yaml").read_text(encoding="utf-8")


def line_of(text: str, needle: str, nth: int = 1) -> int:
    lines = [i for i, line in enumerate(text.splitlines(), 1) if line.startswith(needle)]
    return lines[nth - 1]


def test_two_springs_sections_are_refused_with_their_lines(tmp_path):
    text = CHAIN + "springs:\n  k5: {between: [A, b3], stiffness: k}\n"
    path = tmp_path / "chain.yaml"
    path.write_text(text, encoding="utf-8")
    result = run_cli("derive", path)
    assert result.returncode == 2 and len(result.stderr.splitlines()) == 1
    first, second = line_of(text, "springs:"), line_of(text, "springs:", 2)
    assert (f"line {second}, column 1: the key 'springs' is given twice (first at line {first}"
            in result.stderr), result.stderr


def test_two_springs_of_one_name_are_refused():
    text = CHAIN.replace("  k4: {between: [b3, B], stiffness: k}",
                         "  k4: {between: [b3, B], stiffness: k}\n  k1: {between: [b3, B], stiffness: 5*k}")
    first, second = line_of(text, "  k1:"), line_of(text, "  k1:", 2)
    with pytest.raises(ModelError, match=rf"line {second}, column 3: the key 'k1' is given twice \(first at "
                                         rf"line {first};"):
        model_from_text(text, "chain.yaml")


def test_a_name_twice_in_a_list_section_is_refused():
    with pytest.raises(ModelError, match=r"parameters\[1\]: the name 'm' is given twice"):
        model_from_text("parameters: [m, m]\ncoordinates: [x]\nbodies: {b: {mass: m, block: {coordinate: x}}}")


def test_a_parameter_twice_in_params_is_exit_2():
    result = run_cli("derive", SYSTEMS / "sistema_1.yaml", "--params", "m=2,k=800,m=3")
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.strip().endswith("--params: field 'm': m is given twice"), result.stderr
