"""make pdf: the whole report printed by headless Chromium, one PDF per language."""
from __future__ import annotations

import functools
import typing
from pathlib import Path

import pytest

from conftest import ROOT, tool

from mdof.report.site import cover_lines



@pytest.fixture(scope="module")
def pdfs(browser, server):
    """report-es.pdf and report-en.pdf of the real site, printed by make_pdf's code from the
    print page the census loads on screen at 1280 px (tests/census.py: the page ``make pdf``
    prints, typeset once for the browser tests and the PDF), in the run's Chromium."""
    from census import seen
    from mdof.i18n import LANGUAGES

    units = seen(browser, server, [(lang, "print") for lang in LANGUAGES])
    return [Path(units[(lang, "print")]["pdf"]) for lang in LANGUAGES]


@pytest.fixture(scope="module")
def page_texts(pdfs):
    """The text of every page of each PDF (from the one reading of each: ``reading``)."""
    return [[sheet.text for sheet in reading(p)] for p in pdfs]


class Sheet(typing.NamedTuple):
    """One page of a PDF as the tests read it: its ``text`` (pypdf's), its ``pieces`` of text
    ``[(text, size in pt, left, baseline)]`` (the font's size times the text and the
    transformation matrices' vertical scale, rounded to 0.1 pt; where it starts and its baseline,
    in points from the sheet's left edge and foot; pieces of only spaces left out) and its
    ``marks`` (``page_marks``)."""

    text: str
    pieces: list[tuple[str, float, float, float]]
    marks: list[tuple[float, float, str]]


@functools.lru_cache(maxsize=None)
def reading(pdf) -> list[Sheet]:
    """Every page of ``pdf`` read once for all the tests of the run, in one pass over its content
    stream: pypdf's text extraction parses the stream (the MathJax formulas make it large, a
    million operators in 80 pages: the parse is most of the tenth of a second of CPU a page
    takes), and its visitors see each piece of text and each operator on the way;
    ``page_marks`` reads the same operators. The text, the type sizes and the marks were three
    passes, 30 s of CPU for each PDF."""
    from pypdf import PdfReader

    sheets = []
    for page in PdfReader(pdf).pages:
        pieces = []
        step, marks = page_marks(page)
        forms = [0]  # how deep in forms the operator is: the extraction reads their operators too

        def before(op, args, cm, tm):
            if not forms[0]:
                step(op, args)
            if op == b"Do":
                forms[0] += 1

        def after(op, args, cm, tm):
            if op == b"Do":
                forms[0] -= 1

        def visit(text, cm, tm, font, size):
            if not text.strip():
                return
            c, d = tm[2] * cm[0] + tm[3] * cm[2], tm[2] * cm[1] + tm[3] * cm[3]  # the vertical scale
            pieces.append((text, round(size * (c * c + d * d) ** 0.5, 1), tm[4] * cm[0] + tm[5] * cm[2] + cm[4],
                           tm[4] * cm[1] + tm[5] * cm[3] + cm[5]))

        text = page.extract_text(visitor_operand_before=before, visitor_operand_after=after, visitor_text=visit)
        sheets.append(Sheet(text or "", pieces, marks))
    return sheets


def report_config() -> dict:
    """``extra.report`` of the real mkdocs.yml (its ``!!python/name:`` tags read as nothing)."""
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_multi_constructor("tag:yaml.org,2002:python/name:", lambda loader, suffix, node: None)
    config = yaml.load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"), Loader=Loader)
    return (config.get("extra") or {}).get("report") or {}


def test_one_pdf_per_language_with_the_whole_report(pdfs, page_texts):
    assert [p.name for p in pdfs] == ["report-es.pdf", "report-en.pdf"]
    counts = [len(pages) for pages in page_texts]
    assert min(counts) >= 25 and abs(counts[0] - counts[1]) <= 3, counts
    texts = ["\n".join(pages) for pages in page_texts]
    for text, words in zip(texts, (("Introducción", "Ejemplos 7.3 y 7.6", "Impreso frente a derivado"),
                                   ("Introduction", "Examples 7.3 and 7.6", "Printed versus derived"))):
        for w in words:
            assert w in text
        for raw in ("$$", "\\frac", "\\begin{", "\\left"):
            assert raw not in text, raw          # every formula was typeset before printing
    # Page numbers in the footer: "n / total" on the last page.
    assert f"{counts[0]} / {counts[0]}" in page_texts[0][-1]


