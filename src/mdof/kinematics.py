"""Kinematics of a planar model: time, derivatives, positions of points, the state of rest.

This module owns the symbol ``t``, the fast partial derivative :func:`derivative`, the planar
helpers :func:`rotation` and :func:`cross`, :func:`split_accelerations` (rows linear in q̈ as
M q̈ = f), and :class:`Kinematics`, the part of :class:`mdof.model.Model` that answers where a
point is (:meth:`~Kinematics.position`), which body it belongs to (:meth:`~Kinematics.owner`),
the total time derivative (:meth:`~Kinematics.dt`, the chain rule over q, q̇ and t), the value
at equilibrium (:meth:`~Kinematics.at_rest`).

    >>> import sympy as sp
    >>> rotation(sp.pi / 2) * sp.Matrix([1, 0])
    Matrix([
    [0],
    [1]])
    >>> cross(sp.Matrix([1, 0]), sp.Matrix([0, 2]))
    2
"""
from __future__ import annotations

import sympy as sp
from sympy.polys.domains import EXRAW, QQ, ZZ
from sympy.polys.matrices import DomainMatrix

from . import polynomial

t = sp.Symbol("t", real=True)


def _diff(e: sp.Expr, s: sp.Symbol) -> sp.Expr:
    """``e.diff(s)`` for a plain symbol s, the same expression sympy builds, without its
    ``Derivative`` object and the checks around it (which dominate the cost on the many small
    terms of a long chain). Sums, products, powers, sines and cosines follow sympy's own rules
    step by step (``Add._eval_derivative``, the Leibniz rule of ``Mul._eval_derivative_n_times``,
    ``Pow._eval_derivative``, ``Function._eval_derivative``); anything else goes to sympy."""
    if s not in e.free_symbols:
        return sp.S.Zero
    if e.is_Symbol:
        return sp.S.One
    if e.is_Add:
        return sp.Add(*[_diff(a, s) for a in e.args])
    if e.is_Mul:
        args = list(e.args)
        terms = []
        for i, a in enumerate(args):
            d = _diff(a, s)
            if d is sp.S.Zero:
                continue
            terms.append(1 * sp.Mul(*(args[:i] + [d] + args[i + 1:])))
        return sp.Add(*terms)
    if e.is_Pow:
        return _pow_rule(e, _diff(e.base, s), _diff(e.exp, s))
    if type(e) in _TRIG:
        return _function_rule(e, s)
    return sp.diff(e, s)


def _pow_rule(e: sp.Pow, dbase: sp.Expr, dexp: sp.Expr) -> sp.Expr:
    # Pow._eval_derivative: self * (dexp * log(base) + dbase * exp / base); 0 * log(base) is 0.
    if dexp is sp.S.Zero:
        return e * (dbase * e.exp / e.base)
    return e * (dexp * sp.log(e.base) + dbase * e.exp / e.base)


def _function_rule(e: sp.Expr, s: sp.Symbol) -> sp.Expr:
    # Function._eval_derivative: Σ fdiff(i) * ∂arg_i/∂s over the arguments that hold s.
    terms = []
    for i, a in enumerate(e.args, 1):
        da = _diff(a, s)
        if da is sp.S.Zero or da.is_zero:
            continue
        terms.append(e.fdiff(i) * da)
    return sp.Add(*terms)


_TRIG = (sp.sin, sp.cos)


def derivative(e: sp.Expr, s: sp.Symbol) -> sp.Expr:
    """∂e/∂s for a plain symbol s: the expression's own rule (``e._eval_derivative(s)``),
    applied without sympy's ``Derivative`` machinery (see :func:`_diff`), which dominates the
    cost on the many small terms of a long chain; anything unusual goes to ``sympy.diff``."""
    if s not in e.free_symbols:
        return sp.S.Zero
    if e.is_Symbol:
        return sp.S.One
    if e.is_Add:
        return sp.Add(*[_diff(a, s) for a in e.args])
    if e.is_Mul:
        # Mul._eval_derivative: the product rule, multiplied out factor by factor.
        args = list(e.args)
        terms = []
        for i, a in enumerate(args):
            d = _diff(a, s)
            if d:
                out = sp.S.One
                for x in args[:i] + [d] + args[i + 1:]:
                    out = out * x
                terms.append(out)
        return sp.Add.fromiter(terms)
    if e.is_Pow:
        return _pow_rule(e, _diff(e.base, s), _diff(e.exp, s))
    if type(e) in _TRIG:
        return _function_rule(e, s)
    try:
        out = e._eval_derivative(s)
    except (AttributeError, NotImplementedError, TypeError):
        out = None
    return sp.diff(e, s) if out is None else out


