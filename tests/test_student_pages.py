"""The system pages read as a student writes (#19 §1): terms collected in the printed equations,
the balance labels with the body's own mass. Formulas are language-free: the same Markdown goes
to both languages' pages (``md``)."""
from __future__ import annotations

from mdof.report import narration as R
from conftest import SYSTEMS, derived


def _derive(name):
    return derived(SYSTEMS / f"{name}.yaml")  # made once per process: the tests only read it


def test_example_7_2s_body_equation_collects_its_springs():
    """7.2 eq. 6: (k₁ + k₂ + k₃) x₁ and (k₁a − k₂b + k₃c) sin θ, not k₁x₁ + k₂x₁ + k₃x₁."""
    d = _derive("example_7_2")
    body = R.equation_tex(d, d.fbd.rows[0])
    assert r"\left(k_1 + k_2 + k_3\right) x_1" in body, body
    assert r"\left(k_1 a - k_2 b + k_3 c\right) \sin {\theta}" in body, body
    assert "k_1 x_1 + k_2 x_1" not in body


def test_sistema_1s_equations_have_one_term_per_coordinate():
    """A chain of springs: each coordinate's stiffness terms are one collected term."""
    d = _derive("sistema_1")
    for row in d.fbd.rows:
        pieces, _ = R.expr_pieces(d, row)
        held = [next(iter(sorted(str(s) for s in v.free_symbols))) for _, v in R.collected(d, row) if v != 1]
        assert len(held) == len(set(held)), pieces


def test_a_collected_equation_is_the_same_expression():
    """Collecting changes the writing, not the sum: the collected terms add up to the row."""
    import sympy as sp

    for name in ("example_7_2", "sistema_2", "example_7_3"):
        d = _derive(name)
        for row in d.fbd.rows:
            assert sp.expand(sum(c * v for c, v in R.collected(d, row)) - row) == 0


def test_sistema_2s_balance_labels_carry_each_bodys_mass():
    """Block 2 of sistema_2 has mass 2m: ΣF_x = 2m a_Gx; the bar's moments about its pivot O."""
    d = _derive("sistema_2")
    heads = {(b.body, b.axis): R.balance_head(d, b) for b in d.fbd.balances}
    masses = {b.name: b.mass for b in d.model.bodies}
    two_m = next(name for name, mass in masses.items() if str(mass) == "2*m")
    assert heads[(two_m, "x")] == r"\sum F_x = 2 m\,a_{Gx}:"
    assert any(h.startswith(r"\sum M_{O} = I_{O}") for h in heads.values())
    e72 = _derive("example_7_2")
    assert {R.balance_head(e72, b) for b in e72.fbd.balances if b.axis == "y"} == {
        r"\sum F_y = m_1\,a_{Gy}:", r"\sum F_y = m_2\,a_{Gy}:"}
    assert [R.balance_head(e72, b) for b in e72.fbd.balances if b.axis not in "xy"] == [r"\sum M_G = I_G\,\alpha:"]


def test_sistema_2s_potential_energy_is_written_as_its_free_body_diagram():
    """V = ½k(x₁ − ⅔L sin θ)² + ½(2k)(x₂ − x₁)² − …, the elongations of the forces as the diagram
    labels them (mdof.draw.tex.element_term), not 1/18·k(3x₁ − 2L sin θ)²."""
    from mdof.draw.tex import element_term

    d = _derive("sistema_2")
    V = R.energy(d, "V", d.lagrange.potential_terms, "V")
    assert r"\frac{1}{2} k \left(x_1 - \frac{2}{3} L \sin {\theta}\right)^{2}" in V, V
    assert r"\frac{1}{2} \left(2 k\right) \left(x_2 - x_1\right)^{2}" in V, V
    assert r"\frac{1}{18}" not in V
    drawn = {element_term(f, d.model)[1] for forces in d.fbd.forces.values() for f in forces if f.element is not None}
    # the same elongation in the figure (with the thin space mathtext needs before sin)
    assert r"k\left(x_1 - \frac{2}{3} L\,\sin {\theta}\right)" in drawn