def _squash(text: str) -> str:
    return "".join(text.split()).casefold()


def print_parts(real_build, lang):
    """``[(id, title)]`` of the parts of the print page, in order (its pages' titles, with the ids
    the table of contents and the references point to)."""
    import re

    text = (real_build / "build" / "docs" / f"print.{lang}.md").read_text(encoding="utf-8")
    return re.findall(r"(?m)^#+ (.+?) \{#(p-[^}]+)\}$", text)


#: The outline the table of contents shows, in order (a subsequence of its entries): the
#: assignment's points 1 a–c, 2 a–b, 3 a–b, the systems under them, the annex.
OUTLINE = {
    "es": ["1. Introducción", "a. ¿Qué es un sistema", "b. Características del método", "c. Características del procedimiento",
           "2. Método del diagrama", "a. Descripción del procedimiento", "b. Empleo del método", "2.b.1 Sistema 1",
           "2.b.2 Sistema 2", "3. Método de las ecuaciones", "a. Descripción del procedimiento", "b. Empleo del método",
           "3.b.1 Sistema 1", "3.b.2 Sistema 2", "4. Comparación", "5. Resultados", "5.1 Sistema 1", "5.2 Sistema 2",
           "Anexo A. Ejemplos del capítulo", "A.1 Ejemplos 7.1", "A.2 Ejemplos 7.2", "A.3 Ejemplos 7.3"],
    "en": ["1. Introduction", "a. What is a system", "b. Features of the force-balance", "c. Features of Lagrange",
           "2. Free-body diagram", "a. Description of the procedure", "b. Use of the method", "2.b.1 System 1",
           "2.b.2 System 2", "3. Lagrange", "a. Description of the procedure", "b. Use of the method",
           "3.b.1 System 1", "3.b.2 System 2", "4. Comparison", "5. Results", "5.1 System 1", "5.2 System 2",
           "Appendix A. Chapter examples", "A.1 Examples 7.1", "A.2 Examples 7.2", "A.3 Examples 7.3"],
}


def toc_lines(pages) -> list[tuple[str, int]]:
    """The entries of the table of contents, ``(title, page)``: the lines ending in a number on
    the sheets after the cover and before the first entry's page."""
    import re

    entries = []
    for number, page in enumerate(pages[1:], 2):
        if entries and number >= entries[0][1]:
            break
        for line in page.splitlines():
            found = re.match(r"^(.*\S)\s+(\d+)$", line.strip())
            if found and not re.fullmatch(r"\d+( / \d+)?", line.strip()):
                entries.append((found.group(1), int(found.group(2))))
    return entries


def test_the_pdf_has_a_cover_and_a_table_of_contents_with_page_numbers(page_texts):
    import re

    for pages, (contents, part) in zip(page_texts, (("Comparación de los métodos", "2.b.1 Sistema 1"),
                                           ("Comparison of the methods", "2.b.1 System 1"))):
        cover, toc = pages[0], pages[1]
        # The cover holds the fields mkdocs.yml's extra.report sets, and no placeholder for the
        # others (it printed "Nombre del estudiante", "Profesor: nombre del profesor", "2025").
        lang = "es" if pages is page_texts[0] else "en"
        for line in cover_lines(report_config(), lang).values():
            assert " ".join(line.split()) in " ".join(cover.split()), line
        assert not re.search(r"(?i)nombre del|student's name|professor's name", cover), cover
        assert not re.search(r"(?m)^\s*(19|20)\d\d\s*$", cover), cover  # a bare year is no date
        line = next(l for l in toc.splitlines() if part in l)
        number = int(re.findall(r"(\d+)\s*$", line)[0])
        assert part in pages[number - 1] and part not in "".join(pages[2:number - 1])   # the number is right
        assert re.search(re.escape(contents) + r".*\d+", toc)


