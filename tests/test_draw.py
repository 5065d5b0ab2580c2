"""Figures: every force of the equations is drawn (and no other), saves are reproducible,
plots return their axes, words follow the language, labels do not overlap; shapes know
their outline; a kind of joint, element or load is drawn by the function registered for it."""
from __future__ import annotations

import dataclasses
import re
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from matplotlib.figure import Figure

from conftest import drawn, free_body_route
from mdof import draw, i18n
from mdof.draw import paths, sketches
from mdof.draw.frame import Frame, displaced
from mdof.draw.shapes import Bar, Block, Disk, Polygon, Shape, shape_of
from mdof.draw.sketches import JOINTS, Registry, UnknownKind
from mdof.draw.tex import display, element_term
from mdof.fbd import FreeBodyMethod
from mdof.model import load_model, model_from_dict

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "derivations" / "systems"

# The chapter's cart carrying a double pendulum: pins between bodies, a pin on a block.
PENDULUM = {
    "name": "pendulo_doble",
    "parameters": {"m": {}, "k": {}, "L": {}, "g": {}},
    "coordinates": {"x": {}, "theta1": {"latex": r"\theta_1"}, "theta2": {"latex": r"\theta_2"}},
    "gravity": "g",
    "bodies": {
        "cart": {"mass": "m", "block": {"coordinate": "x", "at": [0, 0], "width": 1.2, "height": 0.6},
                 "es": "carro", "en": "cart"},
        "bar1": {"mass": "m", "rod": {"length": "L", "pin": "A", "angle": "theta1"}},
        "bar2": {"mass": "m", "rod": {"length": "L", "pin": "B", "angle": "theta2"}},
    },
    "points": {"W": {"at": [-2, 0]}, "A": {"body": "cart", "at": [0, 0]}, "B": {"body": "bar1", "along": "L"}},
    "springs": {"k1": {"between": ["W", "cart"], "stiffness": "k"}},
}


@pytest.fixture(scope="module")
def systems():
    """(model, free-body route) of the two assigned systems (made once per process,
    tests/conftest.py) and of the cart with a double pendulum."""
    out = {}
    for name in ("sistema_1", "sistema_2"):
        fbd = free_body_route(SYSTEMS / f"{name}.yaml")
        out[name] = (fbd.model, fbd)
    model = model_from_dict(PENDULUM)
    out["pendulo"] = (model, FreeBodyMethod(model))
    return out


def _gids(ax, prefix: str) -> Counter:
    return Counter(a.get_gid() for a in ax.get_children() if (a.get_gid() or "").startswith(prefix))


def _texts(fig) -> list[str]:
    out = []
    for ax in fig.axes:
        out += [t.get_text() for t in ax.texts if t.get_text()]
        out += [x for x in (ax.get_title(), ax.get_xlabel(), ax.get_ylabel()) if x]
        leg = ax.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
    for leg in fig.legends:
        out += [t.get_text() for t in leg.get_texts()]
    return out


def _words(text: str) -> str:
    """The words of a label, without its mathematics and numbers."""
    return " ".join(re.sub(r"\$[^$]*\$|[0-9.:()=/+-]", " ", text).split())


def _overlapping_texts(fig) -> list[tuple[str, str]]:
    r = fig.canvas.get_renderer()
    bad = []
    for ax in fig.axes:
        texts = [t for t in ax.texts if t.get_text()] + ([ax.title] if ax.get_title() else [])
        boxes = [(t.get_text(), t.get_window_extent(r)) for t in texts]
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                if boxes[i][1].overlaps(boxes[j][1]):
                    bad.append((boxes[i][0], boxes[j][0]))
    return bad


@pytest.mark.parametrize("name", ["sistema_1", "sistema_2", "pendulo"])
def test_every_force_of_the_equations_is_drawn_and_no_other(systems, name):
    model, fbd = systems[name]
    fig = drawn(fbd, "free bodies", "es")
    assert len(fig.axes) == len(model.bodies)
    for ax, body in zip(fig.axes, model.bodies):
        expected = Counter(f"force:{f.source}" for f in fbd.forces[body.name])
        assert _gids(ax, "force:") == expected, body.name
    # One body alone, too.
    body = model.bodies[0].name
    ax = draw.plot_free_body(fbd, body, lang="en")
    assert _gids(ax, "force:") == Counter(f"force:{f.source}" for f in fbd.forces[body])


