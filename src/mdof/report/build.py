"""The build, stage by stage, and its command line (``tools/build_report.py``, ``make report``).

0. stop at once when nothing the site is made from changed since the last build (the digest of
   the inputs, :func:`mdof.report.cache.site_inputs`: sources, model files, ``docs/``, the
   configuration, the package, the requirements, the switches): nothing is staged or run, and
   neither the site engine, Jupytext nor SymPy is imported (the sources' page markers come from
   the cache, :class:`mdof.report.cache.ParsedSources`);
1. stage ``docs/`` into ``build/docs/`` (a fresh copy each time, :mod:`mdof.report.site`);
2. discover the systems (``<sources>/systems/*.yaml``, :mod:`mdof.report.systems`), read
   each model file (a mistake in one stops the build here, said once, before any kernel
   starts: :func:`mdof.report.systems.check_models`) and write a
   chapter ``build/generated/<stem>.py`` for each one without a source of its own; run every
   literate source ``<sources>/*.py`` (:mod:`mdof.report.sources`) and generated chapter in its own Jupyter
   kernel from this virtual environment, with ``cwd`` = the sources folder
   (:mod:`mdof.report.execute`), unless the cache holds its result (:mod:`mdof.report.cache`);
3. write the pages they produced, ``<page>.<lang>.md``, into ``build/docs``, each system's
   downloads (:mod:`mdof.report.downloads`), figures into ``build/docs/figures/`` (and into
   ``figures/<stem>/`` once the site is in place); the navigation from the systems (unless the
   MkDocs configuration has a ``nav:``), and the print page of each language;
4. give the site's pages the screen form of the formulas broken by hand for paper
   (:mod:`mdof.report.screen`; the print pages keep the rows); MathJax is vendored under
   ``docs/assets/javascripts/mathjax/`` and staged with the other assets;
5. the site engine's build (:mod:`mdof.report.engine`: MkDocs, or ProperDocs with ``--engine
   properdocs``), strict, into a temporary folder, swapped for ``site/`` atomically, unless
   neither ``build/docs`` nor the configuration changed since the last build.

Any failure stops the build with one message and leaves the previous ``site/`` and
``figures/`` untouched. The output is reproducible byte for byte (``SOURCE_DATE_EPOCH`` is
fixed, figures are saved deterministically).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any

from mdof.i18n import LANGUAGES
from mdof.report import cache, downloads, engine as engines, execute, figures, screen, site, sources, systems
from mdof.report.messages import BuildError, rel, say


def run_sources(sources_dir: Path, cache_dir: Path, args: argparse.Namespace,
                generated: list[Path] = (), plan: str = "", common: str | None = None,
                first: Any = None) -> dict[Path, Path]:
    """Run every source whose result is not cached; ``{source: its cache entry}``.

    ``generated`` are the chapters written for model files alone (:mod:`mdof.report.systems`);
    they run like the sources, from the sources folder. ``plan`` is the list of systems (what
    the sources that list every system depend on); ``common`` the dependencies' digest
    (:func:`mdof.report.cache.dependencies_digest`), when the caller has taken it; ``first``
    the live preview's first pages of the new chapters (:class:`mdof.report.first_pages.FirstPages`).
    """
    paths = all_sources(sources_dir, generated)
    if not paths:
        say(f"no literate sources in {rel(sources_dir)}")
    common = common or cache.dependencies_digest(sources_dir, args.root)
    pool = getattr(args, "pool", None)  # the live preview's warm kernels (mdof.report.execute)
    if pool is not None:
        pool.prepare(str(sources_dir), common)
    store = cache_dir / cache.DERIVED
    if args.force:
        import shutil

        shutil.rmtree(store, ignore_errors=True)  # --force derives everything again
        shutil.rmtree(cache_dir / cache.SVG_STORE, ignore_errors=True)  # and renders every figure
    jobs: list[dict[str, Any]] = []
    entries: dict[Path, Path] = {}
    for path in paths:
        key = cache.source_key(common, path, sources_dir, plan)
        entry = entries[path] = cache_dir / path.stem
        if not args.force and cache.is_current(entry, key):
            say(f"{rel(path)}: cached")
            continue
        sources.Source(path)  # check the page markers and tags before starting a kernel
        jobs.append({"path": str(path), "name": rel(path), "key": key, "entry": str(entry),
                     "cwd": str(sources_dir), "common": common, "timeout": args.timeout,
                     "traceback": args.traceback,
                     "env": {cache.ENV_DERIVED: str(store), cache.ENV_DERIVED_KEY: common,
                             sources.ENV_SVG_STORE: str(cache_dir / cache.SVG_STORE)}})
    if jobs and first is not None:  # a chapter never run before is new to the site
        new = [Path(job["path"]) for job in jobs if Path(job["path"]) in generated and not Path(job["entry"]).exists()]
        first.plan(new, [Path(job["path"]) for job in jobs if Path(job["path"]) not in new], entries)
        for job in jobs:
            job.update(first.hooks(Path(job["path"])))
    if jobs:
        share = str(Path(sys.prefix) / "share" / "jupyter")
        path_list = [p for p in os.environ.get("JUPYTER_PATH", "").split(os.pathsep) if p]
        if share not in path_list:  # once: a long-lived builder (make serve) runs many builds
            os.environ["JUPYTER_PATH"] = os.pathsep.join([share, *path_list])
        cache_dir.mkdir(parents=True, exist_ok=True)
        errors = execute.run_all(jobs, args.jobs, pool)
        if pool is not None:  # the next kernels parse ahead the labels these sources drew
            pool.prime = [str(figures.mathtext_record(cache_dir / cache.SVG_STORE, Path(job["path"]).stem))
                          for job in jobs]
        if errors:
            raise BuildError("\n".join(sorted(errors)))
    return entries


def all_sources(sources_dir: Path, generated: list[Path] = ()) -> list[Path]:
    """The sources a build runs: the literate sources of the folder and the generated chapters."""
    return sorted([*sources.find(sources_dir), *generated], key=lambda p: p.stem)


def build_report(args: argparse.Namespace) -> None:
    started = time.monotonic()
    engine = engines.named(args.engine)
    sources_dir, docs, build = args.sources.resolve(), args.docs.resolve(), args.build.resolve()
    site_dir, figures_dir, config_path = args.site.resolve(), args.figures.resolve(), args.config.resolve()
    for path, what in [(sources_dir, "--sources"), (docs, "--docs")]:
        if not path.is_dir():
            raise BuildError(f"{what} {rel(path)} is not a folder")
    if not config_path.is_file():
        raise BuildError(f"--config {rel(config_path)} does not exist")
    staged = build / "docs"
    tmp = scratch_site(build, site_dir)

    # The systems first: a model file discovery cannot take stops the build before it writes.
    common = cache.dependencies_digest(sources_dir, args.root)
    pool = getattr(args, "pool", None)  # the live preview's warm kernels: ready for the next edit
    if pool is not None:  # even when this build finds nothing changed
        pool.prepare(str(sources_dir), common)
    parsed = cache.ParsedSources(build / "cache" / cache.PARSED, common)
    found = systems.discover(sources_dir, docs, parsed)

    # 0. nothing changed: stop here (the inputs' digest is the last build's, site/ and figures/
    #    are as it left them)
    generated_sources = systems.write_generated(found, build / "generated")
    plan = systems.plan_text(found)
    config_files = site.config_files(config_path)
    inputs = None
    if config_files is not None:
        keys = [(rel(path), cache.source_key(common, path, sources_dir, plan))
                for path in all_sources(sources_dir, generated_sources)]
        settings = {"engine": engine.name, "strict": args.strict, "sources": sources_dir, "docs": docs,
                    "site": site_dir, "figures": figures_dir}
        inputs = cache.site_inputs(common, keys, plan, [docs, args.root / "docs" / "assets", sources_dir / "systems"],
                                   config_files, settings)
        if not args.force and cache.inputs_are_current(build, inputs, site_dir, figures_dir):
            for name, _ in keys:
                say(f"{name}: cached")
            say(f"nothing changed since the last build: {rel(site_dir)} is up to date ({engine.name} skipped)")
            say(f"done in {time.monotonic() - started:.1f} s")
            return

    # Every model file read before a kernel starts: a mistake in one is said once, not by each
    # source that reads it (only the files whose bytes changed since they last read well)
    systems.check_models(found, parsed)

    # 1. stage docs/ (in the live preview, while the sources run: a copy waits on the disk, a
    #    source on its kernel)
    # 2. the systems: a chapter generated for each model file without a source of its own;
    #    run (or reuse) every literate source
    assets = args.root / "docs" / "assets"
    stamp_path = build / "site.stamp"

    def stage(entries: dict[Path, Path], origin: dict[str, str], print_pages: bool = True) -> Any:
        """3. and 4.: the pages, downloads, print pages (unless not ``print_pages``) and figures of
        ``entries`` into build/docs; the loaded configuration."""
        generated: dict[str, dict[str, str]] = {}
        for path, entry in entries.items():
            for name, texts in cache.read_pages(entry).items():
                if name in origin:
                    raise BuildError(f"{rel(path)}: page {name!r} is also produced by {origin[name]}")
                origin[name] = rel(path)
                generated[name] = texts
        # The navigation first: its chapters number the equations and figures of the whole report.
        navs = systems.navigation(found, set(site.page_files(staged)) | set(generated))
        config = site.load_config(config_path, staged, tmp, args.strict, navs=navs, engine=engine)
        numbers = site.document_numbers(generated, config, origin)
        by_stem = {path.stem: (path, entry) for path, entry in entries.items()}
        for system in found:
            path, entry = by_stem[system.stem]
            downloads.stage(staged, system, path, entry, generated, numbers)
        drawn = {p.relative_to(cache.figures(entry)).as_posix()
                 for entry in entries.values() for p in cache.figures(entry).rglob("*") if p.is_file()}
        site.write_generated(staged, generated, origin, drawn, numbers)
        site.check_languages(staged, docs)
        if print_pages:
            site.write_print_pages(staged, config)
        site.stage_figures(list(entries.values()), staged)
        # 4. the screen form of the formulas broken by hand, on every page but the print pages
        screen.write_screen_forms(staged, skip={f"{site.PRINT_PAGE}.{lang}.md" for lang in LANGUAGES})
        return config

    first = None
    if pool is None:
        origin = site.stage_docs(docs, assets, staged)
        entries = run_sources(sources_dir, build / "cache", args, generated_sources, plan, common)
    else:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(1, thread_name_prefix="mdof-stage") as stager:
            staging = stager.submit(site.stage_docs, docs, assets, staged)
            shown = getattr(args, "shown", None)
            if shown is not None:  # the live preview: a new chapter's first pages ahead of its last
                from mdof.report.first_pages import FirstPages

                def publish_first(entries: dict[Path, Path]) -> Path | None:
                    """The first pages' site in place of site/; the site it replaced, kept aside."""
                    # no print pages: no page links them (make pdf prints the whole site's), and
                    # converting the new chapter's parts of them was a third of the engine's time
                    config = stage(entries, dict(staging.result()), print_pages=False)
                    shutil.rmtree(tmp, ignore_errors=True)
                    # The stamps stay: they hold the digest of the site they were written for, so
                    # the first pages' site is never taken for a built one, and the site put back
                    # after a failure is that site again.
                    before = tmp.with_name(f".{site_dir.name}.before-{os.getpid()}")
                    shutil.rmtree(before, ignore_errors=True)
                    kept: list[Path] = []
                    try:
                        site.run_engine(config, engine)
                        site.swap(tmp, site_dir, lambda old: kept.append(old.rename(before)))
                    finally:
                        shutil.rmtree(tmp, ignore_errors=True)
                    return kept[0] if kept else None

                first = FirstPages({s.stem: s for s in found}, build / "cache", publish_first, shown)
            try:
                entries = run_sources(sources_dir, build / "cache", args, generated_sources, plan, common, first)
            except BaseException:
                staging.exception()  # waited for: the sources' error is the one said
                if first is not None:
                    first.join()
                    first.restore(site_dir)
                raise
            origin = staging.result()
            if first is not None:
                first.join()
    try:
        config = stage(entries, origin)
        # 5. the site engine, unless nothing on the site changed
        digest = cache.hash_tree(staged)
        digest.update(f"\nstrict={args.strict}\nengine={engine.name}\n".encode())
        digest.update(site.config_digest(config_path, engine).encode())
        digest.update(json.dumps(site.effective_navs(config), sort_keys=True).encode())
        cache.hash_tree(cache.PACKAGE / "report", digest)  # the hooks run by the engine, among others
        cache.hash_tree(cache.PACKAGE / "i18n", digest)  # the languages mkdocs.yml takes
        site_inputs = digest.hexdigest()
        if not args.force and cache.site_is_current(stamp_path, site_inputs, site_dir):
            site.update_figures(figures_dir, list(entries.values()))
            if inputs is not None:
                cache.write_inputs_stamp(build, inputs, site_inputs, figures_dir)
            say(f"nothing changed since the last build: {rel(site_dir)} is up to date ({engine.name} skipped)")
            say(f"done in {time.monotonic() - started:.1f} s")
            if first is not None:
                first.discard()
            return

        site_dir.parent.mkdir(parents=True, exist_ok=True)
        shutil.rmtree(tmp, ignore_errors=True)
        t0 = time.monotonic()
        say(f"{engine.name} build{' --strict' if args.strict else ''} ({rel(config_path)}) ...")
        (build / cache.INPUTS_STAMP).unlink(missing_ok=True)
        try:
            site.run_engine(config, engine)
            stamp_path.unlink(missing_ok=True)
            # The previous site, in the live preview, is removed after the reload (a tenth of a
            # second per thousand files): the edit's wait ends with the swap.
            site.swap(tmp, site_dir, site.discard_later if pool is not None else None)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

        def record() -> None:
            """What the next build reads of this one: ``figures/`` and the stamps (the site's digest
            among them, which hashes every file of ``site/``)."""
            site.update_figures(figures_dir, list(entries.values()))
            cache.write_stamp(stamp_path, site_inputs, site_dir)
            if inputs is not None:
                cache.write_inputs_stamp(build, inputs, site_inputs, figures_dir)

        # The live preview reloads the open pages once the new site is in place; the record is
        # nothing they show, so it waits for the preview's answer (args.later; 40–70 ms of hashing
        # and copying on the real site). Until it is written the site counts as not built: a build
        # that stops meanwhile runs the site engine again next time.
        later = getattr(args, "later", None)
        if later is None:
            record()
        else:
            later.append(record)
        count = len(site.page_files(staged))
        say(f"{engine.name} took {time.monotonic() - t0:.1f} s")
        say(f"{rel(site_dir)} updated: {count} pages in each of {', '.join(LANGUAGES)}; done in {time.monotonic() - started:.1f} s")
    except BaseException:
        if first is not None:  # the site from before the edit back in place of its first pages
            first.restore(site_dir)
        raise
    if first is not None:
        first.discard()


