"""Elements: a **law** on a **path**, as sympy.physics.mechanics builds ``LinearSpring(k, pathway)``.

An :class:`Element` is a :class:`Law` (how big its load is: :class:`LinearSpring` k δ,
:class:`ViscousDamper` c δ̇) acting on a :class:`Path` (where it acts and what it measures):

- a :class:`Line` between two points (``between: [a, b]``): its deformation is the elongation
  δ = axis · (Δr_b − Δr_a) along the fixed unit vector ``axis`` (from ``a`` to ``b`` at
  equilibrium), its loads a pair of forces along the line at its points;
- a :class:`Twist` between two bodies, or a body and the ground (``twist: [a, b]``, with
  :data:`GROUND` for the fixed frame): its deformation is the relative angle
  δ = (φ_b − φ_b⁰) − (φ_a − φ_a⁰), its loads a pair of couples on its bodies.

Each deformation is measured from equilibrium. A spring may carry a static force there, its
**preload** P (a tension along a line, a moment across a twist: what holds a weight up), found
from the equilibrium at q = 0 by :mod:`mdof.statics` or written in the file (``preload:``); its
load is then P + k δ and its energy P δ + k δ²/2. A preloaded line whose direction turns as its
ends move sideways (a bob hung from a spring swings) measures its elongation to second order,
δ = axis · Δ + t²/(2ℓ) (t the sideways displacement, ℓ its length at equilibrium), and its force
acts along the turned line, axis + (t/ℓ) n: the preload's stiffness P/ℓ across the line, what
makes a pendulum of a bob on a spring. A law gives
the size of the load from what the path measures (:meth:`Law.measure`: the deformation or its
rate) and its energy term (V or Rayleigh's D); the path turns the size into the
:class:`~mdof.forces.Force` records of the free-body route, each carrying its element. The
routes, the linearisation, the influence coefficients, the drawings and the pages read elements
through this interface only: ``element.size(model)``, ``element.measure(model)``,
``element.forces(model)``, ``element.potential(model)``, ``element.dissipation(model)``,
``element.law.matrix`` (the matrix its coefficient enters, ``"K"`` or ``"C"``) and
``element.path`` (drawn by :mod:`mdof.draw.paths`, one function per path kind).

The section of the model file an element is written in (``springs:``, ``dampers:``) names its
law (:data:`REGISTRY`); its keys say its path.

    >>> import mdof
    >>> m = mdof.load_model("derivations/systems/sistema_1.yaml")
    >>> k1 = m.elements[0]
    >>> k1.kind, k1.path.kind, k1.deformation(m), k1.potential(m)
    ('spring', 'line', x1, k*x1**2/2)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import sympy as sp
from sympy.core.function import AppliedUndef

from . import polynomial
from .forces import Force
from .keys import EXPRESSION, NAME_PAIR, PAIR, TEXT, Case, Entry, Variants
from .kinematics import expand

#: The reserved name of the fixed frame in a twist (``twist: [ground, disk1]``); no body has it.
GROUND = "ground"


# -- paths ------------------------------------------------------------------------------------
class Path:
    """Where an element acts: what it measures (its deformation from equilibrium) and how a
    load of a given size acts on the bodies (:meth:`loads`)."""
    #: The key of its drawing (:mod:`mdof.draw.paths`) and of the Force records' reading.
    kind: ClassVar[str] = ""
    #: The unit of its load and of its deformation (SI), for the units of a coefficient.
    units: ClassVar[tuple[str, str]] = ("", "")
    #: The keys of an entry that give this path (:mod:`mdof.keys`).
    KEYS: ClassVar[dict] = {}
    #: What the pages add to the law's word (``kind_spring`` + ``_twist``: "torsional spring" in
    #: the catalogues ``i18n/<lang>/report.yaml``); empty for the line, the plain word.
    word: ClassVar[str] = ""

    @classmethod
    def read(cls, reader, raw: dict, entry: str) -> "Path":
        raise NotImplementedError

    def deformation(self, model, turning: bool = False) -> sp.Expr:
        """The deformation from equilibrium, an expression of q and t (with ``turning``, a
        preloaded line's elongation to second order as its direction turns)."""
        raise NotImplementedError

    def turns(self, model) -> bool:
        """Whether its direction turns to first order as its bodies move (a preload then stiffens
        it sideways): never for a twist."""
        return False

    def loads(self, model, element: "Element", size: sp.Expr) -> list[Force]:
        """The Force records a load of ``size`` (positive when it resists a positive
        deformation) puts on the bodies of the path."""
        raise NotImplementedError


@dataclass(frozen=True)
class Line(Path):
    """The straight line between points ``a`` and ``b``, along the fixed unit vector ``axis``."""
    a: str
    b: str
    axis: sp.Matrix

    kind = "line"
    units = ("N", "m")
    KEYS = {"between": NAME_PAIR, "axis": PAIR}

    @classmethod
    def read(cls, reader, raw, entry):
        ends = raw.get("between")
        if not (isinstance(ends, list) and len(ends) == 2):
            reader.fail("expected two point names [a, b]", entry, "between")
        a, b = (reader.point_ref(e, entry, "between") for e in ends)
        return cls(a, b, reader.axis(raw, a, b, entry))

    def _along(self, model, u: sp.Matrix) -> sp.Expr:
        """u · (Δr_b − Δr_a), expanded: the relative displacement of the ends along u."""
        ra, rb = model.position(self.a), model.position(self.b)
        # Entry by entry (2 × 1 sympy matrices cost more than their arithmetic).
        zero = model._rest()
        ends = [rb[0], rb[1], ra[0], ra[1]]
        ends += [e.xreplace(zero) for e in ends]
        # Polynomials (most positions) multiplied out as such: the same expression, built once.
        polys = [polynomial.poly(e) for e in [u[0], u[1], *ends]]
        if all(p is not None for p in polys):
            (u0, u1, b0, b1, a0, a1, b00, b10, a00, a10) = polys
            value: dict = {}
            for uk, parts in ((u0, (b0, b00, a0, a00)), (u1, (b1, b10, a1, a10))):
                for part, sign in zip(parts, (1, -1, -1, 1)):
                    polynomial.add_to(value, polynomial.mul(uk, part), sign)
            value = polynomial.expr(value)
        else:
            d = [(rb[k] - rb[k].xreplace(zero)) - (ra[k] - ra[k].xreplace(zero)) for k in (0, 1)]
            value = expand(u[0] * d[0] + u[1] * d[1])
        if any(a.has(sp.sin, sp.cos) for a in u):
            value = model._constant_trigsimp(value)
        return value

    @property
    def normal(self) -> sp.Matrix:
        """The unit vector across the line (the axis turned a quarter turn counter-clockwise)."""
        return sp.Matrix([-self.axis[1], self.axis[0]])

    def length(self, model) -> sp.Expr:
        """ℓ, the distance between the ends at equilibrium (0 when they coincide)."""
        r = model.at_rest(model.position(self.b) - model.position(self.a))
        return sp.sqrt(sp.expand(r[0] ** 2 + r[1] ** 2))

    def transverse(self, model) -> sp.Expr:
        """t = n · (Δr_b − Δr_a), the sideways displacement of b from a."""
        return self._along(model, self.normal)

    def turns(self, model):
        """Its direction turns to first order: the ends are apart at equilibrium and t has a
        part linear in the coordinates or the inputs. (Ends that coincide, ``axis:`` given, are
        taken as a long spring that does not turn.)"""
        if self.length(model) == 0:
            return False
        t_ = self.transverse(model)
        variables = list(model.q) + [i.expr for i in model.inputs]
        return any(model.at_rest(sp.diff(t_, v)) != 0 for v in variables if t_.has(v))

    def deformation(self, model, turning=False):
        """δ = axis · (Δr_b − Δr_a), expanded; ``turning``: + t²/(2ℓ), the elongation to second
        order of a line whose direction turns."""
        value = self._along(model, self.axis)
        if turning:
            value = expand(value + self.transverse(model) ** 2 / (2 * self.length(model)))
        return value

    def direction(self, model, turning: bool = False) -> sp.Matrix:
        """The line's direction from a to b: the fixed axis, or (``turning``) axis + (t/ℓ) n, the
        turned line to first order (the gradient of the second-order elongation)."""
        if not turning:
            return self.axis
        return self.axis + (self.transverse(model) / self.length(model)) * self.normal

    def loads(self, model, element, size):
        """A positive size pulls each end towards the other (a tension)."""
        u = self.direction(model, element.turning(model))
        out = []
        for end, sign in ((self.a, 1), (self.b, -1)):
            owner = model.owner(end)
            if owner is not None:
                out.append(Force(owner, element.kind, element.name, end, model.position(end), size,
                                 sign * u, element.latex, element))
        return out


@dataclass(frozen=True)
class Twist(Path):
    """The relative rotation of body ``b`` from body ``a`` (either may be :data:`GROUND`, ``None``
    here): δ = Δφ_b − Δφ_a, the angles as the file writes them."""
    a: str | None
    b: str | None

    kind = "twist"
    units = ("N·m", "rad")
    word = "_twist"
    KEYS = {"twist": NAME_PAIR}

    @classmethod
    def read(cls, reader, raw, entry):
        ends = raw.get("twist")
        if not (isinstance(ends, list) and len(ends) == 2):
            reader.fail(f"expected two body names [a, b] ({GROUND} for the fixed frame)", entry, "twist")
        bodies = reader.model._bodies
        names = []
        for e in ends:
            if e == GROUND:
                names.append(None)
                continue
            if not isinstance(e, str) or e not in bodies:
                reader.fail(f"unknown body {e!r} (a body name, or {GROUND} for the fixed frame)", entry, "twist")
            if bodies[e].kind != "rigid":
                reader.fail(f"body {e!r} does not turn (a particle): a twist joins rotating bodies", entry, "twist")
            names.append(e)
        if names[0] == names[1]:
            reader.fail("a twist joins two different bodies (or a body and the ground)", entry, "twist")
        return cls(*names)

    @property
    def bodies(self) -> tuple[str, ...]:
        """The bodies it acts on (the ground left out)."""
        return tuple(x for x in (self.a, self.b) if x is not None)

    def _turn(self, model, body: str | None) -> sp.Expr:
        if body is None:
            return sp.S.Zero
        φ = sp.sympify(model.body(body).angle)
        return φ - model.at_rest(φ)

    def deformation(self, model, turning=False):
        return expand(self._turn(model, self.b) - self._turn(model, self.a))

    def loads(self, model, element, size):
        """A positive size turns ``b`` back (clockwise, −size) and ``a`` on (+size)."""
        out = []
        for body, sign in ((self.a, 1), (self.b, -1)):
            if body is not None:
                out.append(Force(body, element.kind, element.name, body, model.body(body).position,
                                 sign * size, None, element.latex, element))
        return out


#: Path kinds, in the order an entry's keys are matched (the first whose key it has; Line last).
PATHS: tuple[type[Path], ...] = (Twist, Line)


# -- laws -------------------------------------------------------------------------------------
class Law:
    """How big an element's load is, from what its path measures; its energy term."""
    #: Whether it may carry a static force at equilibrium (a preload): a spring's does.
    preloads: ClassVar[bool] = False
    #: The kind of the Force records it gives (their colour, legend, table word).
    kind: ClassVar[str] = ""
    #: The section of the model file its elements are written in, and the field of the coefficient.
    section: ClassVar[str] = ""
    field: ClassVar[str] = ""
    #: The matrix of ``M q̈ + C q̇ + K q`` its coefficient enters.
    matrix: ClassVar[str] = ""

    def measure(self, element: "Element", model) -> sp.Expr:
        """What the coefficient multiplies: the deformation, or its rate."""
        raise NotImplementedError

    def size(self, element: "Element", model) -> sp.Expr:
        """The load's size: the coefficient times the measure."""
        return element.coefficient * self.measure(element, model)

    def unit(self, path: Path) -> str:
        """The SI unit of its coefficient on ``path``."""
        raise NotImplementedError

    def potential(self, element: "Element", model) -> sp.Expr | None:
        return None

    def dissipation(self, element: "Element", model) -> sp.Expr | None:
        return None


class LinearSpring(Law):
    """Size P + k δ, potential P δ + k δ²/2 (P its preload, the static force at equilibrium)."""
    kind, section, field, matrix = "spring", "springs", "stiffness", "K"
    #: It may carry a static force at equilibrium (``preload:``, :mod:`mdof.statics`).
    preloads: ClassVar[bool] = True

    def measure(self, element, model):
        return element.deformation(model)

    def size(self, element, model):
        return element.preload + element.coefficient * self.measure(element, model)

    def unit(self, path):
        load, deformation = path.units
        return f"{load}/{deformation}"

    def potential(self, element, model):
        δ = element.deformation(model)
        P, k, d = (polynomial.poly(x) for x in (element.preload, element.coefficient, δ))
        if P is None or k is None or d is None:
            return expand(element.preload * δ + element.coefficient * δ ** 2 / 2)
        # Multiplied out as polynomials: the same expression, no intermediate sums built.
        V = polynomial.mul(P, d)
        return polynomial.expr(polynomial.add_to(V, polynomial.mul(k, polynomial.mul(d, d)), polynomial.Q(1, 2)))


class ViscousDamper(Law):
    """Size c δ̇, Rayleigh's dissipation c δ̇²/2."""
    kind, section, field, matrix = "damper", "dampers", "coefficient", "C"

    def measure(self, element, model):
        return model.dt(element.deformation(model))

    def unit(self, path):
        load, deformation = path.units
        return f"{load}·s/{deformation}"

    def dissipation(self, element, model):
        return expand(element.coefficient * model.dt(element.deformation(model)) ** 2 / 2)


# -- elements ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Element:
    """A ``law`` with its ``coefficient`` (stiffness or damping) on a ``path``; a spring's
    ``preload`` P is its static force at equilibrium (a tension along a line, a moment across a
    twist), ``given`` when the file writes it (``preload:``), else found by :mod:`mdof.statics`."""
    name: str
    law: Law
    path: Path
    coefficient: sp.Expr
    latex: str
    preload: sp.Expr = sp.S.Zero
    given: bool = False

    @property
    def kind(self) -> str:
        return self.law.kind

    @classmethod
    def read(cls, reader, law: Law, name: str, raw: dict, entry: str) -> "Element":
        path_cls = next(p for p in PATHS if p is Line or any(k in raw for k in p.KEYS))
        path = path_cls.read(reader, raw, entry)
        field = law.field
        if field not in raw:
            reader.fail(f"missing the {field}", entry, field)
        k = reader.positive(raw[field], entry, field, field)
        preload, given = sp.S.Zero, "preload" in raw
        if given:
            preload = reader.expr(raw["preload"], entry, "preload")
            extra = preload.free_symbols - {p.symbol for p in reader.model.parameters}
            if extra or preload.atoms(AppliedUndef):
                reader.fail("a preload is a static force: an expression of the parameters only "
                            f"(it holds {', '.join(sorted(map(str, extra))) or 'a function of time'})",
                            entry, "preload")
        return cls(name, law, path, k, reader.latex(raw, entry, reader.tex(k)), preload, given)

    def turning(self, model) -> bool:
        """Its preload turns with its line (the second-order elongation is kept)."""
        return self.law.preloads and self.preload != 0 and self.path.turns(model)

    def deformation(self, model) -> sp.Expr:
        """The path's deformation (computed once per model: the forces and the energy ask both)."""
        cache: dict[int, Any] = model._deformations
        hit = cache.get(id(self))
        if hit is not None and hit[0] is self:
            return hit[1]
        value = self.path.deformation(model, self.turning(model))
        cache[id(self)] = (self, value)
        return value

    def measure(self, model) -> sp.Expr:
        """What the coefficient multiplies (the deformation for a spring, its rate for a damper)."""
        return self.law.measure(self, model)

    def size(self, model) -> sp.Expr:
        """The load's size, positive when it resists a positive deformation (a spring's
        preload included)."""
        return self.law.size(self, model)

    def forces(self, model) -> list[Force]:
        return self.path.loads(model, self, self.size(model))

    def potential(self, model) -> sp.Expr | None:
        """Its term of V (None when it stores no energy)."""
        return self.law.potential(self, model)

    def dissipation(self, model) -> sp.Expr | None:
        """Its term of Rayleigh's D (None when it dissipates none)."""
        return self.law.dissipation(self, model)


def _keys(law: Law, what: str) -> Variants:
    """The keys of an element's entry (:mod:`mdof.keys`): a twist's, or a line's."""
    common = {law.field: EXPRESSION, "latex": TEXT, **({"preload": EXPRESSION} if law.preloads else {})}
    return Variants((
        Case(Entry({**Twist.KEYS, "between": NAME_PAIR, **common}, required=("twist", law.field),
                   exclusive=(("between", "twist"),), what=f"a torsional {what}"), when="twist"),
        Case(Entry({**Line.KEYS, **common}, required=("between", law.field), what=f"a {what}")),
    ))


#: The laws, by the section of the model file their elements are written in.
REGISTRY: dict[str, Law] = {"springs": LinearSpring(), "dampers": ViscousDamper()}
#: The keys of each section's entries.
KEYS: dict[str, Variants] = {"springs": _keys(REGISTRY["springs"], "spring"),
                             "dampers": _keys(REGISTRY["dampers"], "damper")}