def test_block_1_of_sistema_1_reads_as_the_chapter_draws_it(systems):
    model, fbd = systems["sistema_1"]
    ax = draw.plot_free_body(fbd, "b1")
    arrows = {a.get_gid(): a.mdof_ends for a in ax.patches if hasattr(a, "mdof_ends")}

    def direction(gid):
        tail, head = arrows[gid]
        return np.sign(np.round(head - tail, 9))

    assert list(direction("force:k1")) == [-1, 0]      # spring k pulls left: k x_1
    assert list(direction("force:k2")) == [1, 0]       # spring 2k pulls right: 2k(x_2 - x_1)
    assert list(direction("force:g")) == [0, -1]       # weight down
    assert list(direction("force:N_b1")) == [0, 1]     # normal reaction up
    texts = [t.get_text() for t in ax.texts]
    for label in ("$k x_1$", r"$2 k\left(x_2 - x_1\right)$", "$m g$", "$N_{b1}$"):
        assert label in texts
    # The spring k from the right wall on block 3 is compressed when x3 > 0: as a student draws
    # it, the arrow pushes the block away from the wall with a positive size, k x_3 <-, not
    # -k x_3 -> (the procedure's convention, docs/fbd).
    ax = draw.plot_free_body(fbd, "b3")
    arrows = {a.get_gid(): a.mdof_ends for a in ax.patches if hasattr(a, "mdof_ends")}
    tail, head = arrows["force:k4"]
    texts = [t.get_text() for t in ax.texts]
    assert head[0] < tail[0] and "$k x_3$" in texts and "$-k x_3$" not in texts


def _elongation_shown(f, model):
    """(sign, size) of an element's force as the diagram should show it: the coefficient times
    the elongation with a printed minus taken off (sign -1), computed here from the element."""
    e = f.element
    inner = sp.expand(e.measure(model))
    if inner.could_extract_minus_sign() and not isinstance(inner, sp.Add):
        return -1, sp.expand(-e.coefficient * inner)
    return 1, sp.expand(e.coefficient * inner)


def test_sistema_1s_arrows_point_the_way_the_forces_act_with_positive_labels(systems):
    """Sistema 1's free-body diagram: no arrow label starts with a minus, and for every spring
    force the arrow's direction (+1 along the force record's direction, -1 against) times the
    label's size is the force's component along that direction, its magnitude in the equations."""
    model, fbd = systems["sistema_1"]
    fig = drawn(fbd, "free bodies", "en")
    labels = [t.get_text() for ax in fig.axes for t in ax.texts if t.get_text().startswith("$")]
    assert labels and [t for t in labels if t.lstrip("$").lstrip().startswith(("-", "−"))] == []
    frame = Frame(model, displaced(model))
    flipped = 0
    for ax, b in zip(fig.axes, model.bodies):
        arrows = {a.get_gid(): a.mdof_ends for a in ax.patches if hasattr(a, "mdof_ends")}
        for f in fbd.forces[b.name]:
            if f.element is None:
                continue
            tail, head = arrows[f"force:{f.source}"]
            along = int(np.sign(float(np.dot(head - tail, frame.vec(f.direction)))))
            sign, size = _elongation_shown(f, model)
            assert sp.expand(along * size - f.magnitude) == 0, (b.name, f.source)
            negative, body = element_term(f, model)  # the label drawn, and whether it was turned
            assert f"${body}$" in [t.get_text() for t in ax.texts] and negative == (sign < 0), (b.name, f.source)
            flipped += along < 0
    assert flipped >= 1  # k4 on block 3, compressed


