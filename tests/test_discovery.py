"""The tests find the model files on disk: a new file in derivations/systems/ is tested (both
routes, the third route, the CLI, influence coefficients, modes) without editing a list."""
from __future__ import annotations

import re
import shutil

import pytest

import mdof
from mdof.report import systems
from mdof.report.messages import BuildError

from conftest import ROOT, SHIPPED_RESERVED, SYSTEM_STEMS, SYSTEMS, discover_systems
from test_site import run_builder

ONE_BLOCK = """\
name: one_block
title: {es: "Un bloque", en: "One block"}
parameters:
  m: {latex: m}
  k: {latex: k}
coordinates:
  x: {latex: x}
bodies:
  b: {mass: m, block: {coordinate: x, at: [2, 0]}}
points:
  W: {at: [0, 0]}
springs:
  k1: {between: [W, b], stiffness: k}
"""


def test_shipped_systems_are_the_model_files_on_disk():
    on_disk = sorted(p.stem for p in SYSTEMS.iterdir() if p.suffix == ".yaml")
    assert SYSTEM_STEMS == on_disk == discover_systems()
    # The assignment's two systems and the chapter's three examples are all there.
    assert {"sistema_1", "sistema_2", "example_7_1", "example_7_2", "example_7_3"} <= set(SYSTEM_STEMS)


def test_a_one_block_model_dropped_in_the_folder_is_picked_up(tmp_path):
    folder = tmp_path / "systems"
    shutil.copytree(SYSTEMS, folder)
    (folder / "one_block.yaml").write_text(ONE_BLOCK)
    (folder / "notes.txt").write_text("not a model")
    (folder / "drafts.yaml").mkdir()            # a folder named like a model is not one
    found = discover_systems(folder)
    assert found == sorted(SYSTEM_STEMS + ["one_block"])
    assert found == sorted(found)
    # What the parametrised tests then do with it: both routes agree on a block on a spring.
    d = mdof.derive(folder / "one_block.yaml")
    assert d.agreement.holds and d.linear.K[0, 0] == d.model.parameters[1].symbol


# -- what discovery cannot take is named, not skipped --------------------------------------------------

def one_block_folder(tmp_path, name):
    folder = tmp_path / "systems"
    folder.mkdir()
    (folder / "sistema_1.yaml").write_text((SYSTEMS / "sistema_1.yaml").read_text())
    (folder / name).write_text(ONE_BLOCK)
    return folder


@pytest.mark.parametrize("name", ["one_block.yml", "one_block.YAML"])
def test_a_model_file_with_another_yaml_suffix_is_named_with_its_new_name(tmp_path, name):
    folder = one_block_folder(tmp_path, name)
    for discovery in (lambda: discover_systems(folder), lambda: systems.discover(tmp_path)):
        with pytest.raises(BuildError, match=rf"systems/{name}: a model file ends in \.yaml: rename it one_block\.yaml$"):
            discovery()


@pytest.mark.parametrize("name, new", [("Péndulo doble.yaml", "Pendulo_doble.yaml"), ("two blocks.yaml", "two_blocks.yaml"),
                                       ("_draft.yaml", "draft.yaml")])
def test_a_stem_that_cannot_name_a_page_is_named_with_what_to_rename_it(tmp_path, name, new):
    folder = one_block_folder(tmp_path, name)
    with pytest.raises(BuildError, match=rf"cannot name a system's pages .*: rename it {new}$"):
        discover_systems(folder)
    (folder / name).rename(folder / new)  # and renamed as it says, it is a system
    assert new[:-5] in discover_systems(folder)


RESERVED = SHIPPED_RESERVED  # systems.reserved_names(ROOT / "derivations", ROOT / "docs"), read at collection


def test_the_names_the_report_uses_come_from_the_builder_the_docs_and_the_sources():
    assert {"results", "comparison", "index", "fbd", "lagrange", "examples", "print", "downloads", "assets",
            "figures", "about"} <= set(RESERVED)
    assert not set(RESERVED) & set(SYSTEM_STEMS)


@pytest.mark.parametrize("name", sorted(RESERVED))
def test_a_stem_the_report_uses_is_refused_naming_the_clash(tmp_path, name):
    folder = one_block_folder(tmp_path, f"{name.capitalize()}.yaml")  # in any case
    with pytest.raises(BuildError) as info:
        systems.find_models(folder, RESERVED)
    assert f"'{name.capitalize()}' is {RESERVED[name]}: rename the model file" in str(info.value)


def test_a_model_named_like_the_comparison_source_is_not_given_that_source_as_its_chapter(tmp_path):
    sources = tmp_path / "derivations"
    (sources / "systems").mkdir(parents=True)
    shutil.copy(ROOT / "derivations" / "comparison.py", sources)
    (sources / "systems" / "comparison.yaml").write_text(ONE_BLOCK)
    with pytest.raises(BuildError, match="derivations/comparison.py, which is no system's chapter"):
        systems.discover(sources)


