"""make pdf: print the whole report, one PDF per language, with headless Chromium.

Serves site/ on 127.0.0.1 (a free port), opens print.html of each language, waits for MathJax to
typeset every formula, and prints it (A4, page numbers in the footer) to report-es.pdf and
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

from mdof.i18n import DEFAULT, LANGUAGES  # the languages, declared once

ROOT = Path(__file__).resolve().parents[1]
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]
FOOTER = ('<div style="font-size:8px;width:100%;text-align:center;color:#555">'
          '<span class="pageNumber"></span> / <span class="totalPages"></span></div>')


#: A running header: the report's title (the document's, set from the cover by TITLE) at the
#: left, the page number at the right, over a hairline.
HEADER = ('<div style="font-size:8px;width:100%;margin:0 14mm;padding-bottom:1mm;color:#555;'
          'border-bottom:0.5px solid #999;display:flex;justify-content:space-between">'
          '<span class="title"></span><span class="pageNumber"></span></div>')


PDF_OPTIONS = dict(format="A4", print_background=True, display_header_footer=True,
                   header_template=HEADER, footer_template=FOOTER,
                   margin={"top": "16mm", "bottom": "16mm", "left": "14mm", "right": "14mm"})

#: The entries of the print page's table of contents that get a page number (the parts of the
#: report: the second level, under the document's title), each given a placeholder number.
TOC_ENTRIES = """() => {
  const links = [...document.querySelectorAll('.print-toc .toc > ul > li > ul > li > a')];
  for (const a of links) {
    const n = document.createElement('span');
    n.className = 'toc-page';
    n.textContent = '00';
    a.after(n);
  }
  return links.map(a => a.textContent.trim());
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


def _squash(text: str) -> str:
    return "".join(text.split()).casefold()


def toc_pages(pdf: Path, titles: list[str]) -> list[int | None]:
    """The page (1-based) where each title first appears, in order, after the table of contents."""
    from pypdf import PdfReader

    texts = [_squash(page.extract_text() or "") for page in PdfReader(pdf).pages]
    start = 2  # the cover and the table of contents come first
    numbers: list[int | None] = []
    for title in titles:
        key = _squash(title)[:40]
        found = next((i for i in range(start, len(texts)) if key in texts[i]), None)
        numbers.append(found + 1 if found is not None else None)
        if found is not None:
            start = found
    return numbers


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


def print_pdfs(site: Path, out: Path) -> list[Path]:
    from playwright.sync_api import sync_playwright

    written = []
    with serve(site) as base:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium(), args=FLAGS)
            for lang in LANGUAGES:
                started = time.monotonic()
                page = browser.new_page()
                # The print page holds the whole report: on a busy machine it loads in tens of seconds.
                page.set_default_navigation_timeout(180_000)
                page.goto(base + ("print.html" if lang == DEFAULT else f"{lang}/print.html"), wait_until="load")
                page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=60000)
                page.evaluate("MathJax.startup.promise")  # MathJax 4: settles once every formula is typeset
                page.evaluate(TITLE)
                page.emulate_media(media="print")
                target = out / f"report-{lang}.pdf"
                # Two passes: the first finds the sheet each part starts on, the second prints the
                # table of contents with those page numbers (same layout: the numbers take the
                # placeholder's room).
                titles = page.evaluate(TOC_ENTRIES)
                page.pdf(path=str(target), **PDF_OPTIONS)
                page.evaluate(TOC_NUMBERS, toc_pages(target, titles))
                page.pdf(path=str(target), **PDF_OPTIONS)
                page.close()
                print(f"pdf: {target.relative_to(ROOT) if target.is_relative_to(ROOT) else target} "
                      f"({time.monotonic() - started:.1f} s)", flush=True)
                written.append(target)
            browser.close()
    return written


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