@pytest.mark.parametrize("lang", ["es", "en"])
def test_the_table_of_contents_is_the_reports_outline_each_entry_with_its_page(page_texts, lang):
    """1 a–c, 2 a–b (the systems under b), 3 a–b, 4, 5, the annex with its examples: each entry in
    order, with the sheet its heading is on (the heading's words are on that sheet, the pages
    never go back)."""
    from mdof.i18n import LANGUAGES

    pages = page_texts[LANGUAGES.index(lang)]
    entries = toc_lines(pages)
    at = 0
    last = 0
    for wanted in OUTLINE[lang]:
        at = next((i for i in range(at, len(entries)) if _squash(entries[i][0]).startswith(_squash(wanted))), None)
        assert at is not None, (wanted, entries)
        title, number = entries[at]
        assert number >= last, (title, number, last)
        assert _squash(title)[:30] in _squash(pages[number - 1]), (title, number)
        last = number
        at += 1


@pytest.mark.parametrize("lang", ["es", "en"])
def test_each_sheet_names_its_section_in_the_running_header(real_build, pdfs, page_texts, lang):
    """The first line of every sheet after the cover is its section's title (then its page number):
    the title of the part of the report the sheet is in, from the sheet the part starts on to
    the one before the next; the table of contents is headed "Índice"/"Contents"."""
    from mdof import i18n
    from mdof.i18n import LANGUAGES

    make_pdf = tool("make_pdf")
    index = LANGUAGES.index(lang)
    pages, pdf = page_texts[index], pdfs[index]
    starts = make_pdf.destinations(pdf)
    parts = print_parts(real_build, lang)
    assert len(parts) >= 15
    firsts = [starts[anchor] for _, anchor in parts]
    assert firsts == sorted(firsts) and firsts[0] > 2, firsts
    assert _squash(pages[1]).startswith(_squash(i18n.word("chapter", "print_contents", lang)))
    assert not pages[0].strip().startswith(parts[0][0])  # no header on the cover
    named = 0
    for (title, _), first, following in zip(parts, firsts, firsts[1:] + [len(pages) + 1]):
        for number in range(first, max(first + 1, following)):
            assert _squash(pages[number - 1]).startswith(_squash(title)[:25]), (number, title, pages[number - 1][:80])
            named += 1
    assert named == len(pages) - firsts[0] + 1  # every sheet from the first part on


@pytest.mark.parametrize("lang", ["es", "en"])
def test_on_paper_a_link_is_a_reference_to_a_section_and_its_page(real_build, pdfs, page_texts, lang):
    """"sistema 1 (sección 2.b.1, p. 10)": the page is the one the section starts on; "esta página"
    and "la página del método" are not printed, nor a placeholder page."""
    import re

    from mdof import i18n
    from mdof.i18n import LANGUAGES

    index = LANGUAGES.index(lang)
    text = "\n".join(page_texts[index])
    starts = tool("make_pdf").destinations(pdfs[index])
    by_number = {}
    for title, anchor in print_parts(real_build, lang):
        number = re.match(r"((?:[0-9]+|[A-Z])(?:\.[0-9a-z]+)*)\.?\s", title)
        if number:
            by_number[number.group(1)] = starts[anchor]
    word = i18n.word("chapter", "print_section_ref", lang).format(number="")
    found = re.findall(re.escape(word) + r"((?:[0-9]+|[A-Z])(?:\.[0-9a-z]+)*)(?:,)?\s*\(?p\.\s*(\d+)", " ".join(text.split()))
    assert len(found) >= 8, found
    for number, page in found:
        assert by_number[number] == int(page), (number, page)
    assert not re.search(r"(?i)esta página|this page|página del método|p\. 00\b", text)


def test_each_figure_number_names_one_figure_of_the_whole_pdf(page_texts):
    """A caption's "Figura 2.3." once in the whole document (it printed seven "Figura 1"), and
    every figure of the print page has one."""
    import re

    for pages in page_texts:
        text = "\n".join(pages)
        captions = re.findall(r"(?m)^(?:Figura|Figure) ((?:[0-9]+|[A-Z]+)\.\d+)\. ", text)
        assert len(captions) >= 20 and len(captions) == len(set(captions)), captions


