"""The helpers the literate sources (``derivations/*.py``) call to put content on the report,
and the contract between those sources and the builder (:mod:`mdof.report.sources` imports it).

A literate source is a Jupytext "percent" script. Its Markdown cells are prose; its code cells
run once per build in a Jupyter kernel, and what they *display* through the functions below
becomes part of the page (plain ``print`` output is not shown). The report is bilingual, so every
piece of content is either for both languages or for one of them:

* :func:`md` -- one Markdown text for both languages (formulas, tables, anything language-free);
* :func:`say` -- one Markdown text per language (``say(es=..., en=...)``: exactly the languages
  of :data:`mdof.i18n.LANGUAGES`, each one required);
* :func:`figure` -- a matplotlib figure drawn once per language, saved as SVG, shown with its caption.

Pure formatting helpers return strings that you pass to :func:`md` or :func:`say`:
:func:`latex`, :func:`im` (inline math), :func:`eq` (display math) and :func:`table`.

Example (inside a code cell of a literate source)::

    from mdof.report.literate import eq, figure, md, say
    say(es="La ecuación de movimiento es:", en="The equation of motion is:")
    md(eq(M * qdd + K * q, 0))

How the builder (:mod:`mdof.report`, run by ``tools/build_report.py``) and these helpers talk
to each other:

* each output is a ``display_data`` with MIME type ``text/markdown``; the output metadata
  ``{"lang": "es"}`` or ``{"lang": "en"}`` restricts it to one language (no ``lang`` = all);
* the builder passes the source's stem and the folder for figures through the environment
  variables ``MDOF_SOURCE_STEM`` and ``MDOF_FIGURES_DIR``; :func:`figure` writes
  ``<MDOF_FIGURES_DIR>/<stem>/<name>.<lang>.svg`` and links it as ``@figures/<stem>/<name>.<lang>.svg``,
  a placeholder the builder rewrites into the right relative path for the page.

Run outside a kernel (``python derivations/x.py``) the helpers print the Markdown to stdout, each
block preceded by an HTML comment naming its language, and save figures under ``./figures``
unless ``MDOF_FIGURES_DIR`` says otherwise; handy for a quick look, not used by the build.

This module is glue only: it imports matplotlib and sympy lazily, when a helper needs them.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import textwrap
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from mdof.i18n import LANGUAGES

__all__ = ["md", "say", "figure", "latex", "im", "eq", "table", "StudentPrinter", "width", "aligned"]

#: Environment variable holding the folder where figures are saved (set by the builder).
ENV_FIGURES = "MDOF_FIGURES_DIR"
#: Environment variable holding the stem of the literate source being run (set by the builder).
ENV_STEM = "MDOF_SOURCE_STEM"
#: Environment variable holding the folder of saved SVGs kept between builds (set by the
#: builder; :func:`mdof.draw.save_svg` copies a figure saved before instead of rendering it).
ENV_SVG_STORE = "MDOF_SVG_STORE"
#: Prefix of figure links in the emitted Markdown; the builder rewrites it per page depth.
FIGURE_PREFIX = "@figures/"


_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")
_saved: set[tuple[str, str]] = set()


# --------------------------------------------------------------------------- output


def _clean(text: str) -> str:
    """Dedent ``text`` (so triple-quoted strings may be indented) and strip blank edges."""
    if not isinstance(text, str):
        raise TypeError(f"expected Markdown text (str), got {type(text).__name__}")
    return textwrap.dedent(text).strip("\n")


def _in_kernel() -> bool:
    shell = sys.modules.get("IPython")
    if shell is None:
        return False
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython half-imported
        return False
    ip = get_ipython()
    return ip is not None and hasattr(ip, "kernel")


def _emit(text: str, lang: str | None) -> None:
    """Display one Markdown block, for ``lang`` only or (``None``) for every language."""
    if lang is not None and lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r}; expected one of {', '.join(LANGUAGES)}")
    if not os.environ.get(ENV_STEM):  # run by hand: numbers now (the builder numbers each page)
        text = _running()(text, lang)
    if _in_kernel():
        from IPython.display import display

        display({"text/markdown": text}, raw=True, metadata={"lang": lang} if lang else {})
    else:
        print(f"<!-- {lang or '+'.join(LANGUAGES)} -->\n{text}\n")


_RUNNING = None


def _running():
    global _RUNNING
    if _RUNNING is None:
        from mdof.report.numbering import Running

        _RUNNING = Running()
    return _RUNNING


def md(text: str) -> None:
    """Show the Markdown ``text`` on the page, in both languages.

    Use it for language-free content: equations, matrices, tables of numbers. The text is
    dedented first, so an indented triple-quoted string is fine.
    """
    _emit(_clean(text), None)


def say(**texts: str) -> None:
    """Show one Markdown text per language: ``say(es=..., en=...)``, ``es`` on the Spanish page,
    ``en`` on the English one. The keywords must be exactly :data:`mdof.i18n.LANGUAGES`."""
    missing = [lang for lang in LANGUAGES if lang not in texts]
    unknown = [lang for lang in texts if lang not in LANGUAGES]
    if missing or unknown:
        problems = ([f"missing {', '.join(missing)}"] if missing else []) + (
            [f"unknown {', '.join(unknown)}"] if unknown else [])
        raise TypeError(f"say() takes one text per language ({', '.join(LANGUAGES)}): {'; '.join(problems)}")
    for lang in LANGUAGES:
        _emit(_clean(texts[lang]), lang)


# --------------------------------------------------------------------------- figures


def _stem() -> str:
    stem = os.environ.get(ENV_STEM)
    if not stem:
        main = sys.modules.get("__main__")
        stem = Path(getattr(main, "__file__", "untitled")).stem
    return stem


def _figures_dir() -> Path:
    return Path(os.environ.get(ENV_FIGURES) or "figures")


def _alt(caption: str) -> str:
    """A plain-text alternative for an image from its (Markdown) caption."""
    text = re.sub(r"\$([^$]*)\$", r"\1", caption)
    text = re.sub(r"[\\*_`\[\]{}]", "", text)
    return " ".join(text.split()).replace('"', "'")


def figure(
    name: str,
    draw: Callable[[str], Any],
    caption: Mapping[str, str] | str,
    *,
    width: str | None = None,
) -> None:
    """Draw, save and show a figure in each language.

    ``draw(lang)`` must return a :class:`matplotlib.figure.Figure` whose words (labels, titles,
    legends) are in the language ``lang`` (one of :data:`mdof.i18n.LANGUAGES`). Each one is saved as
    ``figures/<stem>/<name>.<lang>.svg`` (``stem`` = the source file's stem) reproducibly: fixed
    ``svg.hashsalt`` and ``svg.id``, no date in the metadata, text as paths (no fonts needed
    by the reader). The figure is closed afterwards.

    ``caption`` is one text per language, ``{"es": ..., "en": ...}`` (Markdown, inline math allowed) or one string for
    both languages. ``width`` is an optional CSS width for the image, e.g. ``"60%"``.

    On each language's page, the image appears with its caption under it.
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"figure name {name!r}: use letters, digits, '_' and '-' only")
    if isinstance(caption, str):
        captions = {lang: caption for lang in LANGUAGES}
    else:
        missing = [lang for lang in LANGUAGES if not caption.get(lang)]
        if missing:
            raise ValueError(f"figure {name!r}: caption missing for {', '.join(missing)}")
        captions = {lang: caption[lang] for lang in LANGUAGES}
    stem = _stem()
    if os.environ.get(ENV_STEM) and (stem, name) in _saved:  # within a build, names are unique
        raise ValueError(f"figure {name!r} is drawn twice in {stem}; give each figure its own name")
    _saved.add((stem, name))

    from matplotlib.figure import Figure

    from mdof.draw import one_layout, paused_collector, save_svg
    from mdof.draw.layout import narrow_page

    folder = _figures_dir() / stem
    folder.mkdir(parents=True, exist_ok=True)
    # Within a build, figures whose state was saved before are copied (mdof.draw.svg); the key
    # also holds the digest of the engine and the requirements the builder passes.
    from mdof.report.cache import ENV_DERIVED_KEY, Store

    kept, context = os.environ.get(ENV_SVG_STORE), os.environ.get(ENV_DERIVED_KEY, "")
    store = Store(Path(kept), ".svg") if kept else None
    if kept:  # a build: every renderer of this kernel shares the parsed labels (same bytes)
        from mdof.draw.svg import share_mathtext

        share_mathtext()
    layouts: dict = {}  # what the first language measured, for the others (mdof.draw.one_layout)
    narrow_layouts: dict = {}
    for lang in LANGUAGES:
        def save(variant: str, layouts: dict) -> Path:
            # No full garbage collections of the kernel's heap while drawing (mdof.draw.paused_collector).
            with paused_collector():
                with one_layout(layouts), (narrow_page() if variant else contextlib.nullcontext()):
                    fig = draw(lang)
                if not isinstance(fig, Figure):
                    raise TypeError(
                        f"figure {name!r}: draw({lang!r}) returned {type(fig).__name__}, "
                        "expected a matplotlib Figure"
                    )
                # One reproducible way to save: fixed hash salt and ids, no date (mdof.draw.save_svg).
                return save_svg(fig, folder / f"{name}{variant}.{lang}.svg", svg_id=f"{stem}-{name}-{lang}{variant.replace('.', '-')}",
                                store=store, context=context)

        wide = save("", layouts)
        images = _images(name, stem, lang, _alt(captions[lang]), width, wide, lambda: save(".narrow", narrow_layouts))
        _emit(
            f'<figure markdown="span">\n'
            f'{images}\n'
            # The figure's number comes from the builder, page by page (mdof.report.numbering).
            f'<figcaption markdown="span">@@fig:{name} {_clean(captions[lang])}</figcaption>\n'
            f"</figure>",
            lang,
        )
    if kept:  # the labels parsed so far, for the live preview's next kernels
        from mdof.draw.svg import recorded_mathtext
        from mdof.report.cache import write_whole

        write_whole(mathtext_record(kept, stem), recorded_mathtext().encode())