def scratch_site(build: Path, site_dir: Path) -> Path:
    """The folder the site engine builds into, swapped for ``site_dir`` after the build: next to
    the cache when it is on the same file system as ``site/`` (renames stay atomic and an
    interrupted build leaves nothing beside ``site/``), otherwise beside ``site/``; named by the
    process (the pages' places in it are the same at every build of a long-lived builder)."""
    site_dir.parent.mkdir(parents=True, exist_ok=True)
    same_fs = os.stat(build).st_dev == os.stat(site_dir.parent).st_dev
    return (build if same_fs else site_dir.parent) / f".{site_dir.name}.tmp-{os.getpid()}"


def warm_engine(args: argparse.Namespace) -> bool:
    """The site engine's build of the staged ``build/docs`` as the last build left it, into the
    scratch folder, its output discarded: for a long-lived builder (``make serve``) whose first
    build found nothing changed, so that the pages its engine converts, indexes and renders are
    in its stores (:mod:`mdof.report.engine`) before the first edit, which then converts and
    renders only what the edit changed. ``site/`` and the stamps are left as they are; whether it
    ran (not without a staged folder, nor when the build folder is busy; a failure says nothing:
    the next build says it)."""
    engine = engines.named(args.engine)
    build, site_dir = args.build.resolve(), args.site.resolve()
    staged, sources_dir = build / "docs", args.sources.resolve()
    if not staged.is_dir() or not args.config.resolve().is_file():
        return False
    try:
        with site.locked(build):
            common = cache.dependencies_digest(sources_dir, args.root)
            found = systems.discover(sources_dir, args.docs.resolve(), cache.ParsedSources(build / "cache" / cache.PARSED, common))
            navs = systems.navigation(found, set(site.page_files(staged)))
            tmp = scratch_site(build, site_dir)
            shutil.rmtree(tmp, ignore_errors=True)
            try:
                with contextlib.redirect_stderr(io.StringIO()):  # its warnings are the next build's to say
                    site.run_engine(site.load_config(args.config.resolve(), staged, tmp, args.strict, navs=navs,
                                                     engine=engine), engine)
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
    except BuildError:
        return False
    return True


