"""What a result depends on, and the results kept between builds.

A source's result (its pages and figures) is kept in ``build/cache/<stem>/`` under a *key*: the
sha256 of the source's bytes and of everything else its output depends on
(:func:`dependencies_digest`: the package ``mdof`` — engine, catalogues, this builder —,
``requirements.txt``, ``tools/build_report.py`` and the helpers ``<sources>/_*.py``; and
:func:`source_key`: the model files the source names, ``systems/<stem>.yaml``, or every model
file and the list of systems when it names none, as ``comparison`` and ``results`` do). A
result whose key matches is reused without starting a kernel; editing one model file runs again
only its chapter and the sources that list every system.

An entry is written whole or not at all (:func:`writing`): into a temporary folder beside it,
renamed into place when the run succeeded. The stamp of the site (:func:`site_is_current`,
:func:`write_stamp`) lets a build whose staged pages did not change skip the site engine; the
stamp of its inputs (:func:`site_inputs`, :func:`inputs_are_current`) lets a build with nothing
changed stop before it stages anything, runs anything or imports the engine, Jupytext or SymPy:
the page markers of each source are kept here too (:class:`ParsedSources`), keyed by its bytes.
"""

from __future__ import annotations

import contextlib
import glob
import hashlib
import json
import os
import re
import shutil
from pathlib import Path
from typing import Any, Iterator

import mdof

CACHE_VERSION = "2"  # bump when the format of the cache changes
PACKAGE = Path(mdof.__file__).resolve().parent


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
        try:
            digest.update(hashlib.sha256(path.read_bytes()).digest())
        except FileNotFoundError:  # removed while we looked (an editor's save): the next digest sees it
            digest.update(b"gone")
    return digest


def dependencies_digest(sources: Path, root: Path) -> str:
    """What every source's output depends on besides the source itself (``root``: the project)."""
    digest = hashlib.sha256(f"mdof-report-cache {CACHE_VERSION}\n".encode())
    for label, path in [
        ("engine", PACKAGE),
        ("requirements", root / "requirements.txt"),
        ("builder", root / "tools" / "build_report.py"),
    ]:
        digest.update(f"\n[{label}]\n".encode())
        hash_tree(path, digest)
    digest.update(b"\n[helpers]\n")
    for path in sorted(sources.glob("_*.py")):
        hash_tree(path, digest)
    return digest.hexdigest()


MODEL_NAME = re.compile(r"systems/([A-Za-z0-9_.-]+?\.ya?ml)")


def models_for(text: str, sources: Path) -> list[Path] | None:
    """The model files a source names (``systems/<stem>.yaml``), or ``None``: it names none, so
    it may read every one (it lists the systems)."""
    names = sorted(set(MODEL_NAME.findall(text)))
    return [sources / "systems" / name for name in names] if names else None


def source_key(common: str, path: Path, sources: Path | None = None, plan: str = "") -> str:
    """The key of one source's result: ``common`` (:func:`dependencies_digest`), the source, and
    the model files it depends on (:func:`models_for`; every one, and ``plan``, the list of
    systems and their pages, for a source that names none)."""
    data = path.read_bytes()
    digest = hashlib.sha256(f"{common}\n{path.name}\n".encode() + data)
    if sources is not None:
        models = models_for(data.decode("utf-8", "replace"), sources)
        if models is None:
            folder = sources / "systems"
            models = sorted(folder.glob("*.yaml")) + sorted(folder.glob("*.yml"))
            digest.update(f"\n[plan]\n{plan}\n".encode())
        digest.update(b"\n[systems]\n")
        for model in models:
            digest.update(model.name.encode() + b"\0")
            digest.update(hashlib.sha256(model.read_bytes()).digest() if model.is_file() else b"missing")
    return digest.hexdigest()


# --------------------------------------------------------------------------- entries


def is_current(entry: Path, key: str) -> bool:
    """Whether ``entry`` holds a complete result stored under ``key``."""
    stored = entry / "key"
    return stored.is_file() and stored.read_text() == key and (entry / "pages.json").is_file()


