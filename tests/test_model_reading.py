"""Model-reading errors that the shipped files never trigger: joints that do not match the
bodies' freedom, a pin the body's kinematics leave, a body that moves across its surface. Each
bad model is a shipped (or tiny) model with one field changed; the error names the file, the
entry and the field."""
from __future__ import annotations

import copy
import functools
from pathlib import Path

import pytest
import sympy as sp
import yaml

import mdof
from mdof import cli
from mdof.model import ModelError, model_from_dict

from conftest import SYSTEMS


def shipped(stem):
    return yaml.safe_load((SYSTEMS / f"{stem}.yaml").read_text())


def raised(data, source, *, derive=False) -> ModelError:
    with pytest.raises(ModelError) as info:
        model = model_from_dict(data, source=source)
        if derive:
            mdof.derive(model)
    return info.value


# -- joints against the bodies' freedom -----------------------------------------------------------

def test_three_mass_chain_with_a_second_floor_under_block_1_has_too_many_reactions():
    """Block 1 already has its floor N_b1; a second surface along the same normal adds a
    reaction without taking a freedom away: 6 balances for 3 coordinates and 4 reactions."""
    data = shipped("sistema_1")
    data["joints"] = {"N2": {"type": "surface", "body": "b1", "normal": [0, 1]}}
    error = raised(data, "sistema_1-two-floors.yaml", derive=True)
    assert (error.file, error.entry, error.field) == ("sistema_1-two-floors.yaml", "joints", None)
    assert "6 balance equations for 3 coordinates and 4 reactions" in str(error)
    assert "the joints do not match the bodies' freedom" in str(error)
    assert str(error).startswith("sistema_1-two-floors.yaml: joints: ")


def test_block_given_by_position_without_its_floor_has_too_few_reactions():
    """A particle at (x, 0) with no joint: nothing holds it at y = 0, 2 balances for 1 coordinate
    and no reaction."""
    data = {"parameters": {"m": {}, "k": {}}, "coordinates": {"x": {}},
            "bodies": {"b": {"mass": "m", "position": ["2 + x", 0]}},
            "points": {"W": {"at": [0, 0]}},
            "springs": {"k1": {"between": ["W", "b"], "stiffness": "k"}}}
    error = raised(data, "floating_block.yaml", derive=True)
    assert (error.file, error.entry) == ("floating_block.yaml", "joints")
    assert "2 balance equations for 1 coordinates and 0 reactions" in str(error)
    assert "the joints do not match the bodies' freedom" in str(error)


def test_three_mass_chain_with_a_second_floor_exits_2_from_the_command_line(tmp_path, capsys):
    data = shipped("sistema_1")
    data["joints"] = {"N2": {"type": "surface", "body": "b1", "normal": [0, 1]}}
    path = tmp_path / "two_floors.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    assert cli.main(["derive", str(path), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.strip() == (f"mdof: {path}: joints: 6 balance equations for 3 coordinates and 4 "
                                    "reactions: the joints do not match the bodies' freedom (each body "
                                    "needs one reaction per direction its kinematics forbid)")


# -- a pin the kinematics do not keep ------------------------------------------------------------

PENDULUM = {
    "parameters": {"m": {}, "L": {}, "g": {}}, "coordinates": {"theta": {}}, "gravity": "g",
    "bodies": {"bar": {"mass": "m", "position": ["L/2*sin(theta)", "-L/2*cos(theta)"], "angle": "theta",
                       "inertia": "m*L**2/12"}},
    "points": {"O": {"at": [0, 0]}},
    "joints": {"O": {"type": "pin", "body": "bar", "at": "O"}},
}


def test_pendulum_given_by_position_is_kept_on_its_pin():
    model = model_from_dict(PENDULUM, source="pendulum.yaml")
    assert mdof.derive(model).agreement.holds


@pytest.mark.parametrize("field, value, gap", [
    # The bar turns the other way from the one its mass centre swings: the top leaves O.
    ("angle", "-theta", "(gap [L*sin(theta), 0])"),
    # The mass centre written as the end's position: the point that starts at O drifts.
    ("position", ["L*sin(theta)", "-L/2*cos(theta)"], "(gap [L*sin(theta)/2, 0])"),
])
def test_pendulum_whose_kinematics_leave_the_pin_is_refused(field, value, gap):
    data = copy.deepcopy(PENDULUM)
    data["bodies"]["bar"][field] = value
    error = raised(data, "pendulum.yaml")
    assert (error.file, error.entry, error.field) == ("pendulum.yaml", "joints.O", "at")
    assert "the kinematics of 'bar' do not keep it on the pin at 'O'" in str(error)
    assert error.message.endswith(gap)
    assert str(error).startswith("pendulum.yaml: joints.O: field 'at': ")


