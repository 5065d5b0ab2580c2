"""Agreement of the two routes: a check that can fail.

Both routes end in ``M(q) q̈ = f(q, q̇, t)``. They agree when they give the same
accelerations, that is when an invertible matrix T(q) relates their rows:
``M_fbd = T M_lag`` and ``f_fbd = T f_lag``. T is the identity when every
free-body equation is the Lagrange equation of its coordinate; it is not when a
moment was taken about a moving point (as in the chapter's example 7.3), and then
:func:`compare` finds T and reports it.

The checks run cheapest first and stop at the first failure:

1. the accelerations of both routes at random numeric points (floats);
2. the mass matrices and forcings entry by entry after ``expand`` (T = I);
3. otherwise each free-body row must lie in the row space of ``[M_lag | f_lag]``: an
   exact determinant test, polynomial in sines and cosines; T = M_fbd M_lag⁻¹ is then
   reported (and ``relation_at_rest``, T at q = 0, which relates the linear equations).

:func:`agree` raises :class:`MethodsDisagree` with the equation and the terms that
differ; :func:`compare` returns an :class:`Agreement` either way.

Example::

    >>> from mdof.model import load_model
    >>> from mdof.fbd import FreeBodyMethod
    >>> from mdof.lagrange import LagrangeMethod
    >>> from mdof.compare import agree
    >>> m = load_model("derivations/systems/sistema_2.yaml")    # doctest: +SKIP
    >>> agree(FreeBodyMethod(m), LagrangeMethod(m)).relation     # doctest: +SKIP
    Matrix([[1, 0, 0], [0, 1, 0], [0, 0, 1]])
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from .model import Model, t


class MethodsDisagree(AssertionError):
    """The two routes give different motions; the message says where."""


@dataclass
class Agreement:
    holds: bool
    relation: sp.Matrix | None            # T with M_fbd = T M_lag, f_fbd = T f_lag
    checks: list[tuple[str, bool, str]] = field(default_factory=list)
    message: str = ""
    relation_at_rest: sp.Matrix | None = None   # T at q = 0: relates the linearised equations

    @property
    def identity(self) -> bool:
        return self.relation is not None and self.relation == sp.eye(self.relation.shape[0])


def numeric_points(model: Model, count: int = 3, seed: int = 2024) -> list[dict]:
    """Random substitutions for every symbol of the model: parameters in [0.5, 2],
    coordinates and rates in [−0.6, 0.6], inputs and their derivatives in [−1, 1]."""
    rng = random.Random(seed)
    points = []
    for _ in range(count):
        p: dict = {s.symbol: sp.Float(rng.uniform(0.5, 2.0)) for s in model.parameters}
        for c in model.coordinates:
            p[c.q] = sp.Float(rng.uniform(-0.6, 0.6))
            p[c.qd] = sp.Float(rng.uniform(-0.6, 0.6))
        tv = sp.Float(rng.uniform(0, 2))
        for i in model.inputs:
            for order in (2, 1):
                p[sp.Derivative(i.expr, (t, order))] = sp.Float(rng.uniform(-1, 1))
            p[i.expr] = sp.Float(rng.uniform(-1, 1))
        p[t] = tv
        points.append(p)
    return points


def evaluate(expr: sp.Expr, point: dict) -> float:
    """A float from an expression and a full substitution (derivatives replaced first)."""
    derivs = {k: v for k, v in point.items() if isinstance(k, sp.Derivative)}
    rest = {k: v for k, v in point.items() if not isinstance(k, sp.Derivative)}
    e = expr.xreplace(derivs).xreplace({k: v for k, v in rest.items() if not isinstance(k, sp.Symbol)})
    return float(e.xreplace({k: v for k, v in rest.items() if isinstance(k, sp.Symbol)}))


def _evaluate_matrix(M: sp.Matrix, point: dict) -> np.ndarray:
    out = np.zeros(M.shape)
    for (i, j), e in M.todok().items():
        out[i, j] = evaluate(e, point)
    return out


def _even_cos_to_sin(e: sp.Expr) -> sp.Expr:
    """cosⁿ → cos^(n mod 2) (1 − sin²)^(n div 2): with single angles, a normal form."""
    return e.replace(lambda x: x.is_Pow and isinstance(x.base, sp.cos) and x.exp.is_Integer and x.exp > 1,
                     lambda x: x.base ** (x.exp % 2) * (1 - sp.sin(x.base.args[0]) ** 2) ** (x.exp // 2))


def _canonical(e: sp.Expr) -> sp.Expr:
    """Single angles, cosines to the first power at most, expanded: zero iff e is zero."""
    return sp.expand(_even_cos_to_sin(sp.expand(sp.expand_trig(e))))


def _tidy(e: sp.Expr) -> sp.Expr:
    """Simplify a small expression: cancel, trigsimp, and cos²→1−sin² (which trigsimp misses
    inside fractions); the shortest form wins."""
    e = sp.cancel(e)
    if not e.has(sp.sin, sp.cos):
        return e
    # Canonical form: single angles, cosines to the first power at most, one fraction.
    canon = sp.factor(sp.cancel(_canonical(e)))
    forms = [canon, sp.trigsimp(canon)]
    return min(forms, key=sp.count_ops)


def _is_zero(e: sp.Expr) -> bool:
    """Exact zero test, cheapest first: expand, then trigsimp, then the full simplification."""
    e = sp.expand(e)
    if e == 0:
        return True
    e = sp.expand(sp.trigsimp(e))
    if e == 0:
        return True
    return _tidy(e) == 0


def _describe_row(model: Model, i: int, fbd_row: sp.Expr, lag_row: sp.Expr) -> str:
    diff = sp.expand(fbd_row - lag_row)
    terms = sp.Add.make_args(diff)[:6]
    return (f"equation of {model.coordinates[i].name}: free-body {sp.sstr(fbd_row)} vs "
            f"Lagrange {sp.sstr(lag_row)}; they differ by {' + '.join(map(sp.sstr, terms))}"
            + (" + …" if len(sp.Add.make_args(diff)) > 6 else ""))


def compare(fbd, lag, points: int = 3, exact: bool = True, tol: float = 1e-9) -> Agreement:
    """Compare the free-body route and the Lagrange route of the same model."""
    model = fbd.model
    Mf, ff, Ml, fl = fbd.mass_matrix, fbd.forcing, lag.mass_matrix, lag.forcing
    n = Mf.shape[0]
    checks: list[tuple[str, bool, str]] = []
    # 1. Accelerations at random points.
    for k, p in enumerate(numeric_points(model, points)):
        A, a, B, b = (_evaluate_matrix(X, p) for X in (Mf, ff, Ml, fl))
        for name, X in (("free-body", A), ("Lagrange", B)):
            if np.linalg.matrix_rank(X) < n:
                msg = f"the {name} mass matrix is singular at a numeric point"
                checks.append((f"point {k + 1}", False, msg))
                return Agreement(False, None, checks, msg)
        qa, qb = np.linalg.solve(A, a[:, 0]), np.linalg.solve(B, b[:, 0])
        err = np.abs(qa - qb)
        scale = 1 + np.abs(qb)
        bad = int(np.argmax(err / scale))
        ok = bool(np.all(err <= tol * scale))
        detail = f"largest difference in the accelerations {err[bad]:.3g} ({model.coordinates[bad].name})"
        checks.append((f"accelerations at numeric point {k + 1}", ok, detail))
        if not ok:
            T = A @ np.linalg.inv(B)
            rows = [i for i in range(n) if abs(a[i, 0] - (T @ b)[i, 0]) > tol * (1 + abs(a[i, 0]))]
            i = rows[0] if rows else bad
            msg = ("the methods disagree: " + _describe_row(model, i, fbd.equations[i].lhs, lag.equations[i])
                   + f" (at a numeric point the accelerations differ by {err[bad]:.3g} in "
                   f"{model.coordinates[bad].name})")
            return Agreement(False, None, checks, msg)
    if not exact:
        return Agreement(True, None, checks, "numeric agreement only")
    # 2. Same rows: the cheap exact check.
    same = all(sp.expand(e) == 0 for e in (Mf - Ml).todok().values()) and \
        all(sp.expand(ff[i] - fl[i]) == 0 for i in range(n))
    if same:
        checks.append(("M and f equal after expand (T = I)", True, ""))
        return Agreement(True, sp.eye(n), checks, "each free-body equation is the Lagrange equation of its coordinate",
                         sp.eye(n))
    # 3. Rows related by an invertible T(q): every free-body row [M_fbd,i | f_fbd,i] lies in the
    #    row space of [M_lag | f_lag], i.e. det([[M_lag, f_lag], [M_fbd,i, f_fbd,i]]) = 0. This is a
    #    polynomial in sines and cosines, so the zero test needs no division.
    A = Ml.row_join(fl)
    for i in range(n):
        det = A.col_join(Mf.row(i).row_join(ff.row(i))).det(method="berkowitz")
        if not (_canonical(det) == 0 or _is_zero(det)):
            msg = "the methods disagree: " + _describe_row(model, i, fbd.equations[i].lhs, lag.equations[i])
            checks.append((f"row {i + 1} of the free-body equations is a combination of the Lagrange rows", False, msg))
            return Agreement(False, None, checks, msg)
    checks.append(("each free-body row is a combination of the Lagrange rows (exact determinant test)", True, ""))
    T = (Ml.T.LUsolve(Mf.T)).T.applyfunc(_tidy)
    T0 = model.at_rest(T).applyfunc(sp.simplify)
    return Agreement(True, T, checks, "the free-body equations are combinations T of the Lagrange equations", T0)


def agree(fbd, lag, **kwargs) -> Agreement:
    """Like :func:`compare`, but raise :class:`MethodsDisagree` when they do not agree."""
    result = compare(fbd, lag, **kwargs)
    if not result.holds:
        raise MethodsDisagree(result.message)
    return result


# -- printed versus derived ---------------------------------------------------------------------

@dataclass
class PrintedMatch:
    """How one printed item compares with the derived one.

    ``status``: ``"equal"``; ``"multiple"`` (a constant non-zero multiple, as an equation
    may be printed with both sides scaled); ``"combination"`` (an equation that is a
    combination of the derived equations, as moments about another point give);
    ``"differs"``. ``difference`` is printed − derived for ``differs``.
    """
    label: str
    printed: sp.Expr
    derived: sp.Expr
    status: str
    factor: sp.Expr | None = None
    difference: sp.Expr | None = None

    @property
    def matches(self) -> bool:
        return self.status != "differs"


def match_printed(label: str, printed: sp.Expr, derived: sp.Expr, *, rows: list[sp.Expr] | None = None,
                  variables: list[sp.Symbol] | None = None) -> PrintedMatch:
    """Compare a printed expression (an entry, or an equation written as lhs − rhs) with the
    derived one. Equations may match up to a constant factor, or — given the derived ``rows``
    and the ``variables`` they are linear in — as a combination of them."""
    printed, derived = sp.sympify(printed), sp.sympify(derived)
    if _is_zero(printed - derived):
        return PrintedMatch(label, printed, derived, "equal", sp.S.One)
    if _is_zero(printed + derived):  # the same equation with its sides exchanged
        return PrintedMatch(label, printed, derived, "equal", sp.S.NegativeOne)
    if derived != 0 and printed != 0:
        ratio = sp.simplify(printed / derived)
        if variables is not None and not (ratio.free_symbols & set(variables)) and ratio != 0:
            return PrintedMatch(label, printed, derived, "multiple", ratio)
    if rows is not None and variables is not None:
        # Is the printed row a combination Σ c_r row_r with coefficients free of the variables?
        cs = sp.symbols(f"c0:{len(rows)}")
        residual = sp.expand(printed - sum(c * r for c, r in zip(cs, rows)))
        eqs = [residual.coeff(v) for v in variables] + [residual.subs({v: 0 for v in variables})]
        solution = sp.solve([e for e in eqs if e != 0], cs, dict=True)
        if solution:
            return PrintedMatch(label, printed, derived, "combination",
                                sp.Matrix([solution[0].get(c, 0) for c in cs]).T)
    return PrintedMatch(label, printed, derived, "differs", difference=sp.expand(printed - derived))
