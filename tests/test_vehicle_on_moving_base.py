"""A vehicle and an instrument on a moving base (issue #18, 5): ``forcing: base:`` moves a ground
point that ``moves:`` with an input; the transmissibility |X/Y| comes from the linear equations
with the input's coefficients in the force vector (B₀ u + B₁ u̇), checked against the classic
curve of a single mass on a spring and a damper to a moving base,
|X/Y| = √((1 + (2ζr)²)/((1 − r²)² + (2ζr)²)), and against a quarter-car's transfer functions
written here by hand; a base that cannot move is refused naming the field."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
import yaml

from conftest import ROOT, derived

FIXTURES = ROOT / "tests" / "fixtures" / "systems"
VEHICLE = FIXTURES / "vehicle_on_moving_base.yaml"
INSTRUMENT = FIXTURES / "support_motion.yaml"       # u(t) |--k, c--| [m]: the seismic instrument

INSTRUMENT_ANALYSIS = """
analysis:
  values: {{m: 2 kg, k: 800 N/m, c: {c} N*s/m}}
  forcing:
    base: {{point: S, amplitude: 0.002, frequencies: [0.5, 100]}}
  duration: 1
"""


def _instrument(tmp_path, c: float):
    import mdof
    from mdof.analysis import load_analysis

    path = tmp_path / f"instrument_{c:g}.yaml"
    path.write_text(INSTRUMENT.read_text(encoding="utf-8") + INSTRUMENT_ANALYSIS.format(c=c), encoding="utf-8")
    d = mdof.derive(path)
    return d, load_analysis(path, d.model)


@pytest.mark.parametrize("ζ", [0.05, 0.1, 0.25, 0.5, 1.0])
def test_instrument_on_a_moving_base_is_the_classic_transmissibility(tmp_path, ζ):
    """m = 2 kg, k = 800 N/m (ωₙ = 20 rad/s), c = 2ζ√(km): |X/Y| against r = ω/ωₙ is the
    textbook curve for every ζ, 1 at r = √2 whatever ζ, and the base is S moving with u(t)."""
    from mdof.analysis import Base, band

    d, analysis = _instrument(tmp_path, 2 * ζ * np.sqrt(800 * 2))
    base = analysis.forcing
    assert isinstance(base, Base) and (base.point, base.input, base.direction) == ("S", "u", (1.0, 0.0))
    w = band(base.frequencies)
    T = np.abs(d.linear.base_response(dict(analysis.values), base.input, w)[0]) / base.stroke
    r = w / 20.0
    assert T == pytest.approx(np.sqrt((1 + (2 * ζ * r) ** 2) / ((1 - r ** 2) ** 2 + (2 * ζ * r) ** 2)), rel=1e-10)
    crossing = np.abs(d.linear.base_response(dict(analysis.values), "u", np.array([20 * np.sqrt(2)])))[0, 0]
    assert crossing == pytest.approx(1.0, rel=1e-12)


def test_instrument_input_coefficients_are_k_and_c():
    """F = k u + c u̇ for the seismic block: B₀ = k, B₁ = c, B₂ = 0, read from the force vector."""

    d = derived(INSTRUMENT)
    k, c = (next(p.symbol for p in d.model.parameters if p.name == n) for n in ("k", "c"))
    assert d.linear.input_coefficients("u") == (sp.Matrix([k]), sp.Matrix([c]), sp.Matrix([0]))


def test_vehicle_on_moving_base_transmissibility_against_the_hand_transfer_functions():
    """The quarter-car, by hand: m₁ẍ₁ + c(ẋ₁ − ẋ₂) + (k + k_t)x₁ − k x₂ = k_t y and
    m₂ẍ₂ + c(ẋ₂ − ẋ₁) + k(x₂ − x₁) = 0, so with D = (k_t + k − ω²m₁ + iωc)(k − ω²m₂ + iωc) − (k + iωc)²,
    X₁/Y = k_t(k − ω²m₂ + iωc)/D and X₂/Y = k_t(k + iωc)/D; at low frequency the car follows
    the road (|X/Y| → 1)."""
    from mdof.analysis import band, load_analysis

    d = derived(VEHICLE)
    analysis = load_analysis(VEHICLE, d.model)
    v = analysis.values
    m1, m2, kt, k, c = (v[n] for n in ("m1", "m2", "kt", "k", "c"))
    names = {p.name: p.symbol for p in d.model.parameters}
    assert d.linear.input_coefficients("y")[0] == sp.Matrix([names["kt"], 0])
    assert d.linear.input_coefficients("y")[1] == sp.zeros(2, 1)
    w = band(analysis.forcing.frequencies)
    s = 1j * w
    D = (kt + k + m1 * s ** 2 + c * s) * (k + m2 * s ** 2 + c * s) - (k + c * s) ** 2
    hand = np.array([kt * (k + m2 * s ** 2 + c * s) / D, kt * (k + c * s) / D])
    ours = d.linear.base_response(dict(v), "y", w) / analysis.forcing.stroke
    assert ours == pytest.approx(hand, rel=1e-9)
    assert np.abs(d.linear.base_response(dict(v), "y", np.array([1e-3])))[:, 0] == pytest.approx([1, 1], rel=1e-6)


def _vehicle_analysis(**base):
    raw = yaml.safe_load(VEHICLE.read_text(encoding="utf-8"))["analysis"]
    raw["forcing"] = {"base": base}
    return raw


@pytest.mark.parametrize("base, where", [
    ({"point": "Q", "amplitude": 0.01, "frequencies": [1, 150]},
     "field 'point': unknown point 'Q' (the ground points that move are R)"),
    ({"point": "A", "amplitude": 0.01, "frequencies": [1, 150]},
     "field 'point': A is a point of body wheel; a base motion moves a ground point with moves:"),
    ({"point": "R", "frequencies": [1, 150]}, "field 'amplitude': give the amplitude Y of the point's motion (m)"),
    ({"point": "R", "amplitude": -0.01, "frequencies": [1, 150]}, "field 'amplitude': expected a positive number"),
    ({"point": "R", "amplitude": 0.01, "frequencies": [150, 1]}, "field 'frequencies': the lowest frequency 150"),
    ({"point": "R", "amplitude": 0.01}, "field 'frequencies': give frequencies"),
    ({"point": "R", "amplitude": 0.01, "frequencies": [1, 150], "speed": 3},
     "analysis: field 'forcing.base.speed': unknown key 'speed' (a base motion takes: amplitude, frequencies, point)"),
])
def test_vehicle_base_mistakes_name_the_field(base, where):
    from mdof.analysis import analysis_from_dict
    from mdof.model import ModelError

    d = derived(VEHICLE)
    with pytest.raises(ModelError) as info:
        analysis_from_dict(_vehicle_analysis(**base), d.model, "v.yaml")
    message = str(info.value)
    assert message.startswith("v.yaml: analysis") and where in message and "\n" not in message, message


def test_a_base_that_does_not_move_or_moves_with_two_inputs_is_refused(tmp_path):
    """A ground point without moves:, and one that moves with two inputs (a base motion needs one)."""
    import mdof
    from mdof.analysis import analysis_from_dict
    from mdof.model import ModelError

    text = VEHICLE.read_text(encoding="utf-8")
    two = text.replace("inputs:\n", "inputs:\n  z: {latex: z}\n").replace("moves: [0, y(t)]", "moves: [z(t), y(t)]")
    still = text.replace("R: {at: [0, 0], moves: [0, y(t)]}", "R: {at: [0, 0]}\n  Q: {at: [3, 0], moves: [0, y(t)]}")
    for body, where in ((two, "the point R moves with 2 inputs (z, y); a base motion needs one"),
                        (still, "R is a ground point that does not move; a base motion moves a ground point with "
                                "moves: (the ground points that move are Q)")):
        path = tmp_path / "vehicle.yaml"
        path.write_text(body, encoding="utf-8")
        d = mdof.derive(path)
        with pytest.raises(ModelError) as info:
            analysis_from_dict(yaml.safe_load(body)["analysis"], d.model, "v.yaml")
        assert f"analysis.forcing.base: field 'point': {where}" in str(info.value), str(info.value)


def test_transmissibility_plot_draws_every_coordinate_in_both_languages():
    """plot_transmissibility: one curve per coordinate, the |X/Y| = 1 line, the natural
    frequencies as ratios, and the axis words of each language's catalogue."""
    from mdof import draw
    from mdof.draw.style import words

    r = np.linspace(0.1, 5, 50)
    T = np.vstack([1 / np.abs(1 - r ** 2 + 0.2j * r), 0.5 / np.abs(1 - r ** 2 + 0.2j * r)])
    for lang in ("es", "en"):
        ax = draw.plot_transmissibility(r, T, ["$x_1$", "$x_2$"], lang=lang, natural=[1.0, 3.0])
        assert ax.get_xlabel() == words("frequency_ratio", lang)
        assert words("transmissibility", lang) in ax.get_ylabel()
        curves = [line for line in ax.get_lines() if len(line.get_xdata()) == len(r)]
        assert len(curves) == 2
        assert [t.get_text() for t in ax.texts] == ["$\\omega_{1}$", "$\\omega_{2}$"]