# -- a body that moves across its surface ------------------------------------------------------------

def test_vehicle_body_guided_horizontally_cannot_heave_through_a_vertical_guide():
    """Example 7.2: the guide H holds the body horizontally (normal [1, 0]); with a vertical
    normal the heave x1 would cross it."""
    data = shipped("example_7_2")
    data["joints"]["H"]["normal"] = [0, 1]
    error = raised(data, "example_7_2-vertical-guide.yaml")
    assert (error.file, error.entry, error.field) == ("example_7_2-vertical-guide.yaml", "joints.H", "normal")
    assert "'car' moves across the surface (normal velocity x1_dot)" in str(error)
    assert str(error).startswith("example_7_2-vertical-guide.yaml: joints.H: field 'normal': ")


def test_three_mass_chain_block_on_a_wall_instead_of_a_floor_is_refused():
    """A surface that pushes block 2 along x, the direction it slides in."""
    data = shipped("sistema_1")
    data["joints"] = {"wall": {"type": "surface", "body": "b2", "normal": [1, 0]}}
    error = raised(data, "sistema_1-wall.yaml")
    assert (error.entry, error.field) == ("joints.wall", "normal")
    assert "'b2' moves across the surface (normal velocity x2_dot)" in str(error)


# -- the drawing: section's numbers ---------------------------------------------------------------

@pytest.mark.parametrize("drawing, where", [
    ({"values": {"L": 1e300}}, "drawing.values: field 'L': 1e+300 is outside [1e-06, 1e+06] in size"),
    ({"values": {"L": -3}}, "drawing.values: field 'L': a value for drawing must be positive"),
    ({"values": {"L": "sqrt(-1)"}}, "drawing.values: field 'L': 'sqrt(-1)' is not real"),
    ({"displaced": {"theta": 1e300}}, "drawing.displaced: field 'theta': 1e+300 is outside"),
    ({"block_scale": 1e300}, "drawing: field 'block_scale': the block scale must be positive and at most 10"),
])
def test_rod_on_two_blocks_drawing_numbers_beyond_a_figure_are_refused(drawing, where):
    data = shipped("sistema_2")
    data["drawing"] = drawing
    e = raised(data, "s2.yaml")
    assert str(e).startswith("s2.yaml: ") and where in str(e), str(e)


def test_rod_on_two_blocks_drawing_numbers_are_read_as_numbers():
    data = shipped("sistema_2")
    data["drawing"] = {"values": {"L": "3/2"}, "displaced": {"theta": 0.3}, "block_scale": 0.8}
    assert model_from_dict(data).drawing == {"values": {"L": 1.5}, "displaced": {"theta": 0.3}, "block_scale": 0.8}


# -- names the engine writes itself, and Python's keywords ------------------------------------------

def two_blocks(**renames):
    """Two blocks on springs, with parameters m, k and coordinates x, y renamed as given (every
    key and every whole word of a value)."""
    import re

    data = {"parameters": {"m": {}, "k": {}}, "coordinates": {"x": {}, "y": {}},
            "bodies": {"b": {"mass": "m", "block": {"coordinate": "x", "at": [2, 0]}},
                       "c": {"mass": "m", "block": {"coordinate": "y", "at": [4, 0]}}},
            "points": {"A": {"at": [0, 0]}},
            "springs": {"k1": {"between": ["A", "b"], "stiffness": "k"}, "k2": {"between": ["b", "c"], "stiffness": "k"}}}

    def rename(x):
        if isinstance(x, dict):
            return {renames.get(k, k): rename(v) for k, v in x.items()}
        if isinstance(x, list):
            return [rename(v) for v in x]
        if isinstance(x, str):
            return re.sub(r"\b\w+\b", lambda w: renames.get(w.group(), w.group()), x)
        return x

    return rename(data)


@pytest.mark.parametrize("old, new, where", [
    ("y", "N_b", "coordinates.N_b: the name 'N_b' is a reaction the engine writes (joint 'N_b' on body 'b')"),
    ("y", "x_dot", "coordinates.x_dot: the name 'x_dot' is a rate the engine writes for coordinate 'x' (x_dot, x_ddot)"),
    ("y", "x_ddot", "coordinates.x_ddot: the name 'x_ddot' is a rate the engine writes for coordinate 'x'"),
    ("k", "N_c", "parameters.N_c: the name 'N_c' is a reaction the engine writes (joint 'N_c' on body 'c')"),
    ("k", "lambda", "parameters.lambda: 'lambda' is a Python keyword, which no expression can use"),
    ("k", "class", "parameters.class: 'class' is a Python keyword"),
    ("y", "None", "coordinates.None: 'None' is a Python keyword"),
])
def test_two_blocks_names_that_clash_with_generated_ones_or_keywords_are_refused(old, new, where):
    """Before, a coordinate N_b beside block b's floor N_b was one symbol for both (a traceback),
    x beside x_dot a singular mass matrix, and a parameter 'class' was declared but unusable."""
    e = raised(two_blocks(**{old: new}), "two.yaml")
    assert str(e).startswith("two.yaml: ") and where in str(e), str(e)


