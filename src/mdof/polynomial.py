"""Exact polynomial arithmetic on sympy expressions, internal to the engine's fast paths.

Most expressions of a derivation are polynomials: sums of products of rational numbers,
symbols and sines, cosines or inputs of plain symbols, each to a positive whole power. sympy
multiplies them out one ``Mul``/``Add`` at a time, each built, flattened, sorted and cached;
here they are a mapping {monomial: coefficient} (a monomial is a frozenset of (factor, power)
pairs, a coefficient a Python ``int`` or an exact rational :data:`Q`), multiplied, added and differentiated
with dictionaries, and turned back into one sympy expression at the end (:func:`expr`).

An expanded polynomial has one form in sympy (a sum of distinct monomials, each a product of
its coefficient and its factors in sympy's canonical order): :func:`expr` builds exactly that
form, the same arguments in the same order that ``Add``/``Mul`` would give, so that
``expr(poly(e)) == sympy.expand(e)``, structurally. Anything outside this class (a float, a
square root, a power of a sum beyond :data:`MAX_POWER`, a function of an expression) is not a
polynomial here: :func:`poly` gives None and the caller takes sympy's own path.

    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> p = poly((x - y) ** 2 / 2)
    >>> expr(p), expr(p) == sp.expand((x - y) ** 2 / 2)
    (x**2/2 - x*y + y**2/2, True)
    >>> expr(derivative(poly(sp.sin(x) ** 2 * y), x))
    2*y*sin(x)*cos(x)
    >>> poly(sp.sqrt(x)) is None
    True
"""
from __future__ import annotations

import sympy as sp
from sympy.core.basic import _args_sortkey
from sympy.core.function import AppliedUndef
from sympy.external.gmpy import MPQ

#: The exact rationals of the coefficients (sympy's own: gmpy's mpq when installed; a light
#: pure-Python class otherwise, about twice as fast as ``fractions.Fraction``).
Q = MPQ

#: Largest power of a sum multiplied out (beyond it, sympy's own expand decides).
MAX_POWER = 8

_ONE: frozenset = frozenset()
_TRIG = (sp.sin, sp.cos)


def _factor(e: sp.Basic) -> bool:
    """A factor of a monomial: a symbol, or a sine, cosine or input of plain symbols."""
    if e.is_Symbol:
        return e.is_commutative is True
    return _function_of_symbols(e)


def _function_of_symbols(e: sp.Basic) -> bool:
    return (type(e) in _TRIG or isinstance(e, AppliedUndef)) and all(a.is_Symbol for a in e.args)


def poly(e: sp.Basic) -> dict | None:
    """{monomial: coefficient} of a polynomial expression, multiplied out; None for anything else."""
    if not isinstance(e, sp.Basic):
        if isinstance(e, int) and not isinstance(e, bool):
            return {_ONE: e} if e else {}
        return None
    if e.is_Rational:
        return {_ONE: number(e)} if e else {}
    if e.is_Add:
        out: dict = {}
        for a in e.args:
            term = _monomial(a)
            if term is not None:   # most terms of a sum: one monomial, read at once
                m, c = term
                v = out.get(m, 0) + c
                if v:
                    out[m] = v
                else:
                    out.pop(m, None)
                continue
            p = poly(a)
            if p is None:
                return None
            add_to(out, p)
        return out
    if e.is_Mul:
        # A monomial's own factors gathered at once; the sums among them multiplied out.
        coeff, powers, sums = 1, {}, []
        for a in e.args:
            if a.is_Rational:
                coeff *= number(a)
            elif _factor(a):
                powers[a] = powers.get(a, 0) + 1
            elif a.is_Pow and a.exp.is_Integer and a.exp > 0 and _factor(a.base):
                powers[a.base] = powers.get(a.base, 0) + int(a.exp)
            else:
                p = poly(a)
                if p is None:
                    return None
                sums.append(p)
        out = {frozenset(powers.items()): coeff} if coeff else {}
        for p in sums:
            out = mul(out, p)
        return out
    if e.is_Pow:
        n = e.exp
        if not (n.is_Integer and n > 0):
            return None
        n = int(n)
        if _factor(e.base):
            return {frozenset(((e.base, n),)): 1}
        if n > MAX_POWER:
            return None
        base = poly(e.base)
        if base is None:
            return None
        out = base
        for _ in range(n - 1):
            out = mul(out, base)
        return out
    if _factor(e):
        return {frozenset(((e, 1),)): 1}
    return None


def _monomial(e: sp.Basic) -> tuple | None:
    """(monomial, coefficient) of a product of a number and factors (powers of factors), or
    None for anything else (a sum inside it, …)."""
    if e.is_Mul:
        coeff, powers = 1, {}
        for a in e.args:
            if a.is_Rational:
                coeff *= number(a)
            elif a.is_Pow:
                n = a.exp
                if not (n.is_Integer and n > 0 and _factor(a.base)):
                    return None
                powers[a.base] = powers.get(a.base, 0) + int(n)
            elif _factor(a):
                powers[a] = powers.get(a, 0) + 1
            else:
                return None
        return frozenset(powers.items()), coeff
    if e.is_Pow:
        n = e.exp
        if n.is_Integer and n > 0 and _factor(e.base):
            return frozenset(((e.base, int(n)),)), 1
        return None
    if e.is_Rational:
        return _ONE, number(e)
    if _factor(e):
        return frozenset(((e, 1),)), 1
    return None


def monomial(g: sp.Basic, n: int = 1) -> dict:
    """The polynomial g**n of one factor."""
    return {frozenset(((g, n),)): 1}


