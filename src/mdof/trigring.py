"""Polynomials in the sines and cosines of single angles, in sympy's sparse polynomial rings: the
exact arithmetic of the agreement check's row-space test (:mod:`mdof.compare`), with a budget
of work.

The routes' matrices are rational functions of sines and cosines, parameters, rates and inputs.
:class:`TrigRing` writes each entry as a quotient of polynomials in the ring
ℤ[cos a, sin a, …, other quantities] (angle sums split by ``expand_trig``, so every argument is a
single angle), which sympy multiplies and divides far faster than it expands expressions.
:meth:`TrigRing.reduce` brings a polynomial to its normal form modulo cos² a + sin² a − 1
(cosines to the first power at most): for independent quantities that form is zero exactly when
the polynomial is, so a nonzero one *proves* the expression is not zero (:attr:`TrigRing.independent`
says whether the quantities are independent; a square root, say, is not).

Every product charges :class:`Work` with the number of term products it takes (deterministic:
the same matrices cost the same on any machine); past its budget :class:`OutOfBudget` is raised,
and the caller says what it proved until then.

    >>> import sympy as sp
    >>> θ, m = sp.symbols("theta m")
    >>> R = TrigRing([m * sp.cos(θ) ** 2 + m * sp.sin(θ) ** 2 - m])
    >>> n, d = R.fraction(m * sp.cos(θ) ** 2 + m * sp.sin(θ) ** 2 - m)
    >>> R.reduce(n) == 0, R.independent
    (True, True)
"""
from __future__ import annotations

from math import comb

import sympy as sp
from sympy import ZZ
from sympy.core.function import AppliedUndef
from sympy.polys.fields import FracField

from .zero import sin_cos


class OutOfBudget(Exception):
    """The work budget of an exact computation ran out."""


class Work:
    """A budget of term products; :meth:`charge` raises :class:`OutOfBudget` past it."""

    def __init__(self, budget: int):
        self.budget, self.spent = budget, 0

    def charge(self, terms: int) -> None:
        self.spent += terms
        if self.spent > self.budget:
            raise OutOfBudget(self.spent)

    def mul(self, a, b):
        self.charge(len(a) * len(b))
        return a * b


class NotRational(ValueError):
    """An entry is not a rational function of sines, cosines and independent quantities."""


