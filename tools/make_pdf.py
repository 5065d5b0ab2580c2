"""make pdf: print the whole report, one PDF per language, with headless Chromium.

Serves site/ on 127.0.0.1 (a free port), opens print.html of each language, waits for MathJax to
typeset every formula, and prints it (A4, a table of contents and references with page numbers,
running headers naming the section, page numbers) to report-es.pdf and
report-en.pdf (one per language of mdof.i18n). Needs Debian's chromium (apt-get install chromium); Playwright drives it.

    .venv/bin/python tools/make_pdf.py [--site site] [--out .]
"""
from __future__ import annotations

import argparse
import contextlib
import functools
import http.server
import shutil
import sys
import threading
import time
from pathlib import Path

from mdof import i18n
from mdof.i18n import DEFAULT, LANGUAGES  # the languages, declared once

ROOT = Path(__file__).resolve().parents[1]
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]
#: The running headers and the page numbers are the print page's own (@page margin boxes of
#: report.css; each part's header names its section: SECTIONS): Chromium's header template knows
#: the document's title, not the section a sheet is in.
PDF_OPTIONS = dict(format="A4", print_background=True, display_header_footer=False,
                   margin={"top": "16mm", "bottom": "16mm", "left": "14mm", "right": "14mm"})

#: Each part of the print page (the table of contents, each page of the report) printed on its own
#: named page (CSS ``page:``) whose running header is the part's title: the section a sheet is in.
#: The title is written into a CSS string with every character but letters, digits and spaces
#: escaped (a model file's words in a title stay words).
SECTIONS = r"""() => {
  const escape = (s) => Array.from(s).map(c => /[A-Za-z0-9 ]/.test(c) ? c : '\\' + c.codePointAt(0).toString(16) + ' ').join('');
  const words = (el) => {
    if (!el) return '';
    const copy = el.cloneNode(true);
    copy.querySelectorAll('.headerlink, svg').forEach(x => x.remove());  // a formula: its MathML's words
    return copy.textContent.replace(/\s+/g, ' ').trim();
  };
  const parts = [[document.querySelector('.print-toc'), '.print-toc-title'],
                 ...[...document.querySelectorAll('.print-page')].map(p => [p, '[id^="p-"]'])];
  const rules = [], names = [];
  parts.forEach(([part, heading], i) => {
    if (!part) return;
    const title = words(part.querySelector(heading));
    part.style.page = 'part-' + i;
    rules.push('@page part-' + i + ' { @top-left { content: "' + escape(title) + '"; } }');
    names.push(title);
  });
  const style = document.createElement('style');
  style.textContent = rules.join('\n');
  document.head.appendChild(style);
  return names;
}"""

#: The entries of the print page's table of contents that get a page number (the parts of the
#: report and their sections, the outline's first two levels: what the table shows), each given
#: a placeholder number; returns the id each entry points to.
TOC_ENTRIES = """() => {
  const links = [...document.querySelectorAll('.print-toc .toc a')].filter(a => a.getClientRects().length);
  for (const a of links) {
    const n = document.createElement('span');
    n.className = 'toc-page';
    n.textContent = '00';
    a.after(n);
  }
  return links.map(a => decodeURIComponent(a.getAttribute('href').replace(/^#/, '')));
}"""
#: The document's title, which Chromium writes as the PDF's title: the report's (the cover's
#: heading), not the page's ("Print - …").
TITLE = """() => {
  const heading = document.querySelector('.cover h1');
  if (!heading) return document.title;
  const copy = heading.cloneNode(true);
  copy.querySelectorAll('.headerlink').forEach(a => a.remove());
  document.title = copy.textContent.trim();
  return document.title;
}"""
TOC_NUMBERS = """(numbers) => {
  const spans = [...document.querySelectorAll('.print-toc .toc-page')];
  spans.forEach((s, i) => { s.textContent = numbers[i] ? String(numbers[i]) : ''; });
}"""
#: A link to another page of the report became a reference to its section (mdof.report.site.
#: print_page): its page, "p. 12", written here; the targets returned in order. The first pass
#: writes "p. 00" (the room of the number), the second the numbers.
REFERENCES = """([word, numbers]) => {
  const spans = [...document.querySelectorAll('.print-ref-page')];
  spans.forEach((s, i) => {
    const n = numbers ? numbers[i] : '00';
    s.textContent = n ? s.dataset.sep + word.replace('{page}', String(n)) : '';
  });
  return spans.map(s => s.dataset.target);
}"""