def test_two_blocks_a_parameter_named_omega2_or_E_is_an_ordinary_parameter():
    """Names sympy or the engine use internally (E, the characteristic polynomial's ω²) are the
    file's own: the polynomial's variable is a Dummy."""
    d = mdof.derive(model_from_dict(two_blocks(k="omega2", m="E")))
    assert d.agreement.holds
    roots = d.linear.symbolic_frequencies()
    w, E = d.model.parameters[1].symbol, d.model.parameters[0].symbol
    assert {str(w), str(E)} == {"omega2", "E"}
    assert all(r.free_symbols == {w, E} for r in roots)

# -- directions: read as unit vectors, fixed, real ---------------------------------------------------

FIXTURES = Path(__file__).parent / "fixtures" / "systems"


def model_data(where):
    """The data of the model file ``where``, a copy of its one reading in this process (the
    module's tests edit a few files fifty times)."""
    return copy.deepcopy(_read(where))


@functools.cache
def _read(where):
    folder = FIXTURES if (FIXTURES / f"{where}.yaml").exists() else SYSTEMS
    return yaml.safe_load((folder / f"{where}.yaml").read_text())


def put(data, path, value):
    for key in path[:-1]:
        data = data[key]
    data[path[-1]] = value


# Every field read as a direction: (model, path to the field, a multiple of its direction, the
# entry and field a message names, a coordinate of that model).
DIRECTIONS = {
    "block axis of the three-mass chain": ("sistema_1", ["bodies", "b1", "block", "axis"], [3, 0], "bodies.b1", "block.axis", "x1"),
    "spring axis of the three-mass chain": ("sistema_1", ["springs", "k1", "axis"], [2, 0], "springs.k1", "axis", "x1"),
    "force on block 3 of the three blocks": ("example_7_1", ["forces", "F", "direction"], [5, 0], "forces.F", "direction", "x3"),
    "guide normal of the vehicle body": ("example_7_2", ["joints", "H", "normal"], [4, 0], "joints.H", "normal", "x1"),
    "seat axis of the vehicle": ("example_7_2", ["bodies", "seat", "block", "axis"], [0, 2], "bodies.seat", "block.axis", "x2"),
    "cable of the massive pulley": ("pulley_cable", ["joints", "T", "direction"], [0, -3], "joints.T", "direction", "x"),
    "floor normal of the rolling disk": ("rolling_disk", ["joints", "C", "normal"], [0, 3], "joints.C", "normal", "x"),
}
#: The vehicle's guide H carries no force (its reaction is 0 whatever the normal's length), so it
#: cannot show a normal read at the length written; the others can.
SCALED = [case for case in DIRECTIONS if case != "guide normal of the vehicle body"]


def derived_summary(data, source):
    d = mdof.derive(model_from_dict(data, source=source))
    assert d.agreement.holds, d.agreement.message
    lin = d.linear
    return [sp.expand(e) for X in (lin.M, lin.C, lin.K, lin.F) for e in X], \
        {str(R): sp.expand(v) for R, v in d.fbd.reactions.items()}


@pytest.mark.parametrize("case", SCALED)
def test_a_direction_written_as_a_multiple_of_its_unit_vector_reads_as_the_unit_vector(case):
    """Writing a direction two to five times as long changes nothing: not the equations (a block
    would otherwise move 3x per unit of x, a spring pull 4x), not the reactions (a floor's or a
    cable's reaction would come out divided by the length)."""
    stem, path, scaled, *_ = DIRECTIONS[case]
    original = derived_summary(model_data(stem), f"{stem}.yaml")
    data = model_data(stem)
    put(data, path, scaled)
    assert derived_summary(data, f"{stem}-scaled.yaml") == original