def test_every_element_force_points_the_way_it_acts_with_its_size_positive():
    """For every shipped model: an element's label is coefficient x elongation with no leading
    minus, and its arrow is the tension direction unless the elongation printed as one negative
    term, which turns it (the force acts the other way, k x_3 <-)."""
    for path in sorted(SYSTEMS.glob("*.yaml")):
        fbd = free_body_route(path)
        model = fbd.model
        for b in model.bodies:
            ax = draw.plot_free_body(fbd, b.name, effective=False)
            arrows = {a.get_gid(): a.mdof_ends for a in ax.patches if hasattr(a, "mdof_ends")}
            texts = [t.get_text() for t in ax.texts]
            frame = Frame(model, displaced(model))
            for f in fbd.forces[b.name]:
                if f.kind not in ("spring", "damper") or f.direction is None:
                    continue
                negative, body = element_term(f, model)
                assert f"${body}$" in texts and not body.startswith("-"), (path.stem, b.name, f.source)
                tail, head = arrows[f"force:{f.source}"]
                d = frame.vec(f.direction)
                assert float(np.dot(head - tail, d)) * (-1 if negative else 1) > 0, (path.stem, b.name, f.source)


def test_a_legend_names_only_what_the_diagram_holds(systems):
    model, fbd = systems["sistema_1"]
    fig = drawn(fbd, "free bodies", "en")
    entries = [t.get_text() for t in fig.legends[0].get_texts()]
    assert entries == ["weight", "springs", "reactions"]  # no dampers, no effective forces
    dampers = dict(PENDULUM, dampers={"c1": {"between": ["W", "cart"], "coefficient": "k"}})
    fbd2 = FreeBodyMethod(model_from_dict(dampers))
    entries = [t.get_text() for t in draw.plot_free_bodies(fbd2, lang="es").legends[0].get_texts()]
    assert entries == ["peso", "resortes y amortiguadores", "reacciones", "fuerzas efectivas"]
    assert "reaction" in draw.free_body_caption(fbd, "en")
    assert "effective" not in draw.free_body_caption(fbd, "en")
    assert "efectivas" in draw.free_body_caption(systems["sistema_2"][1], "es")


def test_spanish_diagrams_hold_no_english_names():
    """Point and reaction names are letters, the same in both languages (no 'front', 'seat',
    'cart' in a Spanish figure): the words of a body are its es/en texts."""
    for name, english in (("example_7_2", ("front", "rear", "mount", "seat", "wheel")),
                          ("example_7_3", ("cart", "bar"))):
        texts = set(_texts(drawn(free_body_route(SYSTEMS / f"{name}.yaml"), "free bodies", "es")))
        for word in english:
            assert not any(re.search(rf"\b{word}\b", t) for t in texts), (name, word)


def test_rigid_body_shows_its_effective_forces(systems):
    _, fbd = systems["sistema_2"]
    ax = draw.plot_free_body(fbd, "rod")
    assert set(_gids(ax, "effective:")) == {"effective:x", "effective:y", "effective:M"}
    assert "=" in "".join(t.get_text() for t in ax.texts)
    ax = draw.plot_free_body(fbd, "rod", effective=False)
    assert not _gids(ax, "effective:")


def test_schematic_draws_every_element_and_coordinate(systems):
    for name, (model, fbd) in systems.items():
        ax = drawn(fbd, "schematic").axes[0]
        elements = {e.name for e in model.elements}
        assert {g.split(":", 1)[1] for g in _gids(ax, "element:")} == elements, name
        assert {g.split(":", 1)[1] for g in _gids(ax, "coordinate:")} == {c.name for c in model.coordinates}
        assert {g.split(":", 1)[1] for g in _gids(ax, "body:")} == {b.name for b in model.bodies}


def test_dimensions_of_the_rod_come_from_its_points(systems):
    _, fbd = systems["sistema_2"]
    texts = [t.get_text() for t in drawn(fbd, "schematic").axes[0].texts]
    assert "$2 L/3$" in texts and "$L/3$" in texts


@pytest.mark.parametrize("name", ["sistema_1", "sistema_2", "pendulo"])
def test_labels_do_not_overlap(systems, name):
    _, fbd = systems[name]
    assert _overlapping_texts(drawn(fbd, "schematic")) == []
    assert _overlapping_texts(drawn(fbd, "free bodies")) == []


