"""A planar lumped system as data: :class:`Model` and the records it is made of.

A :class:`Model` holds parameters (positive symbols), generalized coordinates, prescribed
inputs (functions of time), bodies with the position of their mass centre and their rotation in
terms of the coordinates, points fixed on a body or on the ground, elements (a law on a path:
springs and dampers along a line or across a twist, :mod:`mdof.elements`), applied loads (:mod:`mdof.loads`), joints which carry reactions
(:mod:`mdof.joints`) and uniform gravity. Its kinematics (positions, time derivatives, the state
of rest) come from :class:`mdof.kinematics.Kinematics`; it is read from a file by
:func:`load_model` or from a mapping by :func:`model_from_dict` (:mod:`mdof.reader`), which check
the description and raise :class:`ModelError` naming the file, the entry and the field of the
first mistake.

Coordinates are plain symbols (``x1``), their rates ``x1_dot`` and ``x1_ddot``; time
derivatives go through :meth:`Model.dt`, the chain rule over q, q̇ and t, which keeps
expressions small and differentiation fast.

Example — the three-mass chain of the assignment (paths from the project root)::

    >>> from mdof.model import load_model
    >>> model = load_model("derivations/systems/sistema_1.yaml")
    >>> [c.name for c in model.coordinates]
    ['x1', 'x2', 'x3']
    >>> model.position("b2").T, model.dt(model.position("b2")).T
    (Matrix([[x2 + 9/2, 0]]), Matrix([[x2_dot, 0]]))
    >>> model.symbol_names[model.qd[0]]
    '\\\\dot{x}_{1}'
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Mapping

import sympy as sp

from . import writing
from .elements import GROUND, Element, Line, LinearSpring, Twist, ViscousDamper
from .errors import ModelError
from .expression import FUNCTIONS as _FUNCTIONS, parse
from .joints import Joint
from .kinematics import Kinematics, cross, derivative, rotation, split_accelerations, t
from .loads import Couple, Load, PointForce

__all__ = ["GROUND", "Body", "Coordinate", "Couple", "Element", "Input", "Joint", "Line", "LinearSpring",
           "Load", "Model", "ModelError", "Parameter", "Point", "PointForce", "Twist", "ViscousDamper",
           "cross", "derivative",
           "dot_names", "load_model", "model_from_dict", "model_from_text", "rotation",
           "split_accelerations", "t"]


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


_SUBSCRIPTED = re.compile(r"([A-Za-z]|\\[A-Za-z]+)_(\{[^{}]*\}|[A-Za-z0-9])")


def dot_names(latex: str) -> tuple[str, str]:
    """The LaTeX of the rate and the acceleration of a coordinate named ``latex``, with the dot
    over the letter and not over its subscript.

    >>> dot_names("x_1")
    ('\\\\dot{x}_{1}', '\\\\ddot{x}_{1}')
    >>> dot_names(r"\\theta")
    ('\\\\dot{\\\\theta}', '\\\\ddot{\\\\theta}')
    """
    m = _SUBSCRIPTED.fullmatch(latex.strip())
    if m:
        base, sub = m.groups()
        sub = sub if sub.startswith("{") else "{" + sub + "}"
        return rf"\dot{{{base}}}_{sub}", rf"\ddot{{{base}}}_{sub}"
    return rf"\dot{{{latex}}}", rf"\ddot{{{latex}}}"


@dataclass
class Model(Kinematics):
    """The whole planar system. Build it with :func:`load_model` or :func:`model_from_dict`."""
    name: str
    title: Mapping[str, str]
    description: Mapping[str, str]
    parameters: list[Parameter]
    coordinates: list[Coordinate]
    inputs: list[Input]
    bodies: list[Body]
    points: dict[str, Point]
    elements: list[Element]
    loads: list[Load]
    joints: list[Joint]
    gravity: sp.Expr | None
    source: str = "<model>"
    drawing: Mapping[str, Any] = field(default_factory=dict)
    #: The static equilibrium at q = 0 that gave the springs' preloads (:mod:`mdof.statics`), or
    #: None when no weight and no preload is there.
    statics: Any = None

    def __post_init__(self) -> None:
        self.index()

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
    def writing_order(self) -> list[sp.Symbol]:
        """The parameters in the order a person writes them in a product: masses, inertias,
        damping, stiffness, gravity, then the rest (lengths), each group in the file's order
        (``m g L``, ``\\frac{1}{2} m L``); the pages and the figures print products in it
        (:func:`mdof.writing.writing_order`, from the one grouping of the parameters)."""
        return writing.writing_order(self)

    @property
    def symbol_names(self) -> dict[sp.Basic, str]:
        """LaTeX names of every symbol, for ``sympy.latex(expr, symbol_names=…)``: the one
        table of names (rates with the dot over the letter: ``\\dot{x}_{1}``)."""
        names: dict[sp.Basic, str] = {p.symbol: p.latex for p in self.parameters}
        for c in self.coordinates:
            names[c.q] = c.latex
            names[c.qd], names[c.qdd] = dot_names(c.latex)
        for j in self.joints:
            names.update(zip(j.reactions, j.latex))
        return names


#: The reader's names this module also gives (``from mdof.model import load_model``). The reader
#: builds Models, so it imports this module: they are taken from it when first asked for (PEP
#: 562), not imported here, so that either module may be imported first.
_FROM_READER = frozenset({"MAX_FILE_BYTES", "load_model", "model_from_dict", "model_from_text"})


def __getattr__(name: str):
    if name in _FROM_READER:
        from . import reader

        return getattr(reader, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
