"""Model-reading errors that the shipped files never trigger: joints that do not match the
bodies' freedom, a pin the body's kinematics leave, a body that moves across its surface. Each
bad model is a shipped (or tiny) model with one field changed; the error names the file, the
entry and the field."""
from __future__ import annotations

import copy

import pytest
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
    ({"values": {"L": "sqrt(-1)"}}, "drawing.values: field 'L': expected a real number"),
    ({"values": {"Q": 2}}, "drawing.values: field 'Q': unknown name 'Q'"),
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
