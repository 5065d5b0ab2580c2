"""The new kinds are drawn: rolling contacts, links, cables, disks, bobs and moving supports.

For every model file of ``tests/fixtures/systems`` and every language the schematic and the
free-body diagrams draw, and every force record of every body is an arrow of its free-body
diagram (gid ``force:<source>``, as many as there are records); every joint kind is drawn by the
one function :mod:`mdof.draw.sketches` registers for it, never by its class."""
from __future__ import annotations

import dataclasses
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from conftest import drawn, free_body_route
from mdof import draw, i18n, joints
from mdof.draw.frame import Frame
from mdof.draw.shapes import Bob, Disk, shape_of
from mdof.draw.sketches import JOINTS
from mdof.joints.pin import Pin
from mdof.model import load_model

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = sorted((ROOT / "tests" / "fixtures" / "systems").glob("*.yaml"))


@pytest.fixture(scope="module")
def systems():
    """Each fixture's model and free-body route (made once per process, tests/conftest.py)."""
    out = {}
    for path in FIXTURES:
        fbd = free_body_route(path)
        out[path.stem] = (fbd.model, fbd)
    return out


def _gids(ax, prefix: str) -> Counter:
    return Counter(a.get_gid() for a in ax.get_children() if (a.get_gid() or "").startswith(prefix))


def _arrows(ax) -> dict:
    return {a.get_gid(): a.mdof_ends for a in ax.patches if hasattr(a, "mdof_ends")}


@pytest.mark.parametrize("lang", i18n.LANGUAGES)
@pytest.mark.parametrize("name", [p.stem for p in FIXTURES])
def test_schematic_and_free_bodies_draw_every_body_and_force(systems, name, lang, tmp_path):
    model, fbd = systems[name]
    ax = drawn(fbd, "schematic", lang).axes[0]  # the figures the overlap test below reads too
    assert set(_gids(ax, "body:")) == {f"body:{b.name}" for b in model.bodies}
    assert set(_gids(ax, "coordinate:")) == {f"coordinate:{c.name}" for c in model.coordinates}
    assert {g.split(":", 1)[1] for g in _gids(ax, "element:")} == {e.name for e in model.elements}
    draw.save_svg(ax.figure, tmp_path / "s.svg")
    fig = drawn(fbd, "free bodies", lang)
    assert len(fig.axes) == len(model.bodies)
    for ax, body in zip(fig.axes, model.bodies):
        expected = Counter(f"force:{f.source}" for f in fbd.forces[body.name])
        assert _gids(ax, "force:") == expected, body.name
    draw.save_svg(fig, tmp_path / "f.svg")
    assert b'id="force:' in (tmp_path / "f.svg").read_bytes()


def test_the_new_joint_kinds_are_drawn_by_their_registered_sketch(systems):
    assert set(joints.REGISTRY) - {"guide"} <= set(JOINTS.kinds())
    # a rolling floor and a link's gap in the floors are drawn before the floors; a link draws
    # its own support; strings and cables pull; a mesh force stays on its point
    hints = {k: (JOINTS.get(k).stage, JOINTS.get(k).at_point, JOINTS.get(k).pulls, JOINTS.get(k).on_point)
             for k in ("rolling", "link", "cable", "gear")}
    assert hints == {"rolling": ("ground", False, False, False), "link": ("ground", True, True, False),
                     "cable": ("joints", False, True, False), "gear": ("joints", False, False, True)}
    for name, kind in (("simple_pendulum", "link"), ("double_pendulum", "link"), ("block_pendulum", "link"),
                       ("pulley_cable", "cable")):
        model, fbd = systems[name]
        ax = drawn(fbd, "schematic").axes[0]
        assert set(_gids(ax, "joint:")) == {f"joint:{j.name}" for j in model.joints if j.kind == kind}, name


