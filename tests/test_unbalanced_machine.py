"""A machine with a rotating unbalance on springs (issue #18, 5): the harmonic forcing whose
amplitude depends on the frequency, ``amplitude: "me*w**2"`` with ``w`` the forcing frequency,
read through the expression whitelist; the steady amplitude against the textbook curve
m X/(m₀e) = r²/√((1 − r²)² + (2ζr)²); and the mistakes such a field can hold, each one line
naming the file, the entry and the field."""
from __future__ import annotations

import re

import numpy as np
import pytest
import yaml

from conftest import ROOT, derived

MACHINE = ROOT / "tests" / "fixtures" / "systems" / "unbalanced_machine.yaml"


@pytest.fixture(scope="module")
def machine():
    from mdof.analysis import load_analysis

    d = derived(MACHINE)
    return d, load_analysis(MACHINE, d.model)


def test_unbalanced_machine_amplitude_law_is_read_with_w_the_forcing_frequency(machine):
    """F₀(ω) = m₀e ω²: the law holds the parameter me and w, and gives me ω² at the file's me."""
    from mdof.analysis import W, Harmonic

    d, analysis = machine
    forcing = analysis.forcing
    assert isinstance(forcing, Harmonic) and forcing.amplitude is None
    me = next(p.symbol for p in d.model.parameters if p.name == "me")
    assert forcing.law == me * W ** 2
    ω = np.array([5.0, 60.0, 250.0])
    assert forcing.amplitudes(ω) == pytest.approx(analysis.values["me"] * ω ** 2, rel=1e-14)


def test_unbalanced_machine_steady_amplitude_is_the_textbook_curve(machine):
    """The results page's amplitudes (frequency_response with the force me ω² at each ω) are
    m X/(m₀e) = r²/√((1 − r²)² + (2ζr)²) with r = ω/ωₙ, ωₙ = √(k/m), ζ = c/(2√(km)); at high
    speed X tends to m₀e/m from above."""
    from mdof.analysis import band
    from mdof.linear import frequency_response

    d, analysis = machine
    v = analysis.values
    ωn, ζ = np.sqrt(v["k"] / v["m"]), v["c"] / (2 * np.sqrt(v["k"] * v["m"]))
    w = band(analysis.forcing.frequencies)
    X = frequency_response(*d.linear.numeric(dict(v)), np.outer([1.0], analysis.forcing.amplitudes(w)), w)[0]
    r = w / ωn
    assert v["m"] * X / v["me"] == pytest.approx(r ** 2 / np.sqrt((1 - r ** 2) ** 2 + (2 * ζ * r) ** 2), rel=1e-9)
    assert X[-1] == pytest.approx(v["me"] / v["m"], rel=0.1) and X[-1] > v["me"] / v["m"]   # r ≈ 4: 7 % above


def _analysis(**harmonic):
    raw = yaml.safe_load(MACHINE.read_text(encoding="utf-8"))["analysis"]
    raw["forcing"] = {"harmonic": {"coordinate": "x", **harmonic}}
    return raw


@pytest.mark.parametrize("harmonic, where", [
    ({"amplitude": "me*w**2"}, "field 'frequencies': the amplitude 'me*w**2' depends on the forcing frequency w"),
    ({"amplitude": "me*x**2", "frequencies": [5, 250]}, "field 'amplitude': unknown symbol 'x'"),
    ({"amplitude": "me*t", "frequencies": [5, 250]}, "field 'amplitude': unknown symbol 't'"),
    ({"amplitude": "me*(w - 10)", "frequencies": [5, 250]},
     "field 'amplitude': the amplitude 'me*(w - 10)' is not a finite number of at least 0 at ω = 5 rad/s"),
    ({"amplitude": "me/(w - 20)", "frequencies": [5, 250]},
     "field 'amplitude': the amplitude 'me/(w - 20)' is singular or not real on the interval [5, 250] rad/s (at ω = 20"),
    ({"amplitude": "sqrt(me*(w - 100))", "frequencies": [5, 250]}, "field 'amplitude': the amplitude 'sqrt(me*(w - 100))'"),
    ({"amplitude": "me*w**2*__import__('os')", "frequencies": [5, 250]}, "field 'amplitude'"),
    ({"amplitude": "0*w", "frequencies": [5, 250]}, "field 'amplitude': expected a positive number, got 0.0"),
])
def test_unbalanced_machine_amplitude_mistakes_name_the_field(machine, harmonic, where):
    from mdof.analysis import analysis_from_dict
    from mdof.model import ModelError

    d, _ = machine
    with pytest.raises(ModelError) as info:
        analysis_from_dict(_analysis(**harmonic), d.model, "m.yaml")
    message = str(info.value)
    assert message.startswith("m.yaml: analysis.forcing.harmonic: ") and where in message, message
    assert "\n" not in message


def test_a_parameter_named_w_cannot_be_the_forcing_frequency(tmp_path):
    """w is reserved inside the amplitude only: a model with a parameter w still reads (and a
    number amplitude still works), but an amplitude that uses w is refused, saying why."""
    import mdof
    from mdof.analysis import Harmonic, analysis_from_dict
    from mdof.model import ModelError

    text = re.sub(r"^(\s+)me:", r"\1w:", MACHINE.read_text(encoding="utf-8"), flags=re.M).replace("me*w**2", "w*100")
    path = tmp_path / "w_machine.yaml"
    path.write_text(text, encoding="utf-8")
    d = mdof.derive(path)
    raw = yaml.safe_load(text)["analysis"]
    with pytest.raises(ModelError) as info:
        analysis_from_dict(raw, d.model, "w.yaml")
    assert "field 'amplitude': w is the forcing frequency in this field, and also a parameter" in str(info.value)
    raw["forcing"]["harmonic"]["amplitude"] = 3
    assert analysis_from_dict(raw, d.model, "w.yaml").forcing == Harmonic(0, 3.0, (5.0, 250.0))


def test_a_constant_amplitude_is_read_as_before(machine):
    """A number, or a text of one ("2*pi"), is the constant F₀ it was: no law."""
    from mdof.analysis import analysis_from_dict

    d, _ = machine
    for text, value in ((5, 5.0), ("2*pi", 2 * np.pi)):
        forcing = analysis_from_dict(_analysis(amplitude=text, frequencies=[5, 250]), d.model, "m.yaml").forcing
        assert forcing.law is None and forcing.amplitude == pytest.approx(value)
        assert forcing.amplitudes([1.0, 2.0]) == pytest.approx([value, value])