def test_example_7_1s_energy_keeps_each_spring_its_term():
    """A spring of stiffness 3k: ½(3k)x₃², as its force 3k x₃ is written."""
    d = _derive("example_7_1")
    V = R.energy(d, "V", d.lagrange.potential_terms, "V")
    assert r"\frac{1}{2} \left(3 k\right) x_3^{2}" in V, V


def test_sistema_1s_agreement_is_said_once_without_the_test_states(capsys, monkeypatch):
    """The system page says in words that both methods agree (and how exactly: R = I); the
    random test-state rows are on the page on how the report was built (narration.agreement_checks,
    shown by derivations/comparison.py on about/checks), in both languages."""
    from mdof.report import literate

    monkeypatch.delenv(literate.ENV_STEM, raising=False)
    d = _derive("sistema_1")
    R.agreement_section(d)
    page = capsys.readouterr().out
    for lang, state, exact in (("es", "estado de prueba", "la matriz que las relaciona es"),
                               ("en", "test state", "the matrix relating them is")):
        said = page.split(f"<!-- {lang} -->")[1].split("<!--")[0]
        assert state not in said and exact in said, said
        assert "../about/checks.md" in said
        checks = R.agreement_checks(d, lang)
        assert f"{state} 1" in checks and checks.count("✔") == len(d.agreement.checks)


def test_the_checks_page_is_written_by_the_comparison_source():
    text = (SYSTEMS.parent / "comparison.py").read_text(encoding="utf-8")
    assert 'page="about/checks"' in text and "R.agreement_checks(d, lang)" in text


def _page(capsys, monkeypatch, call):
    """What a narration call shows, per language (run outside a kernel, with no figure drawn), its
    equation labels and references left as the builder receives them."""
    from mdof.report import literate

    monkeypatch.setenv(literate.ENV_STEM, "student_pages")
    monkeypatch.setattr(R, "figure", lambda *a, **k: None)
    call()
    out = capsys.readouterr().out
    return {lang: "".join(part.split("-->", 1)[1] for part in out.split("<!-- ")[1:]
                          if part.startswith((lang, "es+en")))
            for lang in ("es", "en")}


def test_sistema_2s_kinematics_derives_a_G_and_why_P_moves_two_thirds_L_sin_theta(capsys, monkeypatch):
    """Before ΣF = m a_G: the rod's G at ½L from the pin, its acceleration by the chain rule, and
    P at ⅔L along the rod, so x_P = ⅔L sin θ (the spring's elongation x₁ − ⅔L sin θ); in both
    languages, before the first balance."""
    import sympy as sp

    d = _derive("sistema_2")
    m = d.model
    rod = m.body("rod")
    θ, L = m.q[0], next(p.symbol for p in m.parameters if p.name == "L")
    θd, θdd = m.qd[0], m.qdd[0]
    rows = R.kinematics_rows(d, rod)
    # by hand: G at (½L sin θ, −½L cos θ), P at (⅔L sin θ, −⅔L cos θ) from the pin O
    a_Gx = sp.Rational(1, 2) * L * (θdd * sp.cos(θ) - θd**2 * sp.sin(θ))
    expected = [rf"x_G &= {R.tex(d, L * sp.sin(θ) / 2)}",
                rf"a_{{Gx}} = \ddot{{x}}_G &= {R.tex(d, a_Gx)}",
                rf"x_{{P}} &= {R.tex(d, 2 * L * sp.sin(θ) / 3)}",
                rf"\dot{{x}}_{{P}} &= {R.tex(d, 2 * L * θd * sp.cos(θ) / 3)}",
                r"\omega &= \dot{\theta}, \qquad \alpha = \ddot{\theta}"]
    for line in expected:
        assert any(row.startswith(line) for row in rows), (line, rows)
    # the a_G the balance ΣF_x = m a_Gx uses is the one derived here
    bal = next(b for b in d.fbd.balances if b.body == "rod" and b.axis == "x")
    assert sp.expand(bal.effective - rod.mass * a_Gx) == 0
    page = _page(capsys, monkeypatch, lambda: R.fbd_section(d))
    for lang, heading, body in (("es", "### Cinemática", "**Barra**: centro de masa $G$ y punto $P$."),
                                ("en", "### Kinematics", "**Rod**: mass centre $G$ and point $P$.")):
        text = page[lang]
        assert heading in text and body in text, text[:2000]
        assert text.index(heading) < text.index(expected[2]) < text.index(r"\sum F_x = m\,a_{Gx}:")
    # block 2 moves with x₂ alone
    assert R.kinematics_rows(d, m.body("b2"))[2].startswith(r"a_{Gx} = \ddot{x}_G &= \ddot{x}_{2}")


