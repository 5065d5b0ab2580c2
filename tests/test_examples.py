"""Issue 4's pieces: influence coefficients, printed-versus-derived matching, nonlinear simulation."""
from __future__ import annotations


import numpy as np
import pytest
import sympy as sp

import mdof
from mdof.compare import match_printed
from mdof.influence import flexibility_influence, stiffness_influence
from mdof.linear import integrate_free_response
from mdof.simulate import first_crossing, integrate_nonlinear

from conftest import SYSTEMS

k, m = sp.symbols("k m", positive=True)


def test_influence_coefficients_give_the_same_stiffness(derivations, system):
    d = derivations[system]
    n = len(d.model.coordinates)
    K = stiffness_influence(d.model)
    assert (K - d.linear.K).applyfunc(sp.simplify) == sp.zeros(n, n)
    assert (flexibility_influence(d.model, K) * K).applyfunc(sp.simplify) == sp.eye(n)


def test_flexibility_of_sistema_1(derivations):
    A = flexibility_influence(derivations["sistema_1"].model)
    assert (A - sp.Matrix([[5, 4, 2], [4, 6, 3], [2, 3, 5]]) / (7 * k)).applyfunc(sp.simplify) == sp.zeros(3, 3)


def test_influence_stiffness_sees_a_changed_spring(derivations, tmp_path):
    text = (SYSTEMS / "sistema_1.yaml").read_text().replace("stiffness: 2*k", "stiffness: 3*k")
    (tmp_path / "s.yaml").write_text(text)
    K = stiffness_influence(mdof.load_model(tmp_path / "s.yaml"))
    assert K != derivations["sistema_1"].linear.K and K[0, 1] == -3 * k


def test_match_printed_statuses():
    x, y = sp.symbols("x y")
    assert match_printed("a", x + y, x + y).status == "equal"
    assert match_printed("b", -x - y, x + y, variables=[x, y]).status == "equal"      # sides exchanged
    assert match_printed("c", 2 * x + 2 * y, x + y, variables=[x, y]).factor == 2
    combo = match_printed("d", 3 * x + 2 * y, x, rows=[x, y], variables=[x, y])
    assert combo.status == "combination"
    wrong = match_printed("e", x + 2 * y, x + y, variables=[x, y])
    assert wrong.status == "differs" and wrong.difference == y


def test_a_transcription_slip_fails_the_printed_table(derivations, capsys):
    from mdof.report import narration as R
    from mdof.report.checks import CheckFailed
    d = derivations["example_7_1"]
    good = [dict(label="7.1 (d) K", printed="Matrix([[3*k, -2*k, 0], [-2*k, 3*k, -k], [0, -k, 4*k]])",
                 derived=d.linear.K)]
    R.printed_section(d, good)
    slip = [dict(label="7.1 (d) K", printed="Matrix([[3*k, -2*k, 0], [-2*k, 3*k, -k], [0, -k, 3*k]])",
                 derived=d.linear.K)]
    with pytest.raises(CheckFailed, match=r"^example_7_1: printed versus derived failed: .*7.1 \(d\) K"):
        R.printed_section(d, slip)
    explained = [dict(slip[0], why={"es": "errata", "en": "misprint"})]
    R.printed_section(d, explained)                      # an explained mismatch is fine
    with pytest.raises(CheckFailed, match="agree where one does"):
        R.printed_section(d, [dict(good[0], why={"es": "-", "en": "-"})])   # a stale explanation is not
    capsys.readouterr()


def test_three_mass_chain_report_checks_name_the_system_and_what_disagreed(derivations, capsys):
    """The agreement and the influence coefficients are checks (not asserts, which python -O
    drops): a disagreement stops the page with the system, the check and the entries."""
    import dataclasses

    from mdof.compare import Agreement
    from mdof.report import narration as R
    from mdof.report.checks import CheckFailed

    d = derivations["sistema_1"]
    broken = dataclasses.replace(d, agreement=Agreement(False, None, [], "the methods disagree: equation of x1"))
    with pytest.raises(CheckFailed, match=r"^sistema_1: agreement of the free-body and Lagrange routes failed: "
                                          "the methods disagree: equation of x1$"):
        R.agreement_section(broken)
    k = sp.Symbol("k", positive=True)
    K = d.linear.K.copy()
    K[0, 0] = 4 * k
    wrong = dataclasses.replace(d, linear=dataclasses.replace(d.linear, K=K))
    with pytest.raises(CheckFailed, match=r"^sistema_1: influence coefficients K against Lagrange's K failed: "
                                          r"\(1,1\): 3\*k vs 4\*k$"):
        R.influence_section(wrong)
    R.influence_section(d)
    capsys.readouterr()


def test_nonlinear_simulation_meets_the_linear_one_at_small_angles(derivations):
    d = derivations["example_7_3"]
    values = {"m": 1.0, "k": 50.0, "L": 0.5, "g": 9.81}
    Mn, Cn, Kn = d.linear.numeric(values)
    time = np.linspace(0, 2, 201)
    errors = []
    for θ0 in (1e-3, 2e-3):
        q0 = np.array([0.0, θ0, 0.0])
        nl = integrate_nonlinear(d.lagrange, values, q0, np.zeros(3), time)
        lin = integrate_free_response(Mn, Cn, Kn, q0, np.zeros(3), time)
        errors.append(np.abs(nl - lin).max() / θ0)
    assert errors[0] < 5e-5
    assert errors[1] / errors[0] == pytest.approx(4, rel=0.05)   # the error grows as θ0²


def test_first_crossing():
    assert first_crossing([0, 1, 2], [0.0, 0.02, 0.08], 0.05) == pytest.approx(1.5)
    assert first_crossing([0, 1], [0.0, 0.01], 0.05) is None
