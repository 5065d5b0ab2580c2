"""Route 1: free-body diagrams and Newton–Euler, with explicit reactions.

For every body, :class:`FreeBodyMethod` lists every force that acts on it (spring
and damper forces with their elongation and direction, weight, applied loads and
the unknown joint reactions) as :class:`Force` records. The same records give the
balance equations, the drawing of the diagram and the text of the derivation, so a
picture can never show a force the equations did not use.

The balances are ΣF = m a_G (x and y) for every body and ΣM = I α for a rigid
body, about a fixed pivot O when the body is pinned to the ground there (with
I_O = I_G + m d²) and about G otherwise. The reactions are then eliminated one at
a time, as a student does: each step solves the simplest equation that holds a
reaction for it and puts it into the others (a sparse Gaussian elimination; never
``solve`` on the whole system). What is left are n equations of motion,
``mass_matrix * q̈ = forcing``, and every reaction as an expression of q, q̇, q̈.

The forces come from their owners: each element, load and joint kind says what it puts on
which body (``forces(model)``, :mod:`mdof.elements`, :mod:`mdof.loads`, :mod:`mdof.joints`);
this module adds the weights, writes the balances and eliminates the reactions.

Example::

    >>> from mdof.model import load_model
    >>> from mdof.fbd import FreeBodyMethod
    >>> fbd = FreeBodyMethod(load_model("derivations/systems/sistema_1.yaml"))
    >>> [(f.kind, f.source) for f in fbd.forces["b1"]]
    [('spring', 'k1'), ('spring', 'k2'), ('weight', 'g'), ('reaction', 'N_b1')]
    >>> sorted(fbd.reactions.items(), key=str)
    [(N_b1, g*m), (N_b2, g*m), (N_b3, g*m)]
    >>> fbd.mass_matrix
    Matrix([
    [m, 0, 0],
    [0, m, 0],
    [0, 0, m]])
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from . import polynomial
from .forces import Force
from .kinematics import expand, expanded_derivative, expanded_product
from .model import ModelError, cross
from .numeric import numeric_points
from .routes import Route
from .zero import sin_cos, trigsimp

__all__ = ["Balance", "EliminationStep", "EquationOfMotion", "Force", "FreeBodyMethod"]


#: A moment whose expanded product has more terms than this is taken as magnitude × arm (the
#: arm tidied) rather than tidied whole: trigsimp's cost grows steeply with the terms of a sum,
#: and a course's moments have a handful (the most among the project's systems: 3).
TRIGSIMP_TERMS = 24


@dataclass
class Balance:
    """One balance equation of one body: ``external`` = ``effective``.

    ``axis`` is ``'x'``, ``'y'`` or ``'M'``; ``about`` names the moment centre
    (``'G'`` or a pivot point) and ``centre`` is its position. ``terms`` pairs each force with
    its contribution.
    """
    body: str
    axis: str
    about: str | None
    terms: list[tuple[Force, sp.Expr]]
    effective: sp.Expr
    centre: sp.Matrix | None = None

    def arm(self, force: Force) -> sp.Expr | None:
        """The moment arm of ``force`` about the centre of this moment balance: the signed
        perpendicular distance ``(r − r_centre) × direction`` (counter-clockwise positive), so
        that its contribution is ``magnitude · arm``; ``None`` for a force balance or a couple."""
        if self.axis != "M" or self.centre is None or force.direction is None:
            return None
        return self.arm_of(force, self.centre)

    @staticmethod
    def arm_of(force: Force, centre: sp.Matrix) -> sp.Expr:
        """(r − centre) × direction, expanded and tidied (:meth:`arm`)."""
        return expand(trigsimp(expand(cross(force.position - centre, force.direction))))

    @property
    def external(self) -> sp.Expr:
        return sp.Add(*[c for _, c in self.terms])

    @property
    def residual(self) -> sp.Expr:
        """effective − external, zero on every motion."""
        # Expanded polynomials (as a chain's are) added as such: the same sum, built once.
        parts = [self.effective, *(c for _, c in self.terms)]
        if not all(polynomial.is_expanded(x) for x in parts):
            return self.effective - self.external
        total = polynomial.poly(self.effective)
        for c in parts[1:]:
            p = None if total is None else polynomial.poly(c)
            if p is None:
                return self.effective - self.external
            polynomial.add_to(total, p, -1)
        return polynomial.expr(total)


@dataclass
class EliminationStep:
    """The reaction solved from one balance and put into the others."""
    reaction: sp.Symbol
    balance: int
    value: sp.Expr


@dataclass
class EquationOfMotion:
    """A balance left after the elimination: ``lhs = 0``; it came from ``balance``."""
    balance: int
    lhs: sp.Expr
    substituted: list[sp.Symbol] = field(default_factory=list)


def _substituted(row: sp.Expr, R: sp.Symbol, value: sp.Expr) -> sp.Expr:
    """``expand(row.xreplace({R: value}))``; for polynomials, in :mod:`mdof.polynomial`."""
    p, v = polynomial.poly(row), polynomial.poly(value)
    if p is not None and v is not None:
        out = polynomial.substitute(p, R, v)
        if out is not None:
            return polynomial.expr(out)
    return expand(row.xreplace({R: value}))


def _component(magnitude: sp.Expr, d: sp.Expr, known: dict) -> sp.Expr:
    """``expanded_product(magnitude, d)``, the magnitude's polynomial read once (``known``, by
    id: the forces of one element share their magnitude)."""
    hit = known.get(id(magnitude))
    if hit is None or hit[0] is not magnitude:
        hit = known[id(magnitude)] = (magnitude, polynomial.poly(magnitude))
    p, q = hit[1], polynomial.poly(d)
    if p is None or q is None:
        return expanded_product(magnitude, d)
    return polynomial.expr(polynomial.mul(p, q))


def _linear_coefficient(expr: sp.Expr, s: sp.Symbol) -> sp.Expr:
    return expanded_derivative(expr, s)


def _linear_coefficients(expr: sp.Expr, symbols: list[sp.Symbol]) -> dict[sp.Symbol, sp.Expr]:
    """{s: _linear_coefficient(expr, s)} for each s, a polynomial read once for all of them."""
    p = polynomial.poly(expr)
    out = {}
    for s in symbols:
        d = None if p is None or s not in expr.free_symbols else polynomial.derivative(p, s)
        out[s] = polynomial.expr(d) if d is not None else _linear_coefficient(expr, s)
    return out


class FreeBodyMethod(Route):
    """Newton–Euler on free-body diagrams of every body of a :class:`Model`.

    Results (properties): ``forces`` (dict body → list of :class:`Force`),
    ``balances`` (list of :class:`Balance`), ``steps`` (the elimination),
    ``equations`` (n :class:`EquationOfMotion`, one per coordinate, in the order
    of the coordinates they mainly govern), ``mass_matrix`` (n × n),
    ``forcing`` (n × 1), ``reactions`` (dict symbol → expression of q, q̇, q̈, t).
    """

    # -- forces --------------------------------------------------------------------------
    @cached_property
    def forces(self) -> dict[str, list[Force]]:
        m = self.model
        out: dict[str, list[Force]] = {b.name: [] for b in m.bodies}
        for e in m.elements:
            for f in e.forces(m):
                out[f.body].append(f)
        if m.gravity is not None:
            for b in m.bodies:
                out[b.name].append(Force(b.name, "weight", "g", b.name, b.position,
                                         b.mass * m.gravity, sp.Matrix([0, -1])))
        for source in m.loads + m.joints:
            for f in source.forces(m):
                out[f.body].append(f)
        return out

    def pivot(self, body: str) -> str | None:
        """The fixed ground point a body is pinned at, if any (moments are taken there)."""
        for j in self.model.joints:
            p = j.pivot(self.model, body)
            if p is not None:
                return p
        return None

    # -- balances ----------------------------------------------------------------------------
    @cached_property
    def balances(self) -> list[Balance]:
        m = self.model
        out: list[Balance] = []
        magnitudes: dict[int, tuple] = {}   # id → (magnitude, its polynomial): a spring's two ends share it
        for b in m.bodies:
            forces = self.forces[b.name]
            for i, axis in enumerate("xy"):
                # f.vector[i] is magnitude · direction[i]: one product, not a 2 × 1 matrix's. A
                # zero component gives no term (its product, 0, would be left out below).
                terms = [(f, _component(f.magnitude, f.direction[i], magnitudes)) for f in forces
                         if f.direction is not None and f.direction[i] != 0]
                terms = [(f, c) for f, c in terms if c != 0]
                out.append(Balance(b.name, axis, None, terms, self._effective(b, i)))
            if b.kind == "rigid":
                α = m.dt(m.dt(b.angle))
                pivot = self.pivot(b.name)
                if pivot is None:
                    centre, inertia = b.position, b.inertia
                else:
                    centre = m.position(pivot)
                    d = b.position - centre
                    # d² tidied by the engine's trigsimp: a pinned body's is the same at each
                    # derivation of its model (tests, the preview's builds), tidied once.
                    inertia = sp.simplify(b.inertia + b.mass * trigsimp(d[0] ** 2 + d[1] ** 2))
                terms = []
                for f in forces:
                    c = f.magnitude if f.direction is None else cross(f.position - centre, f.vector)
                    c = expand(c)
                    if f.direction is not None and len(sp.Add.make_args(c)) > TRIGSIMP_TERMS:
                        # The moment of a large force (a preloaded spring whose line turns: its
                        # size holds the second-order elongation, over powers of its length) as
                        # magnitude × arm, the arm's identities (the geometry's) tidied: the same
                        # value, in the arm's angles (θ, 2θ), where trigsimp on the whole product
                        # would run for seconds and write sin 3θ, sin 4θ.
                        c = expand(f.magnitude * Balance.arm_of(f, centre))
                    else:
                        c = expand(trigsimp(c))
                    if c != 0:
                        terms.append((f, c))
                out.append(Balance(b.name, "M", pivot or "G", terms, expand(inertia * α), centre))
        n_reactions = sum(len(j.reactions) for j in m.joints)
        n = len(m.coordinates)
        if len(out) != n + n_reactions:
            raise ModelError(
                f"{len(out)} balance equations for {n} coordinates and {n_reactions} reactions: "
                f"the joints do not match the bodies' freedom (each body needs one reaction per "
                f"direction its kinematics forbid)", file=m.source, entry="joints")
        return out

    def _effective(self, b, i: int) -> sp.Expr:
        """m a_i, expanded: for a polynomial position, its second derivative taken in
        :mod:`mdof.polynomial` (the same expression as ``expand(m * dt(dt(r_i)))``)."""
        m = self.model
        r = b.position[i]
        v = m.dt_poly(r)
        a = None if v is None else m.dt_poly(polynomial.expr(v), v)
        mass = None if a is None else polynomial.poly(b.mass)
        if mass is not None:
            return polynomial.expr(polynomial.mul(mass, a))
        return expand(b.mass * m.dt(m.dt(r)))

    # -- elimination of the reactions --------------------------------------------------------------
    @cached_property
    def _elimination(self):
        m = self.model
        reactions = [R for j in m.joints for R in j.reactions]
        place = {R: k for k, R in enumerate(reactions)}
        rows = {i: b.residual for i, b in enumerate(self.balances)}
        used: set[int] = set()
        steps: list[EliminationStep] = []
        substituted = {i: [] for i in rows}
        remaining = list(reactions)
        holds = {i: row.free_symbols & place.keys() for i, row in rows.items()}
        # Which rows hold each reaction, so that a substitution visits only those.
        holders: dict[sp.Symbol, set[int]] = {R: set() for R in reactions}
        for i, hs in holds.items():
            for R in hs:
                holders[R].add(i)
        # Each step solves for the candidate (row i, reaction R) of the least key
        # (reactions left in the row − 1, coefficient vanishing at rest, operations of the
        # coefficient, i), ties to the reaction listed first. A row's candidates change only
        # when a substitution changes the row, so they are computed then, once, and kept in a
        # heap; an entry of an older version of its row (or of a used row) is skipped.
        version = dict.fromkeys(rows, 0)
        heap: list[tuple] = []

        def candidates(i: int) -> None:
            row = rows[i]
            for R in holds[i]:
                coef = _linear_coefficient(row, R)
                if coef == 0:
                    continue
                # Never solve from a coefficient that vanishes at the equilibrium (the
                # sin θ of a link's tension along x): the result would be singular there.
                key = (len(holds[i]) - 1, int(m.at_rest(coef) == 0), sp.count_ops(coef), i)
                heapq.heappush(heap, (key, place[R], version[i], R, coef))

        for i in rows:
            candidates(i)
        while remaining:
            best = None
            while heap:
                key, _, v, R, coef = heapq.heappop(heap)
                i = key[3]
                if i not in used and v == version[i]:
                    best = (key, R, i, coef)
                    break
            if best is None:
                raise ModelError(
                    "the reactions " + ", ".join(map(str, remaining)) + " cannot be found from the "
                    "balances (a joint is redundant, or a body has no equation that holds it)",
                    file=m.source, entry="joints")
            _, R, i, coef = best
            p = polynomial.poly(rows[i]) if coef.is_Rational else None
            if p is not None and polynomial.free_in_factors(p, R):
                # A polynomial row solved with a rational coefficient: its monomials without R
                # over −coef, as expand(−row(R = 0)/coef) gives them.
                value = polynomial.expr({mono: polynomial.Q(c) / -polynomial.number(coef) for mono, c in p.items()
                                         if not any(g == R for g, _ in mono)})
            else:
                value = -(rows[i].xreplace({R: 0})) / coef
                # A lever-arm pivot (cos θ …) leaves a fraction worth simplifying; ±1 needs none.
                # (trigsimp writes cos θ/sin θ as 1/tan θ: back to sines and cosines, which the
                # agreement's exact test and the pages read)
                value = expand(value if coef.is_number else sin_cos(trigsimp(value)))
            used.add(i)
            steps.append(EliminationStep(R, i, value))
            for k in sorted(holders[R]):
                if k in used:
                    continue
                rows[k] = _substituted(rows[k], R, value)
                for S in holds[k]:
                    holders[S].discard(k)
                holds[k] = rows[k].free_symbols & place.keys()
                for S in holds[k]:
                    holders[S].add(k)
                substituted[k].append(R)
                version[k] += 1
                candidates(k)
            remaining.remove(R)
        # Back-substitute so that every reaction is free of the others.
        solved: dict[sp.Symbol, sp.Expr] = {}
        for step in reversed(steps):
            solved[step.reaction] = expand(step.value.xreplace(solved))
        left = [EquationOfMotion(i, rows[i], substituted[i]) for i in rows if i not in used]
        return steps, solved, left

    @property
    def steps(self) -> list[EliminationStep]:
        return self._elimination[0]

    @property
    def reactions(self) -> dict[sp.Symbol, sp.Expr]:
        return self._elimination[1]

    @cached_property
    def equations(self) -> list[EquationOfMotion]:
        m = self.model
        left = self._elimination[2]
        # Give each left-over balance to a coordinate of its own body (the body's angle for a
        # moment balance, a coordinate that moves G along the balance's axis at a constant rate
        # for a force balance), else to the one whose acceleration it carries most; orient it so
        # that this acceleration has a positive coefficient at the equilibrium.
        qdd = m.qdd
        point = numeric_points(m, 1, seed=7)[0]
        # The orientation is read near the equilibrium (the linear equations are taken there):
        # the same parameter values, every coordinate and rate at zero.
        near_rest = {**point, **{s: 0 for s in m.q + m.qd}}
        at_point, at_rest = _Signs(point), _Signs(near_rest)
        place = {s: j for j, s in enumerate(qdd)}
        weights, coefficients = [], []
        for eq in left:
            # Only the accelerations the equation holds (a chain's equation holds three of n),
            # their coefficients taken once (they orient the equation below).
            held = sorted(place[s] for s in eq.lhs.free_symbols if s in place)
            c = _linear_coefficients(eq.lhs, [qdd[j] for j in held])
            w = {j: (self._owns(eq.balance, m.coordinates[j]), abs(at_point(c[qdd[j]]))) for j in held}
            weights.append(w)
            coefficients.append(c)
        order = _assignment(weights, len(qdd))
        out = []
        for j in range(len(qdd)):
            eq = left[order[j]]
            c = coefficients[order[j]].get(qdd[j], sp.S.Zero)
            sign = -1 if (at_rest(c) or at_point(c)) < 0 else 1
            out.append(EquationOfMotion(eq.balance, expand(eq.lhs) if sign == 1 else expanded_product(-1, eq.lhs),
                                        eq.substituted))
        return out

    def _owns(self, index: int, c) -> int:
        balance = self.balances[index]
        body = self.model.body(balance.body)
        if balance.axis == "M":
            return int(c.q in sp.sympify(body.angle).free_symbols)
        component = body.position[0 if balance.axis == "x" else 1]
        rate = expanded_derivative(component, c.q)   # only whether it is a constant ≠ 0 counts
        return int(rate != 0 and not rate.free_symbols & self._coordinate_set)

    @cached_property
    def _coordinate_set(self) -> frozenset:
        return frozenset(self.model.q)

    @property
    def rows(self) -> list[sp.Expr]:
        return [eq.lhs for eq in self.equations]


def _weight(expr: sp.Expr, s: sp.Symbol, point: dict) -> float:
    return abs(_sign_at_point(_linear_coefficient(expr, s), point))


def _sign_at_point(c: sp.Expr, point: dict) -> float:
    return _Signs(point)(c)


class _Signs:
    """:func:`_sign_at_point` at one point, its symbols picked out once."""

    def __init__(self, point: dict):
        self.symbols = {k: v for k, v in point.items() if isinstance(k, sp.Symbol) and k.name != "t"}

    def __call__(self, c: sp.Expr) -> float:
        v = c.xreplace(self.symbols)
        try:
            return float(v)
        except TypeError:  # a coefficient with an input or t in it: only its presence counts
            return 1.0
        except OverflowError:  # beyond floating point: its sign still says the orientation
            return float("-inf") if v.is_negative else float("inf")


def _assignment(weights: list[dict[int, tuple]], n: int) -> list[int]:
    """For each column j, the row it is given: greedy on the largest weight, rows used once.
    ``weights[i]`` maps column j to the weight of row i there (columns it lacks weigh nothing)."""
    pairs = sorted((tuple(-x for x in w), j, i) for i, row in enumerate(weights) for j, w in row.items()
                   if w[1] != 0)
    row_of: dict[int, int] = {}
    taken: set[int] = set()
    for w, j, i in pairs:
        if j not in row_of and i not in taken:
            row_of[j] = i
            taken.add(i)
    spare = iter(i for i in range(len(weights)) if i not in taken)
    return [row_of[j] if j in row_of else next(spare) for j in range(n)]