def test_example_7_3s_second_bar_moves_with_the_cart_and_both_angles():
    """Bar BC hangs from B at the end of bar AB on the cart: x_G = x + L sin θ₁ + ½L sin θ₂, and
    B, where the pin's force acts, at x + L sin θ₁; the cart's points listed, no fixed point."""
    import sympy as sp

    d = _derive("example_7_3")
    m = d.model
    x, θ1, θ2 = m.q
    L = next(p.symbol for p in m.parameters if p.name == "L")
    rows = R.kinematics_rows(d, m.body("bar2"))
    assert rows[0] == rf"x_{{G_{{2}}}} &= {R.tex(d, x + L * sp.sin(θ1) + L * sp.sin(θ2) / 2)}", rows  # its own centre, G₂ as the sketch names it
    assert rf"x_{{B}} &= {R.tex(d, x + L * sp.sin(θ1))}, \qquad y_{{B}} = {R.tex(d, -L * sp.cos(θ1))}" in rows
    assert R.force_points(d, m.body("bar1")) == ["A", "B"]
    assert "W" not in R.force_points(d, m.body("cart"))  # the wall's end of the spring is fixed


def test_sistema_2s_moment_is_force_times_arm():
    """ΣM_O on the rod: the spring's force as its table writes it times its arm ⅔L cos θ, the
    weight times ½L sin θ; not k(⅔L x₁ cos θ − 4/9 L² cos θ sin θ)."""
    d = _derive("sistema_2")
    bal = next(b for b in d.fbd.balances if b.axis == "M")
    pieces = R.balance_pieces(d, bal)
    assert pieces == [r"k\left(x_1 - \frac{2}{3} L \sin {\theta}\right) \cdot \frac{2}{3} L \cos {\theta}",
                      r"- m g \cdot \frac{1}{2} L \sin {\theta}"], pieces
    spring = next(f for f, _ in bal.terms if f.kind == "spring")
    assert R.term(d, spring, spring.magnitude)[1] in pieces[0]  # the force as in its table


def test_each_moment_is_its_force_times_the_arm_the_engine_gives():
    """For every moment balance of the shipped systems and the fixtures, force × arm adds up to
    the balance's contribution (the arm is the engine's, not the page's), and the car of 7.2
    shows its spring at C times c cos θ."""
    from mdof.zero import is_zero

    fixtures = SYSTEMS.parent.parent / "tests" / "fixtures" / "systems"
    bodies_that_turn = [SYSTEMS / f"{n}.yaml" for n in ("sistema_2", "example_7_2", "example_7_3")] + [
        fixtures / f"{n}.yaml" for n in ("bar_held_by_a_spring", "gear_pair", "pinned_bar_torsional_spring",
                                         "pulley_cable", "rolling_disk", "two_disks_on_a_shaft")]
    for path in bodies_that_turn:
        d = derived(path)
        for bal in d.fbd.balances:
            for f, c in bal.terms:
                arm = bal.arm(f)
                if bal.axis != "M" or f.direction is None:
                    assert arm is None
                else:
                    assert is_zero(f.magnitude * arm - c), (path.name, f.source)
    d = _derive("example_7_2")
    bal = next(b for b in d.fbd.balances if b.axis == "M")
    assert r"+ k_3\left(x_2 - x_1 - c \sin {\theta}\right) \cdot c \cos {\theta}" in R.balance_pieces(d, bal)