def test_block_pulled_along_a_3_4_slope_feels_three_fifths_of_the_pull():
    """A block m on a smooth floor, tied to a wall by a spring k, pulled by P(t) along (3, 4)
    (a rope rising 4 in 5): the unit direction is (3/5, 4/5), so m ẍ + k x = (3/5) P(t), and the
    floor carries N = mg − (4/5) P(t)."""
    text = """
parameters: [m, k, g]
coordinates: [x]
inputs: [P]
gravity: g
bodies: {b: {mass: m, block: {coordinate: x}}}
points: {W: {at: [-1, 0]}}
springs: {s: {between: [W, b], stiffness: k}}
forces: {P: {point: b, magnitude: P(t), direction: [3, 4]}}
"""
    from mdof.model import model_from_text
    d = mdof.derive(model_from_text(text, source="block_pulled_on_a_slope.yaml"))
    m, k, g = sp.symbols("m k g", positive=True)
    P = sp.Function("P", real=True)(sp.Symbol("t", real=True))
    assert (d.linear.M, d.linear.K, d.linear.F) == (sp.Matrix([[m]]), sp.Matrix([[k]]), sp.Matrix([[3 * P / 5]]))
    assert sp.expand(d.fbd.reactions[sp.Symbol("N_b", real=True)] - (m * g - 4 * P / 5)) == 0
    assert d.agreement.holds


@pytest.mark.parametrize("variant", ["[q, 1]", "[cos(q), sin(q)]", "[1, t]", "[sin(t), cos(t)]"])
@pytest.mark.parametrize("case", list(DIRECTIONS))
def test_a_direction_that_moves_is_refused(case, variant):
    """A direction holding a coordinate (it turns with the motion) or t (it turns by itself)
    would make the force, the axis or the reaction's line move: none of them is modelled so.
    The model is refused at reading, naming the entry and the field."""
    stem, path, _, entry, field, q = DIRECTIONS[case]
    data = model_data(stem)
    put(data, path, [str(c).replace("q", q) for c in yaml.safe_load(variant)])
    error = raised(data, f"{stem}.yaml")
    assert (error.entry, error.field) == (entry, field)
    assert str(error) == f"{stem}.yaml: {entry}: field '{field}': a direction must be fixed (no coordinate, no t)"


@pytest.mark.parametrize("case", list(DIRECTIONS))
def test_a_direction_whose_sense_depends_on_the_parameters_is_refused(case):
    """[k − m, 0] points one way when k > m and the other when k < m: it was read as
    (k − m)/|k − m|, so a force or an axis flipped with the values given in `analysis:` while the
    figures and the words kept one sense. It is refused at reading, naming the entry and the field."""
    stem, path, _, entry, field, _ = DIRECTIONS[case]
    data = model_data(stem)
    names = list(data["parameters"])
    put(data, path, [f"{names[0]} - {names[1]}", 0])
    error = raised(data, f"{stem}.yaml")
    assert (error.entry, error.field) == (entry, field)
    assert "the sense of this direction depends on the parameters" in str(error) and "\n" not in str(error)


IMAGINARY = {
    # [2√−1, 1] has a real length √3: it passed as a force with an imaginary part ("the methods
    # agree"); [√−1, 2] ended in a TypeError, [√−1, 1] was called the zero vector.
    "force direction [2√−1, 1]": ("example_7_1", ["forces", "F", "direction"], ["2*sqrt(-1)", 1], "forces.F", "direction"),
    "force direction [√−1, 2]": ("example_7_1", ["forces", "F", "direction"], ["sqrt(-1)", 2], "forces.F", "direction"),
    "guide normal [√−1, 1]": ("example_7_2", ["joints", "H", "normal"], ["sqrt(-1)", 1], "joints.H", "normal"),
    "force magnitude √−1 F(t)": ("example_7_1", ["forces", "F", "magnitude"], "sqrt(-1)*F(t)", "forces.F", "magnitude"),
    # A block at [2, √−1] made the wall spring's axis (3, i)/√8: K = 9k/8, "the methods agree".
    "block at [2, √−1]": ("sistema_1", ["bodies", "b1", "block", "at"], [2, "sqrt(-1)"], "bodies.b1", "block.at"),
    "wall point at [√−4, 0]": ("sistema_1", ["points", "A", "at"], ["sqrt(-4)", 0], "points.A", "at"),
    "rod angle θ + √−1": ("sistema_2", ["bodies", "rod", "rod", "angle"], "theta + sqrt(-1)", "bodies.rod", "rod.angle"),
}


@pytest.mark.parametrize("case", list(IMAGINARY))
def test_an_imaginary_quantity_is_refused_at_reading(case):
    """Every quantity of a planar model is real; an expression whose value is not (a square
    root of a negative number) is refused, naming the entry and the field and what it is."""
    stem, path, value, entry, field = IMAGINARY[case]
    data = model_data(stem)
    put(data, path, value)
    error = raised(data, f"{stem}.yaml", derive=True)
    assert (error.entry, error.field) == (entry, field)
    assert "is not real (it is " in str(error) and "I" in str(error) and "\n" not in str(error)