def _images(name: str, stem: str, lang: str, alt: str, width: str | None, wide: Path, narrow: Callable[[], Path]) -> str:
    """The figure's image, and for one wider than a phone's page its narrow arrangement beside it
    (``narrow()`` draws it within :func:`mdof.draw.layout.narrow_page`, saved as
    ``<name>.narrow.<lang>.svg``): the site's stylesheet shows the narrow one on a narrow screen
    and the wide one elsewhere and on paper (classes ``figure-wide``, ``figure-narrow``)."""
    from mdof.draw.layout import NARROW
    from mdof.draw.svg import width_of

    size = f'width="{width}" ' if width else ""
    src = f"{FIGURE_PREFIX}{stem}/{name}.{lang}.svg"
    if width_of(wide) <= NARROW + 0.2:  # it fits a phone as it is
        return f"![{alt}]({src})" + (f"{{ {size.strip()} }}" if width else "")
    narrow()
    return (f"![{alt}]({src}){{ {size}.figure-wide }}\n"
            f"![{alt}]({FIGURE_PREFIX}{stem}/{name}.narrow.{lang}.svg){{ {size}.figure-narrow }}")


def mathtext_record(store: str | Path, stem: str) -> Path:
    """Where a source's run records the mathtext its figures parsed (in the store of saved SVGs;
    :func:`mdof.draw.svg.recorded_mathtext`); the live preview's waiting kernels parse it ahead."""
    return Path(store) / "mathtext" / f"{stem}.json"