def test_example_7_3s_moments_about_G_are_said_to_be_combinations_of_lagranges(capsys, monkeypatch):
    """7.3's free-body equation of θ₁ (moments about the moving G of bar AB) reads −(3/2) m g L θ₁:
    the pages say it is no stiffness and show the row as R(0)'s combination of Lagrange's linear
    equations (the engine's relation), in both languages; a row of the matrix form with the
    opposite sign to its equation is said so. sistema_2 (R = I) says none of it."""
    from mdof.report import numbering
    from mdof.report.numbering import ref

    d = _derive("example_7_3")
    R0 = d.agreement.relation_at_rest
    page = _page(capsys, monkeypatch, lambda: (R.fbd_section(d), R.lagrange_section(d), R.agreement_section(d)))
    theta1 = d.model.coordinates[1].latex
    # the row of θ₁ turned as the free-body page writes it (its first term positive)
    sign = -1 if R.turned(d, R.linear_rows(d.linear_fbd)[1]) else 1
    combination = " ".join(R.signed([(c.could_extract_minus_sign(), (f"{R.tex(d, -c if c.could_extract_minus_sign() else c)} \\cdot " if abs(c) != 1 else "") + ref(f"lag-lin-{j + 1}"))
                                     for j, c in enumerate(sign * R0[1, :]) if c != 0]))
    assert combination.startswith(r"L \cdot @eq:lag-lin-1") and combination.endswith(ref("lag-lin-2")), combination
    for lang, said, stiffness, turned in (
            ("es", f"no es la ecuación de Lagrange de ${theta1}$", "no es una rigidez", "cambiada de signo"),
            ("en", f"is not Lagrange's equation of ${theta1}$", "is no stiffness", "with its sign changed")):
        text = page[lang]
        assert said in text and stiffness in text and turned in text, text[-4000:]
        assert f"&= {combination}" in text, text[-4000:]
        assert r"- \frac{3}{2} m g L" in text.split(stiffness)[0][-200:]
        numbering.resolve(text.replace("@fig:dcl", "1"), lang)  # every reference on the page it names
    d2 = _derive("sistema_2")
    page = _page(capsys, monkeypatch, lambda: (R.fbd_section(d2), R.lagrange_section(d2), R.agreement_section(d2)))
    assert "no es una rigidez" not in page["es"] and "cambiada de signo" not in page["es"]


def test_example_7_2s_transcribed_matrix_prints_minus_k3_c(capsys, monkeypatch):
    """The chapter's K of 7.2 (d), transcribed as written (-k3*c), prints − k₃ c on the page, not
    c(−k₃); the comparison still finds it equal to the derived K."""
    d = _derive("example_7_2")
    chapter = ("Matrix([[k1 + k2 + k3, k1*a - k2*b + k3*c, -k3], [k1*a - k2*b + k3*c, k1*a**2 + k2*b**2 + k3*c**2,"
               " -k3*c], [-k3, -k3*c, k3]])")
    page = _page(capsys, monkeypatch, lambda: R.printed_section(d, [dict(label="7.2 (d) K", printed=chapter,
                                                                        derived=d.linear_fbd.K)]))
    for text in page.values():
        assert r"c \left(- k_3\right)" not in text
        assert r"& - k_3 c\\" in text, text


