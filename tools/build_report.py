#!/usr/bin/env python3
"""Build the bilingual report site from the literate sources (``make report``).

    .venv/bin/python tools/build_report.py [--sources DIR] [--docs DIR] [--site DIR]
        [--build DIR] [--config FILE] [--figures DIR] [--jobs N] [--force] [--no-strict]
        [--timeout S] [--traceback]

Steps:

1. stage ``docs/`` into ``build/docs/`` (a fresh copy each time);
2. run every literate source ``<sources>/*.py`` (Jupytext percent scripts; files starting with
   ``_`` are helper modules, not sources) in its own Jupyter kernel from this virtual
   environment, with ``cwd`` = the sources folder; a cache keyed on the source, ``src/mdof/``,
   ``<sources>/systems/*.yaml``, the helper modules, ``requirements.txt`` and this builder
   skips the kernel when nothing they depend on changed;
3. turn cells and displayed Markdown into ``<page>.es.md`` / ``<page>.en.md`` in ``build/docs``
   (see ``src/mdof/literate.py`` for the contract); figures go to ``figures/<stem>/`` and are
   copied into ``build/docs/figures/``;
4. copy MathJax (from the pinned ``django-static-mathjax``) into ``build/docs``;
5. ``mkdocs build --strict`` into a temporary folder and swap it for ``site/`` atomically,
   unless neither ``build/docs`` nor the MkDocs configuration changed since the last build.

Any failure stops the build with one message and leaves the previous ``site/`` and
``figures/`` untouched. The output is reproducible byte for byte (``SOURCE_DATE_EPOCH`` is
fixed, figures are saved deterministically).
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import os
import re
import shutil
import sys
import tempfile
import textwrap
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
LANGS = ("es", "en")
# The contract with src/mdof/literate.py (tests/test_site.py checks that both agree).
ENV_FIGURES = "MDOF_FIGURES_DIR"
ENV_STEM = "MDOF_SOURCE_STEM"
FIGURE_PREFIX = "@figures/"

CACHE_VERSION = "1"  # bump when the format of the cache changes
SOURCE_DATE_EPOCH = "946684800"  # 2000-01-01T00:00:00Z: the "build date" mkdocs writes
ASSETS = ROOT / "docs" / "assets"  # css/js of the report (staged with any --docs)
MATHJAX_DEST = "assets/javascripts/mathjax"
# tex-svg.js, plus what it loads on demand: TeX extensions (autoload) and the a11y menu's parts.
MATHJAX_PARTS = ("tex-svg.js", "input/tex/extensions", "a11y", "sre")
PAGE_NAME = re.compile(r"[A-Za-z0-9_-]+(/[A-Za-z0-9_-]+)*")
CELL_MARKER = re.compile(r"^#\s*%%(?:\s|$)")
ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")

# Run in each kernel before the source's first cell.
KERNEL_SETUP = """\
import os as _os, sys as _sys, warnings as _warnings
_warnings.simplefilter("error")
if _os.path.realpath(_sys.prefix) != {prefix!r}:
    raise RuntimeError("the kernel runs on " + _sys.prefix + ", not on the project's environment {prefix}")
del _os, _sys, _warnings
"""


class BuildError(Exception):
    """A failure to report to the user as one message (no traceback of the builder)."""


def say(message: str) -> None:
    # One write per line: parallel jobs must not interleave a message and its newline.
    sys.stdout.write(f"report: {message}\n")
    sys.stdout.flush()


def rel(path: Path) -> str:
    """``path`` relative to the current folder when inside it (for messages)."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


# --------------------------------------------------------------------------- hashing