def parse_args(argv: list[str] | None = None, root: Path | None = None) -> argparse.Namespace:
    """The command line; ``root`` is the project (default folders), the current folder by default."""
    root = (root or Path.cwd()).resolve()
    parser = argparse.ArgumentParser(
        prog="build_report.py",
        description="Build the bilingual report site from the literate sources.",
    )
    parser.add_argument("--sources", type=Path, default=root / "derivations", metavar="DIR",
                        help="folder of literate sources *.py (default: derivations/)")
    parser.add_argument("--docs", type=Path, default=root / "docs", metavar="DIR",
                        help="hand-written pages and assets (default: docs/)")
    parser.add_argument("--site", type=Path, default=root / "site", metavar="DIR",
                        help="where the built site goes (default: site/)")
    parser.add_argument("--build", type=Path, default=root / "build", metavar="DIR",
                        help="staging folder and cache (default: build/)")
    parser.add_argument("--config", type=Path, default=root / "mkdocs.yml", metavar="FILE",
                        help="the site's configuration (default: mkdocs.yml); its docs_dir is replaced by BUILD/docs")
    parser.add_argument("--engine", choices=list(engines.ENGINES), default=None,
                        help=f"the site engine (default: ${engines.ENV}, else {engines.DEFAULT}); "
                             "properdocs is the maintained fork of MkDocs 1.6")
    parser.add_argument("--figures", type=Path, default=root / "figures", metavar="DIR",
                        help="where figures are kept (default: figures/)")
    parser.add_argument("--jobs", "-j", type=int, default=2, metavar="N",
                        help="sources run in parallel (default: 2)")
    parser.add_argument("--timeout", type=int, default=900, metavar="S",
                        help="seconds a cell may run (default: 900)")
    parser.add_argument("--force", action="store_true",
                        help="ignore the cache: run every source and the site engine")
    parser.add_argument("--no-strict", dest="strict", action="store_false",
                        help="let the site engine's warnings pass (default: strict)")
    parser.add_argument("--traceback", action="store_true",
                        help="show the traceback of a failing cell")
    args = parser.parse_args(argv)
    if args.engine is None:
        try:
            args.engine = engines.named().name
        except BuildError as exc:
            parser.error(f"${engines.ENV}: {exc}")
    args.root = root
    return args


