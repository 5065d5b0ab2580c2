"""Agreement of the two routes: a check that can fail.

Both routes end in ``M(q) q̈ = f(q, q̇, t)``. They agree when they give the same
accelerations, that is when an invertible matrix T(q) relates their rows:
``M_fbd = T M_lag`` and ``f_fbd = T f_lag``. T is the identity when every
free-body equation is the Lagrange equation of its coordinate; it is not when a
moment was taken about a moving point (as in the chapter's example 7.3), and then
:func:`compare` finds T and reports it.

The checks run cheapest first and stop at the first failure:

1. the accelerations of both routes at random numeric points (floats); a point where a value
   is beyond floating point (inf, nan) is recorded as not compared and decides nothing;
2. the mass matrices and forcings entry by entry after ``expand`` (T = I);
3. otherwise each free-body row must lie in the row space of ``[M_lag | f_lag]``: an
   exact determinant test, polynomial in sines and cosines; T = M_fbd M_lag⁻¹ is then
   reported (and ``relation_at_rest``, T at q = 0, which relates the linear equations).

:func:`agree` raises :class:`MethodsDisagree` with the equation and the terms that
differ; :func:`compare` returns an :class:`Agreement` either way. The random points come from
:mod:`mdof.numeric`, the zero tests from :mod:`mdof.zero`; :func:`match_printed` (printed
versus derived, :mod:`mdof.printed`) is re-exported here.

Example::

    >>> from mdof.model import load_model
    >>> from mdof.fbd import FreeBodyMethod
    >>> from mdof.lagrange import LagrangeMethod
    >>> from mdof.compare import agree
    >>> m = load_model("derivations/systems/sistema_2.yaml")
    >>> agree(FreeBodyMethod(m), LagrangeMethod(m)).relation
    Matrix([
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1]])
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef

from .kinematics import expand
from .model import Model
from .numeric import Evaluator, evaluate, matrix_rank, numeric_points
from .printed import PrintedMatch, match_printed
from .routes import EquationsOfMotion
from .zero import canonical as _canonical, is_zero as _is_zero, sin_cos as _sin_cos, tidy as _tidy

__all__ = ["Agreement", "MethodsDisagree", "PrintedMatch", "agree", "compare", "evaluate",
           "match_printed", "numeric_points"]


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


def _same(X: sp.Matrix, Y: sp.Matrix) -> bool:
    """X − Y expands to zero entry by entry; only the entries non-zero in X or Y are looked
    at, and an entry written the same in both needs no expand."""
    x, y = X.todok(), Y.todok()
    for key in sorted(x.keys() | y.keys()):
        a, b = x.get(key, sp.S.Zero), y.get(key, sp.S.Zero)
        if a == b:
            continue
        if expand(a - b) != 0:
            return False
    return True


def _row(route, i: int) -> sp.Expr:
    """Row i of a route, zero on every motion: its own ``rows`` when it has them, else
    (M q̈ − f)_i."""
    rows = getattr(route, "rows", None)
    if rows is not None:
        return rows[i]
    return sp.expand((route.mass_matrix.row(i) * sp.Matrix(route.model.qdd))[0] - route.forcing[i])


def _describe_row(model: Model, i: int, fbd_row: sp.Expr, lag_row: sp.Expr) -> str:
    diff = sp.expand(fbd_row - lag_row)
    terms = sp.Add.make_args(diff)[:6]
    return (f"equation of {model.coordinates[i].name}: free-body {sp.sstr(fbd_row)} vs "
            f"Lagrange {sp.sstr(lag_row)}; they differ by {' + '.join(map(sp.sstr, terms))}"
            + (" + …" if len(sp.Add.make_args(diff)) > 6 else ""))


def compare(fbd: EquationsOfMotion, lag: EquationsOfMotion, points: int = 3, exact: bool = True, tol: float = 1e-9) -> Agreement:
    """Compare the free-body route and the Lagrange route of the same model."""
    model = fbd.model
    Mf, ff, Ml, fl = fbd.mass_matrix, fbd.forcing, lag.mass_matrix, lag.forcing
    n = Mf.shape[0]
    checks: list[tuple[str, bool, str]] = []
    # 1. Accelerations at random points.
    compared = 0
    for k, p in enumerate(numeric_points(model, points)):
        at = Evaluator(p)
        A, a, B, b = (at.matrix(X) for X in (Mf, ff, Ml, fl))
        if not all(np.all(np.isfinite(X)) for X in (A, a, B, b)):
            # A value beyond floating point (inf, nan) says nothing about agreement: the exact
            # checks below decide, and exit 1 keeps meaning "the methods disagree".
            checks.append((f"accelerations at numeric point {k + 1}", True,
                           "not compared: a value is not finite in floating point (the exact checks decide)"))
            continue
        for name, X in (("free-body", A), ("Lagrange", B)):
            if matrix_rank(X) < n:
                msg = f"the {name} mass matrix is singular at a numeric point"
                checks.append((f"point {k + 1}", False, msg))
                return Agreement(False, None, checks, msg)
        with np.errstate(all="ignore"):
            qa, qb = np.linalg.solve(A, a[:, 0]), np.linalg.solve(B, b[:, 0])
        if not (np.all(np.isfinite(qa)) and np.all(np.isfinite(qb))):
            checks.append((f"accelerations at numeric point {k + 1}", True,
                           "not compared: the accelerations are not finite in floating point (the exact checks decide)"))
            continue
        compared += 1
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
            msg = ("the methods disagree: " + _describe_row(model, i, _row(fbd, i), _row(lag, i))
                   + f" (at a numeric point the accelerations differ by {err[bad]:.3g} in "
                   f"{model.coordinates[bad].name})")
            return Agreement(False, None, checks, msg)
    if not exact:
        if not compared:
            return Agreement(False, None, checks, "no numeric point could be compared (values beyond "
                             "floating point) and the exact checks were not asked for")
        return Agreement(True, None, checks, "numeric agreement only")
    # 2. Same rows: the cheap exact check.
    same = _same(Mf, Ml) and _same(ff, fl)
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
        if not _vanishes(det):
            msg = "the methods disagree: " + _describe_row(model, i, _row(fbd, i), _row(lag, i))
            checks.append((f"row {i + 1} of the free-body equations is a combination of the Lagrange rows", False, msg))
            return Agreement(False, None, checks, msg)
    checks.append(("each free-body row is a combination of the Lagrange rows (exact determinant test)", True, ""))
    T = (Ml.T.LUsolve(Mf.T)).T.applyfunc(_tidy)
    T0 = model.at_rest(T).applyfunc(sp.simplify)
    return Agreement(True, T, checks, "the free-body equations are combinations T of the Lagrange equations", T0)


def _vanishes(det: sp.Expr) -> bool:
    """Exact zero test of a determinant, cheapest first. A free-body route that solved a
    reaction from a row with a cos θ coefficient leaves that cosine in denominators: the
    determinant vanishes when its numerator does. The numerator's canonical form (single
    angles, cosines to the first power) is unique for a polynomial in the sines, cosines and
    other independent quantities, so a nonzero one proves the methods differ; anything else
    (a square root) goes to the full simplification. A tangent (which trigsimp makes of
    sin/cos) is written as sin/cos first, so that its cosine joins the denominators: expand_trig
    would split tan(q1 + q2) into tangents the canonical form does not know."""
    det = _sin_cos(det)
    if _canonical(det) == 0:
        return True
    c = _canonical(sp.fraction(sp.together(sp.expand(det)))[0])
    if c == 0:
        return True
    if _trig_polynomial(c):
        return False
    return _is_zero(det)


def _trig_polynomial(e: sp.Expr) -> bool:
    """e is a polynomial in sines and cosines of single symbols and in other independent
    quantities (symbols, inputs such as y(t) and their rates)."""
    for f in e.atoms(sp.Function):
        if isinstance(f, (sp.sin, sp.cos)):
            if not f.args[0].is_Symbol:
                return False
        elif not isinstance(f, AppliedUndef):
            return False
    return all(p.exp.is_Integer and p.exp > 0 for p in e.atoms(sp.Pow))


def agree(fbd: EquationsOfMotion, lag: EquationsOfMotion, **kwargs) -> Agreement:
    """Like :func:`compare`, but raise :class:`MethodsDisagree` when they do not agree."""
    result = compare(fbd, lag, **kwargs)
    if not result.holds:
        raise MethodsDisagree(result.message)
    return result
