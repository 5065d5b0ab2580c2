"""Reading a model description (YAML text or a mapping) into a :class:`~mdof.model.Model`.

:func:`load_model` (a file), :func:`model_from_text` (YAML text) and :func:`model_from_dict` (a
mapping) check the description one entry at a time and raise :class:`~mdof.errors.ModelError`
naming the file, the entry and the field of the first mistake. Expressions are read by the
whitelist reader :mod:`mdof.expression` (nothing of the text is run); YAML is read without
aliases and with size bounds. The reader builds the :class:`~mdof.model.Model` as it goes and
asks it (its own kinematics) where points are; each joint, element and load kind reads its own
entry (:mod:`mdof.joints`, :mod:`mdof.elements`, :mod:`mdof.loads`). The keys every entry takes
are declared beside the code that reads it (here :data:`SYMBOL`, :data:`BODY`, :data:`POINT`,
:data:`DRAWING`; the kinds' ``KEYS``; :data:`mdof.analysis.KEYS`), gathered by
:func:`model_keys`: a key none of them declares is refused before anything is read
(:func:`mdof.keys.check`), and ``mdof schema`` publishes the same declarations.

    >>> m = model_from_text("coordinates: [x]\\nparameters: [m]\\nbodies: {b: {mass: m, block: {coordinate: x}}}")
    >>> [(j.kind, j.name) for j in m.joints]
    [('surface', 'N_b')]
    >>> model_from_dict({"coordinates": ["x"], "parameters": ["m"], "bodies": {"b": {"mass": "2*q"}}})
    Traceback (most recent call last):
      ...
    mdof.errors.ModelError: <model>: bodies.b: field 'mass': unknown symbol 'q' in '2*q' (declare it under parameters, coordinates or inputs)
"""
from __future__ import annotations

import keyword
import math
from pathlib import Path
from typing import Any

import sympy as sp
import yaml

from . import elements as _elements, keys, loads as _loads, statics as _statics
from .collector import paused_collector
from .errors import ModelError
from .i18n import LANGUAGES
from .expression import FUNCTIONS as _FUNCTIONS, ExpressionError, UnknownName, parse
from .joints import Pin, Surface, entry_keys as _joint_keys, joint_class, latex_name, REGISTRY as JOINTS
from .keys import EXPRESSION, NAME, NULL, NUMBER, PAIR, TEXT, Case, Entry, Names, Variants, quoted, unknown
from .kinematics import column, t
from .latex import problem as latex_problem
from .model import Body, Coordinate, Input, Model, Parameter, Point

#: Largest model file read (bytes): a description of a lumped system is a few kilobytes.
MAX_FILE_BYTES = 256 * 1024
#: The deepest nesting of YAML collections a model file may have (the project's files nest five
#: deep): PyYAML's scanner keeps a possible key per open ``[`` or ``{`` and looks at every one of
#: them at each token, so a line of 50,000 brackets cost it about a second before the composer
#: ran out of stack; past this depth the file is refused at once, with the same words.
MAX_NESTING = 64

_latex_name = latex_name  # the name it had here before

# -- the keys of each entry (mdof.keys), beside the code below that reads them ------------------
#: An entry's words in each language (``es: bloque 1, en: block 1``).
TEXTS = {lang: TEXT for lang in LANGUAGES}
#: ``title:`` and ``description:``: one text for every language, or one per language.
WORDS = Entry(TEXTS, forms=(TEXT,), noun="language", what="a title or description")
#: A parameter, coordinate or input: its LaTeX name and its meaning (or only the LaTeX name).
SYMBOL = Entry({"latex": TEXT, **TEXTS}, forms=(TEXT, NULL), what="a symbol")
#: ``block:``, a body sliding along its coordinate (and the surface it brings).
BLOCK = Entry({"coordinate": NAME, "at": PAIR, "axis": PAIR, "width": EXPRESSION, "height": EXPRESSION,
               "surface": NAME, "surface_latex": TEXT}, required=("coordinate",), what="a block")
#: ``rod:``, a slender rod hanging from a pin (and the pin it brings).
ROD = Entry({"length": EXPRESSION, "pin": NAME, "angle": EXPRESSION, "joint": NAME},
            required=("length", "pin", "angle"), what="a rod")
#: The kinds of ``shape:`` a general body may be drawn as (mdof.draw.shapes.shape_of).
SHAPE_TYPES = ("bar", "block", "bob", "disk", "plate", "rod")
#: ``shape:`` of a general body, for the drawing (mdof.draw.shapes.shape_of reads it).
SHAPE = Entry({"type": {"enum": list(SHAPE_TYPES)}, "radius": EXPRESSION, "width": EXPRESSION,
               "height": EXPRESSION, "length": EXPRESSION}, what="a shape")