def missing_tools(engine: str | None = None) -> str | None:
    """The error to show when the builder's own packages (with the site ``engine``'s) are not
    installed, or ``None``."""
    import importlib.util

    package = engines.named(engine).package
    missing = [name for name in ("jupytext", "nbclient", package, "material", "mkdocs_static_i18n")
               if importlib.util.find_spec(name) is None]
    if missing:
        return (f"report: error: {', '.join(missing)} not installed for {sys.executable}; "
                "run the builder with the project's environment (make report)")
    return None


def run(args: argparse.Namespace) -> int:
    """One build with its messages (the command line's, and each of the live preview's)."""
    try:
        with site.locked(args.build.resolve()):
            build_report(args)
    except BuildError as exc:
        lines = str(exc).splitlines() or ["unknown error"]
        print(f"report: error: {lines[0]}", file=sys.stderr)
        for line in lines[1:]:
            print(f"report: error: {line}" if not line.startswith(" ") else line, file=sys.stderr)
        print(f"report: the previous {rel(args.site.resolve())} is left as it was", file=sys.stderr, flush=True)
        return 1
    return 0


def main(argv: list[str] | None = None, root: Path | None = None) -> int:
    args = parse_args(argv, root)
    problem = missing_tools(args.engine)
    if problem:
        print(problem, file=sys.stderr)
        return 1
    try:
        return run(args)
    except KeyboardInterrupt:
        print("report: interrupted", file=sys.stderr)
        return 130
