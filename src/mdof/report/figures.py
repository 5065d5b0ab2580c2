"""The figures of a page: each one drawn once per language, saved as reproducible SVG into the
build's folder (or copied from the store of figures saved before, :mod:`mdof.draw.svg`; or, when
what draws it and what it reads are those of a call drawn before, not drawn at all:
:mod:`mdof.report.figure_inputs`), and
shown with its caption through the output protocol (:func:`mdof.report.literate` ``_emit``);
and where a source's run records the mathtext its figures parsed, for the live preview.

A literate source imports :func:`figure` from :mod:`mdof.report.literate`, which hands it on.
"""
from __future__ import annotations

import contextlib
import json
import os
import re
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from mdof.i18n import LANGUAGES
from mdof.report.literate import ENV_FIGURES, ENV_STEM, ENV_SVG_STORE, FIGURE_PREFIX, _clean, _emit

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")
_saved: set[tuple[str, str]] = set()


def _stem() -> str:
    stem = os.environ.get(ENV_STEM)
    if not stem:
        main = sys.modules.get("__main__")
        stem = Path(getattr(main, "__file__", "untitled")).stem
    return stem


def _figures_dir() -> Path:
    return Path(os.environ.get(ENV_FIGURES) or "figures")


def _alt(caption: str) -> str:
    """A plain-text alternative for an image from its (Markdown) caption: each formula as a
    reader without MathJax reads it (:func:`~mdof.report.tex_plain.tex_text`), so that a screen
    reader says "x₁(0) = 0,01 m", not "x1(0) = 0,01,mathrmm".

    >>> _alt(r"Free response from $x_1(0) = 0{,}01\\,\\mathrm{m}$, with the damping $\\mathbf{C}$")
    'Free response from x₁(0) = 0,01 m, with the damping C'
    """
    from mdof.report.tex_plain import tex_text

    text = re.sub(r"\$([^$]*)\$", lambda formula: tex_text(formula.group(1)), caption)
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
    from mdof.report.checks import require
    from mdof.report.figure_inputs import ENV_FIGURE_INPUTS, ENV_FIGURE_INPUTS_LOG, inputs_key

    kept, context = os.environ.get(ENV_SVG_STORE), os.environ.get(ENV_DERIVED_KEY, "")
    store = Store(Path(kept), ".svg") if kept else None
    if kept:  # a build: every renderer of this kernel shares the parsed labels (same bytes)
        from mdof.draw.svg import share_mathtext

        share_mathtext()
    layouts: dict = {}  # what the first language measured, for the others (mdof.draw.one_layout)
    narrow_layouts: dict = {}
    # Within a build, a figure whose inputs were drawn before is not drawn: every file of the
    # call (each language, its narrow arrangement, the decision to have one) comes from the
    # store under the key of what draw() runs and reads (mdof.report.figure_inputs). One unit:
    # the languages share what the first one measured (one_layout), so a part is never reused.
    mode = os.environ.get(ENV_FIGURE_INPUTS) or "on"
    if mode not in ("on", "off", "check"):
        raise ValueError(f"{ENV_FIGURE_INPUTS}={mode}: use on, off or check")
    key = inputs_key(draw, name, stem, context) if kept and mode != "off" else None
    calls = Store(Path(kept) / "calls", ".json") if key is not None else None
    stored = _stored(calls.find(f"{stem}-{name}", key), name) if key is not None else None
    checking = stored is not None and mode == "check"

    def save(lang: str, variant: str, layouts: dict) -> Path:
        # No full garbage collections of the kernel's heap while drawing (mdof.draw.paused_collector).
        with paused_collector():
            with one_layout(layouts), (narrow_page() if variant else contextlib.nullcontext()):
                fig = draw(lang)
            if not isinstance(fig, Figure):
                raise TypeError(
                    f"figure {name!r}: draw({lang!r}) returned {type(fig).__name__}, "
                    "expected a matplotlib Figure"
                )
            # One reproducible way to save: fixed hash salt and ids, no date (mdof.draw.save_svg);
            # the check renders it whole, never from the store of saved states.
            return save_svg(fig, folder / f"{name}{variant}.{lang}.svg", svg_id=f"{stem}-{name}-{lang}{variant.replace('.', '-')}",
                            store=None if checking else store, context=context)

    if stored is not None and not checking:
        narrow = stored["narrow"]
        for file, text in stored["files"].items():
            (folder / file).write_bytes(text.encode())
        # the labels its draw parsed, in this source's record as if drawn (the next kernels parse them ahead)
        _copied_mathtext.setdefault(stem, []).extend(stored.get("mathtext", []))
    else:
        parsed_before = len(json.loads(_recorded_mathtext())) if key is not None else 0
        # Within a build, a text laid out once (a label, a tick's number) is not laid out again for
        # the other saves of the figure (mdof.draw.text_layout: the same bytes).
        with _shared_text_layout(bool(kept)):
            wide = {lang: save(lang, "", layouts) for lang in LANGUAGES}
            # One decision for every language (the pages of both say the same): a figure wider than a
            # phone's page in any language gets its narrow arrangement in each.
            narrow = _wider_than_a_phone(wide.values())
            drawn = [*wide.values(), *(save(lang, ".narrow", narrow_layouts) for lang in LANGUAGES if narrow)]
        made = {"narrow": narrow, "files": {p.name: p.read_bytes().decode() for p in drawn}}
        if checking:
            require(made == {k: stored[k] for k in made}, system=stem, check="figure inputs",
                    detail=f"figure {name!r} drawn differs from the one stored under the key of its inputs: "
                           f"its draw reads something the key does not see (mdof.report.figure_inputs)")
        elif key is not None:
            made["mathtext"] = json.loads(_recorded_mathtext())[parsed_before:]  # what this call parsed first
            calls.keep(f"{stem}-{name}", key, json.dumps(made, ensure_ascii=False).encode())
    for lang in LANGUAGES:
        _emit(
            f'<figure markdown="span">\n'
            f'{_images(name, stem, lang, _alt(captions[lang]), width, narrow)}\n'
            # The figure's number comes from the builder, page by page (mdof.report.numbering).
            f'<figcaption markdown="span">@@fig:{name} {_clean(captions[lang])}</figcaption>\n'
            f"</figure>",
            lang,
        )
    if os.environ.get(ENV_FIGURE_INPUTS_LOG):  # what each figure call did, for measuring
        with open(os.environ[ENV_FIGURE_INPUTS_LOG], "a", encoding="utf-8") as log:
            outcome = "nokey" if key is None else "checked" if checking else "hit" if stored is not None else "drawn"
            log.write(f"{stem} {name} {outcome}\n")
    if kept:  # the labels parsed so far (and those of the figures copied), for the live preview's next kernels
        from mdof.report.cache import write_whole

        record = _recorded_mathtext()
        if _copied_mathtext.get(stem):
            entries = json.loads(record)
            seen = {json.dumps(e) for e in entries}
            for entry in _copied_mathtext[stem]:
                if json.dumps(entry) not in seen:
                    seen.add(json.dumps(entry))
                    entries.append(entry)
            record = json.dumps(entries, ensure_ascii=False)
        write_whole(mathtext_record(kept, stem), record.encode())


