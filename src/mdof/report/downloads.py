"""A system's files: every system's page offers them for download.

For each system (:mod:`mdof.report.systems`) the builder stages ``downloads/<stem>/`` in
``build/docs``:

* ``<stem>.yaml`` -- the model file;
* ``<stem>.py`` -- its chapter's literate source (the generated one for a chapter generated
  from the model file alone);
* ``<stem>.ipynb`` -- the notebook as the build executed it (:func:`mdof.report.execute.portable_notebook`:
  no set-up cell, fixed ids, no times), which reruns in Jupyter with ``mdof`` installed;
* ``<stem>.zip`` -- the three laid out to rerun as they are (``<stem>/<stem>.ipynb``,
  ``<stem>/<stem>.py``, ``<stem>/systems/<stem>.yaml``), with the schema the model file names
  (``systems/model.schema.json``, when it sits beside the model: an editor checks the keys
  offline), with fixed dates (same bytes each build);

and ends every page of the system with a box linking them, in each language.
"""
from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

from mdof.i18n import LANGUAGES
from mdof.report import cache
from mdof.report.systems import System, words

FOLDER = "downloads"
SCHEMA = "model.schema.json"
_EPOCH = (2000, 1, 1, 0, 0, 0)


def files(stem: str) -> dict[str, str]:
    """``{kind: file name}`` of a system's downloads."""
    return {"model": f"{stem}.yaml", "source": f"{stem}.py", "notebook": f"{stem}.ipynb", "bundle": f"{stem}.zip"}


def box(stem: str, page: str, lang: str) -> str:
    """The Markdown box of a system's downloads, as seen from ``page``."""
    base = "../" * page.count("/") + f"{FOLDER}/{stem}/"
    items = "\n".join(f"    - [`{name}`]({base}{name}) — {words(f'download_{kind}', lang)}"
                      for kind, name in files(stem).items())
    # The class "downloads" hides the box on paper (report.css): its links lead to files.
    return f'!!! abstract downloads "{words("downloads_title", lang)}"\n    {words("downloads_intro", lang)}\n\n{items}\n'


def numbered_notebook(path: Path, numbers: dict[str, dict[str, dict]] | None = None) -> str:
    """The stored notebook ``path`` (its labels kept: :func:`mdof.report.execute.portable_notebook`)
    with the numbers of the site's pages (:func:`mdof.report.numbering.resolve_notebook`)."""
    import hashlib

    import nbformat

    from mdof.report import numbering

    text = path.read_text(encoding="utf-8")
    # The numbers are {lang: {page: {(kind, name): number}}} of strings and integers: their repr
    # is all of them.
    key = hashlib.sha256(text.encode()).hexdigest() + hashlib.sha256(repr(numbers).encode()).hexdigest()
    if key not in _NUMBERED:
        nb = nbformat.reads(text, as_version=4)
        found = {(page, lang): by_page[page] for lang, by_page in (numbers or {}).items() for page in by_page}
        numbering.resolve_notebook(nb.cells, found)
        if len(_NUMBERED) >= 64:
            _NUMBERED.clear()
        _NUMBERED[key] = nbformat.writes(nb) + "\n"
    return _NUMBERED[key]


#: :func:`numbered_notebook`'s texts in this process, by the stored notebook and the numbers: the
#: live preview stages every system's downloads at each build, and a notebook whose source did not
#: run and whose numbers did not move is not read, numbered and written out again (the same text).
_NUMBERED: dict[str, str] = {}


def write_bundle(target: Path, stem: str, members: dict[str, Path]) -> None:
    with zipfile.ZipFile(target, "w", compression=zipfile.ZIP_DEFLATED) as bundle:
        for name, path in members.items():
            info = zipfile.ZipInfo(f"{stem}/{name}", date_time=_EPOCH)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            bundle.writestr(info, path.read_bytes())


def stage(staged: Path, system: System, source: Path, entry: Path, pages: dict[str, dict[str, str]],
          numbers: dict[str, dict[str, dict]] | None = None) -> None:
    """Stage ``system``'s downloads and add their box to each of its pages in ``pages``; the
    notebook's equations and figures get the numbers of the pages (``numbers``, the document's:
    :func:`mdof.report.site.document_numbers`; each page's alone when not given)."""
    folder = staged / FOLDER / system.stem
    folder.mkdir(parents=True, exist_ok=True)
    names = files(system.stem)
    shutil.copyfile(system.model, folder / names["model"])
    shutil.copyfile(source, folder / names["source"])
    (folder / names["notebook"]).write_text(numbered_notebook(cache.notebook(entry), numbers), encoding="utf-8")
    members = {
        names["notebook"]: folder / names["notebook"],
        names["source"]: folder / names["source"],
        f"systems/{names['model']}": folder / names["model"],
    }
    # `mdof new` writes a first line naming model.schema.json beside the model: the bundle
    # keeps that name valid once unpacked.
    schema = Path(system.model).parent / SCHEMA
    if schema.is_file():
        members[f"systems/{SCHEMA}"] = schema
    write_bundle(folder / names["bundle"], system.stem, members)
    for page in cache.read_pages(entry):
        texts = pages[page]
        for lang in LANGUAGES:
            texts[lang] = texts[lang].rstrip("\n") + "\n\n" + box(system.stem, page, lang)