def test_example_7_3s_free_body_page_has_one_figure_per_body_under_its_heading(capsys, monkeypatch):
    """A cart and two bars, each bar with its effective forces: one free-body figure per body
    (dcl-1, dcl-2, dcl-3, named by the body's place in the model), each right under its body's
    heading and cited by the sentence before that body's force table, in both languages; each
    figure draws its body alone. Sistema 2 (one rod and two blocks) keeps its one figure."""
    from mdof.report import literate

    d = _derive("example_7_3")
    drawn = {}

    def figure(name, draw, caption):
        drawn[name] = (draw, caption)
        print(f"<!-- es+en -->\nFIGURE:{name}\n")

    monkeypatch.setenv(literate.ENV_STEM, "student_pages")
    monkeypatch.setattr(R, "figure", figure)
    R.fbd_section(d)
    out = capsys.readouterr().out
    page = {lang: "".join(part.split("-->", 1)[1] for part in out.split("<!-- ")[1:]
                          if part.startswith((lang, "es+en"))) for lang in ("es", "en")}
    bodies = d.model.bodies
    assert list(drawn) == [f"dcl-{k + 1}" for k in range(len(bodies))] == [f"dcl-{k + 1}" for k in range(3)]
    for lang, text in page.items():
        headings = [text.index(f"### {R.upper_first(R.name(d, b.name, lang))}\n") for b in bodies]
        assert headings == sorted(headings), lang
        ends = headings[1:] + [text.index("\n### ", headings[-1] + 1)]  # the reactions' heading
        for k, (start, end) in enumerate(zip(headings, ends)):
            section = text[start:end]
            name = f"dcl-{k + 1}"
            # the heading, then the figure, then the sentence citing it and the body's table
            assert section.split("\n\n")[1].strip() == f"FIGURE:{name}", (lang, section[:300])
            assert section.index(f"FIGURE:{name}") < section.index(f"@fig:{name}") < section.index("| :--"), lang
            assert text.count(f"@fig:{name}") == 1 and "@fig:dcl)" not in text and "@fig:dcl " not in text
            caption = drawn[name][1][lang]
            assert R.name(d, bodies[k].name, lang).lower() in caption.lower(), caption
    cart = drawn["dcl-1"][0]("es")
    assert len(cart.axes) == 1 and cart.axes[0].get_title() == R.name(d, "cart", "es")
    d2 = _derive("sistema_2")
    drawn.clear()
    R.fbd_section(d2)
    assert list(drawn) == ["dcl"] and capsys.readouterr().out.count("@fig:dcl") == 2 * len(d2.model.bodies)


def test_example_7_3s_balances_name_each_bars_own_centre():
    """Bar AB's balances read a_{G₁} and ΣM_{G₁} = I_{G₁} α, bar BC's G₂, as the sketch names the
    bars' centres, and so do their kinematics and the free-body diagrams; the cart, a particle,
    keeps a_G; sistema 2 (one rigid rod) keeps G."""
    from mdof import draw

    d = _derive("example_7_3")
    heads = {(b.body, b.axis): R.balance_head(d, b) for b in d.fbd.balances}
    assert heads[("bar1", "x")] == r"\sum F_x = m\,a_{G_{1}x}:" and heads[("bar2", "y")] == r"\sum F_y = m\,a_{G_{2}y}:"
    assert heads[("bar1", "M")] == r"\sum M_{G_{1}} = I_{G_{1}}\,\alpha:"
    assert heads[("bar2", "M")] == r"\sum M_{G_{2}} = I_{G_{2}}\,\alpha:"
    assert heads[("cart", "x")] == r"\sum F_x = m\,a_{Gx}:"
    sketch = draw.plot_schematic(d.model, lang="es").figure
    named = sorted(t.get_text() for t in sketch.axes[0].texts if t.get_text().startswith("$G"))
    assert named == ["$G_{1}$", "$G_{2}$"]
    for body, G in (("bar1", "G_{1}"), ("bar2", "G_{2}")):
        rows = R.kinematics_rows(d, d.model.body(body))
        assert rows[0].startswith(f"x_{{{G}}} &=") and any(r.startswith(rf"a_{{{G}x}} = \ddot{{x}}_{{{G}}}") for r in rows)
    fig = draw.plot_free_bodies(d.fbd, lang="es", bodies=["bar1"])
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts.count("$G_{1}$") == 2 and "$G$" not in texts  # on the body and on its effective copy
    d2 = _derive("sistema_2")
    assert any(R.balance_head(d2, b).endswith(r"a_{Gx}:") for b in d2.fbd.balances)
    assert R.kinematics_rows(d2, d2.model.body("rod"))[0].startswith("x_G &=")