def test_svg_is_reproducible(systems, tmp_path):
    model, fbd = systems["sistema_2"]
    a = draw.save_svg(draw.plot_schematic(model, lang="en").figure, tmp_path / "a.svg", svg_id="s2")
    b = draw.save_svg(draw.plot_schematic(model, lang="en").figure, tmp_path / "b.svg", svg_id="s2")
    assert a.read_bytes() == b.read_bytes()
    fig = drawn(fbd, "free bodies")
    draw.save_svg(fig, tmp_path / "c.svg", svg_id="f")
    draw.save_svg(fig, tmp_path / "d.svg", svg_id="f")
    assert (tmp_path / "c.svg").read_bytes() == (tmp_path / "d.svg").read_bytes()
    assert b"<dc:date>" not in a.read_bytes()


@pytest.mark.parametrize("name", ["sistema_1", "sistema_2", "example_7_2", "example_7_3"])
def test_a_force_of_a_diagram_lists_its_terms_as_its_table_does(name):
    """The figures (mdof.draw.tex, the inputs y(t) stood for by symbols) and the pages (the
    narration's settings) print through the one printer (mdof.writing) and put the terms of
    every force and effective force in the same order."""
    from mdof import writing
    from mdof.draw import tex as T

    fbd = free_body_route(SYSTEMS / f"{name}.yaml")
    model = fbd.model
    table, inputs = T.names(model)
    back = {s: e for e, s in inputs.items()}
    pages = writing.settings(model)
    figures = writing.Printer(writing.settings(model, inputs=[inputs[i.expr] for i in model.inputs], symbol_names=table))
    sums = 0
    written = [(f.source, f.magnitude) for forces in fbd.forces.values() for f in forces]
    written += [(f"effective {b.body} {b.axis}", b.effective) for b in fbd.balances]
    for what, expr in written:
        for part in sp.preorder_traversal(sp.expand(expr)):
            if isinstance(part, sp.Add):
                drawn = [t.xreplace(back) for t in figures._as_ordered_terms(part.xreplace(inputs))]
                assert drawn == writing.terms(part, **pages), (what, part)
                sums += 1
    assert sums  # every one of these systems has a force that is a sum


def test_a_stored_svg_is_copied_only_for_a_figure_in_the_same_state(systems, tmp_path, monkeypatch):
    from mdof.draw import svg
    from mdof.report.cache import Store

    model, _ = systems["sistema_2"]
    folder = tmp_path / "store"
    store = Store(folder, ".svg")
    fresh = draw.save_svg(draw.plot_schematic(model, lang="en").figure, tmp_path / "fresh.svg", svg_id="s2")
    first = draw.save_svg(draw.plot_schematic(model, lang="en").figure, tmp_path / "first.svg", svg_id="s2", store=store)
    assert first.read_bytes() == fresh.read_bytes()
    assert [p.read_bytes() for p in folder.iterdir()] == [fresh.read_bytes()]
    rendered = []
    real = Figure.savefig
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: rendered.append(1) or real(self, *a, **k))
    # the same drawing, made again: copied, not rendered
    again = draw.save_svg(draw.plot_schematic(model, lang="en").figure, tmp_path / "again.svg", svg_id="s2", store=store)
    assert again.read_bytes() == fresh.read_bytes() and rendered == []
    # another language, another context (engine), another id: each its own render
    for kwargs in ({"svg_id": "s2", "context": "another engine"}, {"svg_id": "s2-b"}):
        draw.save_svg(draw.plot_schematic(model, lang="en").figure, tmp_path / "x.svg", store=store, **kwargs)
    draw.save_svg(draw.plot_schematic(model, lang="es").figure, tmp_path / "es.svg", svg_id="s2", store=store)
    assert len(rendered) == 3
    assert (tmp_path / "es.svg").read_bytes() != fresh.read_bytes()
    # the store keeps the last save of each id: s2 (es), s2-b
    assert sorted(p.name.rsplit("-", 1)[0] for p in folder.iterdir()) == ["s2", "s2-b"]
    # a figure that cannot be pickled has no key: rendered every time, nothing stored
    fig = draw.plot_schematic(model, lang="en").figure
    fig.canvas.mpl_connect("draw_event", lambda event: None)
    fig.axes[0]._mdof_unpicklable = lambda: None
    assert svg.figure_key(fig, "s3") is None
    draw.save_svg(fig, tmp_path / "y.svg", svg_id="s3", store=store)
    assert len(rendered) == 4 and not list(folder.glob("s3-*"))


