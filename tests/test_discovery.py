"""The tests find the model files on disk: a new file in derivations/systems/ is tested (both
routes, the third route, the CLI, influence coefficients, modes) without editing a list."""
from __future__ import annotations

import shutil

import mdof

from conftest import SYSTEM_STEMS, SYSTEMS, discover_systems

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
