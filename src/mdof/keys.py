"""The keys of a model file: what each kind of entry accepts, declared once, checked, published.

Every part of the engine that reads an entry of a model file declares, beside the code that
reads it, the keys that entry takes: an :class:`Entry` (its keys, each with the kind of value it
holds, and which are required), a :class:`Names` (a mapping of free names, the parameters or the
bodies, to entries), or :class:`Variants` (an entry whose keys depend on its kind: a joint by its
``type``, a body by its helper). :func:`check` walks a file's raw data along those declarations
and refuses the first key no declaration knows, naming the entry and the field and the closest
known key; :func:`json_schema` turns the same declarations into the JSON Schema that
``mdof schema`` prints, so that the reader and the schema cannot disagree on a key.

The values' kinds are small JSON Schema fragments (:data:`EXPRESSION`, :data:`PAIR` …): the schema
says what an editor can check; the readers check the rest (an expression's symbols, a point's name).

    >>> SPRING = Entry({"between": NAME_PAIR, "stiffness": EXPRESSION}, required=("between", "stiffness"))
    >>> def fail(message, entry, field): raise ValueError(f"{entry}: {field}: {message}")
    >>> check({"between": ["W", "b"], "stiffnes": "k"}, SPRING, ["springs.k1"], fail)
    Traceback (most recent call last):
      ...
    ValueError: springs.k1: stiffnes: unknown key 'stiffnes' (did you mean 'stiffness'?)
    >>> SPRING.schema()["required"]
    ['between', 'stiffness']
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Any, Callable, Mapping

#: An expression: a number, or the text of one (read by :mod:`mdof.expression`).
EXPRESSION: dict = {"type": ["string", "number"]}
#: A number (drawing hints).
NUMBER: dict = {"type": "number"}
#: The name of something the file declares (a point, a body, a coordinate).
NAME: dict = {"type": "string"}
#: Words shown to readers (a title, a meaning) or a LaTeX name.
TEXT: dict = {"type": ["string", "number"]}
#: A vector [x, y] of expressions.
PAIR: dict = {"type": "array", "items": EXPRESSION, "minItems": 2, "maxItems": 2}
#: Two names [a, b] (the ends of an element).
NAME_PAIR: dict = {"type": "array", "items": NAME, "minItems": 2, "maxItems": 2}
#: Nothing (``dampers:`` left empty).
NULL: dict = {"type": "null"}

#: ``fail(message, entry, field)``: how a reader reports a mistake (it raises).
Fail = Callable[[str, "str | None", "str | None"], Any]
#: ``names(section)``: the names a file declares in a section (for :attr:`Names.among`).
Declared = Callable[[str], "set[str]"]


@dataclass(frozen=True)
class Entry:
    """A mapping with fixed keys: ``keys`` maps each key to the kind of its value (a JSON Schema
    fragment, or a nested :class:`Entry`, :class:`Names` or :class:`Variants`). ``required``
    are the keys it cannot do without (the reader says so in its own words; the schema requires
    them). ``forms`` are the other ways the entry may be written (JSON Schema fragments: a bare
    string for a parameter's LaTeX name). ``exclusive`` are groups of keys of which at most one
    may be given. ``what`` names the entry in a message ("a block body"), ``noun`` its keys."""
    keys: Mapping[str, Any]
    required: tuple[str, ...] = ()
    forms: tuple[dict, ...] = ()
    exclusive: tuple[tuple[str, ...], ...] = ()
    what: str = ""
    noun: str = "key"

    def __add__(self, other: "Entry") -> "Entry":
        """This entry's keys and ``other``'s (its ``what`` and ``noun`` win)."""
        return Entry({**self.keys, **other.keys}, tuple(dict.fromkeys(self.required + other.required)),
                     self.forms + other.forms, self.exclusive + other.exclusive,
                     other.what or self.what, other.noun)

    def object_schema(self) -> dict:
        """The schema of the entry written as a mapping (not in its other ``forms``)."""
        props = {key: _schema(value) for key, value in self.keys.items()}
        out: dict = {"type": "object", "properties": props, "additionalProperties": False}
        if self.required:
            out["required"] = list(self.required)
        if self.exclusive:
            out["not"] = {"anyOf": [{"required": [a, b]} for group in self.exclusive
                                    for i, a in enumerate(group) for b in group[i + 1:]]}
        if self.what:
            out["description"] = self.what
        return out

    def schema(self) -> dict:
        return with_forms(self.object_schema(), self.forms)


@dataclass(frozen=True)
class Names:
    """A mapping from names the file chooses to entries (or to values) of one kind. ``among``:
    the names must be those declared in that section of the file (``analysis.values`` holds
    parameters); ``noun`` is what one name is called in a message. ``lists``: the section may
    also be a list of names (``parameters: [m, k]``; the reader also takes a list of entries
    with a ``name``, which the schema leaves out: one way to write an entry, for the editor)."""
    entry: Any
    among: str | None = None
    noun: str = "name"
    lists: bool = False

    def schema(self) -> dict:
        out: dict = {"type": "object", "additionalProperties": _schema(self.entry)}
        return {"anyOf": [out, {"type": "array", "items": NAME}, NULL]} if self.lists else out


@dataclass(frozen=True)
class Case:
    """One kind of a :class:`Variants` entry: chosen when the entry has the key ``when`` (with
    one of the values ``equals``, when given); ``when=None`` is the case of every other entry."""
    entry: Entry
    when: str | None = None
    equals: tuple[str, ...] = ()


@dataclass(frozen=True)
class Variants:
    """An entry whose keys depend on its kind: the first of ``cases`` that matches it. A case's
    keys must leave out the keys that choose the cases before it (then the schema's ``anyOf``
    means the same as the first match: :func:`_choose`). An entry none of the cases matches is
    left to the reader (an unknown joint ``type`` is its message)."""
    cases: tuple[Case, ...]

    def schema(self) -> dict:
        out = []
        for c in self.cases:
            s = c.entry.object_schema()
            if c.equals:
                s["properties"][c.when] = {"enum": list(c.equals)}
            if c.when is not None and c.when not in s.get("required", []):
                s["required"] = [c.when, *s.get("required", [])]
            out.append(with_forms(s, c.entry.forms))
        return {"anyOf": out}


def _choose(spec: Variants, raw: dict) -> Entry | None:
    for c in spec.cases:
        if c.when is None or (c.when in raw and (not c.equals or raw[c.when] in c.equals)):
            return c.entry
    return None


def with_forms(schema: dict, forms: tuple[dict, ...]) -> dict:
    return {"anyOf": [schema, *forms]} if forms else schema


def _schema(value: Any) -> dict:
    return value.schema() if isinstance(value, (Entry, Names, Variants)) else dict(value)


#: Longest key or name quoted whole in a message (a message stays one readable line).
_LONG = 60


def _cut(text: str) -> str:
    return text if len(text) <= _LONG else text[:_LONG] + "…"


def quoted(text: str) -> str:
    """A text of the file quoted for a message, cut when long (a message stays one readable
    line; the reader quotes the values it refuses the same way).

    >>> quoted("2*kk")
    "'2*kk'"
    >>> quoted("x" * 70)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx'… (70 characters)"
    """
    return repr(text) if len(text) <= _LONG else repr(text[:_LONG]) + f"… ({len(text)} characters)"


def unknown(word: str, given: Any, known: list[str] | set[str], what: str = "", listing: str = "") -> str:
    """The message for a key or a name nobody declared, with the closest known one (else the
    known ones, after ``listing``, or what ``what`` takes).

    >>> unknown("key", "axes", ["axis", "at", "width"])
    "unknown key 'axes' (did you mean 'axis'?)"
    >>> unknown("key", "torsional", ["axis", "at"], "a block")
    "unknown key 'torsional' (a block takes: at, axis)"
    >>> unknown("parameter", "q", ["k", "m"], listing="the parameters are")
    "unknown parameter 'q' (the parameters are k, m)"
    """
    text = str(given)
    shown = quoted(text)
    close = difflib.get_close_matches(text, [str(k) for k in known], n=1) if len(text) <= _LONG else []
    if close:
        return f"unknown {word} {shown} (did you mean {close[0]!r}?)"
    lead = listing or (f"{what} takes:" if what else "known:")
    return f"unknown {word} {shown} ({lead} {', '.join(sorted(map(str, known)))})"


def check(raw: Any, spec: Any, path: list[str], fail: Fail, declared: Declared | None = None) -> None:
    """Refuse the first key of ``raw`` (at ``path`` in the file) that ``spec`` does not declare,
    and the first group of exclusive keys given together, through ``fail``. The entry named in
    the message is the path down to the innermost free name (``bodies.b1``; a top-level
    section's own key is its entry), the field the rest (``block.axes``). ``declared`` gives the
    names a file declares, for :attr:`Names.among` (without it those names are not checked).
    What is not a mapping where one is expected is left to the reader, which says so."""
    if isinstance(spec, Variants):
        if isinstance(raw, dict):
            case = _choose(spec, raw)
            if case is not None:
                check(raw, case, path, fail, declared)
    elif isinstance(spec, Entry):
        if not isinstance(raw, dict):
            return
        for key in raw:
            if key not in spec.keys:
                entry, fld = _where(path, _cut(str(key)))
                fail(unknown(spec.noun, key, list(spec.keys), spec.what), entry, fld)
        for group in spec.exclusive:
            given = [k for k in group if k in raw]
            if len(given) > 1:
                entry, fld = _where(path, given[1])
                choice = (f"{group[0]!r} or {group[1]!r}, not both" if len(group) == 2 else
                          f"one of {', '.join(map(repr, group))}, not {' and '.join(map(repr, given))}")
                fail(f"give {choice}", entry, fld)
        for key, value in raw.items():
            check(value, spec.keys[key], [*path, str(key)], fail, declared)
    elif isinstance(spec, Names):
        if isinstance(raw, list) and spec.lists:
            items = [(str(item["name"]), {k: v for k, v in item.items() if k != "name"})
                     for item in raw if isinstance(item, dict) and "name" in item]
        elif isinstance(raw, dict):
            items = [(str(name), value) for name, value in raw.items()]
        else:
            return
        known = declared(spec.among) if (declared and spec.among) else None
        for name, value in items:
            here = [".".join([*path, _cut(name)])]
            if known is not None and name not in known:
                fail(unknown(spec.noun, name, sorted(known), listing=f"the {spec.among} are"), here[0], None)
            check(value, spec.entry, here, fail, declared)


def _where(path: list[str], key: str) -> tuple[str, str | None]:
    """(entry, field) of ``key`` at ``path``: the first part is the entry, the rest the field."""
    parts = [*path, key]
    return parts[0], (".".join(parts[1:]) or None)


def json_schema(spec: Entry, title: str, description: str = "") -> dict:
    """The JSON Schema (draft 2020-12) of a file laid out as ``spec``."""
    out = {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": title}
    if description:
        out["description"] = description
    body = spec.schema()
    body.pop("description", None)
    out.update(body)
    return out