def test_disks_and_bobs_have_their_shapes_and_a_rolling_disk_touches_its_floor(systems):
    model, _ = systems["rolling_disk"]
    frame = Frame(model)
    disk = shape_of(model, frame, "disk")
    assert type(disk) is Disk and np.isclose(disk.r, 1.0)
    j = model.joints[0]
    assert np.allclose(disk.center - disk.r * frame.vec(j.normal), frame.vec(j.contact(model)))
    model, _ = systems["double_pendulum"]
    frame = Frame(model)
    assert all(isinstance(shape_of(model, frame, b.name), Bob) for b in model.bodies)


def test_contact_forces_push_and_tensions_pull(systems):
    _, fbd = systems["rolling_disk"]
    ax = draw.plot_free_body(fbd, "disk")
    # Both rolling reactions share the gid force:C; the normal one is vertical, ends at the contact.
    normal = [a.mdof_ends for a in ax.patches if a.get_gid() == "force:C"
              and abs((a.mdof_ends[1] - a.mdof_ends[0])[0]) < 1e-9]
    assert len(normal) == 1
    tail, head = normal[0]
    assert head[1] > tail[1]  # N pushes the disk up from below
    assert np.isclose(head[1], 0.0)  # its head at the contact, on the floor
    _, fbd = systems["block_pendulum"]
    tail, head = _arrows(draw.plot_free_body(fbd, "cart"))["force:S"]
    assert head[1] < tail[1]  # the string pulls the cart down, towards the bob
    tail, head = _arrows(draw.plot_free_body(fbd, "bob"))["force:S"]
    assert head[1] > tail[1]  # and the bob up, towards A
    _, fbd = systems["pulley_cable"]
    tail, head = _arrows(draw.plot_free_body(fbd, "block"))["force:T"]
    assert head[1] > tail[1]
    tail, head = _arrows(draw.plot_free_body(fbd, "pulley"))["force:T"]
    assert head[1] < tail[1] and np.isclose(tail[0], 1.0)  # down, from the tangent point (r, 0)


def test_a_joint_class_with_a_sketch_method_is_not_how_it_is_drawn(monkeypatch):
    """One home for drawing: a ``sketch`` method on a joint class is not called; its kind is
    drawn by the function :mod:`mdof.draw.sketches` registers (here the pin's)."""
    called = []

    @dataclasses.dataclass(frozen=True)
    class Axle(Pin):
        def sketch(self, sc):
            called.append(self.name)

    model = load_model(ROOT / "derivations" / "systems" / "sistema_2.yaml")
    odd = dataclasses.replace(model, joints=[
        Axle(**{f.name: getattr(j, f.name) for f in dataclasses.fields(j) if f.init}) if j.kind == "pin" else j
        for j in model.joints])
    drawn = []
    monkeypatch.setattr(JOINTS, "_sketches", dict(JOINTS._sketches))
    pin = JOINTS.get("pin")
    monkeypatch.setitem(JOINTS._sketches, "pin", dataclasses.replace(
        pin, draw=lambda sc, j: (drawn.append(j.name), pin.draw(sc, j))))
    draw.plot_schematic(odd)
    assert called == [] and drawn == [j.name for j in model.joints if j.kind == "pin"]


def test_a_link_swings_its_end_about_its_anchor(systems):
    model, _ = systems["double_pendulum"]
    swing = JOINTS.get("link").swing
    assert [swing(j, model) for j in model.joints if j.kind == "link"] == [(j.end, j.at) for j in model.joints
                                                                           if j.kind == "link"]
    assert JOINTS.get("pin").swing is None


@pytest.mark.parametrize("name", [p.stem for p in FIXTURES])
def test_labels_of_the_new_kinds_do_not_overlap(systems, name):
    from test_draw import _overlapping_texts

    _, fbd = systems[name]
    for lang in i18n.LANGUAGES:
        assert _overlapping_texts(drawn(fbd, "schematic", lang)) == []
        assert _overlapping_texts(drawn(fbd, "free bodies", lang)) == []