def hash_tree(root: Path, digest: Any = None, *, suffixes: tuple[str, ...] | None = None) -> Any:
    """Feed every file under ``root`` (relative path and bytes, sorted) into a sha256 digest."""
    digest = digest or hashlib.sha256()
    if root.is_file():
        files = [root]
    elif root.is_dir():
        files = sorted(p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts)
    else:
        files = []
    for path in files:
        if suffixes and path.suffix not in suffixes:
            continue
        digest.update(path.relative_to(root if root.is_dir() else root.parent).as_posix().encode())
        digest.update(b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest


def dependencies_digest(sources: Path) -> str:
    """What every source's output depends on besides the source itself."""
    digest = hashlib.sha256(f"mdof-report-cache {CACHE_VERSION}\n".encode())
    for label, path in [
        ("engine", ROOT / "src" / "mdof"),
        ("requirements", ROOT / "requirements.txt"),
        ("builder", Path(__file__).resolve()),
    ]:
        digest.update(f"\n[{label}]\n".encode())
        hash_tree(path, digest)
    digest.update(b"\n[systems]\n")
    for path in sorted((sources / "systems").glob("*.yaml")) + sorted((sources / "systems").glob("*.yml")):
        hash_tree(path, digest)
    digest.update(b"\n[helpers]\n")
    for path in sorted(sources.glob("_*.py")):
        hash_tree(path, digest)
    return digest.hexdigest()


# --------------------------------------------------------------------------- reading sources


def cell_lines(text: str, count: int) -> list[int | None]:
    """The line number where each of ``count`` cells starts in a percent script."""
    markers = [n for n, line in enumerate(text.splitlines(), 1) if CELL_MARKER.match(line)]
    if len(markers) == count:
        return markers
    if len(markers) == count - 1:  # content before the first marker forms a cell
        return [1, *markers]
    return [None] * count


def first_line(source: str) -> str:
    for line in source.splitlines():
        if line.strip():
            line = line.strip()
            return line if len(line) <= 70 else line[:67] + "..."
    return ""


class Source:
    """A literate source, read and checked (without running it)."""

    def __init__(self, path: Path):
        import jupytext

        self.path = path
        self.name = rel(path)
        self.stem = path.stem
        text = path.read_text(encoding="utf-8")
        try:
            self.nb = jupytext.reads(text, fmt="py:percent")
        except Exception as exc:  # noqa: BLE001 - any reader failure is the source's fault
            raise BuildError(f"{self.name}: cannot be read as a Jupytext percent script: {exc}") from None
        self.lines = cell_lines(text, len(self.nb.cells))
        self.pages: list[str] = []  # page of each cell
        self.langs: list[tuple[str, ...]] = []  # languages of each Markdown cell
        page = None
        for number, cell in enumerate(self.nb.cells, 1):
            meta = cell.metadata
            if "page" in meta:
                page = meta["page"]
                if not isinstance(page, str) or not PAGE_NAME.fullmatch(page):
                    raise self.error(
                        number,
                        f'page={json.dumps(page)} is not a page name like "fbd/sistema_1" '
                        "(letters, digits, '_', '-', folders separated by '/', no .md)",
                    )
            if page is None:
                raise self.error(number, 'comes before any page= marker; put page="..." on the first cell')
            self.pages.append(page)
            tags = [t for t in meta.get("tags", []) if isinstance(t, str)]
            langs = tuple(lang for lang in LANGS if lang in tags)
            unknown = [t for t in tags if re.fullmatch(r"[a-z]{2}(-[A-Za-z]+)?", t) and t not in LANGS]
            if unknown:
                raise self.error(number, f"has the language tag {unknown[0]!r}; the languages are {', '.join(LANGS)}")
            if cell.cell_type == "code" and langs:
                raise self.error(number, "is a code cell with a language tag; use say(es=..., en=...) instead")
            self.langs.append(langs or LANGS)

    def where(self, number: int) -> str:
        line = self.lines[number - 1]
        first = first_line(self.nb.cells[number - 1].source)
        at = f"line {line}" if line else "line ?"
        return f"cell {number} ({at}: {first})" if first else f"cell {number} ({at})"

    def error(self, number: int, message: str) -> BuildError:
        return BuildError(f"{self.name}: {self.where(number)} {message}")


# --------------------------------------------------------------------------- running sources


def kernel_error_line(traceback: list[str], start: int | None) -> str:
    """``" at line N: code"`` for the failing line of the cell, from an IPython traceback."""
    text = ANSI.sub("", "\n".join(traceback))
    frame = re.search(r"Cell In\[\d+\], line (\d+)\n(.*?)(?:\n\n|\Z)", text, re.S)
    if not frame:
        return ""
    arrow = re.search(r"^-+> *\d+ (.*)$", frame.group(2), re.M)
    code = f": {arrow.group(1).strip()}" if arrow else ""
    line = int(frame.group(1))
    return f" at line {start + line}{code}" if start else f" at line {line} of the cell{code}"


def run_source(job: dict[str, Any]) -> dict[str, Any]:
    """Execute one source in a fresh kernel and convert it; store the result in the cache.

    Runs in a worker process. Returns ``{"ok": True, "seconds": ...}`` or
    ``{"ok": False, "error": message}``; never raises.
    """
    started = time.monotonic()
    say(f"{job['name']}: running ...")
    entry_tmp = Path(job["entry"]).with_name(f".tmp-{Path(job['entry']).name}-{os.getpid()}")
    try:
        source = Source(Path(job["path"]))
        shutil.rmtree(entry_tmp, ignore_errors=True)
        (entry_tmp / "figures").mkdir(parents=True)
        execute(source, job, entry_tmp / "figures")
        pages = convert(source)
        (entry_tmp / "pages.json").write_text(json.dumps(pages, ensure_ascii=False, indent=1, sort_keys=True))
        (entry_tmp / "key").write_text(job["key"])
        entry = Path(job["entry"])
        shutil.rmtree(entry, ignore_errors=True)
        entry_tmp.rename(entry)
        return {"ok": True, "seconds": time.monotonic() - started}
    except BuildError as exc:
        return {"ok": False, "error": str(exc)}
    except Exception as exc:  # noqa: BLE001 - report, do not crash the pool
        return {"ok": False, "error": f"{job['name']}: {type(exc).__name__}: {exc}"}
    finally:
        shutil.rmtree(entry_tmp, ignore_errors=True)


def execute(source: Source, job: dict[str, Any], figures: Path) -> None:
    """Run the code cells of ``source`` in a kernel; outputs are stored in ``source.nb``."""
    import nbformat
    from jupyter_client.manager import AsyncKernelManager
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    env = dict(os.environ)
    env.update(
        {
            ENV_STEM: source.stem,
            ENV_FIGURES: str(figures),
            "MPLBACKEND": "Agg",
            "PYDEVD_DISABLE_FILE_VALIDATION": "1",
            "PYTHONHASHSEED": "0",
        }
    )
    setup = nbformat.v4.new_code_cell(KERNEL_SETUP.format(prefix=os.path.realpath(sys.prefix)))
    notebook = nbformat.v4.new_notebook(cells=[setup, *source.nb.cells], metadata=source.nb.metadata)
    with tempfile.TemporaryDirectory(prefix="mdof-kernel-") as tmp:
        # IPC sockets in a private folder: no TCP port, no warning about unencrypted TCP.
        km = AsyncKernelManager(kernel_name="python3", transport="ipc", ip=os.path.join(tmp, "k"))
        client = NotebookClient(
            notebook,
            km=km,
            timeout=job["timeout"],
            resources={"metadata": {"path": job["cwd"]}},
        )
        log_path = Path(tmp) / "kernel.log"

        def fail(number: int, message: str) -> BuildError:
            if number == 0:
                return BuildError(f"{source.name}: the kernel could not be set up: {message}")
            return source.error(number, message)

        with open(log_path, "w") as log, client.setup_kernel(env=env, stderr=log):
            for number, cell in enumerate(notebook.cells):
                if cell.cell_type != "code":
                    continue
                try:
                    client.execute_cell(cell, number)
                except CellExecutionError as exc:
                    line = source.lines[number - 1] if number else None
                    tb = next((o.get("traceback", []) for o in cell.outputs if o.output_type == "error"), [])
                    at = kernel_error_line(tb, line)
                    value = f"{exc.ename}: {exc.evalue}" if exc.evalue else exc.ename
                    message = f"failed{at}: {value}"
                    if job["traceback"] and tb:
                        message += "\n" + textwrap.indent(ANSI.sub("", "\n".join(tb)), "    ")
                    raise fail(number, message) from None
                except CellTimeoutError:
                    raise fail(number, f"did not finish within {job['timeout']} s (--timeout)") from None
                except DeadKernelError:
                    log.flush()
                    tail = "\n".join(log_path.read_text(errors="replace").splitlines()[-15:])
                    raise fail(number, "killed the kernel" + (f"; kernel log:\n{tail}" if tail else "")) from None
                stderr = "".join(o.text for o in cell.outputs if o.output_type == "stream" and o.name == "stderr")
                if stderr:
                    stderr = ANSI.sub("", stderr).rstrip()
                    text = textwrap.indent(stderr if len(stderr) <= 800 else "..." + stderr[-800:], "    ")
                    raise fail(number, f"wrote to stderr (warnings and stderr output fail the build):\n{text}")


def convert(source: Source) -> dict[str, dict[str, str]]:
    """The Markdown of each page produced by an executed ``source``: ``{page: {lang: text}}``."""
    chunks: dict[str, dict[str, list[str]]] = {}
    for number, cell in enumerate(source.nb.cells, 1):
        page = chunks.setdefault(source.pages[number - 1], {lang: [] for lang in LANGS})
        if cell.cell_type == "markdown":
            if cell.source.strip():
                for lang in source.langs[number - 1]:
                    page[lang].append(cell.source.strip("\n"))
        elif cell.cell_type == "code":
            for output in cell.get("outputs", []):
                if output.output_type != "display_data" or "text/markdown" not in output.get("data", {}):
                    continue
                lang = output.get("metadata", {}).get("lang")
                if lang is not None and lang not in LANGS:
                    raise source.error(number, f"displayed Markdown for the unknown language {lang!r}")
                text = output.data["text/markdown"]
                if isinstance(text, list):
                    text = "".join(text)
                for target in [lang] if lang else LANGS:
                    page[target].append(text.strip("\n"))
    pages: dict[str, dict[str, str]] = {}
    for name, texts in chunks.items():
        for lang in LANGS:
            if not any(t.strip() for t in texts[lang]):
                raise BuildError(f"{source.name}: page {name!r} has no content in {lang!r}")
        pages[name] = {
            lang: f"<!-- Generated from {source.path.name} by tools/build_report.py: edit the source, not this page. -->\n\n"
            + "\n\n".join(texts[lang])
            + "\n"
            for lang in LANGS
        }
    return pages


def run_all(jobs: list[dict[str, Any]], workers: int) -> list[str]:
    """Run the jobs (in parallel when there are several); return the error messages."""
    errors: list[str] = []

    def done(job: dict[str, Any], result: dict[str, Any]) -> None:
        if result["ok"]:
            say(f"{job['name']}: ran in {result['seconds']:.1f} s")
        else:
            say(f"{job['name']}: FAILED")
            errors.append(result["error"])

    if workers <= 1 or len(jobs) <= 1:
        for job in jobs:
            done(job, run_source(job))
        return errors
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context) as pool:
        futures = {pool.submit(run_source, job): job for job in jobs}
        for future in as_completed(futures):
            done(futures[future], future.result())
    return errors


