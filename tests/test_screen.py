"""The screen form of formulas broken by hand for paper (mdof.report.screen): on the site's pages
the rows are joined for MathJax 4 to break at the column; the print page keeps them."""
from __future__ import annotations

from mdof.report.lines import broken
from mdof.report.screen import screen_form, screen_page, write_screen_forms

#: The first balance of example 7.3's rod (ΣM_G), as the narration writes its pieces.
ROD_MOMENTS = [r"- \frac{1}{2} A_x L \cos {\theta_1}", r"- \frac{1}{2} A_y L \sin {\theta_1}",
               r"- \frac{1}{2} B_x L \cos {\theta_1}", r"- \frac{1}{2} B_y L \sin {\theta_1}"]


def _squash(tex: str) -> str:
    return " ".join(tex.split())


def test_a_balance_broken_for_paper_is_one_line_on_screen_under_its_head():
    head = r"\sum M_G = I_G\,\alpha:\quad"
    rhs = r"\frac{1}{12} m L^{2} \ddot{\theta}_{1}"
    paper = broken(ROD_MOMENTS, rhs=rhs, head=head, budget=12)
    assert paper.startswith(r"\begin{aligned}") and paper.count(r"\\") >= 2  # broken by hand
    whole = broken(ROD_MOMENTS, rhs=rhs, budget=1e9)  # the same formula on one line
    assert _squash(screen_form(paper + r" \tag{5}")) == _squash(rf"{head} \\ {whole} \tag{{5}}")


def test_an_equation_with_a_left_side_keeps_its_terms_in_order():
    pieces = [f"+ k_{i} x_{i}" if i else "k_0 x_0" for i in range(12)]
    paper = broken(pieces, lhs="F", budget=10)
    assert paper.count(r"&\quad") >= 2
    assert _squash(screen_form(paper)) == _squash(broken(pieces, lhs="F", budget=1e9))


def test_matrices_keep_their_rows_and_columns():
    """Sistema 1's matrix equation broken before its stiffness term: the matrices' own ``\\\\``
    and ``&`` stay; only the rows of the block are joined."""
    mass = r"\left[\begin{matrix}m_1 & 0\\0 & m_2\end{matrix}\right] \ddot{q}"
    stiffness = r"\left[\begin{matrix}k_1 + k_2 & - k_2\\- k_2 & k_2\end{matrix}\right] q"
    paper = rf"\begin{{aligned}} & {mass} \\ &\quad + {stiffness} \\ &= 0 \end{{aligned}} \tag{{@@eq:fbd-matrix}}"
    assert _squash(screen_form(paper)) == _squash(rf"{mass} + {stiffness} = 0 \tag{{@@eq:fbd-matrix}}")


def test_a_list_of_reactions_stays_one_equation_a_line():
    paper = r"\begin{aligned} A_x &= m \ddot{x} \\ &\quad + k x \\ A_y &= m g \end{aligned}"
    assert _squash(screen_form(paper)) == _squash(r"A_x = m \ddot{x} + k x \\ A_y = m g")


def test_other_formulas_are_left_as_they_are():
    for tex in [r" T = \frac{1}{2} m \dot{x}^{2} \tag{1} ", r"\begin{matrix} a & b \end{matrix}",
                r"\begin{aligned} a &= b \end{aligned} + c"]:
        assert screen_form(tex) == tex


def test_the_print_pages_keep_the_rows_broken_by_hand(tmp_path):
    paper = r"$$ \begin{aligned} & a \\ &\quad + b \end{aligned} $$"
    (tmp_path / "lagrange").mkdir()
    (tmp_path / "lagrange" / "sistema_2.es.md").write_text(f"Texto\n\n{paper}\n", encoding="utf-8")
    (tmp_path / "print.es.md").write_text(f"{paper}\n", encoding="utf-8")
    write_screen_forms(tmp_path, skip={"print.es.md"})
    assert (tmp_path / "print.es.md").read_text(encoding="utf-8") == f"{paper}\n"
    page = (tmp_path / "lagrange" / "sistema_2.es.md").read_text(encoding="utf-8")
    assert page == "Texto\n\n" + screen_page(paper) + "\n" and r"\begin{aligned}" not in page
    assert _squash(page) == _squash("Texto $$ a + b $$")


def test_a_balance_on_a_page_is_its_head_then_its_equation_each_a_display_formula():
    """Sistema 2's bar: the head ΣM_O and the balance, which MathJax 4 then breaks at the column
    (it breaks no line of a body set in several with ``\\\\``); in a paragraph, one body."""
    paper = (r"$$ \begin{aligned} & \sum M_O = I_O\,\alpha:\quad \\ & - k L x_1 \\ &\quad + m g L \theta"
             r" \\ &= \frac{1}{3} m L^{2} \ddot{\theta} \end{aligned} \tag{@@eq:bal-1} $$")
    page = screen_page(f"Sobre la barra:\n\n{paper}\n\nY luego $$ x $$ {paper} fin.\n")
    text, head, balance, paragraph = page.split("\n\n")
    assert text == "Sobre la barra:"
    assert _squash(head) == _squash(r"$$ \sum M_O = I_O\,\alpha:\quad $$")
    assert _squash(balance) == _squash(
        r"$$ - k L x_1 + m g L \theta = \frac{1}{3} m L^{2} \ddot{\theta} \tag{@@eq:bal-1} $$")
    assert paragraph.startswith("Y luego $$ x $$ $$ ") and paragraph.count(r"\\") == 1  # one body
    assert page.count(r"\tag{@@eq:bal-1}") == 2 and r"\begin{aligned}" not in page


def test_a_page_staged_again_gets_the_screen_form_of_its_new_text(tmp_path):
    """The live preview stages every page at each build; the screen forms kept from one build
    (screen._screen_page_once) are those of the texts, never of the page's name."""
    page = tmp_path / "lagrange" / "sistema_2.es.md"
    page.parent.mkdir()
    texts = [r"$$ \begin{aligned} & a \\ &\quad + b \end{aligned} $$", r"$$ \begin{aligned} & c \\ &\quad - d \end{aligned} $$"]
    for text in [*texts, texts[0]]:
        page.write_text(f"{text}\n", encoding="utf-8")
        write_screen_forms(tmp_path, skip=set())
        assert page.read_text(encoding="utf-8") == screen_page(f"{text}\n")
    assert _squash(page.read_text(encoding="utf-8")) == _squash("$$ a + b $$")