# --------------------------------------------------------------------------- formatting


def _student_printer_class():
    """:class:`StudentPrinter`, built on first use (SymPy is imported lazily)."""
    global _PRINTER
    if _PRINTER is not None:
        return _PRINTER
    import sympy as sp
    from sympy.printing.latex import LatexPrinter

    from mdof.writing import factor_key, ordered_terms

    class _Student(LatexPrinter):
        """SymPy's LaTeX printer with the terms and factors in the order a person writes them.

        * A sum lists its terms by the first coordinate each one holds, in the order of the
          setting ``coordinates`` (give accelerations, then rates, then coordinates, then
          inputs: inertia, damping, stiffness, then the rest); terms with none come last. A short
          sum that would start with a minus starts with its first positive term (``x_2 - x_1``).
        * A product puts the number first, then the parameters in the order of ``parameters``
          (masses, damping, stiffness, gravity, lengths: ``m g L``), then coordinates, then
          functions (``\\frac{3}{2} m g L \\sin\\theta``); unknown symbols (reactions) go before
          the parameters.
        """

        _default_settings = {**LatexPrinter._default_settings, "coordinates": (), "parameters": ()}

        def __init__(self, settings=None):
            super().__init__(settings)
            self._coord = {s: i for i, s in enumerate(self._settings["coordinates"])}
            self._param = {s: i for i, s in enumerate(self._settings["parameters"])}

        # -- sums (the order the figures use too: mdof.writing)
        def _as_ordered_terms(self, expr, order=None):
            if not self._coord and not self._param:
                return super()._as_ordered_terms(expr, order=order)
            return ordered_terms(list(expr.args) if expr.is_Add else [expr], self._coord)

        def _print_Function(self, expr, exp=None):
            # sin θ may drop its brackets (fold_func_brackets); an input F(t) never does.
            from sympy.core.function import AppliedUndef

            if isinstance(expr, AppliedUndef) and self._settings.get("fold_func_brackets"):
                self._settings["fold_func_brackets"] = False
                try:
                    return super()._print_Function(expr, exp)
                finally:
                    self._settings["fold_func_brackets"] = True
            return super()._print_Function(expr, exp)

        def _print_Symbol(self, expr, style="plain"):
            text = super()._print_Symbol(expr, style=style)
            # The engine names a rate \\dot{x_1}; written \\dot{x}_{1}, its square sits right.
            return re.sub(r"^\\(d?dot)\{(\\?[A-Za-z]+)_(\{?[0-9A-Za-z]+\}?)\}$", r"\\\1{\2}_{\3}", text)

        # -- products
        def _factor_key(self, f):
            return factor_key(f, self._param, self._coord)

        def _product(self, factors):
            out = []
            for i, f in enumerate(factors):
                text = self._print(f)
                if f.is_Add or (i and f.is_Rational and f.is_negative):
                    text = rf"\left({text}\right)"
                out.append(text)
            return " ".join(out)

        def _print_Mul(self, expr):
            if not self._coord and not self._param:
                return super()._print_Mul(expr)
            coeff, rest = expr.as_coeff_Mul()
            if coeff.is_negative:
                return "- " + self._print(-expr)
            if not coeff.is_Rational:
                return super()._print_Mul(expr)
            num, den = [], []
            for f in sp.Mul.make_args(rest):
                if f.is_Pow and f.exp.is_Rational and f.exp.is_negative:
                    den.append(f.base ** -f.exp)
                else:
                    num.append(f)
            if any(not (f.is_Symbol or f.is_Pow or f.is_Function or f.is_Add) for f in num + den):
                return super()._print_Mul(expr)
            num.sort(key=self._factor_key)
            den.sort(key=self._factor_key)
            p, q = coeff.p, coeff.q
            if den:
                top = " ".join(x for x in ((str(p) if p != 1 or not num else ""),
                                           self._print(num[0]) if len(num) == 1 and p == 1 else self._product(num)) if x)
                bottom = " ".join(x for x in ((str(q) if q != 1 else ""), self._product(den)) if x)
                return rf"\frac{{{top}}}{{{bottom}}}"
            if p == 1 and q != 1 and len(num) == 1 and num[0].is_Symbol:
                return rf"\frac{{{self._print(num[0])}}}{{{q}}}"  # L/2, as written
            lead = "" if coeff == 1 else (str(p) if q == 1 else rf"\frac{{{p}}}{{{q}}}")
            body = self._product(num)
            return f"{lead} {body}".strip() if body else (lead or "1")

    _PRINTER = _Student
    return _PRINTER


