"""The one printer of pages and figures (mdof.writing): the pages' narration and the figures'
labels print through the same class with the same settings, the writing order and the units
table read one grouping of the parameters, and a spring's term is written once (with the
double minus of the pulley's cable and of the gear pair gone, and a sum as coefficient in
parentheses)."""
from __future__ import annotations

import sympy as sp

import mdof
from mdof import writing
from mdof.draw import tex as T
from mdof.report import literate, narration as R
from conftest import ROOT, SYSTEMS, derived

FIXTURES = ROOT / "tests" / "fixtures" / "systems"


def test_literate_is_only_the_output_protocol():
    """The printer, the line-width layout and the figure store live in modules of their own;
    the names a literate source imports from literate still work."""
    from mdof.report import figures, lines, markup

    for name in ("StudentPrinter", "_student_printer_class", "broken", "width", "pack", "BUDGET"):
        assert name not in vars(literate), name
    assert literate.figure is figures.figure and literate.table is markup.table
    assert literate.eq is markup.eq and literate.im is markup.im
    assert R.broken is lines.broken
    for module in (figures, lines, markup, literate, writing):
        assert module.__doc__ and module.__doc__.strip(), module.__name__


def test_sistema_2_prints_the_same_in_its_figure_and_on_its_page():
    """One printer: a figure's label and a page's formula of the same expression are one string
    (the figure names an input y(t) so; sistema_2 has none)."""
    d = derived(SYSTEMS / "sistema_2.yaml")
    m = d.model
    L, k, th = (m.namespace[s] for s in ("L", "k", "theta"))
    for expr in (k * (m.q[0] - 2 * L * sp.sin(th) / 3), sp.Rational(1, 3) * m.namespace["m"] * L**2 * m.qdd[1],
                 2 * k * (m.q[1] - m.q[0]) * L * sp.cos(th)):
        # The same printer; a figure adds the thin space before a function that mathtext,
        # unlike TeX on the pages, does not put by itself (writing.Printer's thin_space).
        assert T.tex(expr, m).replace(r"\,", " ") == R.tex(d, expr)
    assert not hasattr(T, "_Printer")


def test_the_writing_order_and_the_units_read_one_grouping(monkeypatch):
    """Moving a parameter to another group in mdof.writing.parameter_groups moves it both in the
    writing order and in the units table."""
    d = mdof.derive(SYSTEMS / "sistema_2.yaml")
    m = d.model
    before_units, before_order = R.parameter_units(d), m.writing_order
    real = writing.parameter_groups
    L = m.namespace["L"]

    def with_l_as_a_mass(model):
        groups = real(model)
        return [("mass", groups[0][1] | {L}, groups[0][2]), *[(r, s - {L}, u) for r, s, u in groups[1:]]]

    monkeypatch.setattr(writing, "parameter_groups", with_l_as_a_mass)
    monkeypatch.setattr(R, "load_analysis", lambda *a, **k: None)  # the units from the model, not analysis:
    assert R.parameter_units(d)["L"] == "kg"
    assert m.writing_order.index(L) < before_order.index(L)
    monkeypatch.setattr(writing, "parameter_groups", real)
    assert R.parameter_units(d)["L"] == "m"
    assert before_units["L"] == "m" and m.writing_order == before_order


def test_pulley_cable_and_gear_pair_balances_have_no_double_minus():
    for name in ("pulley_cable", "gear_pair"):
        d = derived(FIXTURES / f"{name}.yaml")
        for bal in d.fbd.balances:
            pieces = R.signed_pieces(d, [c for _, c in bal.terms], [f for f, _ in bal.terms])
            assert not any(p.startswith("- -") or p.startswith("+ -") for p in pieces), (name, pieces)


def test_a_sum_as_coefficient_is_in_parentheses_in_beam_names():
    """beam_names's spring has the coefficient β γ + E I/N³: written as a factor, in parentheses,
    on the page and in the figure."""
    d = derived(FIXTURES / "beam_names.yaml")
    spring = next(f for forces in d.fbd.forces.values() for f in forces
                  if f.element is not None and isinstance(f.element.coefficient, sp.Add))
    _, figure = T.element_term(spring, d.model)
    _, page = R.term(d, spring, spring.magnitude)
    for body in (figure, page):
        assert r"\left(\beta \gamma + \frac{E I}{N^{3}}\right)" in body, body