def test_two_stems_that_differ_only_in_case_are_refused(tmp_path):
    folder = one_block_folder(tmp_path, "Sistema_1.yaml")
    with pytest.raises(BuildError, match="differ only in case"):
        discover_systems(folder)


def test_make_report_stops_at_discovery_with_one_line_and_leaves_the_site(tmp_path):
    sources = tmp_path / "derivations"
    shutil.copytree(one_block_folder(tmp_path, "one block.yaml"), sources / "systems")
    (tmp_path / "site").mkdir()
    (tmp_path / "site" / "index.html").write_text("the previous site")
    result = run_builder(tmp_path, sources, "--config", str(ROOT / "mkdocs.yml"), docs=ROOT / "docs")
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    assert len(lines) == 2 and "Traceback" not in result.stderr, result.stderr
    assert lines[0].startswith("report: error: ") and "one block.yaml" in lines[0] and "one_block.yaml" in lines[0]
    assert "left as it was" in lines[1]
    assert [p.name for p in (tmp_path / "site").iterdir()] == ["index.html"]
    assert not (tmp_path / "build" / "docs").exists()  # stopped before staging anything


def test_a_mistake_in_model_files_stops_the_build_once_per_file_before_any_kernel(tmp_path):
    """Each model file is read before a kernel starts: a misspelt key, a bad value in its
    ``analysis:`` and broken YAML are one line each (the file, the entry, the field), said by the
    builder, not once by every source that reads the file after the others have run."""
    sources = tmp_path / "derivations"
    folder = shutil.copytree(one_block_folder(tmp_path, "one_block.yaml"), sources / "systems")
    (folder / "misspelt.yaml").write_text(ONE_BLOCK.replace("stiffness: k", "stifness: k"))
    (folder / "negative.yaml").write_text(ONE_BLOCK + "analysis: {values: {m: 2 kg, k: -800 N/m}, initial: {x: 0.01}}\n")
    (folder / "broken.yaml").write_text(ONE_BLOCK.replace("k1: {between", "k1: {between:: ["))
    (tmp_path / "site").mkdir()
    (tmp_path / "site" / "index.html").write_text("the previous site")
    result = run_builder(tmp_path, sources, "--config", str(ROOT / "mkdocs.yml"), docs=ROOT / "docs")
    assert result.returncode == 1 and "Traceback" not in result.stderr, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 4 and lines[3].endswith("/site is left as it was"), result.stderr
    at = r"report: error: \S*/derivations/systems/"
    assert re.fullmatch(at + r"broken\.yaml: malformed YAML at line 13, column \d+: .*", lines[0]), lines
    assert re.fullmatch(at + r"misspelt\.yaml: springs\.k1: field 'stifness': unknown key 'stifness' "
                        r"\(did you mean 'stiffness'\?\)", lines[1]), lines
    assert re.fullmatch(at + r"negative\.yaml: analysis\.values\.k: field 'value': .*'-800'", lines[2]), lines
    assert "running" not in result.stdout, result.stdout  # no source was started
    assert [p.name for p in (tmp_path / "site").iterdir()] == ["index.html"]
    assert not (tmp_path / "build" / "docs").exists()  # stopped before staging anything


def test_a_model_file_that_reads_is_kept_as_read_and_one_with_a_mistake_is_read_again(tmp_path, monkeypatch):
    from mdof.model import ModelError
    from mdof.report import cache

    reads = []
    original = systems.read_model
    monkeypatch.setattr(systems, "read_model", lambda path: reads.append(path.name) or original(path))
    parsed = cache.ParsedSources(tmp_path / "parsed", "common")
    good, bad = tmp_path / "one_block.yaml", tmp_path / "misspelt.yaml"
    good.write_text(ONE_BLOCK)
    bad.write_text(ONE_BLOCK.replace("stiffness: k", "stifness: k"))
    for _ in range(2):
        assert parsed.checked(good) is True
        with pytest.raises(ModelError, match="stifness"):
            parsed.checked(bad)
    assert reads == ["one_block.yaml", "misspelt.yaml", "misspelt.yaml"]
    good.write_text(ONE_BLOCK + "\n")  # its bytes changed: read again
    assert parsed.checked(good) is True and reads[-1] == "one_block.yaml" and len(reads) == 4


def test_a_long_lived_builder_reads_one_model_file_ahead_once(tmp_path, monkeypatch):
    """After its build the preview reads one model file (systems.read_models_ahead), so that the
    first edit of a model file does not wait for the reader's first read; once per process."""
    reads = []
    monkeypatch.setattr(systems, "read_model", lambda path: reads.append(path.name))
    monkeypatch.setattr(systems, "_read_ahead", False)
    folder = tmp_path / "systems"
    folder.mkdir()
    (folder / "one_block.yaml").write_text(ONE_BLOCK)
    systems.read_models_ahead()  # no folder: imports only
    assert reads == []
    systems.read_models_ahead(tmp_path)
    systems.read_models_ahead(tmp_path)
    assert reads == ["one_block.yaml"]