_PRINTER = None


def StudentPrinter(**settings):  # noqa: N802 - a class, built lazily
    """SymPy's LaTeX printer ordering terms and factors as a person writes them (see the class doc)."""
    return _student_printer_class()(settings)


def latex(expr: Any, **options: Any) -> str:
    """LaTeX of a SymPy expression (or anything ``sympy.latex`` accepts); a ``str`` is returned unchanged.

    ``options`` go to :func:`sympy.latex` (e.g. ``mat_delim="["``); with ``coordinates`` or
    ``parameters`` (sequences of symbols) the terms and factors are ordered as a student writes
    them (:func:`StudentPrinter`).
    """
    if isinstance(expr, str):
        return expr
    import sympy

    if options.get("coordinates") or options.get("parameters"):
        return StudentPrinter(**options).doprint(expr)
    options.pop("coordinates", None)
    options.pop("parameters", None)
    return sympy.latex(expr, **options)


# Rough widths of typeset TeX, in em, to break long formulas before they reach the margin.
_GLYPH = {r"\sin": 1.35, r"\cos": 1.6, r"\tan": 1.5, r"\quad": 1.0, r"\qquad": 2.0, r"\,": 0.17,
          r"\;": 0.28, r"\sum": 1.1, r"\partial": 0.6, r"\omega": 0.65, r"\alpha": 0.65, r"\theta": 0.5}


