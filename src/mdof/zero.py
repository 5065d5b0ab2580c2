"""Exact zero tests and tidying of trigonometric expressions (single angles), shared by the
agreement check (:mod:`mdof.compare`) and the printed-versus-derived matching
(:mod:`mdof.printed`).

    >>> import sympy as sp
    >>> θ = sp.Symbol("theta")
    >>> is_zero(sp.cos(θ) ** 2 + sp.sin(θ) ** 2 - 1), canonical(sp.cos(θ) ** 3)
    (True, -sin(theta)**2*cos(theta) + cos(theta))
"""
from __future__ import annotations

import functools

import sympy as sp


def _even_cos_to_sin(e: sp.Expr) -> sp.Expr:
    """cosⁿ → cos^(n mod 2) (1 − sin²)^(n div 2): with single angles, a normal form."""
    return e.replace(lambda x: x.is_Pow and isinstance(x.base, sp.cos) and x.exp.is_Integer and x.exp > 1,
                     lambda x: x.base ** (x.exp % 2) * (1 - sp.sin(x.base.args[0]) ** 2) ** (x.exp // 2))


def sin_cos(e: sp.Expr) -> sp.Expr:
    """tan, cot, sec and csc written with sines and cosines (trigsimp likes cos θ/sin θ as
    1/tan θ; the canonical form below knows sines and cosines only).

        >>> θ = sp.Symbol("theta")
        >>> sin_cos(sp.tan(θ) + 1 / sp.tan(2 * θ))
        sin(theta)/cos(theta) + cos(2*theta)/sin(2*theta)
    """
    e = sp.sympify(e)
    if not e.has(sp.tan, sp.cot, sp.sec, sp.csc):
        return e
    return e.replace(sp.tan, lambda a: sp.sin(a) / sp.cos(a)).replace(
        sp.cot, lambda a: sp.cos(a) / sp.sin(a)).replace(
        sp.sec, lambda a: 1 / sp.cos(a)).replace(sp.csc, lambda a: 1 / sp.sin(a))


def canonical(e: sp.Expr) -> sp.Expr:
    """Single angles, cosines to the first power at most, expanded: zero iff e is zero (a
    polynomial in sines and cosines; tan is first written sin/cos)."""
    return sp.expand(_even_cos_to_sin(sp.expand(sp.expand_trig(sin_cos(e)))))


def tidy(e: sp.Expr) -> sp.Expr:
    """Simplify a small expression: cancel, trigsimp, and cos²→1−sin² (which trigsimp misses
    inside fractions); the shortest form wins."""
    e = sp.cancel(e)
    if not e.has(sp.sin, sp.cos):
        return e
    # Canonical form: single angles, cosines to the first power at most, one fraction.
    canon = sp.factor(sp.cancel(canonical(e)))
    forms = [canon, sp.trigsimp(canon)]
    return min(forms, key=sp.count_ops)


_TRIGONOMETRIC = (sp.functions.elementary.trigonometric.TrigonometricFunction,
                  sp.functions.elementary.hyperbolic.HyperbolicFunction)


def trigsimp(e: sp.Expr) -> sp.Expr:
    """``sympy.trigsimp(e)``, skipped where e holds no trigonometric (or hyperbolic) function:
    sympy's default method then gives e back unchanged, after a costly walk. An expression
    tidied before in this process is given its result again (:func:`_trigsimp`)."""
    e = sp.sympify(e)
    if not e.has(*_TRIGONOMETRIC):
        return e
    return _trigsimp(e)


@functools.lru_cache(maxsize=4096)
def _trigsimp(e: sp.Expr) -> sp.Expr:
    """``sympy.trigsimp(e)``, once per process for equal expressions (equal in SymPy's sense: the
    same tree, the same symbols with the same assumptions; the result is a function of it): the
    routes of one model derived again (a broken diagram beside its Lagrange route, a model read
    twice, the live preview's next build) tidy the same rows, arms and energies, seconds each."""
    return sp.trigsimp(e)


def is_zero(e: sp.Expr) -> bool:
    """Exact zero test, cheapest first: expand, then trigsimp, then the full simplification."""
    e = sp.expand(e)
    if e == 0:
        return True
    e = sp.expand(sp.trigsimp(e))
    if e == 0:
        return True
    return tidy(e) == 0