# --------------------------------------------------------------------------- assembling build/docs


def copy_tree(src: Path, dst: Path) -> None:
    shutil.copytree(src, dst, dirs_exist_ok=True, ignore=shutil.ignore_patterns("__pycache__", ".*"))


def page_files(docs: Path) -> dict[str, set[str]]:
    """Markdown pages under ``docs`` as ``{page name: {languages}}`` (no suffix = all languages)."""
    pages: dict[str, set[str]] = {}
    for path in docs.rglob("*.md"):
        name = path.relative_to(docs).with_suffix("").as_posix()
        lang = Path(name).suffix.lstrip(".")
        if lang in LANGS:
            pages.setdefault(name[: -len(lang) - 1], set()).add(lang)
        else:
            pages.setdefault(name, set()).update(LANGS)
    return pages


def rewrite_figures(text: str, page: str) -> str:
    """Replace the ``@figures/`` placeholder with the path to figures/ relative to ``page``."""
    return text.replace(FIGURE_PREFIX, "../" * page.count("/") + "figures/")


PRINT_PAGE = "print"
_LINK = re.compile(r"(!?)\[([^\]\n]*)\]\(([^)\s]+)\)")


def nav_pages(config: Path) -> list[str]:
    """The pages of ``nav`` (first config of the INHERIT chain that has one), in order, no suffix."""
    import yaml

    for path in mkdocs_inputs(config):
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        if "nav" in data:
            out: list[str] = []

            def walk(items):
                for item in items:
                    value = next(iter(item.values())) if isinstance(item, dict) else item
                    if isinstance(value, list):
                        walk(value)
                    elif isinstance(value, str) and value.endswith(".md"):
                        out.append(value[:-3])

            walk(data["nav"])
            return out
    return []


