"""A MkDocs hook (named in mkdocs.yml): each language searches its own pages, online and from disk.

mkdocs-static-i18n builds one search index for the whole site, both languages in it, so the
Spanish site found English pages first. After the build this hook splits it: ``search/`` keeps
the default language's pages and ``<lang>/search/`` each other language's, with locations
relative to that language's root; and each page of another language points Material's ``base``
(where the search index is fetched from) at its language's root.

Opened from disk (``file://``) a browser fetches no JSON and starts no web worker, so Material's
``offline`` plugin (enabled in mkdocs.yml) makes the page load ``search/search_index.js``
(``var __index = …``, the index as a script) instead, and runs the search worker in an iframe
through the ``iframe-worker`` shim (vendored in ``docs/assets/javascripts/iframe-worker/``,
named in ``extra.polyfills``). The plugin writes that script from the whole-site index only;
this hook writes one per language, from the same split data as the JSON, and therefore runs
after the plugin (priority -150, below the plugin's and mkdocs-static-i18n's -100).

Snippets are the pages' text with TeX turned into plain Unicode (:func:`plain`): ``\\mathcal{L}``
is ℒ, not the rod's length L, ``\\dot\\theta`` is θ̇, ``\\tfrac L2`` is L/2. Bytes stay
reproducible.
"""
from __future__ import annotations

import json
import os
import re
import unicodedata
from pathlib import Path

from mdof.report.hooks import event_priority, outermost

from mdof.i18n import DEFAULT, LANGUAGES

_BASE = re.compile(r'("base": ")([^"]*)(")')
_DISPLAY = re.compile(r"\\\[.*?\\\]|\$\$.*?\$\$", re.S)
_INLINE = re.compile(r"\\\((.*?)\\\)", re.S)


# --------------------------------------------------------------------------- TeX to plain text

_GREEK = dict(zip("alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi omicron pi rho "
                  "sigma tau upsilon phi chi psi omega".split(), "αβγδεζηθικλμνξοπρστυφχψω"))
_SYMBOLS = {
    **_GREEK, **{name.capitalize(): letter.upper() for name, letter in _GREEK.items()},
    "varepsilon": "ε", "vartheta": "ϑ", "varphi": "φ", "varrho": "ϱ", "varsigma": "ς", "ell": "ℓ",
    "sum": "Σ", "prod": "Π", "int": "∫", "partial": "∂", "nabla": "∇", "infty": "∞",
    "approx": "≈", "equiv": "≡", "sim": "∼", "propto": "∝", "neq": "≠", "ne": "≠", "le": "≤", "leq": "≤",
    "ge": "≥", "geq": "≥", "ll": "≪", "gg": "≫", "pm": "±", "mp": "∓", "cdot": "·", "times": "×",
    "div": "÷", "circ": "∘", "to": "→", "rightarrow": "→", "Rightarrow": "⇒", "leftarrow": "←",
    "dots": "…", "ldots": "…", "cdots": "⋯", "vert": "|", "lvert": "|", "rvert": "|", "|": "‖",
    "prime": "′", "langle": "⟨", "rangle": "⟩", "{": "{", "}": "}", "%": "%", "_": "_", "#": "#",
    ",": " ", ";": " ", ":": " ", " ": " ", "quad": " ", "qquad": " ", "!": "", "\\": " ",
}
#: Typefaces and sizes: only their argument (or nothing) is shown.
_WRAPPERS = {"mathbf", "mathrm", "mathit", "mathsf", "mathtt", "boldsymbol", "bm", "text", "textrm",
             "textbf", "textit", "operatorname", "mbox"}
_DROPPED = {"left", "right", "big", "Big", "bigg", "Bigg", "displaystyle", "textstyle", "limits"}
_ACCENTS = {"dot": "\u0307", "ddot": "\u0308", "hat": "\u0302", "bar": "\u0304", "tilde": "\u0303",
            "vec": "\u20d7"}
_FRACTIONS = {"frac", "tfrac", "dfrac", "cfrac"}
#: Operator names (\sin …) are shown as words, set off by spaces.
_OPERATORS = set("sin cos tan cot sec csc sinh cosh tanh arcsin arccos arctan exp log ln lg det max min "
                 "lim sup inf arg deg dim ker gcd Re Im".split())
_SUP = dict(zip("0123456789+-=()abcdefghijklmnoprstuvwxyzABDEGHIJKLMNOPRTUVWθ∘′",
                "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁼⁽⁾ᵃᵇᶜᵈᵉᶠᵍʰⁱʲᵏˡᵐⁿᵒᵖʳˢᵗᵘᵛʷˣʸᶻᴬᴮᴰᴱᴳᴴᴵᴶᴷᴸᴹᴺᴼᴾᴿᵀᵁⱽᵂᶿ°′"))
_SUB = dict(zip("0123456789+-=()aehijklmnoprstuvxβγρφχ",
                "₀₁₂₃₄₅₆₇₈₉₊₋₌₍₎ₐₑₕᵢⱼₖₗₘₙₒₚᵣₛₜᵤᵥₓᵦᵧᵨᵩᵪ"))
_TOKEN = re.compile(r"\\([A-Za-z]+|.)|(.)", re.S)


def _script(letter: str) -> str:
    """The calligraphic capital (``\\mathcal{L}`` → ℒ); Unicode keeps some in Letterlike Symbols."""
    for name in (f"MATHEMATICAL SCRIPT CAPITAL {letter}", f"SCRIPT CAPITAL {letter}"):
        try:
            return unicodedata.lookup(name)
        except KeyError:
            pass
    return letter