def width(tex: str) -> float:
    """An estimate of the typeset width of ``tex`` in em (MathJax's TeX fonts), generous on purpose."""
    tex = re.sub(r"\\(left|right|big|Big|displaystyle|mathbf|mathrm|text|mathcal|operatorname)\b", "", tex)
    return _width(tex)


def _group(tex: str, i: int) -> tuple[str, int]:
    """The braced group starting at ``tex[i] == '{'`` (without braces) and the index after it."""
    depth, j = 0, i
    while j < len(tex):
        if tex[j] == "{":
            depth += 1
        elif tex[j] == "}":
            depth -= 1
            if depth == 0:
                return tex[i + 1:j], j + 1
        j += 1
    return tex[i + 1:], len(tex)


def _width(tex: str) -> float:
    total, i = 0.0, 0
    while i < len(tex):
        ch = tex[i]
        if tex.startswith(r"\frac", i) or tex.startswith(r"\tfrac", i) or tex.startswith(r"\dfrac", i):
            i = tex.index("{", i)
            a, i = _group(tex, i)
            b, i = _group(tex, i) if i < len(tex) and tex[i] == "{" else ("", i)
            total += max(_width(a), _width(b)) + 0.3
        elif tex.startswith(r"\begin{matrix}", i) or tex.startswith(r"\begin{bmatrix}", i):
            kind = tex[i + 7:tex.index("}", i)]
            end = tex.find(rf"\end{{{kind}}}", i)
            inner = tex[tex.index("}", i) + 1:end if end >= 0 else len(tex)]
            rows = [row.split("&") for row in re.split(r"\\\\", inner)]
            cols = max(len(r) for r in rows)
            widths = [max(_width(r[c]) if c < len(r) else 0 for r in rows) for c in range(cols)]
            total += sum(widths) + 1.0 * (cols - 1) + 0.8
            i = end + len(rf"\end{{{kind}}}") if end >= 0 else len(tex)
        elif ch == "\\":
            m = re.match(r"\\([A-Za-z]+|.)", tex[i:])
            word = m.group(0)
            i += len(word)
            if word in (r"\dot", r"\ddot", r"\hat", r"\bar", r"\tilde", r"\vec"):
                continue  # the accent sits on the next group
            total += _GLYPH.get(word, 0.6 if len(word) > 2 else 0.3)
        elif ch in "^_":
            i += 1
            if i < len(tex) and tex[i] == "{":
                g, i = _group(tex, i)
            else:
                g, i = tex[i:i + 1], i + 1
            total += 0.72 * _width(g)
        elif ch in "{}":
            i += 1
        elif ch in "+-=<>":
            total += 1.45
            i += 1
        elif ch in "()[]|":
            total += 0.4
            i += 1
        elif ch in " &~":
            i += 1
        else:
            total += 0.55
            i += 1
    return total


def aligned(rows: Sequence[str]) -> str:
    """Rows of an ``aligned`` block, each already holding its ``&``; one row is returned as is."""
    if len(rows) == 1:
        return rows[0].replace("&", "")
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


def im(expr: Any, **options: Any) -> str:
    """Inline math: ``$<latex of expr>$``."""
    return f"${latex(expr, **options)}$"


def eq(lhs: Any, rhs: Any = None, *, sep: str = "=", **options: Any) -> str:
    """Display math for ``lhs`` or for the equation ``lhs <sep> rhs``, as a ``$$ ... $$`` block.

    Each side may be a SymPy object or a LaTeX string; ``options`` go to :func:`sympy.latex`.
    """
    body = latex(lhs, **options)
    if rhs is not None:
        body = f"{body} {sep} {latex(rhs, **options)}"
    return f"$$\n{body}\n$$"