#: The sizes of a shape: read as expressions here, so that the drawing never reads a text.
_SIZES = ("radius", "width", "height", "length")
_MASS = Entry({"mass": EXPRESSION, **TEXTS}, required=("mass",))
#: A body, by the way it is given (:meth:`_Reader.read_body`): the first case it matches.
BODY = Variants((
    Case(_MASS + Entry({"block": BLOCK}, what="a block body"), when="block"),
    Case(_MASS + Entry({"rod": ROD, "inertia": EXPRESSION}, what="a rod body"), when="rod"),
    Case(_MASS + Entry({"position": PAIR, "angle": EXPRESSION, "inertia": EXPRESSION, "shape": SHAPE},
                       required=("position", "angle", "inertia"), what="a rotating body"), when="angle"),
    Case(_MASS + Entry({"position": PAIR, "shape": SHAPE}, required=("position",),
                       what="a body without an angle (a particle)")),
))
#: A point on a body (body frame, from G; or a distance along a rod) or on the ground.
POINT = Variants((
    Case(Entry({"body": NAME, "at": PAIR, "along": EXPRESSION}, required=("body",),
               exclusive=(("at", "along"),), what="a point on a body"), when="body"),
    Case(Entry({"at": PAIR, "moves": PAIR}, forms=(PAIR, NULL), what="a ground point")),
))
#: ``drawing:``, the hints of the figures (mdof.draw.frame and mdof.draw.shapes read them).
DRAWING = Entry({"values": Names(NUMBER, among="parameters", noun="parameter"),
                 "displaced": Names(NUMBER, among="coordinates", noun="coordinate"),
                 "block_scale": NUMBER}, what="the drawing")


def model_keys() -> Entry:
    """Every key of a model file: the sections and, in each, the keys of its entries."""
    from .analysis import KEYS as ANALYSIS  # analysis reads the file through load_data below

    def named(entry):
        return Names(entry, lists=True)

    return Entry({
        "name": TEXT, "title": WORDS, "description": WORDS,
        "parameters": named(SYMBOL), "coordinates": named(SYMBOL), "inputs": named(SYMBOL),
        "gravity": {"anyOf": [EXPRESSION, NULL]}, "bodies": named(BODY), "points": named(POINT),
        **{section: named(spec) for section, spec in _elements.KEYS.items()},
        **{section: named(cls.KEYS) for section, cls in _loads.REGISTRY.items()},
        "joints": named(_joint_keys()), "drawing": DRAWING, "analysis": ANALYSIS,
    }, required=("parameters", "coordinates", "bodies"), noun="section", what="a model file")


def schema() -> dict:
    """The JSON Schema of a model file (``mdof schema``), from :func:`model_keys`."""
    return keys.json_schema(model_keys(), "mdof model file",
                            "A planar lumped system for mdof (python -m mdof derive FILE).")


#: The schema's file beside the model files (derivations/systems/), named by the first line
#: ``mdof new`` writes, ``# yaml-language-server: $schema=model.schema.json``.
SCHEMA_FILE = "model.schema.json"


def schema_text() -> str:
    """:func:`schema` as ``mdof schema`` prints it and :data:`SCHEMA_FILE` holds it."""
    import json

    return json.dumps(schema(), indent=2, ensure_ascii=False) + "\n"


def load_model(path: str | Path) -> Model:
    """Read a model file (YAML). Raises :class:`ModelError` on any mistake."""
    path = Path(path)
    return model_from_dict(load_data(path), source=str(path), default_name=path.stem)


def load_data(path: str | Path) -> Any:
    """The raw content of a model file (YAML → plain data), read with the model file's bounds:
    at most :data:`MAX_FILE_BYTES`, UTF-8, no aliases, no deep nesting. Every part that reads a
    model file (the model, its ``analysis:``, the report's titles) reads it through this."""
    path = Path(path)
    name = str(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ModelError(f"the file is {size} bytes long (a model file is at most "
                             f"{MAX_FILE_BYTES} bytes)", file=name)
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelError(f"cannot read the file ({exc.strerror})", file=name) from None
    except UnicodeDecodeError:
        raise ModelError("the file is not UTF-8 text", file=name) from None
    return parse_data(text, name)


class _DuplicateKey(yaml.constructor.ConstructorError):
    """A key given twice in one mapping (YAML itself would keep the last one without a word)."""


class _TooDeep(Exception):
    """Collections nested deeper than :data:`MAX_NESTING`."""


class _DataLoader(yaml.SafeLoader):
    """PyYAML's safe loader without aliases: ``*name`` can repeat a node so that a short file
    expands to millions of nodes, and a model file has no use for it. A mapping that holds a
    key twice (two ``springs:`` sections, two springs ``k1``) is refused: the last would win.
    Collections nested deeper than :data:`MAX_NESTING` are refused as they are read."""

    _depth = 0

    def fetch_flow_collection_start(self, TokenClass):
        if self.flow_level >= MAX_NESTING:  # the scanner reads ahead of the composer
            raise _TooDeep
        super().fetch_flow_collection_start(TokenClass)

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, "YAML aliases (*name) are not allowed in a model file", event.start_mark)
        if self._depth >= MAX_NESTING:  # block collections ("- - - x") too
            raise _TooDeep
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        first: dict = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                line = first.setdefault(key, key_node.start_mark.line + 1)
            except TypeError:  # an unhashable key: the constructor says so
                continue
            if line != key_node.start_mark.line + 1:
                raise _DuplicateKey(None, None, f"the key {key!r} is given twice (first at line {line}; "
                                                "YAML would keep the last one)", key_node.start_mark)
        return super().construct_mapping(node, deep)