def test_each_plot_returns_the_axes_it_drew_on(systems):
    model, fbd = systems["sistema_1"]
    labels = [c.latex for c in model.coordinates]
    ω = np.array([1.0, 2.0, 3.0])
    Φ = np.eye(3)
    t = np.linspace(0, 1, 50)
    X = np.vstack([np.sin(t), np.cos(t), t])
    calls = [
        lambda ax: draw.plot_schematic(model, ax=ax),
        lambda ax: draw.plot_free_body(fbd, "b2", ax=ax),
        lambda ax: draw.plot_modes(ω, Φ, labels, ax=ax),
        lambda ax: draw.plot_response(t, {"a": X, "b": X + 1e-9}, labels, ax=ax),
        lambda ax: draw.plot_frequency_response(ω, np.abs(Φ) + 0.1, labels, ax=ax, natural=ω),
    ]
    for call in calls:
        fig = Figure()
        ax = fig.add_subplot(1, 1, 1)
        assert call(ax) is ax
        assert call(None) is not None


def test_words_follow_the_language(systems):
    model, fbd = systems["sistema_2"]
    for make in (lambda lang: drawn(fbd, "schematic", lang),
                 lambda lang: drawn(fbd, "free bodies", lang),
                 lambda lang: draw.plot_modes([1.0, 2.0, 3.0], np.eye(3), ["x_1", "x_2", r"\theta"],
                                              lang=lang).figure):
        es, en = set(_texts(make("es"))), set(_texts(make("en")))
        assert es != en
        words_es = {_words(w) for w in es} - {""}
        words_en = {_words(w) for w in en} - {""}
        assert words_es and words_en and not (words_es & words_en)
    assert "pared" in _texts(drawn(systems["sistema_1"][1], "schematic", "es"))
    assert "wall" in _texts(drawn(systems["sistema_1"][1], "schematic", "en"))
    with pytest.raises(ValueError):
        draw.plot_schematic(model, lang="fr")


def test_displayed_magnitude_reads_positive():
    k, x1, x2, x3 = sp.symbols("k x1 x2 x3")
    mag, d = display(-k * x3, np.array([1.0, 0.0]))
    assert mag == k * x3 and list(d) == [-1.0, 0.0]
    mag, d = display(2 * k * (x2 - x1), np.array([1.0, 0.0]))
    assert sp.expand(mag - 2 * k * (x2 - x1)) == 0 and list(d) == [1.0, 0.0]


def test_drawing_values_from_the_model_file(tmp_path):
    # sistema_2.yaml has its own drawing: section; a second one would be refused (a key twice).
    text = (SYSTEMS / "sistema_2.yaml").read_text(encoding="utf-8").replace("drawing:\n  values: {L: 3}\n", "")
    assert "drawing:" not in text
    text += "drawing: {values: {L: 3}}\n"
    path = tmp_path / "s2.yaml"
    path.write_text(text, encoding="utf-8")
    model = load_model(path)
    ax = draw.plot_schematic(model)
    rod = next(a for a in ax.lines if a.get_gid() == "body:rod")
    assert np.isclose(abs(np.diff(rod.get_ydata())[0]), 3.0)


# -- shapes ----------------------------------------------------------------------------------


def _on_block_outline(b: Block, p) -> bool:
    ex, ey = b.frame
    x, y = abs((p - b.center) @ ex), abs((p - b.center) @ ey)
    return (np.isclose(x, b.w / 2) and y <= b.h / 2 + 1e-9) or (np.isclose(y, b.h / 2) and x <= b.w / 2 + 1e-9)


def test_a_block_contains_its_centre_and_a_ray_leaves_it_on_its_outline():
    b = Block("b", np.array([1.0, 2.0]), 0.3, w=2.0, h=1.0)
    assert b.contains(b.center) and not b.contains(b.center + np.array([3.0, 0.0]))
    for a in np.linspace(0, 2 * np.pi, 13):
        d = np.array([np.cos(a), np.sin(a)])
        q = b.exit(b.center, d)
        assert _on_block_outline(b, q), a
        assert np.isclose((q - b.center) @ d, np.hypot(*(q - b.center)))  # along d, not back
    outside = b.center + np.array([5.0, 5.0])
    assert np.array_equal(b.exit(outside, np.array([1.0, 0.0])), outside)
    assert np.isclose(b.half_along(b.frame[0]), 1.0) and np.isclose(b.half_along(b.frame[1]), 0.5)
    assert all(_on_block_outline(b, p) for p in b.outline())
    assert all(b.contains(p) for p in b.samples(0.1))