class _TeX:
    """A small reader of inline TeX: groups, one-token arguments, commands with their arguments."""

    def __init__(self, tex: str):
        self.tokens = [(m.group(1), m.group(2)) for m in _TOKEN.finditer(tex)]
        self.i = 0

    def peek(self):
        return self.tokens[self.i] if self.i < len(self.tokens) else (None, None)

    def until_close(self) -> str:
        out = []
        while self.i < len(self.tokens) and self.peek() != (None, "}"):
            out.append(self.one())
        self.i += 1  # the closing brace, if any
        return "".join(out)

    def argument(self) -> str:
        """A command's or a script's argument: a ``{group}``, a command, or one character."""
        while self.peek()[1] is not None and self.peek()[1].isspace():
            self.i += 1
        return self.one() if self.i < len(self.tokens) else ""

    def one(self) -> str:
        command, char = self.tokens[self.i]
        self.i += 1
        if command is None:
            if char == "{":
                return self.until_close()
            if char in "^_":
                arg = self.argument()
                table = _SUP if char == "^" else _SUB
                if arg and all(c in table for c in arg):
                    return "".join(table[c] for c in arg)
                # No Unicode form (v_G): written as in plain-text mathematics, set off from a
                # letter that follows (I_O θ̇², not I_Oθ̇²).
                command, after = self.peek()
                return char + arg + (" " if command or (after and after.isalnum()) else "")
            return {"~": " ", "\\": ""}.get(char, char)  # a lone backslash at the end: nothing
        if command in _WRAPPERS:
            return self.argument()
        if command in _DROPPED:
            if self.peek() == (None, "."):  # \left. is an invisible delimiter
                self.i += 1
            return ""
        if command in ("mathcal", "mathscr"):
            return "".join(_script(c) for c in self.argument())
        if command in _ACCENTS:
            return unicodedata.normalize("NFC", self.argument() + _ACCENTS[command])
        if command in _FRACTIONS:
            top, bottom = self.argument(), self.argument()
            return f"{_atom(top)}/{_atom(bottom)}"
        if command == "sqrt":
            return "√" + _atom(self.argument())
        if command in _OPERATORS:
            follows = self.peek()
            return f" {command}" if follows[1] in ("(", "|") else f" {command} "
        return _SYMBOLS.get(command, command)  # an unknown command: its name, never a backslash


def _atom(text: str) -> str:
    """``text`` in parentheses when it is more than one term (a fraction's top or bottom)."""
    text = text.strip()
    return f"({text})" if re.search(r"[\s+\-−/=]", text) else text


def tex_text(tex: str) -> str:
    """One inline formula as plain Unicode text: ``\\mathcal{L} = T - V`` → ``ℒ = T - V``."""
    reader = _TeX(tex)
    out = []
    while reader.i < len(reader.tokens):
        out.append(reader.one())
    text = " ".join("".join(out).split())
    text = re.sub(r"\b(%s) \(" % "|".join(sorted(_OPERATORS)), r"\1(", text)  # sin{\left(θ\right)}: sin(θ)
    return re.sub(r"\(\s+", "(", re.sub(r"\s+([),])", r"\1", text))


def plain(text: str) -> str:
    """A search snippet without raw TeX: display formulas dropped, inline ones as plain Unicode."""
    return " ".join(_INLINE.sub(lambda m: tex_text(m.group(1)), _DISPLAY.sub(" ", text)).split())


# --------------------------------------------------------------------------- the split


def split(data: dict) -> dict[str, dict]:
    """The whole-site index as one index per language: ``{lang: index}``, locations relative to
    the language's root, each with its own ``lang`` (so that lunr stems its words)."""
    others = [lang for lang in LANGUAGES if lang != DEFAULT]
    parts: dict[str, list] = {lang: [] for lang in LANGUAGES}
    for doc in data["docs"]:
        lang = next((x for x in others if doc["location"].startswith(f"{x}/")), DEFAULT)
        if lang != DEFAULT:
            doc = dict(doc, location=doc["location"][len(lang) + 1:])
        parts[lang].append(dict(doc, text=plain(doc.get("text", ""))))
    return {lang: dict(data, docs=parts[lang], config=dict(data["config"], lang=[lang])) for lang in LANGUAGES}


def _offline(config) -> bool:
    """Whether Material's offline plugin is on (then each language gets its index as a script)."""
    plugin = config["plugins"].get("material/offline") or config["plugins"].get("offline")
    return plugin is not None and plugin.config.enabled


@event_priority(-150)  # after mkdocs-static-i18n merged the index and the offline plugin wrote it (both -100)
def on_post_build(config, **kwargs):
    if not outermost(config):  # an inner language's build: the index is still partial
        return
    site = Path(config["site_dir"])
    index = site / "search" / "search_index.json"
    if not index.is_file():
        return
    offline = _offline(config)
    for lang, out in split(json.loads(index.read_text(encoding="utf-8"))).items():
        folder = site / "search" if lang == DEFAULT else site / lang / "search"
        folder.mkdir(parents=True, exist_ok=True)
        index_text = json.dumps(out, ensure_ascii=False, separators=(",", ":"))
        (folder / "search_index.json").write_text(index_text, encoding="utf-8")
        if offline:  # the same line the offline plugin writes, for this language's index only
            (folder / "search_index.js").write_text(f"var __index = {index_text}", encoding="utf-8")
        if lang == DEFAULT:
            continue
        root = site / lang
        for page in root.rglob("*.html"):
            text = page.read_text(encoding="utf-8")
            rel = os.path.relpath(root, page.parent).replace(os.sep, "/")
            new = _BASE.sub(lambda m: m.group(1) + rel + m.group(3), text, count=1)
            if new != text:
                page.write_text(new, encoding="utf-8")