#: The mathtext the figures this process copied from the store had parsed when they were drawn,
#: by source (stem).
_copied_mathtext: dict[str, list] = {}


def _recorded_mathtext() -> str:
    from mdof.draw.svg import recorded_mathtext

    return recorded_mathtext()


def _stored(path: Path | None, name: str) -> dict | None:
    """The files of a figure call kept in the store (:func:`figure`), or ``None`` if there are
    none or they are not whole."""
    if path is None:
        return None
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        files = stored["files"]
        ok = isinstance(stored["narrow"], bool) and isinstance(stored.get("mathtext", []), list) and \
            isinstance(files, dict) and files and all(
            isinstance(k, str) and _FILE.fullmatch(k) and k.startswith(f"{name}.") and isinstance(v, str) for k, v in files.items())
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return stored if ok else None


_FILE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*(\.narrow)?\.[a-z]+\.svg")


def _shared_text_layout(build: bool):
    """The build's cache of laid-out text (:func:`mdof.draw.text_layout.shared_text_layout`), or
    nothing outside a build."""
    if not build:
        return contextlib.nullcontext()
    from mdof.draw.text_layout import shared_text_layout

    return shared_text_layout()


def _wider_than_a_phone(svgs) -> bool:
    """Whether a figure, as saved (one SVG per language), is wider than a phone's page."""
    from mdof.draw.layout import NARROW
    from mdof.draw.svg import width_of

    return any(width_of(svg) > NARROW + 0.2 for svg in svgs)


def _images(name: str, stem: str, lang: str, alt: str, width: str | None, narrow: bool) -> str:
    """The figure's image, and with ``narrow`` (a figure wider than a phone's page) its narrow
    arrangement beside it (drawn within :func:`mdof.draw.layout.narrow_page`, saved as
    ``<name>.narrow.<lang>.svg``): the site's stylesheet shows the narrow one on a narrow screen
    and the wide one elsewhere and on paper (classes ``figure-wide``, ``figure-narrow``).

    Each image is a gallery of its own for the tap-to-enlarge view (glightbox's
    ``data-gallery``): in one gallery for the page, swiping went through the arrangements the
    screen hides, so a phone showed every figure twice."""
    size = f'width="{width}" ' if width else ""
    src = f"{FIGURE_PREFIX}{stem}/{name}.{lang}.svg"
    if not narrow:  # it fits a phone as it is
        return f'![{alt}]({src}){{ {size}data-gallery="{stem}.{name}" }}'
    return (f'![{alt}]({src}){{ {size}.figure-wide data-gallery="{stem}.{name}" }}\n'
            f'![{alt}]({FIGURE_PREFIX}{stem}/{name}.narrow.{lang}.svg){{ {size}.figure-narrow data-gallery="{stem}.{name}.narrow" }}')


def mathtext_record(store: str | Path, stem: str) -> Path:
    """Where a source's run records the mathtext its figures parsed (in the store of saved SVGs;
    :func:`mdof.draw.svg.recorded_mathtext`); the live preview's waiting kernels parse it ahead."""
    return Path(store) / "mathtext" / f"{stem}.json"