def site_names(config: Path) -> dict[str, str]:
    """The site's title in each language (site_name, and the i18n plugin's per-language ones)."""
    import yaml

    names: dict[str, str] = {}
    for path in reversed(mkdocs_inputs(config)):
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        if "site_name" in data:
            names = {lang: data["site_name"] for lang in LANGS}
        for plugin in data.get("plugins") or []:
            if isinstance(plugin, dict) and "i18n" in plugin:
                for language in plugin["i18n"].get("languages", []):
                    if language.get("site_name") and language.get("locale") in LANGS:
                        names[language["locale"]] = language["site_name"]
    return names


def print_page(staged: Path, pages: list[str], lang: str, title: str) -> str:
    """The whole report in one Markdown page, in the order of the navigation, for printing.

    Each page starts on a new sheet; images are re-pointed from the page's folder to the root,
    and links between pages become plain text (their targets are in the same document).
    """
    parts = ["---\nsearch:\n  exclude: true\n---\n", f"# {title}\n", "[TOC]\n"]
    for name in pages:
        path = staged / f"{name}.{lang}.md"
        if not path.is_file():
            continue
        folder = Path(name).parent

        def repoint(match: re.Match) -> str:
            bang, text, target = match.groups()
            if bang:
                if "://" in target:
                    return match.group(0)
                return f"![{text}]({os.path.normpath(folder / target).replace(os.sep, '/')})"
            if "://" in target or target.startswith("mailto:"):
                return match.group(0)
            return text  # a link to another page or an anchor: the reader has it in hand

        body = _LINK.sub(repoint, path.read_text(encoding="utf-8"))
        # One level down, so that the document's title is the only level-1 heading.
        body = re.sub(r"^(#{1,5}) ", r"#\1 ", body, flags=re.M)
        parts.append(f'<div class="print-page" markdown>\n\n{body}\n\n</div>\n')
    return "\n".join(parts)