def test_a_disk_a_bar_and_a_polygon_know_their_outline():
    d = Disk("d", np.array([0.0, 0.0]), r=0.5)
    q = d.exit(np.array([0.1, 0.0]), np.array([0.0, 1.0]))
    assert np.isclose(np.hypot(*q), 0.5) and q[1] > 0
    assert d.contains(d.center) and np.isclose(d.half_along(np.array([0.6, 0.8])), 0.5)
    bar = Bar("r", np.array([0.0, -1.0]), ends=(np.array([0.0, 0.0]), np.array([0.0, -2.0])), pin="O")
    assert not bar.contains(bar.center) and np.array_equal(bar.exit(bar.center, np.array([1.0, 0.0])), bar.center)
    assert np.isclose(bar.length, 2.0) and np.isclose(bar.half_along(np.array([0.0, 1.0])), 1.0)
    moved = bar.moved(np.array([1.0, 0.0]))
    assert isinstance(moved, Bar) and np.allclose(moved.ends[1], [1.0, -2.0]) and moved.pin == "O"
    tri = Polygon("p", np.array([0.0, 0.0]), points=np.array([[-1.0, -1.0], [1.0, -1.0], [0.0, 1.0]]))
    assert tri.extent() == (-1.0, 1.0, -1.0, 1.0) and np.isclose(tri.half_along(np.array([0.0, 1.0])), 1.0)
    assert np.allclose(tri.moved(np.array([0.0, 2.0])).outline()[2], [0.0, 3.0])
    for s in (d, bar, tri):
        assert isinstance(s, Shape) and s.size() > 0 and s.span() > 0


def test_bodies_become_the_shape_of_their_kind(systems):
    model, _ = systems["sistema_2"]
    frame = Frame(model)
    shapes = {b.name: shape_of(model, frame, b.name) for b in model.bodies}
    assert isinstance(shapes["rod"], Bar) and shapes["rod"].pin
    assert all(isinstance(s, Block) for n, s in shapes.items() if n != "rod")


# -- registries of sketches -------------------------------------------------------------------


def test_every_kind_of_the_models_has_a_sketch(systems):
    for model, _ in systems.values():
        assert {j.kind for j in model.joints} <= set(sketches.JOINTS.kinds())
        assert {e.kind for e in model.elements} <= set(sketches.ELEMENTS.kinds())
        assert {e.path.kind for e in model.elements} <= set(paths.PATHS)
        assert {f.kind for f in model.loads} <= set(sketches.LOADS.kinds())


def _as_kind(j, kind: str):
    """The same joint as an instance of a subclass whose kind is ``kind`` (a kind is a class's)."""
    cls = type(f"Odd{type(j).__name__}", (type(j),), {"kind": kind})
    return cls(**{f.name: getattr(j, f.name) for f in dataclasses.fields(j) if f.init})


def _with_pins_as(model, kind: str):
    return dataclasses.replace(model, joints=[_as_kind(j, kind) if j.kind == "pin" else j for j in model.joints])


def test_an_unknown_kind_is_named(systems):
    with pytest.raises(UnknownKind, match=r"joint of kind 'odd_hinge'.*known: .*pin"):
        JOINTS.get("odd_hinge")
    model, _ = systems["sistema_2"]
    odd = _with_pins_as(model, "odd_hinge")
    with pytest.raises(UnknownKind, match="'odd_hinge'"):
        draw.plot_schematic(odd)
    reg = Registry("element")
    with pytest.raises(UnknownKind, match="element of kind 'inerter'"):
        reg.get("inerter")
    with pytest.raises(ValueError, match="stage"):
        reg.register("inerter", stage="later")