def table(
    rows: Iterable[Sequence[Any]],
    header: Sequence[Any],
    *,
    align: str | Sequence[str] | None = None,
) -> str:
    """A Markdown table. ``header`` and each row are sequences of cells (converted with ``str``).

    ``align`` gives one of ``"l"``, ``"c"``, ``"r"`` per column (a string such as ``"lrr"`` or a
    sequence); default: left. A ``|`` in a cell is escaped (``\\|``) in text and becomes
    ``\\vert`` inside ``$...$`` math, so it does not split the row. Returns the table as a string.
    """
    header = [str(cell) for cell in header]
    body = [[str(cell) for cell in row] for row in rows]
    for number, row in enumerate(body, 1):
        if len(row) != len(header):
            raise ValueError(f"table row {number} has {len(row)} cells, the header has {len(header)}")
    align = list(align or "l" * len(header))
    if len(align) != len(header) or any(a not in "lcr" for a in align):
        raise ValueError(f"align must give one of l, c, r per column, got {align!r}")
    rule = {"l": ":--", "c": ":-:", "r": "--:"}

    def escape(cell: str) -> str:
        parts = re.split(r"(\$[^$]*\$)", cell)
        return "".join(
            part.replace("|", r"\vert ") if part.startswith("$") else part.replace("|", r"\|")
            for part in parts
        )

    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(escape(cell) for cell in cells) + " |"

    return "\n".join([line(header), "| " + " | ".join(rule[a] for a in align) + " |", *map(line, body)])


#: The width, in em, that a display formula may take: the text column at 1280 px and on A4.
BUDGET = 31.0


def ordered_terms(expr: Any, **options: Any) -> list:
    """The terms of ``expr`` in the order :func:`StudentPrinter` writes them."""
    import sympy as sp

    expr = sp.sympify(expr)
    if not expr.is_Add:
        return [expr]
    return StudentPrinter(**options)._as_ordered_terms(expr)


def signed(pieces: Sequence[tuple[bool, str]], first: bool = True) -> list[str]:
    """``(negative?, tex)`` pieces as the strings a sum is written with: ``a``, ``+ b``, ``- c``."""
    out = []
    for i, (negative, tex) in enumerate(pieces):
        if i == 0 and first:
            out.append(f"- {tex}" if negative else tex)
        else:
            out.append(f"- {tex}" if negative else f"+ {tex}")
    return out


def pack(pieces: Sequence[str], groups: Sequence[Any] | None = None, budget: float = BUDGET,
         first_line: float = 0.0) -> list[str]:
    """Signed pieces packed into lines no wider than ``budget`` em, breaking between groups when
    it can (a group: the terms of one coordinate) and between terms when a group is too long.
    ``first_line`` is what the first line already holds (e.g. a left side)."""
    groups = list(groups) if groups is not None else list(range(len(pieces)))
    runs: list[list[str]] = []
    for piece, group in zip(pieces, groups):
        if runs and runs[-1][0] == group:
            runs[-1][1].append(piece)
        else:
            runs.append([group, [piece]])
    lines: list[list[str]] = [[]]
    used = first_line
    for _, run in runs:
        run_width = sum(width(p) for p in run)
        if lines[-1] and used + run_width > budget and run_width <= budget - 1.5:
            lines.append([])
            used = 1.5
        for piece in run:
            w = width(piece)
            if lines[-1] and used + w > budget:
                lines.append([])
                used = 1.5
            lines[-1].append(piece)
            used += w
    return [" ".join(line) for line in lines if line]


def broken(pieces: Sequence[str], *, lhs: str | None = None, rhs: str | None = None,
           groups: Sequence[Any] | None = None, head: str | None = None, budget: float = BUDGET) -> str:
    """A display formula ``[head] [lhs =] pieces [= rhs]`` broken at term boundaries when it is
    wider than ``budget``: an ``aligned`` block, aligned at ``=`` (``lhs`` given) or on the left,
    continuation lines indented, as a student writes a long equation. Returns the TeX body."""
    body = " ".join(pieces) or "0"
    one = (f"{head} " if head else "") + (f"{lhs} = " if lhs else "") + body + (f" = {rhs}" if rhs else "")
    if width(one) <= budget:
        return one
    rows = [f"& {head}"] if head else []
    if lhs:
        lines = pack(pieces, groups, budget, width(lhs) + 1.5)
        rows.append(f"{lhs} &= {lines[0]}")
        rows += [rf"&\quad {line}" for line in lines[1:]]
        if rhs:
            rows.append(f"&= {rhs}")
    else:
        lines = pack(pieces, groups, budget)
        rows.append(f"& {lines[0]}")
        rows += [rf"&\quad {line}" for line in lines[1:]]
        if rhs:
            if width(lines[-1]) + width(rhs) + 1.5 <= budget:
                rows[-1] += f" = {rhs}"
            else:
                rows.append(rf"&= {rhs}")
    return aligned(rows)