def text_measures(pdf, first: int = 2) -> tuple[dict[float, int], float]:
    """Of the text on the pages from ``first`` (0-based: after the cover and the table of
    contents): ``{size in pt: characters}`` (each piece's size, ``Sheet``), and where the leftmost
    piece of text starts, in mm from the sheet's left edge (the running header and the page
    numbers are in the margin boxes above and below the column, inside its sides)."""
    sizes: dict[float, int] = {}
    left = float("inf")
    for sheet in reading(pdf)[first:]:
        for text, pt, x, _ in sheet.pieces:
            sizes[pt] = sizes.get(pt, 0) + len(text.strip())
            left = min(left, x)
    return sizes, left / 72 * 25.4


def test_the_body_text_is_set_at_10_to_11_pt(pdfs):
    """The size most of the text is set in (the body: paragraphs and lists) is a book's, 10–11 pt
    (it was about 8.6 pt: Material's print size, shrunk to the A4 sheet)."""
    for pdf in pdfs:
        sizes = text_measures(pdf)[0]
        body = max(sizes, key=sizes.get)
        assert 10.0 <= body <= 11.0, (pdf.name, body, sorted(sizes.items(), key=lambda kv: -kv[1])[:6])


def test_the_text_column_is_the_sheet_between_make_pdfs_margins(pdfs):
    """The column starts at make pdf's left margin (14 mm): the paper rules and the figures'
    paper test measure in the 182 mm between its margins. Material's stylesheet sets 25 mm on
    every side and Chromium takes the CSS margins over the ones it is given; report.css states
    make pdf's, and this fails if they stop being the ones used (the column was 160 mm)."""
    margin = float(tool("make_pdf").PDF_OPTIONS["margin"]["left"].removesuffix("mm"))
    for pdf in pdfs:
        left = text_measures(pdf)[1]
        assert abs(left - margin) < 1.5, (pdf.name, f"the text starts {left:.1f} mm from the edge, not {margin} mm")


def test_the_pdf_is_titled_as_the_report(pdfs):
    from pypdf import PdfReader

    from mdof.i18n import LANGUAGES, language

    for pdf, lang in zip(pdfs, LANGUAGES):
        title = PdfReader(pdf).metadata.title
        assert title == language(lang)["site_name"], (pdf.name, title)
        assert not title.startswith("Print")



def _times(a, b):
    """The matrix ``a`` then ``b`` (PDF's row-vector convention: a point ``p`` goes to ``p·a·b``)."""
    return [a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3],
            a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3],
            a[4] * b[0] + a[5] * b[2] + b[4], a[4] * b[1] + a[5] * b[3] + b[5]]