def test_a_new_kind_is_drawn_by_registering_one_function(systems, monkeypatch):
    model, _ = systems["sistema_2"]
    monkeypatch.setattr(JOINTS, "_sketches", dict(JOINTS._sketches))
    drawn = []

    @JOINTS.register("odd_hinge", at_point=True)
    def _odd_hinge(sc, joint):
        drawn.append(joint.name)
        sc.cv.line([sc.frame.pos(joint.at), sc.frame.pos(joint.at) + 0.1], gid=f"joint:{joint.name}")

    with pytest.raises(ValueError, match="already registered"):
        JOINTS.register("odd_hinge")(_odd_hinge)
    odd = _with_pins_as(model, "odd_hinge")
    ax = draw.plot_schematic(odd)
    pins = [j.name for j in model.joints if j.kind == "pin"]
    assert drawn == pins and set(_gids(ax, "joint:")) == {f"joint:{n}" for n in pins}


def test_words_come_from_the_catalogues():
    for lang in i18n.LANGUAGES:
        for key in i18n.catalogue("figures", lang):
            assert draw.words(key, lang) == i18n.word("figures", key, lang)
    assert draw.words("wall") == "pared"
    with pytest.raises(KeyError, match="no_such_word"):
        draw.words("no_such_word", "en")


def test_figures_name_symbols_with_the_models_table(systems):
    model, fbd = systems["sistema_2"]
    ax = draw.plot_free_body(fbd, "rod")
    texts = " ".join(t.get_text() for t in ax.texts)
    c = next(c for c in model.coordinates if c.q in sp.sympify(model.body("rod").angle).free_symbols)
    assert model.symbol_names[c.qdd] in texts  # the effective I_G α reads the engine's name of θ̈


_FACTOR_THEN_FUNCTION = re.compile(r"[A-Za-z0-9}]\s+\\(?:sin|cos|tan)\b")


def test_a_factor_and_a_function_are_set_apart_by_a_thin_space_as_a_typesetter_does():
    """``a\\,\\sin\\theta``, ``\\frac{2}{3} L\\,\\sin\\theta``: mathtext puts no space between a
    factor and sin (``a sinθ`` reads like arcsin), so the figures' printer puts TeX's thin space.
    Every label of the shipped systems' figures that multiplies a function has it."""
    from mdof.draw.tex import tex

    model = load_model(SYSTEMS / "sistema_2.yaml")
    θ, L = model.q[0], next(s for s in model.writing_order if s.name == "L")
    a = sp.Symbol("a")
    for expr in (L * sp.sin(θ), sp.Rational(2, 3) * L * sp.sin(θ), 2 * sp.cos(θ), L * sp.cos(θ) * sp.sin(θ),
                 a * sp.sin(θ) ** 2):
        printed = tex(expr, model)
        assert not _FACTOR_THEN_FUNCTION.search(printed), printed
        assert printed.count(r"\,\s") + printed.count(r"\,\c") == sum(
            1 for f in sp.Mul.make_args(expr) if (f.base if f.is_Pow else f).is_Function), printed
    assert r"\," not in tex(sp.sin(θ), model)  # nothing to set apart
    spaced = 0
    for path in sorted(SYSTEMS.glob("*.yaml")):
        fbd = free_body_route(path)
        figs = [drawn(fbd, "schematic", "en"), drawn(fbd, "free bodies", "en")]
        for text in (t for fig in figs for t in _texts(fig)):
            assert not _FACTOR_THEN_FUNCTION.search(text), (path.stem, text)
            spaced += bool(re.search(r"\\,\\(?:sin|cos)", text))
    assert spaced >= 1


def _label_gap(fig, ax, text) -> float:
    """How far (points) the label ``text`` of ``ax`` sits from the point it names, once placed."""
    renderer = fig.canvas.get_renderer()
    t = next(t for t in ax.texts if t.get_text() == text)
    box, (x, y) = t.get_window_extent(renderer), ax.transData.transform(t.xy)
    return float(np.hypot(max(box.x0 - x, 0.0, x - box.x1), max(box.y0 - y, 0.0, y - box.y1))) * 72 / fig.dpi