def expand(e):
    """``sympy.expand(e)``, faster on polynomials: a sum of products of numbers, symbols, positive
    integer powers and sines, cosines or inputs of plain symbols (most of a derivation's
    expressions). One already expanded is given back at once (none of expand's hints has anything
    to do); another such polynomial is multiplied out by :mod:`mdof.polynomial`, which builds the
    one form an expanded polynomial has in sympy (a sum of distinct monomials), so both give what
    ``sympy.expand`` gives; anything else goes to ``sympy.expand``."""
    if isinstance(e, sp.Basic):
        if polynomial.is_expanded(e):
            return e
        p = polynomial.poly(e)
        if p is not None:
            return polynomial.expr(p)
    return sp.expand(e)


def expanded_derivative(e: sp.Expr, s: sp.Symbol) -> sp.Expr:
    """``expand(derivative(e, s))``, a polynomial e differentiated term by term in
    :mod:`mdof.polynomial` (the same expression: an expanded polynomial has one form)."""
    if s not in e.free_symbols:
        return sp.S.Zero
    p = polynomial.poly(e)
    if p is not None:
        d = polynomial.derivative(p, s)
        if d is not None:
            return polynomial.expr(d)
    return expand(derivative(e, s))


def expanded_sum_derivative(terms: list[sp.Expr], s: sp.Symbol) -> sp.Expr:
    """``expand(Σ derivative(term, s))``: the polynomial terms' derivatives added as
    polynomials, one sympy expression built at the end."""
    total: dict = {}
    for e in terms:
        p = polynomial.poly(e)
        d = None if p is None else polynomial.derivative(p, s)
        if d is None:
            return expand(sp.Add(*[derivative(x, s) for x in terms]))
        polynomial.add_to(total, d)
    return polynomial.expr(total)


def expanded_product(a: sp.Expr, b: sp.Expr) -> sp.Expr:
    """``expand(a * b)``, polynomials multiplied as such."""
    p = polynomial.poly(a)
    q = None if p is None else polynomial.poly(b)
    if q is None:
        return expand(a * b)
    return polynomial.expr(polynomial.mul(p, q))


def expanded_combination(pairs: list[tuple[int, sp.Expr]]) -> sp.Expr:
    """``expand(Σ c·e)`` over (whole number c, expression e): polynomials added as such, one
    sympy expression built at the end."""
    total: dict = {}
    for c, e in pairs:
        p = polynomial.poly(e)
        if p is None:
            return expand(sp.Add(*[c * e for c, e in pairs]))
        polynomial.add_to(total, p, c)
    return polynomial.expr(total)


def split_accelerations(rows: list[sp.Expr], qdd: list[sp.Symbol]) -> tuple[sp.Matrix, sp.Matrix]:
    """Rows linear in the accelerations, ``row_i = Σ_j M_ij q̈_j − f_i``, as (M, f)."""
    n = len(qdd)
    M, f = {}, {}   # the entries, the matrices built at the end (:func:`filled`)
    zero = {s: 0 for s in qdd}
    column = {s: j for j, s in enumerate(qdd)}
    for i, row in enumerate(rows):
        # Only the accelerations the row holds (a chain's row holds two or three of n).
        held = sorted(column[s] for s in row.free_symbols if s in column)
        p = polynomial.poly(row)
        if p is not None and all(g.is_Symbol or not (g.free_symbols & zero.keys()) for m in p for g, _ in m):
            # A polynomial whose accelerations are factors of its monomials: each M_ij its
            # derivative, f_i minus the monomials free of them (row.xreplace(q̈ = 0)).
            for j in held:
                M[i, j] = polynomial.expr(polynomial.derivative(p, qdd[j]))
            f[i, 0] = polynomial.expr({m: -c for m, c in p.items() if not any(g in zero for g, _ in m)})
            continue
        for j in held:
            M[i, j] = expanded_derivative(row, qdd[j])
        f[i, 0] = expand(-row.xreplace(zero))
    return filled(len(rows), n, M), filled(len(rows), 1, f)


