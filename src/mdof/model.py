"""A planar lumped system, described once and read by every route.

A :class:`Model` holds parameters (positive symbols), generalized coordinates,
prescribed inputs (functions of time), bodies with the position of their mass
centre and their rotation in terms of the coordinates, points fixed on a body or
on the ground, springs, dampers, applied forces and moments, joints (which carry
reactions) and uniform gravity. It is built from a YAML file by
:func:`load_model` or from a mapping by :func:`model_from_dict`; both check the
description and raise :class:`ModelError` naming the file, the entry and the
field of the first mistake.

Coordinates are plain symbols (``x1``), their rates ``x1_dot`` and ``x1_ddot``;
time derivatives go through :meth:`Model.dt`, the chain rule over q, q̇ and t,
which keeps expressions small and differentiation fast.

Example — the three-mass chain of the assignment::

    >>> from mdof.model import load_model
    >>> model = load_model("derivations/systems/sistema_1.yaml")   # doctest: +SKIP
    >>> [c.name for c in model.coordinates]                          # doctest: +SKIP
    ['x1', 'x2', 'x3']
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import sympy as sp
import yaml
from .expression import FUNCTIONS as _FUNCTIONS, ExpressionError, UnknownName, parse

t = sp.Symbol("t", real=True)

#: Largest model file read (bytes): a description of a lumped system is a few kilobytes.
MAX_FILE_BYTES = 256 * 1024


class ModelError(ValueError):
    """A model description that cannot be used, with where the mistake is.

    ``str(error)`` reads ``FILE: ENTRY: field 'FIELD': MESSAGE``.
    """

    def __init__(self, message: str, *, file: str | None = None, entry: str | None = None,
                 field: str | None = None):
        self.file, self.entry, self.field, self.message = file, entry, field, message
        super().__init__(str(self))

    def __str__(self) -> str:
        where = [self.file or "<model>"]
        if self.entry:
            where.append(self.entry)
        if self.field:
            where.append(f"field '{self.field}'")
        return ": ".join(where + [self.message])


def derivative(e: sp.Expr, s: sp.Symbol) -> sp.Expr:
    """∂e/∂s for a plain symbol s. It calls the expression's own rule directly: sympy's
    ``diff`` builds and checks a ``Derivative`` object first, which dominates the cost on
    the many small terms of a long chain."""
    if s not in e.free_symbols:
        return sp.S.Zero
    try:
        out = e._eval_derivative(s)
    except (AttributeError, NotImplementedError, TypeError):
        out = None
    return sp.diff(e, s) if out is None else out


def split_accelerations(rows: list[sp.Expr], qdd: list[sp.Symbol]) -> tuple[sp.Matrix, sp.Matrix]:
    """Rows linear in the accelerations, ``row_i = Σ_j M_ij q̈_j − f_i``, as (M, f)."""
    n = len(qdd)
    M, f = sp.zeros(len(rows), n), sp.zeros(len(rows), 1)
    zero = {s: 0 for s in qdd}
    for i, row in enumerate(rows):
        present = row.free_symbols
        for j, s in enumerate(qdd):
            if s in present:
                M[i, j] = sp.expand(derivative(row, s))
        f[i] = sp.expand(-row.xreplace(zero))
    return M, f


def rotation(φ: sp.Expr) -> sp.Matrix:
    """Counter-clockwise rotation matrix of angle φ (2 × 2)."""
    return sp.Matrix([[sp.cos(φ), -sp.sin(φ)], [sp.sin(φ), sp.cos(φ)]])


def cross(r: sp.Matrix, F: sp.Matrix) -> sp.Expr:
    """z component of the planar cross product r × F."""
    return r[0] * F[1] - r[1] * F[0]


@dataclass(frozen=True)
class Parameter:
    name: str
    symbol: sp.Symbol
    latex: str
    text: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Coordinate:
    """A generalized coordinate q with its rate q̇ and acceleration q̈ (plain symbols)."""
    name: str
    q: sp.Symbol
    qd: sp.Symbol
    qdd: sp.Symbol
    latex: str
    text: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Input:
    """A prescribed function of time, such as a force F(t) or a base motion y1(t)."""
    name: str
    function: sp.FunctionClass
    latex: str
    text: Mapping[str, str] = field(default_factory=dict)

    @property
    def expr(self) -> sp.Expr:
        return self.function(t)


@dataclass(frozen=True)
class Body:
    """A particle (``kind='particle'``) or a rigid body (``kind='rigid'``).

    ``position`` is r_G(q, t) (2 × 1) and ``angle`` the counter-clockwise rotation
    φ(q) (zero for a particle); ``inertia`` is the centroidal moment of inertia.
    ``shape`` keeps what a drawing needs (``block`` or ``rod`` with its length).
    """
    name: str
    kind: str
    mass: sp.Expr
    inertia: sp.Expr
    position: sp.Matrix
    angle: sp.Expr
    shape: Mapping[str, Any]
    text: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Point:
    """A point of a body (``local``: body-frame offset from G) or of the ground.

    A ground point sits at ``local`` plus an optional prescribed motion ``moves``.
    """
    name: str
    body: str | None
    local: sp.Matrix
    moves: sp.Matrix | None = None


@dataclass(frozen=True)
class Element:
    """A linear spring (``coefficient`` = stiffness) or viscous damper between two points.

    It acts along the fixed unit vector ``axis`` (from ``a`` to ``b`` at
    equilibrium): elongation δ = axis · (Δr_b − Δr_a), displacements from equilibrium.
    """
    name: str
    kind: str  # "spring" or "damper"
    a: str
    b: str
    coefficient: sp.Expr
    axis: sp.Matrix
    latex: str


@dataclass(frozen=True)
class Load:
    """An applied force ``magnitude · direction`` at a point, or a couple on a body."""
    name: str
    kind: str  # "force" or "moment"
    body: str | None
    point: str | None
    magnitude: sp.Expr
    direction: sp.Matrix | None
    latex: str


@dataclass(frozen=True)
class Joint:
    """A joint that carries reactions.

    ``pin``: ``body`` is pinned at point ``at`` (of the ground or of another body);
    the reaction (R_x, R_y) acts on ``body`` and its opposite on the owner of ``at``.
    ``surface``: a smooth surface or guide pushes ``body`` at point ``at`` along
    the fixed unit ``normal`` with an unknown magnitude N.
    """
    name: str
    kind: str
    body: str
    at: str
    normal: sp.Matrix | None
    reactions: tuple[sp.Symbol, ...]
    latex: tuple[str, ...]


@dataclass
class Model:
    """The whole planar system. Build it with :func:`load_model` or :func:`model_from_dict`."""
    name: str
    title: Mapping[str, str]
    description: Mapping[str, str]
    parameters: list[Parameter]
    coordinates: list[Coordinate]
    inputs: list[Input]
    bodies: list[Body]
    points: dict[str, Point]
    springs: list[Element]
    dampers: list[Element]
    loads: list[Load]
    joints: list[Joint]
    gravity: sp.Expr | None
    source: str = "<model>"
    drawing: Mapping[str, Any] = field(default_factory=dict)

    # -- symbols -------------------------------------------------------------------------
    @property
    def q(self) -> list[sp.Symbol]:
        return [c.q for c in self.coordinates]

    @property
    def qd(self) -> list[sp.Symbol]:
        return [c.qd for c in self.coordinates]

    @property
    def qdd(self) -> list[sp.Symbol]:
        return [c.qdd for c in self.coordinates]

    def body(self, name: str) -> Body:
        return self._bodies[name]

    def __post_init__(self) -> None:
        self._bodies = {b.name: b for b in self.bodies}
        self._positions: dict[str, sp.Matrix] = {}

    @property
    def namespace(self) -> dict[str, Any]:
        """Names → sympy objects, for reading expressions written with the file's names
        (``x1``, ``x1_dot``, ``x1_ddot``, ``F`` as a function of ``t``)."""
        names: dict[str, Any] = dict(_FUNCTIONS)
        names["t"] = t
        names.update({p.name: p.symbol for p in self.parameters})
        for c in self.coordinates:
            names.update({c.name: c.q, c.qd.name: c.qd, c.qdd.name: c.qdd})
        names.update({i.name: i.function for i in self.inputs})
        return names

    def read(self, text: str, evaluate: bool = True) -> sp.Expr:
        """An expression (or ``Matrix([...])``) written with the file's names; with
        ``evaluate=False`` it keeps the written form, for display."""
        return parse(text, self.namespace, evaluate=evaluate, matrices=True)

    @property
    def symbol_names(self) -> dict[sp.Basic, str]:
        """LaTeX names of every symbol, for ``sympy.latex(expr, symbol_names=…)``."""
        names: dict[sp.Basic, str] = {p.symbol: p.latex for p in self.parameters}
        for c in self.coordinates:
            names[c.q] = c.latex
            names[c.qd] = rf"\dot{{{c.latex}}}"
            names[c.qdd] = rf"\ddot{{{c.latex}}}"
        for j in self.joints:
            names.update(zip(j.reactions, j.latex))
        return names

    # -- kinematics ------------------------------------------------------------------------
    def dt(self, expr):
        """Total time derivative of an expression (or matrix) of q, q̇ and t."""
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.dt)
        expr = sp.sympify(expr)
        free = expr.free_symbols
        out = sp.diff(expr, t) if (t in free) else sp.S.Zero
        for c in self.coordinates:
            if c.q in free:
                out += derivative(expr, c.q) * c.qd
            if c.qd in free:
                out += derivative(expr, c.qd) * c.qdd
        return out

    def position(self, point: str) -> sp.Matrix:
        """Position r(q, t) of a named point (a body's name stands for its mass centre)."""
        if point in self._bodies:
            return self._bodies[point].position
        if point not in self._positions:
            p = self.points[point]
            if p.body is None:
                r = p.local + (p.moves if p.moves is not None else sp.zeros(2, 1))
            else:
                b = self._bodies[p.body]
                r = b.position + rotation(b.angle) * p.local
            self._positions[point] = r.applyfunc(sp.expand)
        return self._positions[point]

    def owner(self, point: str) -> str | None:
        """The body a point belongs to (None for the ground)."""
        if point in self._bodies:
            return point
        return self.points[point].body

    def at_rest(self, expr):
        """The value at the equilibrium: q = 0 and every input at zero."""
        zero = {s: 0 for s in self.q}
        zero.update({i.expr: 0 for i in self.inputs})
        # xreplace rebuilds (and so evaluates: sin(0) → 0) and is far faster than subs.
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(lambda e: e.xreplace(zero))
        return sp.sympify(expr).xreplace(zero)

    def elongation(self, element: Element) -> sp.Expr:
        """δ = axis · (Δr_b − Δr_a), measured from the equilibrium."""
        ra, rb = self.position(element.a), self.position(element.b)
        d = (rb - self.at_rest(rb)) - (ra - self.at_rest(ra))
        return sp.expand((element.axis.T * d)[0])


# ----------------------------------------------------------------------------------------
# Reading a description
# ----------------------------------------------------------------------------------------

def load_model(path: str | Path) -> Model:
    """Read a model file (YAML). Raises :class:`ModelError` on any mistake."""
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
    return model_from_text(text, name, path.stem)


class _DataLoader(yaml.SafeLoader):
    """PyYAML's safe loader without aliases: ``*name`` can repeat a node so that a short file
    expands to millions of nodes, and a model file has no use for it."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, "YAML aliases (*name) are not allowed in a model file", event.start_mark)
        return super().compose_node(parent, index)


def model_from_text(text: str, source: str = "<model>", default_name: str = "model") -> Model:
    """Read a model description from YAML text (the file's content). Raises :class:`ModelError`."""
    name = source
    if len(text.encode("utf-8")) > MAX_FILE_BYTES:
        raise ModelError(f"the text is longer than {MAX_FILE_BYTES} bytes", file=name)
    try:
        data = yaml.load(text, Loader=_DataLoader)
    except RecursionError:
        raise ModelError("the YAML is nested too deeply", file=name) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "?"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        what = "YAML" if "not allowed" in problem else "malformed YAML"
        raise ModelError(f"{what} at {where}: {problem}", file=name) from None
    return model_from_dict(data, source=name, default_name=default_name)


class _Reader:
    """Turns the raw mapping into a :class:`Model`, one entry at a time."""

    def __init__(self, data: Any, source: str):
        self.source = source
        if not isinstance(data, dict):
            self.fail("the file must hold a mapping (name: …, coordinates: …, bodies: …)")
        self.data = data
        self.names: dict[str, Any] = dict(_FUNCTIONS)
        self.names["t"] = t

    def fail(self, message: str, entry: str | None = None, field: str | None = None):
        raise ModelError(message, file=self.source, entry=entry, field=field)

    # -- scalars ---------------------------------------------------------------------------
    def expr(self, value: Any, entry: str, field: str) -> sp.Expr:
        if isinstance(value, bool) or value is None:
            self.fail(f"expected an expression, got {value!r}", entry, field)
        if isinstance(value, float) and not math.isfinite(value):
            self.fail(f"the number {value!r} is not finite", entry, field)
        if isinstance(value, (int, float)):
            return sp.nsimplify(value) if isinstance(value, float) else sp.Integer(value)
        if not isinstance(value, str):
            self.fail(f"expected an expression, got {type(value).__name__}", entry, field)
        try:
            # A whitelist reader: nothing of the text is run, and the work is bounded.
            out = parse(value, self.names)
        except UnknownName as exc:
            self.fail(f"unknown symbol '{exc.name}' in {_short(value)} (declare it under parameters, "
                      "coordinates or inputs)", entry, field)
        except ExpressionError as exc:
            self.fail(f"{exc} in {_short(value)}", entry, field)
        if not isinstance(out, sp.Expr):
            self.fail(f"{value!r} is not a scalar expression", entry, field)
        return out

    def vector(self, value: Any, entry: str, field: str) -> sp.Matrix:
        if not (isinstance(value, list) and len(value) == 2):
            self.fail(f"expected a pair [x, y], got {value!r}", entry, field)
        return sp.Matrix([self.expr(v, entry, field) for v in value])

    def unit(self, value: Any, entry: str, field: str) -> sp.Matrix:
        v = self.vector(value, entry, field)
        n = sp.sqrt(sp.simplify(v[0] ** 2 + v[1] ** 2))
        if n == 0:
            self.fail("a direction cannot be the zero vector", entry, field)
        if (v.free_symbols & set(self.coord_syms)) or t in v.free_symbols:
            self.fail("a direction must be fixed (no coordinate, no t)", entry, field)
        return (v / n).applyfunc(sp.simplify)

    def positive(self, value: Any, entry: str, field: str, what: str) -> sp.Expr:
        e = self.expr(value, entry, field)
        if e.free_symbols & (set(self.coord_syms) | {t}):
            self.fail(f"the {what} must be a constant, not depend on coordinates or time", entry, field)
        if e.is_positive is False or e.is_zero or (e.is_number and not e > 0):
            self.fail(f"the {what} must be positive, got {value!r}", entry, field)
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
                    out[item] = {}
                elif isinstance(item, dict) and "name" in item:
                    out[str(item["name"])] = {k: v for k, v in item.items() if k != "name"}
                else:
                    self.fail("each item needs a 'name'", f"{key}[{i}]")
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
        return {lang: str(d[lang]) for lang in ("es", "en") if lang in d}

    def name_ok(self, name: str, entry: str) -> None:
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name (letters, digits and _)", entry)
        if name in self.names and name not in ("t",) and name not in _FUNCTIONS:
            self.fail(f"the name '{name}' is already used", entry)
        if name in _FUNCTIONS or name == "t":
            self.fail(f"the name '{name}' is reserved", entry)

    # -- sections --------------------------------------------------------------------------
    def read(self, default_name: str) -> Model:
        d = self.data
        known = {"name", "title", "description", "parameters", "coordinates", "inputs", "gravity",
                 "bodies", "points", "springs", "dampers", "forces", "moments", "joints", "drawing", "analysis"}
        for key in d:
            if key not in known:
                self.fail(f"unknown section '{key}' (known: {', '.join(sorted(known))})", str(key))
        parameters = []
        for name, raw in self.mapping("parameters").items():
            entry = f"parameters.{name}"
            self.name_ok(name, entry)
            raw = self.entry_dict(raw, entry)
            s = sp.Symbol(name, positive=True)
            parameters.append(Parameter(name, s, str(raw.get("latex", name)), self.text(raw)))
            self.names[name] = s
        coordinates = []
        for name, raw in self.mapping("coordinates").items():
            entry = f"coordinates.{name}"
            self.name_ok(name, entry)
            raw = self.entry_dict(raw, entry)
            c = Coordinate(name, sp.Symbol(name, real=True), sp.Symbol(f"{name}_dot", real=True),
                           sp.Symbol(f"{name}_ddot", real=True), str(raw.get("latex", name)),
                           self.text(raw))
            coordinates.append(c)
            self.names[name] = c.q
        if not coordinates:
            self.fail("declare at least one coordinate", "coordinates")
        self.coord_syms = [c.q for c in coordinates]
        inputs = []
        for name, raw in self.mapping("inputs", required=False).items():
            entry = f"inputs.{name}"
            self.name_ok(name, entry)
            raw = self.entry_dict(raw, entry)
            f = sp.Function(name, real=True)
            inputs.append(Input(name, f, str(raw.get("latex", name)), self.text(raw)))
            self.names[name] = f
        gravity = None
        if d.get("gravity") is not None:
            gravity = self.positive(d["gravity"], "gravity", "gravity", "gravity")

        bodies, joints = self.read_bodies()
        points: dict[str, Point] = {}
        for name, raw in self.mapping("points", required=False).items():
            points[name] = self.read_point(name, raw, bodies)
        self.bodies_by_name = {b.name: b for b in bodies}
        self.points = points

        def point_ref(value: Any, entry: str, fld: str) -> str:
            if not isinstance(value, str) or (value not in points and value not in self.bodies_by_name):
                self.fail(f"unknown point {value!r} (a point or a body name)", entry, fld)
            return value

        springs, dampers = [], []
        for section, kind, coef, out in (("springs", "spring", "stiffness", springs),
                                         ("dampers", "damper", "coefficient", dampers)):
            for name, raw in self.mapping(section, required=False).items():
                entry = f"{section}.{name}"
                raw = self.entry_dict(raw, entry)
                ends = raw.get("between")
                if not (isinstance(ends, list) and len(ends) == 2):
                    self.fail("expected two point names [a, b]", entry, "between")
                a, b = (point_ref(e, entry, "between") for e in ends)
                if coef not in raw:
                    self.fail(f"missing the {coef}", entry, coef)
                k = self.positive(raw[coef], entry, coef, coef)
                out.append(Element(name, kind, a, b, k, self.axis(raw, a, b, entry),
                                   str(raw.get("latex", sp.latex(k)))))
        loads = []
        for name, raw in self.mapping("forces", required=False).items():
            entry = f"forces.{name}"
            raw = self.entry_dict(raw, entry)
            p = point_ref(raw.get("point"), entry, "point")
            if "magnitude" not in raw:
                self.fail("missing the magnitude", entry, "magnitude")
            loads.append(Load(name, "force", self.owner(p), p, self.expr(raw["magnitude"], entry, "magnitude"),
                              self.unit(raw.get("direction", [1, 0]), entry, "direction"),
                              str(raw.get("latex", name))))
            if loads[-1].body is None:
                self.fail("a force on the ground does nothing; put it on a body's point", entry, "point")
        for name, raw in self.mapping("moments", required=False).items():
            entry = f"moments.{name}"
            raw = self.entry_dict(raw, entry)
            b = raw.get("body")
            if b not in self.bodies_by_name:
                self.fail(f"unknown body {b!r}", entry, "body")
            if "magnitude" not in raw:
                self.fail("missing the magnitude", entry, "magnitude")
            loads.append(Load(name, "moment", b, None, self.expr(raw["magnitude"], entry, "magnitude"),
                              None, str(raw.get("latex", name))))
        for name, raw in self.mapping("joints", required=False).items():
            joints.append(self.read_joint(name, self.entry_dict(raw, f"joints.{name}"), point_ref))

        model = Model(
            name=str(d.get("name", default_name)),
            title=self.text(d["title"]) if isinstance(d.get("title"), dict) else {"es": str(d.get("title", default_name)), "en": str(d.get("title", default_name))},
            description=self.text(d["description"]) if isinstance(d.get("description"), dict) else {},
            parameters=parameters, coordinates=coordinates, inputs=inputs, bodies=bodies,
            points=points, springs=springs, dampers=dampers, loads=loads, joints=joints,
            gravity=gravity, source=self.source,
            drawing=d.get("drawing") or {},
        )
        self.check(model)
        return model

    def owner(self, point: str) -> str | None:
        if point in self.bodies_by_name:
            return point
        return self.points[point].body

    def axis(self, raw: dict, a: str, b: str, entry: str) -> sp.Matrix:
        if "axis" in raw:
            return self.unit(raw["axis"], entry, "axis")
        ra, rb = self.rest_position(a), self.rest_position(b)
        d = (rb - ra).applyfunc(sp.simplify)
        if d == sp.zeros(2, 1):
            self.fail("the two ends coincide at equilibrium: give the line of action as 'axis'", entry, "between")
        n = sp.sqrt(sp.simplify(d[0] ** 2 + d[1] ** 2))
        return (d / n).applyfunc(sp.simplify)

    def rest_position(self, point: str) -> sp.Matrix:
        """Where a point sits at equilibrium: q = 0, inputs at zero."""
        zero = {s: 0 for s in self.coord_syms}
        if point in self.bodies_by_name:
            r = self.bodies_by_name[point].position
        else:
            r = self._point_position(self.points[point], list(self.bodies_by_name.values()))
        r = r.xreplace(zero)
        return r.xreplace({f: 0 for f in r.atoms(sp.core.function.AppliedUndef)})

    def read_point(self, name: str, raw: Any, bodies: list[Body]) -> Point:
        entry = f"points.{name}"
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name", entry)
        if any(b.name == name for b in bodies):
            self.fail(f"the name '{name}' is already a body's", entry)
        raw = self.entry_dict(raw, entry) if not isinstance(raw, list) else {"at": raw}
        body = raw.get("body")
        if body is None:
            local = self.vector(raw.get("at", [0, 0]), entry, "at")
            if local.free_symbols & set(self.coord_syms):
                self.fail("a ground point cannot depend on coordinates", entry, "at")
            moves = self.vector(raw["moves"], entry, "moves") if "moves" in raw else None
            return Point(name, None, local, moves)
        b = next((b for b in bodies if b.name == body), None)
        if b is None:
            self.fail(f"unknown body {body!r}", entry, "body")
        if "along" in raw:
            if b.shape.get("type") != "rod":
                self.fail("'along' is for rods; give 'at' (body frame, from G)", entry, "along")
            s = self.expr(raw["along"], entry, "along")
            local = sp.Matrix([0, b.shape["length"] / 2 - s])
        else:
            local = self.vector(raw.get("at", [0, 0]), entry, "at")
        if local.free_symbols & (set(self.coord_syms) | {t}):
            self.fail("a body point is fixed on the body (no coordinate, no t)", entry, "at")
        return Point(name, body, local)

    def read_bodies(self):
        bodies: list[Body] = []
        joints: list[Joint] = []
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
                    if owner is not None and owner not in {b.name for b in bodies}:
                        if owner not in raw_bodies:
                            self.fail(f"unknown body {owner!r} for point {rod['pin']!r}", entry, "rod.pin")
                        continue  # its pin's body is read first
                body, extra_joints = self.read_body(name, raw, bodies)
                bodies.append(body)
                joints.extend(extra_joints)
                del pending[name]
            if not pending:
                break
        if pending:
            self.fail("rods pinned to each other in a loop", f"bodies.{next(iter(pending))}", "rod.pin")
        order = {n: i for i, n in enumerate(raw_bodies)}
        bodies.sort(key=lambda b: order[b.name])
        return bodies, joints

    def _point_owner(self, pin: str) -> str | None:
        """The body a declared point is on (None for the ground or an undeclared point)."""
        raw = (self.data.get("points") or {}).get(pin) if isinstance(self.data.get("points"), dict) else None
        return str(raw["body"]) if isinstance(raw, dict) and raw.get("body") else None

    def read_body(self, name, raw, bodies):
        """One body, and the joint its helper (block, rod) brings with it."""
        entry = f"bodies.{name}"
        if not name.isidentifier():
            self.fail(f"'{name}' is not a valid name", entry)
        if "mass" not in raw:
            self.fail("missing the mass", entry, "mass")
        m = self.positive(raw["mass"], entry, "mass", "mass")
        text = self.text(raw)
        new_joints: list[Joint] = []
        if "block" in raw:
            blk = raw["block"]
            if not isinstance(blk, dict) or "coordinate" not in blk:
                self.fail("a block needs its coordinate: block: {coordinate: x1}", entry, "block")
            q = self.names.get(str(blk["coordinate"]))
            if q not in self.coord_syms:
                self.fail(f"unknown coordinate {blk['coordinate']!r}", entry, "block.coordinate")
            at = self.vector(blk.get("at", [0, 0]), entry, "block.at")
            axis = self.unit(blk.get("axis", [1, 0]), entry, "block.axis")
            position = at + axis * q
            normal = sp.Matrix([-axis[1], axis[0]])
            shape = {"type": "block", "width": blk.get("width", 1), "height": blk.get("height", 0.8)}
            body = Body(name, "particle", m, sp.S.Zero, position, sp.S.Zero, shape, text)
            jname = str(blk.get("surface", f"N_{name}"))
            latex = str(blk.get("surface_latex", _latex_name(jname)))
            new_joints.append(Joint(jname, "surface", name, name, normal,
                                    (sp.Symbol(jname, real=True),), (latex,)))
            return body, new_joints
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
            r_pin = self._point_position(self.read_point(pin, raw_points[pin], bodies), bodies)
            # Hanging rod: from the pin, the rod points along (sin φ, −cos φ).
            u = sp.Matrix([sp.sin(φ), -sp.cos(φ)])
            position = (r_pin + Lr / 2 * u).applyfunc(sp.expand)
            inertia = m * Lr ** 2 / 12
            if "inertia" in raw:
                inertia = self.positive(raw["inertia"], entry, "inertia", "moment of inertia")
            shape = {"type": "rod", "length": Lr, "pin": pin}
            body = Body(name, "rigid", m, inertia, position, φ, shape, text)
            jname = str(rod.get("joint", pin))
            latex = _latex_name(jname)
            new_joints.append(Joint(jname, "pin", name, pin, None,
                                    (sp.Symbol(f"{jname}_x", real=True), sp.Symbol(f"{jname}_y", real=True)),
                                    (f"{latex}_x", f"{latex}_y")))
            return body, new_joints
        if "position" not in raw:
            self.fail("give 'position' (and 'angle', 'inertia'), or use a helper: block, rod", entry, "position")
        position = self.vector(raw["position"], entry, "position")
        if "angle" in raw:
            φ = self.expr(raw["angle"], entry, "angle")
            if "inertia" not in raw:
                self.fail("a rotating body needs its centroidal moment of inertia", entry, "inertia")
            inertia = self.positive(raw["inertia"], entry, "inertia", "moment of inertia")
            shape = dict(raw.get("shape") or {"type": "plate"})
            return Body(name, "rigid", m, inertia, position, φ, shape, text), new_joints
        shape = dict(raw.get("shape") or {"type": "block"})
        return Body(name, "particle", m, sp.S.Zero, position, sp.S.Zero, shape, text), new_joints

    def _point_position(self, p: Point, bodies: list[Body]) -> sp.Matrix:
        if p.body is None:
            return p.local + (p.moves if p.moves is not None else sp.zeros(2, 1))
        b = next(b for b in bodies if b.name == p.body)
        return b.position + rotation(b.angle) * p.local

    def read_joint(self, name: str, raw: dict, point_ref) -> Joint:
        entry = f"joints.{name}"
        kind = raw.get("type")
        body = raw.get("body")
        if body not in self.bodies_by_name:
            self.fail(f"unknown body {body!r}", entry, "body")
        at = point_ref(raw.get("at", body), entry, "at")
        latex = str(raw.get("latex", _latex_name(name)))
        if kind == "pin":
            return Joint(name, "pin", body, at, None,
                         (sp.Symbol(f"{name}_x", real=True), sp.Symbol(f"{name}_y", real=True)),
                         (f"{latex}_x", f"{latex}_y"))
        if kind in ("surface", "guide"):
            if "normal" not in raw:
                self.fail("a surface needs its normal direction", entry, "normal")
            return Joint(name, "surface", body, at, self.unit(raw["normal"], entry, "normal"),
                         (sp.Symbol(name, real=True),), (latex,))
        self.fail(f"unknown joint type {kind!r} (pin, surface)", entry, "type")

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
        for b in model.bodies:
            if b.angle.free_symbols - set(self.coord_syms):
                self.fail("the angle may depend on coordinates only", f"bodies.{b.name}", "angle")
        for j in model.joints:
            entry = f"joints.{j.name}"
            b = model.body(j.body)
            r_at = model.position(j.at)
            if j.kind == "pin":
                # The material point of the body that sits at the pin at rest must stay there.
                r0 = model.at_rest(r_at - b.position)
                local = rotation(-model.at_rest(b.angle)) * r0
                gap = (b.position + rotation(b.angle) * local - r_at).applyfunc(lambda e: sp.simplify(sp.expand(e)))
                if gap != sp.zeros(2, 1):
                    self.fail(f"the kinematics of '{j.body}' do not keep it on the pin at '{j.at}' "
                              f"(gap {list(gap)})", entry, "at")
            else:
                v = model.dt(r_at)
                if j.at != j.body and model.owner(j.at) != j.body:
                    self.fail(f"point '{j.at}' is not on body '{j.body}'", entry, "at")
                slip = sp.simplify((j.normal.T * v)[0])
                if slip != 0:
                    self.fail(f"'{j.body}' moves across the surface (normal velocity {slip})", entry, "normal")


def _short(text: str, limit: int = 60) -> str:
    """A text quoted for a message, cut when long (a message stays one readable line)."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"… ({len(text)} characters)"


def _latex_name(name: str) -> str:
    """``N_b1`` → ``N_{b1}``; ``O`` → ``O``."""
    if "_" in name:
        head, tail = name.split("_", 1)
        return f"{head}_{{{tail}}}"
    return name


def model_from_dict(data: Any, source: str = "<model>", default_name: str = "model") -> Model:
    """Build a :class:`Model` from a mapping with the layout of a model file."""
    return _Reader(data, source).read(default_name)