def page_marks(page):
    """``(step, marks)``: ``step(op, args)`` reads the next operator of ``page``'s content stream
    (``reading`` hands them over in order, those of the page and not those inside a form), and
    ``marks`` fills with ``[(top, bottom, kind)]``, in points from the sheet's foot, of
    everything drawn on ``page`` that is not white: each piece of text (``"text"``: from its
    baseline a font's ascent up and its descent down), each filled or stroked path and each image
    or form (``"drawing"``: a figure is printed as a form, a formula and a table's rules as
    paths). The white rectangles Chromium fills under the page are no content."""
    marks = []
    ctm, stack, path = [1, 0, 0, 1, 0, 0], [], []
    fill = stroke = (0.0,)
    tm = line = [1, 0, 0, 1, 0, 0]
    size = leading = 0.0
    xobjects = (page.get("/Resources") or {}).get("/XObject") or {}

    def ys(matrix, points):
        return [matrix[1] * x + matrix[3] * y + matrix[5] for x, y in points]

    def white(colour):
        return len(colour) in (1, 3) and min(colour) >= 0.97

    def numbers(args):
        return tuple(float(a) for a in args) if all(isinstance(a, (int, float)) for a in args) else None

    def step(op, args):
        nonlocal ctm, path, fill, stroke, tm, line, size, leading
        if op in (b"m", b"l", b"c", b"v", b"y"):  # first: a formula's outlines are most of the operators
            values = [float(a) for a in args]
            path += zip(values[0::2], values[1::2])
        elif op == b"q":
            stack.append((ctm, fill, stroke))
        elif op == b"Q":
            ctm, fill, stroke = stack.pop()
        elif op == b"cm":
            ctm = _times([float(a) for a in args], ctm)
        elif op in (b"rg", b"g", b"sc", b"scn"):
            fill = numbers(args) or fill
        elif op in (b"RG", b"G", b"SC", b"SCN"):
            stroke = numbers(args) or stroke
        elif op == b"re":
            x, y, w, h = (float(a) for a in args)
            path += [(x, y), (x + w, y + h)]
        elif op in (b"f", b"F", b"f*", b"B", b"B*", b"b", b"b*", b"S", b"s", b"n"):
            fills, strokes = op not in (b"S", b"s", b"n"), op not in (b"f", b"F", b"f*", b"n")
            if path and ((fills and not white(fill)) or (strokes and not white(stroke))):
                y = ys(ctm, path)
                marks.append((max(y), min(y), "drawing"))
            path = []
        elif op == b"BT":
            tm = line = [1, 0, 0, 1, 0, 0]
        elif op == b"Tf":
            size = float(args[1])
        elif op == b"TL":
            leading = float(args[0])
        elif op == b"Tm":
            tm = line = [float(a) for a in args]
        elif op in (b"Td", b"TD", b"T*"):
            dx, dy = (float(args[0]), float(args[1])) if args else (0.0, -leading)
            tm = line = _times([1, 0, 0, 1, dx, dy], line)
        elif op in (b"Tj", b"TJ", b"'", b'"') and not white(fill):
            y = ys(_times(tm, ctm), [(0, -0.25 * size), (0, 0.8 * size)])
            marks.append((max(y), min(y), "text"))
        elif op == b"Do":
            xobject = xobjects[args[0]].get_object()
            if xobject.get("/Subtype") == "/Form":
                x0, y0, x1, y1 = (float(a) for a in xobject["/BBox"])
                matrix = _times([float(a) for a in xobject.get("/Matrix", [1, 0, 0, 1, 0, 0])], ctm)
                y = ys(matrix, [(x0, y0), (x1, y1), (x0, y1), (x1, y0)])
            else:
                y = ys(ctm, [(0, 0), (1, 1), (0, 1), (1, 0)])
            marks.append((max(y), min(y), "drawing"))

    return step, marks


def page_bands(marks, gap: float = 1.0) -> list[list]:
    """The marks of a sheet as horizontal bands, from the top: ``[top, bottom, kinds]``, marks
    that overlap or come within ``gap`` points of each other in one band (a line of text with its
    inline formulas, a row of a formula, a figure)."""
    bands = []
    for top, bottom, kind in sorted(marks, key=lambda m: -m[0]):
        if bands and top >= bands[-1][1] - gap:
            bands[-1][1] = min(bands[-1][1], bottom)
            bands[-1][2].add(kind)
        else:
            bands.append([top, bottom, {kind}])
    return bands


def sheets(pdf):
    """``(body_top, body_bottom, [bands of each sheet's body], [Sheet])``: the body is what lies
    between the running header and the foot line (the same place on every sheet: the bands that
    are highest and lowest on every sheet but the cover), its top and bottom the highest and
    lowest any sheet's body reaches (a full sheet's)."""
    read = reading(pdf)
    every = [page_bands(sheet.marks) for sheet in read]
    header = min(round(bands[0][0]) for bands in every[1:])
    foot = max(round(bands[-1][1]) for bands in every[1:])
    bodies = [[b for b in bands if round(b[0]) < header and round(b[1]) > foot] for bands in every]
    top = max(b[0] for bands in bodies for b in bands)
    bottom = min(b[1] for bands in bodies for b in bands)
    return top, bottom, bodies, read


def baselines(sheet) -> list[tuple[float, str]]:
    """``[(baseline, words)]`` of the text of a sheet, in points from its foot."""
    return [(y, text) for text, _, _, y in sheet.pieces]