def column(*entries) -> sp.Matrix:
    """``sympy.Matrix(list(entries))``: the same column (the same entries, the same inner
    representation), without the constructor's reading of its many forms of input, which costs
    more than a 2 × 1 matrix's arithmetic on a long chain."""
    return sp.Matrix._new(len(entries), 1, [e if isinstance(e, sp.Basic) else sp.sympify(e) for e in entries],
                          copy=False)


def filled(rows: int, cols: int, entries: dict) -> sp.Matrix:
    """``sympy.zeros(rows, cols)`` with ``M[i, j] = e`` for each (i, j): e of ``entries``, built
    at once: the same matrix, in the domain setting the entries one by one leaves it in (ZZ while
    every entry is a whole number, QQ while a rational, else EXRAW), without a conversion of the
    whole sparse matrix at each entry set (a chain's M, f and K: thousands of entries)."""
    dod: dict = {}
    domain = ZZ
    for (i, j), e in entries.items():
        e = sp.sympify(e)
        if domain is not EXRAW and not e.is_Integer:
            domain = QQ if e.is_Rational else EXRAW
        if e != 0:
            dod.setdefault(i, {})[j] = e
    rep = DomainMatrix(dod, (rows, cols), EXRAW)
    return sp.Matrix._fromrep(rep if domain is EXRAW else rep.convert_to(domain))


def rotation(φ: sp.Expr) -> sp.Matrix:
    """Counter-clockwise rotation matrix of angle φ (2 × 2)."""
    return sp.Matrix([[sp.cos(φ), -sp.sin(φ)], [sp.sin(φ), sp.cos(φ)]])


def cross(r: sp.Matrix, F: sp.Matrix) -> sp.Expr:
    """z component of the planar cross product r × F."""
    return r[0] * F[1] - r[1] * F[0]


def _stamp(*lists: list) -> tuple:
    """What tells a cached table of a model's lists out of date: each list, its length and its
    last entry (the reader appends; :meth:`Kinematics.index` forgets every table)."""
    return tuple((id(x), len(x), id(x[-1]) if x else None) for x in lists)