@contextlib.contextmanager
def writing(entry: Path, key: str) -> Iterator[Path]:
    """A fresh folder to write a result into; it replaces ``entry`` when the block succeeds."""
    tmp = entry.with_name(f".tmp-{entry.name}-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    (tmp / "figures").mkdir(parents=True)
    try:
        yield tmp
        (tmp / "key").write_text(key)
        shutil.rmtree(entry, ignore_errors=True)
        tmp.rename(entry)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def figures(entry: Path) -> Path:
    """The folder of an entry where the source's figures go (``<stem>/<name>.<lang>.svg``)."""
    return entry / "figures"


def write_pages(entry: Path, pages: dict[str, dict[str, str]]) -> None:
    (entry / "pages.json").write_text(json.dumps(pages, ensure_ascii=False, indent=1, sort_keys=True))


def notebook(entry: Path) -> Path:
    """The executed notebook of an entry (written by :mod:`mdof.report.execute`)."""
    return entry / "notebook.ipynb"


def read_pages(entry: Path) -> dict[str, dict[str, str]]:
    """``{page: {lang: Markdown}}`` of a stored result."""
    return json.loads((entry / "pages.json").read_text())


# --------------------------------------------------------------------------- the site's stamp


def site_is_current(stamp_path: Path, inputs: str, site: Path) -> bool:
    """Whether ``site`` was built from ``inputs`` (a digest) and has not been touched since."""
    try:
        stamp = json.loads(stamp_path.read_text())
    except (OSError, ValueError):
        return False
    return (
        stamp.get("inputs") == inputs
        and stamp.get("site_dir") == str(site)
        and site.is_dir()
        and stamp.get("site") == hash_tree(site).hexdigest()
    )


def write_stamp(stamp_path: Path, inputs: str, site: Path) -> None:
    stamp_path.write_text(json.dumps({"inputs": inputs, "site_dir": str(site), "site": hash_tree(site).hexdigest()}))


# --------------------------------------------------------------------------- nothing changed


#: The stamp of a build's inputs, beside the site's (:func:`write_inputs_stamp`); a file of its
#: own, so that the site's stamp changes only when the site does (the live preview reloads the
#: open pages when it does).
INPUTS_STAMP = "inputs.stamp"


def site_inputs(common: str, keys: list[tuple[str, str]], plan: str, folders: list[Path],
                files: list[Path], settings: dict[str, Any]) -> str:
    """A digest of everything the site and ``figures/`` are made from, taken before anything is
    staged or run: ``common`` (:func:`dependencies_digest`: the package, the requirements, the
    builder), the sources' keys (``(name, key)``, :func:`source_key`, in order), the list of
    systems and their pages (``plan``), the handwritten pages and assets and the model files
    (``folders``), the configuration and the files it inherits (``files``) and the build's
    ``settings`` (the site engine, strict, the folders). Equal digests, equal site: a build
    whose digest is the last one's has nothing to do (:func:`inputs_are_current`)."""
    digest = hashlib.sha256(f"mdof-report-inputs {CACHE_VERSION}\n{common}\n".encode())
    digest.update(json.dumps(settings, sort_keys=True, default=str).encode())
    for name, key in keys:
        digest.update(f"\n[source] {name} {key}".encode())
    digest.update(f"\n[plan]\n{plan}\n".encode())
    for label, paths in (("folder", folders), ("file", files)):
        for path in paths:
            digest.update(f"\n[{label}] {path}\n".encode())
            hash_tree(path, digest)
    return digest.hexdigest()


def inputs_are_current(build: Path, inputs: str, site: Path, figures: Path) -> bool:
    """Whether the last build had the same ``inputs`` (:func:`site_inputs`) and left ``site``
    (its stamp, :func:`site_is_current`) and ``figures`` as they are now."""
    try:
        stamp = json.loads((build / INPUTS_STAMP).read_text())
    except (OSError, ValueError):
        return False
    return (stamp.get("inputs") == inputs and stamp.get("figures_dir") == str(figures)
            and site_is_current(build / "site.stamp", stamp.get("site_inputs"), site)
            and stamp.get("figures") == hash_tree(figures).hexdigest())


def write_inputs_stamp(build: Path, inputs: str, site_inputs_digest: str, figures: Path) -> None:
    """Record the inputs of a build that succeeded, with the site's own digest (its stamp)."""
    write_whole(build / INPUTS_STAMP, json.dumps({
        "inputs": inputs, "site_inputs": site_inputs_digest, "figures_dir": str(figures),
        "figures": hash_tree(figures).hexdigest()}).encode())


#: The folder, beside the entries, of the sources' parsed page markers (:class:`ParsedSources`).
PARSED = "_parsed"


class ParsedSources:
    """What the builder reads of a file before anything runs, kept in a store
    (``build/cache/_parsed``) under a key of the file's bytes and of ``common`` (the package,
    whose readers read them, and the pinned Jupytext and PyYAML): the page of each cell of a
    literate source (:meth:`pages`; reading a source with Jupytext takes a tenth of a second,
    and discovery reads each one at every build) and the titles of a model file
    (:meth:`titles`; the model reader imports SymPy), and that a model file reads
    (:meth:`checked`). A file that cannot be read is read again (and its error said) at every
    build."""

    def __init__(self, folder: Path, common: str):
        self.store, self.common = Store(Path(folder), ".json"), common

    def _kept(self, kind: str, path: Path, read: Any, valid: Any) -> Any:
        path = Path(path)
        data = path.read_bytes()
        key = hashlib.sha256(f"{kind}\n{self.common}\n{path.name}\n".encode() + data).hexdigest()[:32]
        name = f"{kind}-{path.stem}"
        found = self.store.find(name, key)
        if found is not None:
            try:
                value = json.loads(found.read_text(encoding="utf-8"))
                if valid(value):
                    return value
            except (OSError, ValueError):
                pass
        value = read(path)
        self.store.keep(name, key, json.dumps(value, ensure_ascii=False).encode())
        return value

    def pages(self, path: Path) -> list[str]:
        """The page of each cell of the literate source ``path`` (:class:`mdof.report.sources.Source`)."""
        from mdof.report.sources import Source

        return self._kept("pages", path, lambda p: Source(p).pages,
                          lambda v: isinstance(v, list) and all(isinstance(x, str) for x in v))

    def checked(self, model: Path) -> bool:
        """Whether the model file ``model`` reads (:func:`mdof.report.systems.read_model`): kept
        when it does, so a build reads again only the model files whose bytes changed; a
        :class:`~mdof.model.ModelError` as the reader raises it otherwise."""
        from mdof.report.systems import read_model

        return self._kept("checked", model, read_model, lambda v: v is True)

    def titles(self, model: Path) -> dict[str, str]:
        """The title of the model file ``model`` in each language (:func:`mdof.report.systems.titles_of`)."""
        from mdof.report.systems import titles_of

        return self._kept("titles", model, titles_of,
                          lambda v: isinstance(v, dict) and all(isinstance(x, str) for x in v.values()))


# --------------------------------------------------------------------------- stores


def write_whole(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` whole or not at all: into a temporary file beside it, then
    renamed (two sources may write the same file at once)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


class Store:
    """A folder of files kept between builds, one per name: ``NAME-KEY.SUFFIX``, where the key
    (32 hex digits) is a digest of what the file was made from. Keeping a new file for a name
    drops the older ones, so the folder never holds more than the last of each.

    >>> import tempfile
    >>> s = Store(Path(tempfile.mkdtemp()), ".txt")
    >>> _ = s.keep("a", "0" * 32, b"old"); _ = s.keep("a", "1" * 32, b"new")
    >>> s.find("a", "0" * 32), s.find("a", "1" * 32).read_bytes()
    (None, b'new')
    """

    def __init__(self, folder: Path, suffix: str):
        self.folder, self.suffix = Path(folder), suffix

    def path(self, name: str, key: str) -> Path:
        return self.folder / f"{name}-{key}{self.suffix}"

    def find(self, name: str, key: str) -> Path | None:
        """The file kept for ``name`` under ``key``, or ``None``."""
        path = self.path(name, key)
        return path if path.is_file() else None

    def keep(self, name: str, key: str, data: bytes) -> Path:
        path = self.path(name, key)
        write_whole(path, data)
        # glob's pattern for "a-*" also matches a name "a-b": the full match keeps those
        pattern = re.compile(re.escape(name) + r"-[0-9a-f]{32}" + re.escape(self.suffix))
        for old in self.folder.glob(f"{glob.escape(name)}-*{glob.escape(self.suffix)}"):
            if old != path and pattern.fullmatch(old.name):
                old.unlink(missing_ok=True)
        return path


# --------------------------------------------------------------------------- derivations


#: Set by the builder in each kernel (:mod:`mdof.report.execute`): the folder where
#: :func:`derived` keeps derivations, and the digest of what they depend on besides the model
#: file (:func:`dependencies_digest`).
ENV_DERIVED = "MDOF_DERIVED_DIR"
ENV_DERIVED_KEY = "MDOF_DERIVED_KEY"
DERIVED = "_derived"  # beside the entries; a stem starting with "_" is a helper, never a source
#: The folder, beside the entries, of the SVGs kept between builds (mdof.draw.save_svg), and in
#: it the mathtext each source parsed (:func:`mdof.report.figures.mathtext_record`).
SVG_STORE = "_svg"
#: The folder, beside the entries, of Material's compiled templates (mdof.report.hooks).
JINJA = "_jinja"


def derived(model: str | Path) -> Any:
    """``mdof.derive(model)``, kept between builds for the sources that list every system
    (``comparison``, ``results``): an edit of one model file derives that one again, not all
    of them (the double pendulum alone takes seconds).

    The derivation is pickled under a key of the model file's bytes, the engine and the
    requirements (the digest the builder passes), and Python's version; run outside a build
    (no store), it is ``mdof.derive`` itself. What both sources read (the agreement, the
    linear system, the reactions) is computed before it is stored.
    """
    import pickle
    import sys

    folder, common = os.environ.get(ENV_DERIVED), os.environ.get(ENV_DERIVED_KEY)
    if not folder or not common:
        return mdof.derive(model)
    path = Path(model)
    data = path.read_bytes()
    key = hashlib.sha256(f"{common}\n{sys.version}\n{path.name}\n".encode() + data).hexdigest()[:32]
    store = Store(Path(folder), ".pickle")
    try:
        return pickle.loads(store.path(path.stem, key).read_bytes())
    except (OSError, EOFError, pickle.UnpicklingError, AttributeError, ImportError, TypeError, ValueError):
        pass
    d = mdof.derive(model)
    d.fbd.reactions  # noqa: B018 - a lazy part the summaries read: stored with the rest
    store.keep(path.stem, key, pickle.dumps(d, protocol=pickle.HIGHEST_PROTOCOL))
    return d

