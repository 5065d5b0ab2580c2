"""The live preview's first pages of a new chapter (``make serve``).

A model file just added gets its chapter on the site in two steps: as soon as the cells of every
page but its last have run (the free-body and Lagrange pages) and every other source of the build
is done, the builder publishes a site with those pages, its last page (the results, whose
figures take most of the chapter's time) standing as a short note that it is being computed
(:func:`pending_page`); the whole site follows when the chapter's source is done, as in every
build. The note is words of :mod:`mdof.i18n` (``page_pending``) under the page's own title.

Only in the live preview (``make report`` publishes once, and its bytes never depend on this),
only for a chapter new to the site (an edited chapter keeps its old pages until all of them are
new: no page of one model shows beside a page of another), and never at the cost of the build:
a first site that cannot be built is left out with one line, and a build that fails after one
was shown puts the site from before the edit back (:meth:`FirstPages.restore`), as the preview
promises after a failed build.
"""
from __future__ import annotations

import shutil
import threading
from pathlib import Path
from typing import Any, Callable

from mdof.i18n import LANGUAGES
from mdof.report import cache
from mdof.report.messages import say


def pending_page(page: str, titles: dict[str, str], stem: str) -> dict[str, str]:
    """The Markdown, in every language, of ``page`` (``results/<stem>``) while it is computed:
    its title, as the chapter writes it (:data:`mdof.report.systems.HEADINGS`), and the note.

    >>> pending_page("results/x", {"es": "Nuevo", "en": "New"}, "x")["en"].splitlines()[0]
    '# New: results'
    """
    from mdof import plain
    from mdof.report.systems import HEADINGS, words

    kind = page.split("/")[0]
    out = {}
    for lang in LANGUAGES:
        title = titles.get(lang) or next(iter(titles.values()), stem)
        heading = f"# {words(HEADINGS[kind][0], lang, title=plain.markdown(title))}\n\n" if kind in HEADINGS else ""
        out[lang] = heading + words("page_pending", lang) + "\n"
    return out


class FirstPages:
    """One build's first pages of its new chapters (see the module's docstring).

    ``systems`` are the build's, by stem (:class:`mdof.report.systems.System`: a pending page's
    title); ``folder`` is where the first pages' entries are written; ``publish(entries)`` builds
    and swaps in a site from such entries (the builder's stages 3–5 without the stamps) and
    returns the folder of the site it replaced, kept aside until :meth:`discard` or :meth:`restore`;
    ``shown(stems)`` tells the preview that the first pages of these chapters are in place."""

    def __init__(self, systems: dict[str, Any], folder: Path, publish: Callable[[dict[Path, Path]], Path | None],
                 shown: Callable[[list[str]], None]):
        self.systems, self.folder = systems, folder
        self.publish, self.shown = publish, shown
        self.new: dict[Path, Any] = {}
        self.entries: dict[Path, Path] = {}
        self.pending: set[Path] = set()  # the other sources still running
        self.ready: dict[Path, Path] = {}  # a new chapter's source → the entry of its first pages
        self.finished: set[Path] = set()
        self.lock = threading.Lock()
        self.thread: threading.Thread | None = None
        self.previous: Path | None = None  # the site before the first pages, kept

    def plan(self, new: list[Path], others: list[Path], entries: dict[Path, Path]) -> None:
        """The build's sources: ``new`` chapters (generated, never run before), the ``others``
        it runs, and every source's cache entry."""
        self.new = {path: self.systems[path.stem] for path in new if path.stem in self.systems}
        self.pending, self.entries = set(others), dict(entries)

    def hooks(self, path: Path) -> dict[str, Any]:
        """What :func:`mdof.report.execute.run_source` calls for the job of ``path``."""
        hooks: dict[str, Any] = {"on_done": lambda: self._done(path)}
        if path in self.new:
            hooks["on_cell"] = lambda source, number, notebook, figures: self._cell(path, source, number, notebook, figures)
        return hooks

    def _cell(self, path: Path, source: Any, number: int, notebook: Any, figures: Path) -> None:
        last = source.pages[-1]
        first_of_last = source.pages.index(last) + 1
        code = [n for n in range(1, first_of_last) if source.nb.cells[n - 1].cell_type == "code"]
        if not code or number != code[-1] or any(page != last for page in source.pages[first_of_last - 1:]):
            return  # not the last cell before the last page (or a last page whose cells are not together)
        from mdof.report.execute import portable_notebook
        from mdof.report.sources import convert

        done = set(source.pages[:first_of_last - 1])
        entry = self.folder / ".first" / path.stem  # named as an entry is: its figures are under its name
        try:
            shutil.rmtree(entry, ignore_errors=True)
            (entry / "figures").mkdir(parents=True)
            pages = convert(source, only=done)
            for page in dict.fromkeys(source.pages):
                if page not in pages:
                    pages[page] = pending_page(page, self.new[path].titles, path.stem)
            cache.write_pages(entry, pages)
            if (figures / path.stem).is_dir():
                shutil.copytree(figures / path.stem, entry / "figures" / path.stem)
            cache.notebook(entry).write_text(portable_notebook(notebook), encoding="utf-8")
        except Exception as exc:  # noqa: BLE001 - the source goes on, and the build publishes it whole
            _left_out(exc)
            return
        with self.lock:
            self.ready[path] = entry
        self._start()

    def _done(self, path: Path) -> None:
        with self.lock:
            self.pending.discard(path)
            if path in self.new:
                self.finished.add(path)
        self._start()

    def _start(self) -> None:
        """Publish once: every other source done, every new chapter's first pages ready (or the
        chapter done), and one of them still running."""
        with self.lock:
            if self.thread is not None or self.pending or not self.ready:
                return
            if any(path not in self.ready and path not in self.finished for path in self.new):
                return  # another new chapter has not got its first pages yet
            if all(path in self.finished for path in self.ready):
                return  # the whole chapter is there: the build publishes it
            entries = {**self.entries, **{path: entry for path, entry in self.ready.items() if path not in self.finished}}
            self.thread = threading.Thread(target=self._publish, args=(entries, sorted(self.ready)),
                                           name="mdof-first-pages", daemon=True)
            self.thread.start()

    def _publish(self, entries: dict[Path, Path], paths: list[Path]) -> None:
        try:
            self.previous = self.publish(entries)
        except Exception as exc:  # noqa: BLE001 - the build goes on and publishes the whole site
            _left_out(exc)
            return
        self.shown([self.new[path].stem for path in paths])

    def join(self) -> None:
        """Wait for the first pages' site (before the builder stages the whole one)."""
        if self.thread is not None:
            self.thread.join()
        for entry in self.ready.values():
            shutil.rmtree(entry, ignore_errors=True)

    def discard(self) -> None:
        """The whole site is in place: the one from before the edit goes (in the background)."""
        from mdof.report.site import discard_later

        if self.previous is not None and self.previous.exists():
            discard_later(self.previous)
        self.previous = None

    def restore(self, site_dir: Path) -> None:
        """The build failed after its first pages were shown: the site from before the edit back."""
        from mdof.report.site import discard_later, swap

        if self.previous is not None and self.previous.exists():
            swap(self.previous, site_dir, discard_later)
        self.previous = None


def _left_out(exc: Exception) -> None:
    say(f"the first pages were not shown ahead ({type(exc).__name__}: {exc}); the whole site follows")