class TrigRing:
    """The ring of the given expressions' sines, cosines and other quantities (see the module)."""

    def __init__(self, exprs):
        exprs = [sp.expand_trig(sin_cos(sp.sympify(e))) for e in exprs]
        if any(e.has(sp.Float) for e in exprs):
            raise NotRational("a floating-point number")   # converted to a fraction it would be another number
        args: set = set()
        for e in exprs:
            for f in e.atoms(sp.sin, sp.cos):
                args.add(f.args[0])
        self.angles = sorted(args, key=sp.default_sort_key)
        cos_ = [sp.Dummy(f"c{i}") for i in range(len(self.angles))]
        sin_ = [sp.Dummy(f"s{i}") for i in range(len(self.angles))]
        trig = {**{sp.cos(a): c for a, c in zip(self.angles, cos_)},
                **{sp.sin(a): s for a, s in zip(self.angles, sin_)}}
        # Inputs (F(t)) and their derivatives are quantities of their own at a point (xreplace
        # meets a derivative before the input inside it).
        functions: set = set()
        for e in exprs:
            functions |= e.atoms(sp.Derivative) | e.atoms(AppliedUndef)
        funcs = sorted(functions, key=sp.default_sort_key)
        fdum = {f: sp.Dummy(f"u{i}") for i, f in enumerate(funcs)}
        self._to_ring = {**trig}
        self._functions = fdum
        plain = [e.xreplace(fdum).xreplace(trig) for e in exprs]
        symbols = sorted(set().union(*(e.free_symbols for e in plain)) - set(cos_) - set(sin_),
                         key=sp.default_sort_key)
        # Independent: single symbols as angles, and no function left (sqrt, exp, Abs …).
        self.independent = (all(a.is_Symbol for a in self.angles)
                            and not any(e.atoms(sp.Function) for e in plain)
                            and all(p.exp.is_Integer for e in plain for p in e.atoms(sp.Pow)))
        if any(e.atoms(sp.Function) for e in plain):
            raise NotRational("a function other than sin and cos")
        # cos before sin (and both before the rest) in lex order: cos² is the leading term of
        # cos² + sin² − 1, so that reduce() is the normal form.
        self.gens = cos_ + sin_ + symbols
        self.field = FracField(self.gens, ZZ)
        self.ring = self.field.ring
        k = len(self.angles)
        self.pairs = [(i, k + i) for i in range(k)]
        self._back = {**{c: sp.cos(a) for a, c in zip(self.angles, cos_)},
                      **{s: sp.sin(a) for a, s in zip(self.angles, sin_)},
                      **{d: f for f, d in fdum.items()}}

    def fraction(self, e: sp.Expr):
        """(numerator, denominator) of e as polynomials of the ring."""
        e = sp.expand_trig(sin_cos(sp.sympify(e)))
        plain = e.xreplace(self._functions).xreplace(self._to_ring)
        try:
            f = self.field.from_expr(plain)
        except ValueError as err:
            raise NotRational(str(err)) from None
        return f.numer, f.denom

    def reduce(self, p):
        """The normal form of p modulo cos² + sin² − 1 for each angle: cosⁿ → cos^(n mod 2)
        (1 − sin²)^(n div 2)."""
        if not any(m[c] >= 2 for m in p.itermonoms() for c, _ in self.pairs):
            return p
        out: dict = {}
        for monom, coeff in p.items():
            parts = [(monom, coeff)]
            for c, s in self.pairs:
                k = monom[c]
                if k < 2:
                    continue
                new = []
                for m, v in parts:
                    base = list(m)
                    base[c] = k % 2
                    for r in range(k // 2 + 1):
                        mm = base.copy()
                        mm[s] += 2 * r
                        new.append((tuple(mm), v * comb(k // 2, r) * (-1) ** r))
                parts = new
            for m, v in parts:
                out[m] = out.get(m, 0) + v
        return self.ring.from_dict({m: v for m, v in out.items() if v})

    def as_expr(self, p) -> sp.Expr:
        return p.as_expr().xreplace(self._back)


def det(rows, work: Work):
    """The determinant of a square matrix of polynomials (lists of rows): :class:`Elimination`'s
    last pivot, zero when the matrix is singular."""
    if not rows:
        return 1
    if all(x == 0 for r in rows for x in r):
        return 0
    return Elimination(rows, work).det


class Elimination:
    """Bareiss' fraction-free elimination of the n rows of a matrix ``[M | f]`` (n × m, m ≥ n;
    the pivots in the first n columns, each the shortest nonzero entry of its column), kept so
    that any further row can be reduced against it: :meth:`residue` of a row is
    ± det([[M, f], [row]]) when m = n + 1, zero exactly when the row lies in their row space (M
    invertible). :attr:`det` is det(M), zero when M is singular (:attr:`singular`; then
    :meth:`residue` raises ``ZeroDivisionError``). The determinant of a square matrix (:func:`det`)
    is the same elimination with no column beside M."""

    def __init__(self, rows, work: Work):
        A = [list(r) for r in rows]
        n = len(A)
        self.work, self.steps = work, []
        ring = next(x for r in A for x in r if x != 0).ring
        prev, sign = ring.one, 1
        self.singular = False
        for k in range(n):
            candidates = [i for i in range(k, n) if A[i][k] != 0]
            if not candidates:
                self.singular, self.det = True, ring.zero
                return
            p = min(candidates, key=lambda i: (len(A[i][k]), i))
            if p != k:
                A[k], A[p] = A[p], A[k]
                sign = -sign
            pivot = A[k][k]
            for i in range(k + 1, n):
                self._update(A[i], A[k], k, prev)
            self.steps.append((A[k], prev))
            prev = pivot
        self.det = prev if sign > 0 else -prev

    def _update(self, row, pivot_row, k: int, prev) -> None:
        """One step of Bareiss on ``row``: row_j ← (row_j · pivot − row_k · pivot_row_j) / prev,
        exact."""
        pivot, work = pivot_row[k], self.work
        for j in range(k + 1, len(row)):
            num = work.mul(row[j], pivot) - work.mul(row[k], pivot_row[j])
            if prev != 1:
                work.charge(len(num) * len(prev))
                num = num.exquo(prev)
            row[j] = num
        row[k] = pivot.ring.zero

    def residue(self, row):
        if self.singular:
            raise ZeroDivisionError("singular")
        r = list(row)
        for k, (U, prev) in enumerate(self.steps):
            self._update(r, U, k, prev)
        return r[-1]