def destinations(pdf: Path) -> dict[str, int]:
    """``{id: page}`` (1-based) of every heading of the print page: Chromium writes a named
    destination in the PDF for each target of a link of the page (the table of contents, the
    references), on the sheet where the heading landed."""
    from pypdf import PdfReader

    reader = PdfReader(pdf)
    return {str(name).lstrip("/"): reader.get_destination_page_number(dest) + 1
            for name, dest in reader.named_destinations.items()}


def toc_pages(pdf: Path, targets: list[str]) -> list[int | None]:
    """The page (1-based) each of ``targets`` (ids of the print page) is on, ``None`` when the
    PDF has no destination for it."""
    found = destinations(pdf)
    return [found.get(target) for target in targets]


def chromium() -> str:
    path = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
    if path is None:
        raise SystemExit("pdf: Chromium is missing: apt-get install chromium (Debian's package)")
    return path


@contextlib.contextmanager
def serve(site: Path):
    """Serve a folder on 127.0.0.1 at a free port, quietly; yields the base URL."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(site)))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    finally:
        httpd.shutdown()
        httpd.server_close()


def print_pdfs(site: Path, out: Path, browser=None) -> list[Path]:
    """Print the print page of each language of ``site`` to ``out``/report-LANG.pdf. ``browser``:
    a Playwright browser already running in this process (the tests' one: Playwright's sync API
    cannot start a second one inside the first's event loop); without it one is launched."""
    with serve(site) as base:
        if browser is not None:
            return _print(browser, base, out)
        from playwright.sync_api import sync_playwright

        with sync_playwright() as p:
            launched = p.chromium.launch(executable_path=chromium(), args=FLAGS)
            try:
                return _print(launched, base, out)
            finally:
                launched.close()


def _print(browser, base: str, out: Path) -> list[Path]:
    # Every language's print page is opened first: each loads and typesets in a renderer of its
    # own while the one before is printed (the load and MathJax are half of a language's time,
    # the two prints the rest).
    started = time.monotonic()
    pages = []
    try:
        for lang in LANGUAGES:
            page = browser.new_page()
            pages.append(page)
            page.goto(base + ("print.html" if lang == DEFAULT else f"{lang}/print.html"), wait_until="commit",
                      timeout=180_000)
        return [_print_page(page, lang, out, started) for page, lang in zip(pages, LANGUAGES)]
    finally:
        for page in pages:
            page.close()


def _print_page(page, lang: str, out: Path, started: float) -> Path:
    # The print page holds the whole report: on a busy machine it loads in tens of seconds.
    page.wait_for_load_state("load", timeout=180_000)
    page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=60000)
    page.evaluate("MathJax.startup.promise")  # MathJax 4: settles once every formula is typeset
    page.evaluate(TITLE)
    page.emulate_media(media="print")
    page.evaluate(SECTIONS)
    target = out / f"report-{lang}.pdf"
    # Two passes: the first finds the sheet each part and section starts on, the second
    # prints the table of contents and the references with those page numbers (same
    # layout: the numbers take the placeholders' room).
    entries = page.evaluate(TOC_ENTRIES)
    word = i18n.word("chapter", "print_page_ref", lang)
    references = page.evaluate(REFERENCES, [word, None])
    page.pdf(path=str(target), **PDF_OPTIONS)
    page.evaluate(TOC_NUMBERS, toc_pages(target, entries))
    page.evaluate(REFERENCES, [word, toc_pages(target, references)])
    page.pdf(path=str(target), **PDF_OPTIONS)
    print(f"pdf: {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target} "
          f"({time.monotonic() - started:.1f} s)", flush=True)
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="make_pdf.py", description=__doc__.splitlines()[0])
    parser.add_argument("--site", type=Path, default=ROOT / "site", help="the built site (default: site/)")
    parser.add_argument("--out", type=Path, default=ROOT, help="where the PDFs go (default: the project root)")
    args = parser.parse_args(argv)
    if not (args.site / "print.html").is_file():
        print(f"pdf: {args.site}/print.html is missing: run make report first", file=sys.stderr)
        return 2
    print_pdfs(args.site, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