def parse_data(text: str, source: str = "<model>") -> Any:
    """YAML text → plain data, with the model file's bounds; :class:`ModelError` otherwise."""
    if len(text.encode("utf-8")) > MAX_FILE_BYTES:
        raise ModelError(f"the text is longer than {MAX_FILE_BYTES} bytes", file=source)
    try:
        return yaml.load(text, Loader=_DataLoader)
    except (RecursionError, _TooDeep):
        raise ModelError("the YAML is nested too deeply", file=source) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "?"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        what = "YAML" if "not allowed" in problem or isinstance(exc, _DuplicateKey) else "malformed YAML"
        raise ModelError(f"{what} at {where}: {problem}", file=source) from None


def model_from_text(text: str, source: str = "<model>", default_name: str = "model") -> Model:
    """Read a model description from YAML text (the file's content). Raises :class:`ModelError`."""
    return model_from_dict(parse_data(text, source), source=source, default_name=default_name)


def model_from_dict(data: Any, source: str = "<model>", default_name: str = "model") -> Model:
    """Build a :class:`Model` from a mapping with the layout of a model file."""
    return _Reader(data, source).read(default_name)


def _simplified(e: sp.Expr) -> sp.Expr:
    """``sympy.simplify(e)``; a rational number is given back at once (it is its simplest form)."""
    return e if e.is_Rational else sp.simplify(e)