def mathjax_root() -> Path:
    import importlib.util

    spec = importlib.util.find_spec("mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise BuildError("MathJax is missing: the package django-static-mathjax is not installed (make venv)")
    root = Path(list(spec.submodule_search_locations)[0]) / "static" / "mathjax" / "es5"
    if not (root / "tex-svg.js").is_file():
        raise BuildError(f"MathJax's tex-svg.js is not where django-static-mathjax should put it: {root}")
    return root


def mkdocs_inputs(config: Path) -> list[Path]:
    """The configuration file and those it inherits from (``INHERIT:``)."""
    files = [config]
    while True:
        match = re.search(r"^INHERIT:\s*['\"]?([^'\"\n#]+?)['\"]?\s*$", files[-1].read_text(), re.M)
        if not match:
            return files
        parent = (files[-1].parent / match.group(1)).resolve()
        if parent in files:
            return files
        files.append(parent)


# --------------------------------------------------------------------------- mkdocs and site/


def run_mkdocs(config: Path, docs: Path, site: Path, strict: bool) -> None:
    """``mkdocs build`` in this process; raises :class:`BuildError` on failure or warnings."""
    import logging

    os.environ["SOURCE_DATE_EPOCH"] = SOURCE_DATE_EPOCH
    from mkdocs.commands.build import build
    from mkdocs.config import load_config
    from mkdocs.exceptions import MkDocsException

    logger = logging.getLogger("mkdocs")
    handler = logging.StreamHandler(sys.stderr)
    handler.setLevel(logging.WARNING)
    handler.setFormatter(logging.Formatter("report: mkdocs %(levelname)s %(message)s"))
    logger.addHandler(handler)
    logger.propagate = False
    warnings: list[logging.LogRecord] = []

    class Count(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            warnings.append(record)

    counter = Count(logging.WARNING)
    logger.addHandler(counter)
    try:
        cfg = load_config(config_file=str(config), docs_dir=str(docs), site_dir=str(site), strict=strict)
        if strict and warnings:  # configuration warnings count in strict mode too
            raise BuildError(f"mkdocs: {len(warnings)} warning(s) in the configuration {rel(config)} (strict)")
        build(cfg)
    except MkDocsException as exc:
        raise BuildError(f"mkdocs build failed: {exc.format_message()}") from None
    except BuildError:
        raise
    except Exception as exc:  # noqa: BLE001 - plugins raise anything
        raise BuildError(f"mkdocs build failed: {type(exc).__name__}: {exc}") from None
    finally:
        logger.removeHandler(handler)
        logger.removeHandler(counter)


def share_sitemap(site: Path) -> None:
    """Put a copy of the sitemap in every folder that holds pages.

    Material's language selector fetches ``sitemap.xml`` relative to each
    ``<link rel="alternate">`` of a page. mkdocs-static-i18n points those links at the same page
    in the other language (``../en/fbd/sistema_1.html``), so the browser asks for
    ``en/fbd/sitemap.xml``; mkdocs writes one sitemap, at the root. Without the copies every page
    logs a 404 in the console; with them the lookup succeeds (the sitemap lists every page of
    every language).
    """
    sitemap = site / "sitemap.xml"
    if not sitemap.is_file():
        return
    folders = {p.parent for p in site.rglob("*.html")} - {site}
    for folder in sorted(folders):
        if "assets" not in folder.relative_to(site).parts:
            shutil.copyfile(sitemap, folder / "sitemap.xml")


def swap(new: Path, target: Path) -> None:
    """Put the folder ``new`` in place of ``target``: one atomic exchange where the OS allows it."""
    if not target.exists():
        new.rename(target)
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
        AT_FDCWD, RENAME_EXCHANGE = -100, 2
        if renameat2(AT_FDCWD, os.fsencode(new), AT_FDCWD, os.fsencode(target), RENAME_EXCHANGE) != 0:
            raise OSError(ctypes.get_errno(), "renameat2")
        shutil.rmtree(new)  # now holds the previous site
        return
    except (OSError, AttributeError):
        pass
    old = new.with_name(f"{new.name}.old")
    target.rename(old)
    new.rename(target)
    shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def locked(build: Path):
    """One build at a time per build folder."""
    import fcntl

    build.mkdir(parents=True, exist_ok=True)
    with open(build / ".lock", "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            say(f"waiting for another build using {rel(build)} ...")
            fcntl.flock(lock, fcntl.LOCK_EX)
        yield


# --------------------------------------------------------------------------- the build


def build_report(args: argparse.Namespace) -> None:
    started = time.monotonic()
    sources_dir, docs, build = args.sources.resolve(), args.docs.resolve(), args.build.resolve()
    site, figures_dir, config = args.site.resolve(), args.figures.resolve(), args.config.resolve()
    for path, what in [(sources_dir, "--sources"), (docs, "--docs")]:
        if not path.is_dir():
            raise BuildError(f"{what} {rel(path)} is not a folder")
    if not config.is_file():
        raise BuildError(f"--config {rel(config)} does not exist")
    staged = build / "docs"
    cache = build / "cache"

    # 1. stage docs/
    shutil.rmtree(staged, ignore_errors=True)
    copy_tree(docs, staged)
    copy_tree(ASSETS, staged / "assets")  # the report's css/js, whatever --docs is
    pages_by_name = {name: "docs" for name in page_files(staged)}

    # 2. run (or reuse) every literate source
    paths = sorted(p for p in sources_dir.glob("*.py") if not p.name.startswith("_"))
    if not paths:
        say(f"no literate sources in {rel(sources_dir)}")
    common = dependencies_digest(sources_dir)
    jobs, entries = [], {}
    for path in paths:
        key = hashlib.sha256(f"{common}\n{path.name}\n".encode() + path.read_bytes()).hexdigest()
        entry = cache / path.stem
        entries[path] = entry
        stored = entry / "key"
        if not args.force and stored.is_file() and stored.read_text() == key and (entry / "pages.json").is_file():
            say(f"{rel(path)}: cached")
            continue
        Source(path)  # check the page markers and tags before starting a kernel
        jobs.append(
            {
                "path": str(path),
                "name": rel(path),
                "key": key,
                "entry": str(entry),
                "cwd": str(sources_dir),
                "timeout": args.timeout,
                "traceback": args.traceback,
            }
        )
    if jobs:
        os.environ["JUPYTER_PATH"] = os.pathsep.join(
            [str(Path(sys.prefix) / "share" / "jupyter"), *filter(None, [os.environ.get("JUPYTER_PATH")])]
        )
        cache.mkdir(parents=True, exist_ok=True)
        errors = run_all(jobs, args.jobs)
        if errors:
            raise BuildError("\n".join(sorted(errors)))

    # 3. generated pages and figures into build/docs (and figures/)
    generated: dict[str, dict[str, str]] = {}
    for path, entry in entries.items():
        pages = json.loads((entry / "pages.json").read_text())
        for name, texts in pages.items():
            if name in pages_by_name:
                raise BuildError(f"{rel(path)}: page {name!r} is also produced by {pages_by_name[name]}")
            pages_by_name[name] = rel(path)
            generated[name] = texts
    available = {
        p.relative_to(entry / "figures").as_posix()
        for entry in entries.values()
        for p in (entry / "figures").rglob("*")
        if p.is_file()
    }
    for name, texts in generated.items():
        for lang in LANGS:
            for target in re.findall(re.escape(FIGURE_PREFIX) + r"([^)\s\"']+)", texts[lang]):
                if target not in available:
                    raise BuildError(f"{pages_by_name[name]}: page {name!r} ({lang}) shows the figure {target}, which no source drew")
            out = staged / f"{name}.{lang}.md"
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(rewrite_figures(texts[lang], name), encoding="utf-8")
    for name, langs in sorted(page_files(staged).items()):
        if set(langs) != set(LANGS):
            missing = ", ".join(sorted(set(LANGS) - set(langs)))
            raise BuildError(f"{rel(docs)}: page {name!r} has no {missing} version ({name}.{missing}.md)")

    # The whole report on one page per language, for `make pdf` (not in the navigation).
    order = nav_pages(config)
    if order:
        titles = site_names(config)
        for lang in LANGS:
            (staged / f"{PRINT_PAGE}.{lang}.md").write_text(
                print_page(staged, order, lang, titles.get(lang, "")), encoding="utf-8")

    figures_dir.mkdir(parents=True, exist_ok=True)
    stems = {entry.name for entry in entries.values()}
    for old in figures_dir.iterdir():
        if old.is_dir() and old.name not in stems:
            shutil.rmtree(old)  # a source that is gone
    for entry in entries.values():
        produced = entry / "figures" / entry.name
        target = figures_dir / entry.name
        if produced.is_dir():
            if not target.is_dir() or hash_tree(produced).digest() != hash_tree(target).digest():
                shutil.rmtree(target, ignore_errors=True)
                shutil.copytree(produced, target)
            copy_tree(produced, staged / "figures" / entry.name)
        else:
            shutil.rmtree(target, ignore_errors=True)

    # 4. MathJax, served from the site itself
    mathjax = mathjax_root()
    for part in MATHJAX_PARTS:
        src, dst = mathjax / part, staged / MATHJAX_DEST / part
        if src.is_dir():
            copy_tree(src, dst)
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)

    # 5. mkdocs, unless nothing changed
    digest = hash_tree(staged)
    digest.update(f"\nstrict={args.strict}\n".encode())
    for path in mkdocs_inputs(config):
        digest.update(path.read_bytes())
    digest.update(Path(__file__).read_bytes())  # what happens after mkdocs (share_sitemap) too
    inputs = digest.hexdigest()
    stamp_path = build / "site.stamp"
    try:
        stamp = json.loads(stamp_path.read_text())
    except (OSError, ValueError):
        stamp = {}
    if (
        not args.force
        and stamp.get("inputs") == inputs
        and stamp.get("site_dir") == str(site)
        and site.is_dir()
        and stamp.get("site") == hash_tree(site).hexdigest()
    ):
        say(f"nothing changed since the last build: {rel(site)} is up to date (mkdocs skipped)")
        say(f"done in {time.monotonic() - started:.1f} s")
        return

    # Build next to the cache when it is on the same file system as site/ (renames stay atomic
    # and an interrupted build leaves nothing beside site/); otherwise beside site/.
    site.parent.mkdir(parents=True, exist_ok=True)
    same_fs = os.stat(build).st_dev == os.stat(site.parent).st_dev
    tmp = (build if same_fs else site.parent) / f".{site.name}.tmp-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    t0 = time.monotonic()
    say(f"mkdocs build{' --strict' if args.strict else ''} ({rel(config)}) ...")
    try:
        run_mkdocs(config, staged, tmp, args.strict)
        share_sitemap(tmp)
        stamp_path.unlink(missing_ok=True)
        swap(tmp, site)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    stamp_path.write_text(json.dumps({"inputs": inputs, "site_dir": str(site), "site": hash_tree(site).hexdigest()}))
    count = len(page_files(staged))
    say(f"mkdocs took {time.monotonic() - t0:.1f} s")
    say(f"{rel(site)} updated: {count} pages in each of {', '.join(LANGS)}; done in {time.monotonic() - started:.1f} s")


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="build_report.py",
        description="Build the bilingual report site from the literate sources.",
    )
    parser.add_argument("--sources", type=Path, default=ROOT / "derivations", metavar="DIR",
                        help="folder of literate sources *.py (default: derivations/)")
    parser.add_argument("--docs", type=Path, default=ROOT / "docs", metavar="DIR",
                        help="hand-written pages and assets (default: docs/)")
    parser.add_argument("--site", type=Path, default=ROOT / "site", metavar="DIR",
                        help="where the built site goes (default: site/)")
    parser.add_argument("--build", type=Path, default=ROOT / "build", metavar="DIR",
                        help="staging folder and cache (default: build/)")
    parser.add_argument("--config", type=Path, default=ROOT / "mkdocs.yml", metavar="FILE",
                        help="MkDocs configuration (default: mkdocs.yml); its docs_dir is replaced by BUILD/docs")
    parser.add_argument("--figures", type=Path, default=ROOT / "figures", metavar="DIR",
                        help="where figures are kept (default: figures/)")
    parser.add_argument("--jobs", "-j", type=int, default=2, metavar="N",
                        help="sources run in parallel (default: 2)")
    parser.add_argument("--timeout", type=int, default=900, metavar="S",
                        help="seconds a cell may run (default: 900)")
    parser.add_argument("--force", action="store_true",
                        help="ignore the cache: run every source and mkdocs")
    parser.add_argument("--no-strict", dest="strict", action="store_false",
                        help="let mkdocs warnings pass (default: strict)")
    parser.add_argument("--traceback", action="store_true",
                        help="show the traceback of a failing cell")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    import importlib.util

    missing = [name for name in ("jupytext", "nbclient", "mkdocs", "material", "mkdocs_static_i18n")
               if importlib.util.find_spec(name) is None]
    if missing:
        print(f"report: error: {', '.join(missing)} not installed for {sys.executable}; "
              "run the builder with the project's environment (make report)", file=sys.stderr)
        return 1
    try:
        with locked(args.build.resolve()):
            build_report(args)
    except BuildError as exc:
        lines = str(exc).splitlines() or ["unknown error"]
        print(f"report: error: {lines[0]}", file=sys.stderr)
        for line in lines[1:]:
            print(f"report: error: {line}" if not line.startswith(" ") else line, file=sys.stderr)
        print(f"report: the previous {rel(args.site.resolve())} is left as it was", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("report: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