class Kinematics:
    """Positions, rates and the state of rest of a model (mixed into :class:`mdof.model.Model`).

    It needs ``coordinates``, ``inputs``, ``points`` and the index of bodies by name that
    :meth:`index` builds; call :meth:`index` again after changing ``bodies`` or ``points``.
    """

    def index(self) -> None:
        """(Re)build the index of bodies by name and forget cached positions."""
        self._bodies = {b.name: b for b in self.bodies}
        self._positions: dict[str, sp.Matrix] = {}
        self._deformations: dict[int, tuple] = {}  # mdof.elements.Element.deformation
        self._rates_cache = None
        self._rest_cache = None

    #: The tables :meth:`index` forgets: caches of what the rest of the state gives, some keyed
    #: by ``id()`` (addresses, meaningless in another process).
    _CACHES = ("_positions", "_deformations", "_rates_cache", "_rest_cache")

    def __getstate__(self) -> dict:
        """The state without the caches: a pickle is the same bytes in every process (the key of
        a figure, :mod:`mdof.report.figure_inputs`), and an unpickled model never looks up a
        table keyed by the addresses of another process's objects."""
        return {k: v for k, v in self.__dict__.items() if k not in self._CACHES}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._positions, self._deformations, self._rates_cache, self._rest_cache = {}, {}, None, None

    def index_body(self, body) -> None:
        """:meth:`index` after one body was appended: the index gains it, the caches are
        forgotten."""
        self._bodies[body.name] = body
        self._positions = {}
        self._deformations = {}
        self._rates_cache = None
        self._rest_cache = None

    def dt(self, expr):
        """Total time derivative of an expression (or matrix) of q, q̇ and t."""
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.dt)
        expr = sp.sympify(expr)
        free = expr.free_symbols
        out = sp.diff(expr, t) if (t in free) else sp.S.Zero
        # The coordinates in their order, but only those the expression holds (not all n).
        rates = self._rates()
        for _, s, rate in sorted(rates[s] for s in free if s in rates):
            out += derivative(expr, s) * rate
        return out

    def dt_expanded(self, expr):
        """``expand(dt(expr))``: for a polynomial of q and q̇ without t, the chain rule taken in
        :mod:`mdof.polynomial` (the same expression, built once)."""
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.dt_expanded)
        expr = sp.sympify(expr)
        p = self.dt_poly(expr)
        return expand(self.dt(expr)) if p is None else polynomial.expr(p)

    def dt_poly(self, expr: sp.Expr, p: dict | None = None) -> dict | None:
        """d/dt of a polynomial of q and q̇ without t, as a polynomial (:mod:`mdof.polynomial`;
        ``p`` its polynomial when known); None for anything else."""
        free = expr.free_symbols
        if t in free:
            return None
        if p is None:
            p = polynomial.poly(expr)
            if p is None:
                return None
        rates = self._rates()
        out: dict = {}
        for _, s, rate in sorted(rates[s] for s in free if s in rates):
            d = polynomial.derivative(p, s)
            if d is None:
                return None
            polynomial.add_to(out, polynomial.mul(d, polynomial.monomial(rate)))
        return out

    def _rates(self) -> dict:
        """q → (place, q, q̇) and q̇ → (place, q̇, q̈), place the order in which :meth:`dt` adds
        them (coordinate by coordinate, q before q̇)."""
        coords = self.coordinates
        key = _stamp(coords)
        cache = getattr(self, "_rates_cache", None)
        if cache is None or cache[0] != key:
            table = {}
            for k, c in enumerate(self.coordinates):
                table[c.q] = ((k, 0), c.q, c.qd)
                table[c.qd] = ((k, 1), c.qd, c.qdd)
            cache = self._rates_cache = (key, table)
        return cache[1]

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

    def rest(self) -> dict:
        """The substitution of the equilibrium: q = 0, every input and its rates at zero."""
        return dict(self._rest())

    def _rest(self) -> dict:
        return self._rest_state()[1]

    def _rest_state(self) -> tuple:
        """(stamp, the substitution of the equilibrium, the values at rest found so far)."""
        # Built once per set of coordinates and inputs (every element and body asks for it).
        coords, inputs = self.coordinates, self.inputs
        key = _stamp(coords, inputs)
        cache = getattr(self, "_rest_cache", None)
        if cache is None or cache[0] != key:
            zero: dict = {c.q: 0 for c in coords}
            for i in inputs:
                zero.update({sp.Derivative(i.expr, (t, n)): 0 for n in (3, 2, 1)})
                zero[i.expr] = 0
            cache = self._rest_cache = (key, zero, {})
        return cache

    def at_rest(self, expr):
        """The value at the equilibrium: q = 0 and every input (and its rates) at zero."""
        _, zero, values = self._rest_state()
        # xreplace rebuilds (and so evaluates: sin(0) → 0) and is far faster than subs; an
        # expression asked again (a body's position, from each spring at it) is looked up.
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.at_rest)
        e = sp.sympify(expr)
        value = values.get(e)
        if value is None:
            value = values[e] = e.xreplace(zero)
        return value

    def _constant_trigsimp(self, value: sp.Expr) -> sp.Expr:
        """A sum whose coefficients hold sines and cosines of constants (an axis at a symbolic
        angle α), each coefficient simplified: x cos²α + x sin²α is x, so that an inclined
        spring's K reads k, not k sin⁴α + 2k sin²α cos²α + k cos⁴α."""
        variables = [c.q for c in self.coordinates] + [i.expr for i in self.inputs] + [t]
        groups: dict[sp.Expr, list[sp.Expr]] = {}
        for term in sp.Add.make_args(value):
            constant, rest = term.as_independent(*variables, as_Add=False)
            groups.setdefault(rest, []).append(constant)
        return expand(sp.Add(*[sp.trigsimp(sp.Add(*cs)) * rest for rest, cs in groups.items()]))