class _Reader:
    """Turns the raw mapping into a :class:`Model`, one entry at a time. The model is built
    first (empty) and filled in, so that every question about positions goes to its own
    kinematics."""

    def __init__(self, data: Any, source: str):
        self.source = source
        if not isinstance(data, dict):
            self.fail("the file must hold a mapping (name: …, coordinates: …, bodies: …)")
        self.data = data
        self.names: dict[str, Any] = dict(_FUNCTIONS)
        self.names["t"] = t
        self.coord_syms: list[sp.Symbol] = []
        self._read: dict[str, sp.Expr] = {}          # text → expression (:meth:`expr`)
        self._units: dict[tuple, sp.Matrix] = {}     # (x, y) → unit vector (:meth:`unit`)
        self._positive: set = set()                  # (expression, coordinates) found positive
        self._tex: dict[sp.Expr, str] = {}           # expression → its TeX (:meth:`tex`)

    def _coordinate_set(self) -> frozenset:
        """The coordinates' symbols as a set, built once (not once per entry of a long model)."""
        syms = self.coord_syms
        cache = getattr(self, "_coordinate_cache", None)
        if cache is None or cache[0] is not syms or cache[1] != len(syms):
            cache = self._coordinate_cache = (syms, len(syms), frozenset(syms))
        return cache[2]

    def fail(self, message: str, entry: str | None = None, field: str | None = None):
        raise ModelError(message, file=self.source, entry=entry, field=field)

    # -- scalars ---------------------------------------------------------------------------
    def expr(self, value: Any, entry: str, field: str) -> sp.Expr:
        if isinstance(value, bool) or value is None:
            self.fail(f"expected an expression, got {value!r}", entry, field)
        if isinstance(value, float) and not math.isfinite(value):
            self.fail(f"the number {value!r} is not finite", entry, field)
        if isinstance(value, (int, float)):
            # A number is read as the text it was written as (a decimal is the fraction of its
            # digits, never a constant it approaches) and with the expression reader's bounds.
            value = repr(float(value)) if isinstance(value, float) else str(value)
        if not isinstance(value, str):
            self.fail(f"expected an expression, got {type(value).__name__}", entry, field)
        # A text read once is read again as the same expression (names are only ever added,
        # never rebound): a model repeats "m", "k", "0" in every entry.
        known = self._read.get(value)
        if known is not None:
            return known
        try:
            # A whitelist reader: nothing of the text is run, and the work is bounded.
            out = parse(value, self.names)
        except UnknownName as exc:
            self.fail(f"unknown symbol '{exc.name}' in {quoted(value)} (declare it under parameters, "
                      "coordinates or inputs)", entry, field)
        except ExpressionError as exc:
            self.fail(f"{exc} in {quoted(value)}", entry, field)
        if not isinstance(out, sp.Expr):
            self.fail(f"{value!r} is not a scalar expression", entry, field)
        if out.is_real is False or (out.has(sp.I) and out.is_real is not True):
            # Every quantity of a planar model is real: sqrt(-1) in a position, a direction or a
            # magnitude would pass as an imaginary spring axis or force ("the methods agree").
            # (I·F(t) is not known to be complex, F(t) may vanish: an i left in it is enough.)
            self.fail(f"{quoted(value)} is not real (it is {quoted(sp.sstr(out))})", entry, field)
        self._read[value] = out
        return out

    def vector(self, value: Any, entry: str, field: str) -> sp.Matrix:
        if not (isinstance(value, list) and len(value) == 2):
            self.fail(f"expected a pair [x, y], got {value!r}", entry, field)
        return column(*(self.expr(v, entry, field) for v in value))

    def unit(self, value: Any, entry: str, field: str) -> sp.Matrix:
        key = (tuple((type(x), x) for x in value), self._coordinate_set()) \
            if isinstance(value, list) and all(isinstance(x, (str, int, float)) for x in value) else None
        known = self._units.get(key) if key is not None else None
        if known is not None:
            return known.copy()   # the same direction read again (each block's [1, 0])
        out = self._unit(value, entry, field)
        if key is not None:
            self._units[key] = out.copy()
        return out

    def _unit(self, value: Any, entry: str, field: str) -> sp.Matrix:
        v = self.vector(value, entry, field)
        n = sp.sqrt(sp.simplify(v[0] ** 2 + v[1] ** 2))
        if n == 0:
            self.fail("a direction cannot be the zero vector", entry, field)
        if (v.free_symbols & self._coordinate_set()) or t in v.free_symbols:
            self.fail("a direction must be fixed (no coordinate, no t)", entry, field)
        if n.has(sp.Abs):  # its sense would change with the parameters' values, silently
            self.fail(f"the sense of this direction depends on the parameters (its length is {n}): "
                      "write one whose sense is fixed, e.g. [1, 0], and put a sign in the magnitude",
                      entry, field)
        return (v / n).applyfunc(sp.simplify)

    def positive(self, value: Any, entry: str, field: str, what: str) -> sp.Expr:
        e = self.expr(value, entry, field)
        key = (e, self._coordinate_set())
        if key in self._positive:
            return e
        if e.free_symbols & (self._coordinate_set() | {t}):
            self.fail(f"the {what} must be a constant, not depend on coordinates or time", entry, field)
        if e.is_positive is False or e.is_zero or (e.is_number and not e > 0):
            self.fail(f"the {what} must be positive, got {value!r}", entry, field)
        self._positive.add(key)
        return e

    def mapping(self, key: str, required: bool = True) -> dict:
        value = self.data.get(key)
        if value is None:
            if required:
                self.fail(f"missing section '{key}'", key)
            return {}
        if isinstance(value, list):  # a list of single-key mappings, or of names
            out = {}
            for i, item in enumerate(value):
                if isinstance(item, str):
                    name, entry = item, {}
                elif isinstance(item, dict) and "name" in item:
                    name, entry = str(item["name"]), {k: v for k, v in item.items() if k != "name"}
                else:
                    self.fail("each item needs a 'name'", f"{key}[{i}]")
                if name in out:
                    self.fail(f"the name '{name}' is given twice", f"{key}[{i}]")
                out[name] = entry
            return out
        if not isinstance(value, dict):
            self.fail("expected a mapping of names to entries", key)
        return {str(k): ({} if v is None else v) for k, v in value.items()}

    def entry_dict(self, value: Any, entry: str) -> dict:
        if isinstance(value, str):
            return {"latex": value}
        if not isinstance(value, dict):
            self.fail(f"expected a mapping, got {value!r}", entry)
        return value

    @staticmethod
    def text(d: dict) -> dict[str, str]:
        return {lang: str(d[lang]) for lang in LANGUAGES if lang in d}

    def name_ok(self, name: str, entry: str) -> None:
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name (letters, digits and _)", entry)
        if keyword.iskeyword(name):
            # An expression is read by Python's own parser, where a keyword cannot be a name.
            self.fail(f"'{name}' is a Python keyword, which no expression can use: choose another name "
                      f"(e.g. '{name}_'; its latex can still be anything)", entry)
        if name in self.names and name not in ("t",) and name not in _FUNCTIONS:
            self.fail(f"the name '{name}' is already used", entry)
        if name in _FUNCTIONS or name == "t":
            self.fail(f"the name '{name}' is reserved", entry)

    def size(self, value: Any, entry: str, field: str) -> sp.Expr:
        """A drawn size (a width, a radius): a positive constant, read by the expression reader
        like every other expression of the file (the drawing evaluates it, never the text)."""
        return self.positive(value, entry, field, "size")

    def shape(self, raw: Any, entry: str, default: str) -> dict:
        """A general body's ``shape:``: its type among :data:`SHAPE_TYPES`, its sizes read."""
        if raw is None:
            return {"type": default}
        if not isinstance(raw, dict):
            self.fail("expected a mapping such as {type: disk, radius: R}", entry, "shape")
        kind = str(raw.get("type", default))
        if kind not in SHAPE_TYPES:
            self.fail(unknown("shape type", kind, SHAPE_TYPES), entry, "shape.type")
        if kind == "rod":   # "rod" elsewhere is a rod hung from its pin (rod:); drawn alike, a bar
            kind = "bar"
        return {"type": kind, **{k: self.size(raw[k], entry, f"shape.{k}") for k in _SIZES if k in raw}}

    def identifier(self, name: str, entry: str, field: str | None = None) -> str:
        """An element's, a load's or a joint's name: letters, digits and _, for it becomes a
        symbol and, without a ``latex:``, the TeX of its formulas (:mod:`mdof.latex`)."""
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name (letters, digits and _)", entry, field)
        return name

    def latex(self, raw: dict, entry: str, default: str, key: str = "latex", field: str | None = None) -> str:
        """An entry's ``latex:`` name, ``default`` when absent: TeX from the allowed set only
        (:mod:`mdof.latex`), for it is written into every formula of the pages and figures."""
        if key not in raw:
            return default
        value = raw[key]
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            value = str(value)
        why = latex_problem(value)
        if why is not None:
            self.fail(why, entry, field or key)
        return value

    def tex(self, e: sp.Expr) -> str:
        """``sympy.latex(e)``, written once per expression (a chain's springs all have stiffness k)."""
        known = self._tex.get(e)
        if known is None:
            known = self._tex[e] = sp.latex(e)
        return known

    def point_ref(self, value: Any, entry: str, fld: str) -> str:
        """A point name (or a body name, for its mass centre) that the model knows."""
        if not isinstance(value, str) or (value not in self.model.points and value not in self.model._bodies):
            self.fail(f"unknown point {value!r} (a point or a body name)", entry, fld)
        return value

    # -- sections --------------------------------------------------------------------------
    @paused_collector()   # a long model's many expressions, no cycles among them
    def read(self, default_name: str) -> Model:
        d = self.data
        # Every key of every entry, the analysis's too, before anything is read: a misspelt key
        # would otherwise be a default (K = 0) without a word.
        keys.check(d, model_keys(), [], self.fail, lambda section: set(self.mapping(section, required=False)))
        title = d.get("title", default_name)
        description = d.get("description")
        self.model = model = Model(
            name=str(d.get("name", default_name)),
            title=self.text(title) if isinstance(title, dict) else {lang: str(title) for lang in LANGUAGES},
            description=(self.text(description) if isinstance(description, dict) else
                         {lang: str(description) for lang in LANGUAGES} if description is not None else {}),
            parameters=[], coordinates=[], inputs=[], bodies=[], points={}, elements=[],
            loads=[], joints=[], gravity=None, source=self.source, drawing={})
        for name, raw in self.mapping("parameters").items():
            entry = f"parameters.{name}"
            self.name_ok(name, entry)
            raw = self.entry_dict(raw, entry)
            s = sp.Symbol(name, positive=True)
            model.parameters.append(Parameter(name, s, self.latex(raw, entry, name), self.text(raw)))
            self.names[name] = s
        for name, raw in self.mapping("coordinates").items():
            entry = f"coordinates.{name}"
            self.name_ok(name, entry)
            raw = self.entry_dict(raw, entry)
            c = Coordinate(name, sp.Symbol(name, real=True), sp.Symbol(f"{name}_dot", real=True),
                           sp.Symbol(f"{name}_ddot", real=True), self.latex(raw, entry, name),
                           self.text(raw))
            model.coordinates.append(c)
            self.names[name] = c.q
        if not model.coordinates:
            self.fail("declare at least one coordinate", "coordinates")
        self.coord_syms = model.q
        for name, raw in self.mapping("inputs", required=False).items():
            entry = f"inputs.{name}"
            self.name_ok(name, entry)
            raw = self.entry_dict(raw, entry)
            f = sp.Function(name, real=True)
            model.inputs.append(Input(name, f, self.latex(raw, entry, name), self.text(raw)))
            self.names[name] = f
        if d.get("gravity") is not None:
            model.gravity = self.positive(d["gravity"], "gravity", "gravity", "gravity")

        model.drawing = self.drawing_hints(d.get("drawing"))
        self.read_bodies()
        model.points = {}
        model.index()
        for name, raw in self.mapping("points", required=False).items():
            model.points[name] = self.read_point(name, raw)
        model.index()
        for section, law in _elements.REGISTRY.items():
            for name, raw in self.mapping(section, required=False).items():
                entry = f"{section}.{name}"
                self.identifier(name, entry)
                model.elements.append(_elements.Element.read(self, law, name, self.entry_dict(raw, entry), entry))
        for section, cls in _loads.REGISTRY.items():
            for name, raw in self.mapping(section, required=False).items():
                entry = f"{section}.{name}"
                self.identifier(name, entry)
                model.loads.append(cls.read(self, name, self.entry_dict(raw, entry), entry))
        for name, raw in self.mapping("joints", required=False).items():
            model.joints.append(self.read_joint(name, self.entry_dict(raw, f"joints.{name}")))
        model.index()
        self.check(model)
        # Each spring's static force, from the equilibrium at q = 0 (the weights it carries).
        model.elements, model.statics = _statics.solve(model, self.fail)
        return model

    #: The size a number of the ``drawing:`` section may have: the figures are drawn in the
    #: file's units, and beyond this range matplotlib's coordinates overflow or collapse.
    DRAWING_RANGE = (1e-6, 1e6)

    def drawing_hints(self, raw: Any) -> dict:
        """The ``drawing:`` section, its numbers checked here (read once, by the reader): each
        of ``values`` (parameters, positive) and ``displaced`` (coordinates) a finite real number
        within :data:`DRAWING_RANGE` in size, ``block_scale`` positive and at most 10."""
        if raw is None:
            return {}
        if not isinstance(raw, dict):
            self.fail("expected a mapping (values, displaced, block_scale)", "drawing")
        lo, hi = self.DRAWING_RANGE

        def number(value: Any, entry: str, field: str) -> float:
            e = self.expr(value, entry, field)
            if not (e.is_number and e.is_real):
                self.fail(f"expected a real number, got {value!r}", entry, field)
            return float(e)

        out = dict(raw)
        for section, names in (("values", [p.name for p in self.model.parameters]),
                               ("displaced", [c.name for c in self.model.coordinates])):
            given = raw.get(section)
            if given is None:
                continue
            if not isinstance(given, dict):
                self.fail("expected a mapping of names to numbers", "drawing", section)
            read = {}
            for name, value in given.items():
                entry = f"drawing.{section}"
                if name not in names:
                    self.fail(f"unknown name {name!r} (known: {', '.join(names)})", entry, name)
                v = number(value, entry, name)
                if section == "values" and not v > 0:
                    self.fail(f"a value for drawing must be positive, got {value!r}", entry, name)
                if v != 0 and not lo <= abs(v) <= hi:
                    self.fail(f"{value!r} is outside [{lo:g}, {hi:g}] in size (the figure is drawn in "
                              "these numbers)", entry, name)
                read[name] = v
            out[section] = read
        if raw.get("block_scale") is not None:
            v = number(raw["block_scale"], "drawing", "block_scale")
            if not 0 < v <= 10:
                self.fail(f"the block scale must be positive and at most 10, got {raw['block_scale']!r}",
                          "drawing", "block_scale")
            out["block_scale"] = v
        return out

    def axis(self, raw: dict, a: str, b: str, entry: str) -> sp.Matrix:
        """An element's line of action: ``axis`` if given, else from ``a`` to ``b`` at rest."""
        if "axis" in raw:
            return self.unit(raw["axis"], entry, "axis")
        m = self.model
        # Entry by entry (2 × 1 sympy matrices cost more than their arithmetic).
        rb, ra = m.position(b), m.position(a)
        # (A rational number is simplified already: a chain's ends two units apart need no
        # simplify, which costs more than the rest of the reading.)
        d = [_simplified(m.at_rest(rb[k]) - m.at_rest(ra[k])) for k in (0, 1)]
        if d[0] == 0 and d[1] == 0:
            self.fail("the two ends coincide at equilibrium: give the line of action as 'axis'", entry, "between")
        n = sp.sqrt(_simplified(d[0] ** 2 + d[1] ** 2))
        return column(*(_simplified(x / n) for x in d))

    def read_point(self, name: str, raw: Any) -> Point:
        entry = f"points.{name}"
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name", entry)
        if name in self.model._bodies:
            self.fail(f"the name '{name}' is already a body's", entry)
        raw = self.entry_dict(raw, entry) if not isinstance(raw, list) else {"at": raw}
        body = raw.get("body")
        if body is None:
            local = self.vector(raw.get("at", [0, 0]), entry, "at")
            if local.free_symbols & self._coordinate_set():
                self.fail("a ground point cannot depend on coordinates", entry, "at")
            moves = self.vector(raw["moves"], entry, "moves") if "moves" in raw else None
            return Point(name, None, local, moves)
        b = self.model._bodies.get(body) if isinstance(body, str) else None
        if b is None:
            self.fail(f"unknown body {body!r}", entry, "body")
        if "along" in raw:
            if b.shape.get("type") != "rod":
                self.fail("'along' is for rods; give 'at' (body frame, from G)", entry, "along")
            s = self.expr(raw["along"], entry, "along")
            local = sp.Matrix([0, b.shape["length"] / 2 - s])
        else:
            local = self.vector(raw.get("at", [0, 0]), entry, "at")
        if local.free_symbols & (self._coordinate_set() | {t}):
            self.fail("a body point is fixed on the body (no coordinate, no t)", entry, "at")
        return Point(name, body, local)

    def read_bodies(self) -> None:
        model = self.model
        raw_bodies = self.mapping("bodies")
        if not raw_bodies:
            self.fail("declare at least one body", "bodies")
        pending = dict(raw_bodies)
        # Rods pinned at another body's point need that body first: read in dependency order.
        for _ in range(len(pending) + 1):
            for name in list(pending):
                raw = pending[name]
                entry = f"bodies.{name}"
                if not isinstance(raw, dict):
                    self.fail("expected a mapping", entry)
                rod = raw.get("rod")
                if isinstance(rod, dict) and isinstance(rod.get("pin"), str):
                    owner = self._point_owner(rod["pin"])
                    if owner is not None and owner not in model._bodies:
                        if owner not in raw_bodies:
                            self.fail(f"unknown body {owner!r} for point {rod['pin']!r}", entry, "rod.pin")
                        continue  # its pin's body is read first
                self.read_body(name, raw)
                del pending[name]
            if not pending:
                break
        if pending:
            self.fail("rods pinned to each other in a loop", f"bodies.{next(iter(pending))}", "rod.pin")
        order = {n: i for i, n in enumerate(raw_bodies)}
        model.bodies.sort(key=lambda b: order[b.name])
        model.index()

    def _point_owner(self, pin: str) -> str | None:
        """The body a declared point is on (None for the ground or an undeclared point)."""
        raw = (self.data.get("points") or {}).get(pin) if isinstance(self.data.get("points"), dict) else None
        return str(raw["body"]) if isinstance(raw, dict) and raw.get("body") else None

    def add_body(self, body: Body, *joints) -> None:
        self.model.bodies.append(body)
        self.model.joints.extend(joints)
        self.model.index_body(body)   # not index(): rebuilding it for each body is O(n²)

    def read_body(self, name: str, raw: dict) -> None:
        """One body, and the joint its helper (block, rod) brings with it."""
        entry = f"bodies.{name}"
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name", entry)
        if name == _elements.GROUND:
            self.fail(f"the name '{name}' is reserved for the fixed frame (twist: [{name}, body])", entry)
        if "mass" not in raw:
            self.fail("missing the mass", entry, "mass")
        m = self.positive(raw["mass"], entry, "mass", "mass")
        text = self.text(raw)
        if "block" in raw:
            blk = raw["block"]
            if not isinstance(blk, dict) or "coordinate" not in blk:
                self.fail("a block needs its coordinate: block: {coordinate: x1}", entry, "block")
            q = self.names.get(str(blk["coordinate"]))
            if q not in self._coordinate_set():
                self.fail(f"unknown coordinate {blk['coordinate']!r}", entry, "block.coordinate")
            at = self.vector(blk.get("at", [0, 0]), entry, "block.at")
            axis = self.unit(blk.get("axis", [1, 0]), entry, "block.axis")
            shape = {"type": "block", "width": self.size(blk.get("width", 1), entry, "block.width"),
                     "height": self.size(blk.get("height", 0.8), entry, "block.height")}
            # at + axis q, entry by entry; a zero component of the axis adds nothing (0 · q would
            # ask sympy whether q is finite, the costliest step of reading a long chain's block).
            position = column(*(a + u * q if u != 0 else a for a, u in zip(at, axis)))
            body = Body(name, "particle", m, sp.S.Zero, position, sp.S.Zero, shape, text)
            jname = self.identifier(str(blk.get("surface", f"N_{name}")), entry, "block.surface")
            normal = column(-axis[1], axis[0])
            return self.add_body(body, Surface.build(jname, name, name, normal,
                                                     self.latex(blk, entry, latex_name(jname), "surface_latex", "block.surface_latex")))
        if "rod" in raw:
            rod = raw["rod"]
            if not isinstance(rod, dict):
                self.fail("a rod needs {length, pin, angle}", entry, "rod")
            for key in ("length", "pin", "angle"):
                if key not in rod:
                    self.fail(f"a rod needs its {key}", entry, f"rod.{key}")
            Lr = self.positive(rod["length"], entry, "rod.length", "length")
            φ = self.expr(rod["angle"], entry, "rod.angle")
            pin = str(rod["pin"])
            raw_points = self.data.get("points") or {}
            if not (isinstance(raw_points, dict) and pin in raw_points):
                self.fail(f"unknown point {pin!r} (declare it under points)", entry, "rod.pin")
            self.model.points[pin] = self.read_point(pin, raw_points[pin])
            self.model.index()
            # Hanging rod: from the pin, the rod points along (sin φ, −cos φ).
            u = sp.Matrix([sp.sin(φ), -sp.cos(φ)])
            position = (self.model.position(pin) + Lr / 2 * u).applyfunc(sp.expand)
            inertia = m * Lr ** 2 / 12
            if "inertia" in raw:
                inertia = self.positive(raw["inertia"], entry, "inertia", "moment of inertia")
            shape = {"type": "rod", "length": Lr, "pin": pin}
            body = Body(name, "rigid", m, inertia, position, φ, shape, text)
            return self.add_body(body, Pin.build(self.identifier(str(rod.get("joint", pin)), entry, "rod.joint"), name, pin))
        if "position" not in raw:
            self.fail("give 'position' (and 'angle', 'inertia'), or use a helper: block, rod", entry, "position")
        position = self.vector(raw["position"], entry, "position")
        if "angle" in raw:
            φ = self.expr(raw["angle"], entry, "angle")
            if "inertia" not in raw:
                self.fail("a rotating body needs its centroidal moment of inertia", entry, "inertia")
            inertia = self.positive(raw["inertia"], entry, "inertia", "moment of inertia")
            shape = self.shape(raw.get("shape"), entry, "plate")
            return self.add_body(Body(name, "rigid", m, inertia, position, φ, shape, text))
        shape = self.shape(raw.get("shape"), entry, "block")
        return self.add_body(Body(name, "particle", m, sp.S.Zero, position, sp.S.Zero, shape, text))

    def read_joint(self, name: str, raw: dict):
        entry = f"joints.{name}"
        self.identifier(name, entry)
        kind = raw.get("type")
        cls = joint_class(kind)
        if cls is None:
            self.fail(f"unknown joint type {kind!r} ({', '.join(JOINTS)})", entry, "type")
        body, at = cls.subject(self, name, raw)  # body and at (a gear pair reads its bodies)
        return cls.read(self, name, raw, body, at)

    # -- whole-model checks ------------------------------------------------------------------
    def check(self, model: Model) -> None:
        used = set()
        for b in model.bodies:
            used |= b.position.free_symbols | sp.sympify(b.angle).free_symbols
        for p in model.points.values():
            if p.moves is not None:
                used |= p.moves.free_symbols
        for c in model.coordinates:
            if c.q not in used:
                self.fail("no body moves with this coordinate", f"coordinates.{c.name}")
        # An angle is a function of the coordinates, with parameters (a wheel turns by −x/R)
        # and prescribed inputs in it, but not of t directly.
        allowed = self._coordinate_set() | {p.symbol for p in model.parameters}
        for b in model.bodies:
            angle = sp.sympify(b.angle).xreplace({i.expr: sp.Dummy() for i in model.inputs})
            extra = {s for s in angle.free_symbols if not isinstance(s, sp.Dummy)} - allowed
            if extra:
                self.fail("the angle may depend on coordinates, parameters and inputs only (it holds "
                          f"{', '.join(sorted(map(str, extra)))})", f"bodies.{b.name}", "angle")
        self.check_generated_names(model)
        for j in model.joints:
            j.check(model)

    def check_generated_names(self, model: Model) -> None:
        """A declared name must not be one the engine writes itself: the rates ``<q>_dot``,
        ``<q>_ddot`` of a coordinate and the reactions of the joints (N_b of block b's floor).
        Either would be one symbol for two quantities."""
        declared = {p.name: f"parameters.{p.name}" for p in model.parameters}
        declared.update({c.name: f"coordinates.{c.name}" for c in model.coordinates})
        declared.update({i.name: f"inputs.{i.name}" for i in model.inputs})
        for c in model.coordinates:
            for s in (c.qd, c.qdd):
                if s.name in declared:
                    self.fail(f"the name '{s.name}' is a rate the engine writes for coordinate '{c.name}' "
                              f"({c.qd.name}, {c.qdd.name}): choose another name", declared[s.name])
        for j in model.joints:
            for R in j.reactions:
                if R.name in declared:
                    self.fail(f"the name '{R.name}' is a reaction the engine writes (joint '{j.name}' on body "
                              f"'{j.body}'): choose another name, or give the joint another one",
                              declared[R.name])