def leading_item(bands, words, top, height):
    """``(height, what)`` of the item that cannot break the sheet starts with, after at most a
    heading and a sentence (text lines reaching less than 15 % of the sheet down: what may be kept
    with it): a figure with its caption (the drawing down to a caption, "Figura 3.2. …", and the
    caption's lines), or else a formula block (drawing rows within a line's gap of each other);
    ``(0, what)`` when it starts with text that may break between its lines, or a table (between
    its rows)."""
    import re

    def said(band):
        return " ".join(w for y, w in words if band[1] - 1 <= y <= band[0] + 1).strip()

    def drawing(band):  # a figure's or a display formula's band; a line of text with an inline formula is text
        return band[2] == {"drawing"} and band[0] - band[1] > 14

    at = 0
    while at < len(bands) and not drawing(bands[at]):
        if top - bands[at][1] > 0.15 * height:
            return 0.0, f"text or a table ({said(bands[0])[:60]!r})"
        at += 1
    if at == len(bands):
        return 0.0, "nothing"
    first = at
    while at < len(bands) and bands[at][2] == {"drawing"}:
        at += 1
    caption = said(bands[at]) if at < len(bands) else ""
    if re.match(r"(Figura|Figure) [0-9A-Z]+\.\d+\.", caption):
        end = at
        while end + 1 < len(bands) and bands[end][1] - bands[end + 1][0] < 8:
            end += 1
        return bands[first][0] - bands[end][1], f"figure {caption.split()[1].rstrip('.')} and its caption"
    end = first
    while end + 1 < len(bands) and bands[end + 1][2] == {"drawing"} and bands[end][1] - bands[end + 1][0] < 8:
        end += 1
    return bands[first][0] - bands[end][1], f"a formula block ({said(bands[first])[:40]!r})"


@pytest.mark.parametrize("lang", ["es", "en"])
def test_every_sheet_is_at_least_half_full_or_says_why_not(real_build, pdfs, lang):
    """Every sheet's body reaches at least half-way down, unless it has a reason: it is the cover
    or the table of contents, or the last sheet, or the last of a part of the report (the next
    part starts a new sheet), or the next sheet starts with an item that cannot break (a figure
    with its caption, a formula block, after at most a heading and a sentence kept with it) taller
    than the room left on this one. A sheet short for any other reason (a small figure dragged to
    the next sheet by the heading and sentence kept with it, a table that would not break between
    its rows) is named with how full it is and what follows it."""
    from mdof.i18n import LANGUAGES

    index = LANGUAGES.index(lang)
    pdf = pdfs[index]
    starts = tool("make_pdf").destinations(pdf)
    firsts = {starts[anchor] for _, anchor in print_parts(real_build, lang)}
    top, bottom, bodies, read = sheets(pdf)
    height = top - bottom
    short = []
    for number, bands in enumerate(bodies, 1):
        if number < min(firsts) or number == len(bodies) or number + 1 in firsts:
            continue
        reaches = min((b[1] for b in bands), default=top)
        full = (top - reaches) / height
        if full >= 0.5:
            continue
        item, what = leading_item(bodies[number], baselines(read[number]), top, height)
        if item and item + 0.05 * height > reaches - bottom:  # the item's margins: 5 % of the sheet
            continue
        short.append(f"{pdf.name} p. {number}: {full:.0%} full, {reaches - bottom:.0f} pt left; "
                     f"p. {number + 1} starts with {what} ({item:.0f} pt)")
    assert not short, "\n".join(short)


# --------------------------------------------------------------------------- the print page's outline

NAV = [{"Introducción": "index.md"},
       {"Método del diagrama de cuerpo libre": [{"Procedimiento": "fbd/index.md"}, {"Sistema 1": "fbd/sistema_1.md"}]},
       {"Comparación de los métodos": "comparison.md"},
       {"Ejemplos del capítulo": [{"Ejemplos 7.1 y 7.4": "examples/example_7_1.md"}]},
       {"Cómo se hizo este informe": "about.md"}]