def test_example_7_2s_sketch_shows_G_and_the_distances_a_b_c_to_A_B_C():
    """Its table is headed "parameters of the sketch": the sketch holds them. a, b and c are each
    measured from G, and A, B, C are named at the points they measure to."""
    fbd = free_body_route(SYSTEMS / "example_7_2.yaml")
    model = fbd.model
    for lang in i18n.LANGUAGES:
        texts = set(_texts(drawn(fbd, "schematic", lang)))
        assert {"$G$", "$a$", "$b$", "$c$", "$A$", "$B$", "$C$"} <= texts, lang
    fig = drawn(fbd, "schematic", "en")
    fig.canvas.draw()
    ax = fig.axes[0]
    for name in ("A", "B", "C", "G"):  # within the label engine's rings round its point (22 pt at most)
        assert _label_gap(fig, ax, f"${name}$") < 23.0, name
    arrows = [a.mdof_ends for a in ax.patches if hasattr(a, "mdof_ends")]
    G = Frame(model).pos("car")
    for length, point in (("a", "A"), ("b", "B"), ("c", "C")):
        p = Frame(model).pos(point)
        # a dimension arrow from G's station to the point's, along the body
        span = sorted([p[0], G[0]])
        assert any(np.allclose(sorted([t[0], h[0]]), span) and np.isclose(t[1], h[1]) for t, h in arrows), length


def test_example_7_2s_free_body_point_C_is_named_beside_it():
    """C (the seat spring's point, near G and crossed by the guide's reaction) is named as close
    to its point as A and B are to theirs."""
    fig = drawn(free_body_route(SYSTEMS / "example_7_2.yaml"), "free bodies", "en")
    fig.canvas.draw()
    ax = fig.axes[0]
    assert _label_gap(fig, ax, "$C$") <= max(_label_gap(fig, ax, "$A$"), _label_gap(fig, ax, "$B$")) + 1.0


def test_example_7_3s_sketch_names_the_free_end_C_and_each_bars_G():
    fbd = free_body_route(SYSTEMS / "example_7_3.yaml")
    model = fbd.model
    fig = drawn(fbd, "schematic", "es")
    texts = _texts(fig)
    # each bar's centre named apart: G₁ and G₂ (issue 19 §6; both were "G")
    centres = [t for t in texts if t.startswith("$G")]
    assert "$C$" in texts and sorted(centres) == ["$G_{1}$", "$G_{2}$"]
    assert len(centres) == sum(1 for b in model.bodies if b.kind == "rigid") == 2
    fig.canvas.draw()
    assert _label_gap(fig, fig.axes[0], "$C$") < 23.0


def test_example_7_2s_text_defines_the_points_A_B_C_of_its_free_body_diagram():
    source = (ROOT / "derivations" / "example_7_2.py").read_text(encoding="utf-8")
    for heading in ("## Diagramas de cuerpo libre", "## Free-body diagrams"):
        cell = source[source.index(heading):].split("# %%")[0]
        assert all(f"${p}$" in cell for p in ("A", "B", "C", "G", "a", "b", "c")), heading


def test_two_bars_of_a_cart_with_a_double_pendulum_have_their_own_centres(systems):
    """Example 7.3's schematic names its two bars' mass centres G₁ and G₂ (both were "G"), in the
    order of the bodies, as the page's text does; a system with one bar keeps "G"."""
    texts = _texts(drawn(free_body_route(SYSTEMS / "example_7_3.yaml"), "schematic", "es"))
    assert texts.count("$G_{1}$") == 1 and texts.count("$G_{2}$") == 1 and "$G$" not in texts, texts
    assert "$G$" in _texts(drawn(systems["sistema_2"][1], "schematic", "es"))


def test_example_7_3s_bar_BC_sets_its_long_effective_force_on_two_lines_to_fit_the_page():
    """Bar BC's m(ẍ + L θ̈₁ cos θ₁ + …) on one line made its figure 10.3 in wide, wider than a
    wide page (9 in: its words under 7 pt on A4); on two lines it fits. Bar AB's, whose figure
    fits on one line, stays on one line."""
    from mdof.draw.layout import page_width

    fbd = free_body_route(SYSTEMS / "example_7_3.yaml")
    for body, lines in (("bar2", 2), ("bar1", 1)):
        fig = drawn(fbd, "free bodies", "es", (body,))
        assert fig.get_size_inches()[0] <= page_width(), (body, fig.get_size_inches())
        x = next(t.get_text() for t in fig.axes[0].texts
                 if "\\ddot{x}" in t.get_text() and t.get_text().startswith("$m"))
        assert x.count("\n") + 1 == lines, (body, x)