def scaled(p: dict, c) -> dict:
    """c · p for a number c."""
    return {m: c * v for m, v in p.items()} if c else {}


def number(r: sp.Rational):
    """A sympy rational as a Python ``int`` or a :data:`Q`."""
    return int(r.p) if r.q == 1 else Q(int(r.p), int(r.q))


def add_to(out: dict, p: dict, scale=1) -> dict:
    """``out += scale * p`` in place (terms that cancel are dropped)."""
    for m, c in p.items():
        v = out.get(m, 0) + (c if scale == 1 else scale * c)
        if v:
            out[m] = v
        else:
            out.pop(m, None)
    return out


def _times(a: frozenset, b: frozenset) -> frozenset:
    if not a:
        return b
    if not b:
        return a
    powers = dict(a)
    for g, n in b:
        powers[g] = powers.get(g, 0) + n
    return frozenset(powers.items())


def mul(p: dict, q: dict) -> dict:
    """The product of two polynomials."""
    out: dict = {}
    for a, c in p.items():
        for b, d in q.items():
            m = _times(a, b)
            v = out.get(m, 0) + c * d
            if v:
                out[m] = v
            else:
                out.pop(m, None)
    return out


def derivative(p: dict, s: sp.Symbol) -> dict | None:
    """∂p/∂s for a plain symbol s (sin s → cos s, cos s → −sin s); None when a factor is an
    input of s (its derivative is no polynomial here)."""
    out: dict = {}
    for m, c in p.items():
        for g, n in m:
            if g == s:
                d = {(g, n - 1)} if n > 1 else set()
                sign = 1
            elif g.is_Symbol or s not in g.args:
                continue
            elif type(g) is sp.sin:
                d, sign = {(sp.cos(s), 1)}, 1
            elif type(g) is sp.cos:
                d, sign = {(sp.sin(s), 1)}, -1
            else:
                return None
            if g != s and n > 1:
                d.add((g, n - 1))
            rest = frozenset(x for x in m if x[0] != g)
            add_to(out, {_times(rest, frozenset(d)): sign * n * c})
    return out


def expr(p: dict) -> sp.Expr:
    """The sympy expression of a polynomial: the form ``sympy.expand`` gives, built directly."""
    terms = []
    constant = None
    for m, c in p.items():
        if not c:
            continue
        coeff = sp.Integer(c) if isinstance(c, int) else sp.Rational(int(c.numerator), int(c.denominator))
        if not m:
            constant = coeff
            continue
        factors = [g if n == 1 else sp.Pow(g, n) for g, n in m]
        if len(factors) > 1:
            factors.sort(key=_args_sortkey)
        if coeff is sp.S.One:
            term = factors[0] if len(factors) == 1 else sp.Mul._from_args(factors, True)
        else:
            term = sp.Mul._from_args([coeff, *factors], True)
        terms.append(term)
    if not terms:
        return constant if constant is not None else sp.S.Zero
    terms.sort(key=_args_sortkey)
    if constant is not None:
        terms.insert(0, constant)
    return terms[0] if len(terms) == 1 else sp.Add._from_args(terms, True)


def substitute(p: dict, s: sp.Symbol, value: dict) -> dict | None:
    """p with the symbol s replaced by the polynomial ``value``, multiplied out; None when s is
    inside a factor (a sine of s: no polynomial here)."""
    out: dict = {}
    powers: dict[int, dict] = {0: {_ONE: 1}}
    for m, c in p.items():
        n = 0
        for g, k in m:
            if g == s:
                n = k
            elif not g.is_Symbol and s in g.free_symbols:
                return None
        if not n:
            add_to(out, {m: c})
            continue
        if n not in powers:
            below = max(j for j in powers if j < n)
            x = powers[below]
            for _ in range(n - below):
                x = mul(x, value)
            powers[n] = x
        rest = frozenset(x for x in m if x[0] != s)
        add_to(out, mul({rest: c}, powers[n]))
    return out


def free_in_factors(p: dict, s: sp.Symbol) -> bool:
    """s is no argument of a factor of p (only a factor itself): setting it to a value acts
    monomial by monomial."""
    return not any(not g.is_Symbol and s in g.free_symbols for m in p for g, _ in m)


def is_expanded(e: sp.Basic) -> bool:
    """e is written as an expanded sum already, which ``sympy.expand`` gives back as it is: a sum
    of products of atoms (no float: sympy's own order of rounding) and positive whole powers of
    symbols or of sines, cosines and inputs of symbols."""
    return all(_expanded_term(a) for a in e.args) if e.is_Add else _expanded_term(e)


def _expanded_term(e: sp.Basic) -> bool:
    return all(_expanded_factor(a) for a in e.args) if e.is_Mul else _expanded_factor(e)


def _expanded_factor(e: sp.Basic) -> bool:
    if e.is_Atom:
        return not e.is_Float
    if e.is_Pow:
        x = e.exp
        return x.is_Integer and x > 0 and (e.base.is_Symbol or _function_of_symbols(e.base))
    return _function_of_symbols(e)


def at(p: dict, value) -> dict | None:
    """p with each factor g replaced by ``value(g)`` (an expression: a number, the factor
    itself, another polynomial), multiplied out; None when a value is not a polynomial."""
    values: dict = {}
    out: dict = {}
    for m, c in p.items():
        term = {_ONE: c}
        for g, n in m:
            v = values.get(g)
            if v is None:
                v = values[g] = poly(value(g))
                if v is None:
                    return None
            for _ in range(n):
                term = mul(term, v)
        add_to(out, term)
    return out
