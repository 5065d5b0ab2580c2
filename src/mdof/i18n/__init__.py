"""The report's languages and every word it shows, kept by name, one folder per language.

A language is a folder ``mdof/i18n/<code>/`` holding ``language.yaml`` (its name, its place in
the order, the site's title in it) and any number of catalogues ``<area>.yaml``
(``figures.yaml``, ``report.yaml`` …), each a flat mapping from a key to a text. Adding a
language is adding a folder; adding a word is adding one key to every language's catalogue
of that area (:func:`missing` names what a language lacks, and a test fails on it).

Example::

    >>> from mdof import i18n
    >>> i18n.LANGUAGES
    ('es', 'en')
    >>> i18n.DEFAULT
    'es'
    >>> i18n.language('en')['name']
    'English'
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Mapping

import yaml

#: PyYAML's safe loader, in C when PyYAML was built with libyaml (ten times faster; the same data).
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_HERE = Path(__file__).parent


def _folders() -> list[Path]:
    return [p for p in _HERE.iterdir() if (p / "language.yaml").is_file()]


@lru_cache(maxsize=None)
def _language_file(code: str) -> Mapping:
    return yaml.load((_HERE / code / "language.yaml").read_text(encoding="utf-8"), Loader=_LOADER) or {}


#: Language codes, the default (first) one first: the folders' ``order`` fields, ascending.
LANGUAGES: tuple[str, ...] = tuple(
    p.name for p in sorted(_folders(), key=lambda p: (_language_file(p.name).get("order", 99), p.name)))
#: The default language: the site's root and the language a word falls back to nowhere.
DEFAULT: str = LANGUAGES[0]


def language(code: str) -> Mapping:
    """The description of one language (``name``, ``order``, ``site_name`` …)."""
    check(code)
    return _language_file(code)


def check(code: str) -> str:
    """``code`` itself when it is a known language; a ValueError naming the known ones otherwise."""
    if code not in LANGUAGES:
        raise ValueError(f"unknown language {code!r}; expected one of {', '.join(LANGUAGES)}")
    return code


#: How a computed result (a frequency, a mode's component, an amplitude) is written on the pages
#: and in the figures: four significant figures with their trailing zeros, so that a table or a
#: caption writes every result to one precision (15,60 beside 29,85, not 15,6 beside 29,85).
RESULT = "#.4g"


@lru_cache(maxsize=None)
def number(x: float, lang: str, spec: str = ".4g", math: bool = False) -> str:
    """``x`` as ``lang`` writes it: ``format(x, spec)`` with the language's decimal mark
    (``decimal:`` in its ``language.yaml``; inside math a comma is written ``{,}`` so that TeX
    puts no space after it).

    A power of ten is written as a person writes it, not as ``e-12``, and outside math a
    negative number takes the minus sign (−), not the hyphen:

    >>> number(0.25, "es"), number(0.25, "es", math=True), number(1234.5, "en", ".1f")
    ('0,25', '0{,}25', '1234.5')
    >>> number(4.5e-12, "es", ".1e"), number(4.5e-12, "en", ".1e", math=True), number(-0.5878, "es")
    ('4,5·10⁻¹²', '4.5 \\\\cdot 10^{-12}', '−0,5878')
    >>> number(3.2, "es", ".1e")  # no power of ten when it is 10⁰
    '3,2'

    With :data:`RESULT` (``#``: trailing zeros kept) every result has four significant figures,
    and a whole number no stray point:

    >>> number(15.6, "es", RESULT), number(29.85, "es", RESULT), number(1234.5, "en", RESULT), number(1, "en", RESULT)
    ('15,60', '29,85', '1234', '1.000')
    """
    text = format(float(x), spec)
    mantissa, _, exponent = text.partition("e")
    mantissa = mantissa.rstrip(".")  # '1234.': the alternate form (#) keeps a whole number's point
    mark = str(language(lang).get("decimal", "."))
    if mark != ".":
        mantissa = mantissa.replace(".", "{,}" if (math and mark == ",") else mark)
    power = int(exponent or 0)
    if power:  # 3.2e+00 is 3,2, not 3,2·10⁰
        if math:
            mantissa = rf"{mantissa} \cdot 10^{{{power}}}"
        else:
            mantissa = f"{mantissa}·10{str(power).translate(SUPERSCRIPTS)}"
    if not math and mantissa.startswith("-"):
        mantissa = "−" + mantissa[1:]
    return mantissa


#: Digits and minus as superscripts (powers of ten here, of units in the parameter tables).
SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


@lru_cache(maxsize=None)
def catalogue(area: str, code: str) -> Mapping[str, str]:
    """Every word of one area (``figures``, ``report`` …) in one language."""
    check(code)
    path = _HERE / code / f"{area}.yaml"
    if not path.is_file():
        return {}
    data = yaml.load(path.read_text(encoding="utf-8"), Loader=_LOADER) or {}
    return {str(k): str(v) for k, v in data.items()}


def areas() -> list[str]:
    """The names of the catalogues found in any language."""
    return sorted({p.stem for code in LANGUAGES for p in (_HERE / code).glob("*.yaml")} - {"language"})


def word(area: str, key: str, lang: str) -> str:
    """The text named ``key`` in area ``area``, in ``lang``; a KeyError naming both when absent."""
    words = catalogue(area, lang)
    if key not in words:
        raise KeyError(f"no word '{key}' in mdof/i18n/{lang}/{area}.yaml")
    return words[key]


def missing() -> dict[str, list[str]]:
    """For each language, the ``area:key`` names that another language has and it lacks."""
    out: dict[str, list[str]] = {}
    for area in areas():
        every = set().union(*(catalogue(area, c) for c in LANGUAGES))
        for code in LANGUAGES:
            lack = sorted(every - set(catalogue(area, code)))
            if lack:
                out.setdefault(code, []).extend(f"{area}:{k}" for k in lack)
    return out