def test_the_print_outline_is_the_navigations_with_the_annex_under_its_own_heading():
    from mdof.report.site import print_outline
    from mdof.report.systems import chapters

    assert print_outline(NAV, chapters(NAV), "es") == [
        ("page", "index", 0), ("page", "fbd/index", 0), ("page", "fbd/sistema_1", 1), ("page", "comparison", 0),
        ("heading", "Anexo A. Ejemplos del capítulo", 0), ("page", "examples/example_7_1", 1), ("page", "about", 0)]
    assert ("heading", "Appendix A. Ejemplos del capítulo", 0) in print_outline(NAV, chapters(NAV), "en")


def staged_report(tmp_path):
    pages = {
        "index": "# 1. Introducción\n\n## a. Qué\n\n| 1 a–c | [esta página](index.md) |\n\n"
                 "Procedimiento en el capítulo del [método](fbd/index.md#a-descripcion); [cómo](about.md).",
        "fbd/index": "# 2. Método\n\n## b. Empleo\n\nAplicación: [Sistema 1](sistema_1.md), [fuera](https://example.org).",
        "fbd/sistema_1": "# 2.b.1 Sistema 1\n\n## Diagramas\n\n![Esquema](../figures/sistema_1/esquema.es.svg)",
        "comparison": "# 4. Comparación\n\nVer [sistema 1](fbd/sistema_1.md).",
        "examples/example_7_1": "# A.1 Ejemplos 7.1 y 7.4\n\nVolver a la [introducción](../index.md).",
        "about": "# Cómo se hizo este informe\n\nTexto.",
    }
    for name, text in pages.items():
        path = tmp_path / f"{name}.es.md"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return tmp_path


def test_on_paper_a_link_to_a_page_is_a_reference_to_its_section_and_page(tmp_path):
    import re

    from mdof.report.site import print_outline, print_page
    from mdof.report.systems import chapters

    text = print_page(staged_report(tmp_path), print_outline(NAV, chapters(NAV), "es"), "es", "Informe")

    def reference(target, sep=", "):
        return f'<span class="print-ref-page" data-target="p-{target}" data-sep="{sep}"></span>)</span>'

    # a link to another page: its text, the section's number, the page make pdf writes
    assert ('[Sistema 1](#p-fbd-sistema_1)<span class="print-ref"> (sección 2.b.1' + reference("fbd-sistema_1")) in text
    assert '[método](#p-fbd-index)<span class="print-ref"> (sección 2' + reference("fbd-index") in text  # the page, not its anchor
    assert '[introducción](#p-index)<span class="print-ref"> (sección 1' + reference("index") in text
    # "esta página" on paper: the section it is
    assert '| 1 a–c | [sección 1](#p-index)<span class="print-ref print-ref-bare"> (' + reference("index", "") in text
    # a page without a number is named by its page alone; a link out of the report stays a link
    assert '[cómo](#p-about)<span class="print-ref print-ref-bare"> (' + reference("about", "") in text
    assert "[fuera](https://example.org)" in text
    assert "![Esquema](figures/sistema_1/esquema.es.svg)" in text
    # the outline's depth: a section's pages one level under its index, the annex under its heading
    headings = re.findall(r"(?m)^(#+) (.+?)(?: \{#(p-[^}]+)\})?$", text)
    assert [(len(h), title, anchor) for h, title, anchor in headings] == [
        (1, "Informe", ""), (2, "1. Introducción", "p-index"), (3, "a. Qué", ""), (2, "2. Método", "p-fbd-index"),
        (3, "b. Empleo", ""), (3, "2.b.1 Sistema 1", "p-fbd-sistema_1"), (4, "Diagramas", ""),
        (2, "4. Comparación", "p-comparison"), (2, "Anexo A. Ejemplos del capítulo", ""),
        (3, "A.1 Ejemplos 7.1 y 7.4", "p-examples-example_7_1"), (2, "Cómo se hizo este informe", "p-about")]
    # the annex's heading is on the sheet of its first page, not alone on one
    assert re.search(r'<div class="print-page" markdown>\s*## Anexo A\. Ejemplos del capítulo\s*### A\.1', text)
