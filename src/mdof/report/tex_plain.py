"""TeX as plain Unicode text: one inline formula as a reader without MathJax sees it
(``\\mathcal{L} = T - V`` → ``ℒ = T - V``, ``\\dot\\theta`` → θ̇, ``\\tfrac L2`` → L/2). Its
users: the search snippets (:mod:`mdof.report.search_split`), a figure's alternative text
(:mod:`mdof.report.figures`) and the model's words that spell one of its symbols
(:func:`mdof.report.narration.symbol_spellings`). A module of its own so that a
literate source, which needs the last two, does not import the site engine's hooks (and MkDocs
with them) for it.

>>> tex_text(r"\\frac{1}{2} m \\dot{x}_{1}^{2}")
'1/2 m ẋ₁²'
"""
from __future__ import annotations

import re
import unicodedata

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
