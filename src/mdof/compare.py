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
   exact determinant test, polynomial in sines and cosines, worked in sympy's sparse
   polynomial rings (:mod:`mdof.trigring`: the Lagrange rows eliminated once, fraction-free,
   each free-body row reduced against them); T = M_fbd M_lag⁻¹ is then reported, by Cramer's
   rule in the same ring (and ``relation_at_rest``, T at q = 0, which relates the linear
   equations). The stage has a budget of work (:data:`BUDGET` term products, deterministic):
   past it the check says which rows it proved and which it could not decide
   (``Agreement.proved`` is then False; the numeric points still agree).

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
from sympy.matrices.utilities import dotprodsimp as _dotprodsimp
from sympy.core.function import AppliedUndef

from .collector import paused_collector
from .kinematics import expand
from .model import Model
from .numeric import Evaluator, evaluate, matrix_rank, numeric_points, pattern_blocks, solve
from .printed import PrintedMatch, match_printed
from .routes import EquationsOfMotion
from .trigring import Elimination, NotRational, OutOfBudget, TrigRing, Work, det as _det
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
    proved: bool = True   # False: the exact stage was not asked for, or did not finish (checks say which rows)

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


@paused_collector()
def compare(fbd: EquationsOfMotion, lag: EquationsOfMotion, points: int = 3, exact: bool = True, tol: float = 1e-9,
            budget: int | None = None) -> Agreement:
    """Compare the free-body route and the Lagrange route of the same model. ``budget`` bounds
    the exact stage's work (:data:`BUDGET` by default)."""
    budget = BUDGET if budget is None else budget
    model = fbd.model
    Mf, ff, Ml, fl = fbd.mass_matrix, fbd.forcing, lag.mass_matrix, lag.forcing
    n = Mf.shape[0]
    checks: list[tuple[str, bool, str]] = []
    # 1. Accelerations at random points.
    compared = 0
    # The blocks of each mass matrix, found once from its pattern (the same at every point).
    blocks = {"free-body": pattern_blocks(Mf), "Lagrange": pattern_blocks(Ml)}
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
            if matrix_rank(X, blocks[name]) < n:
                msg = f"the {name} mass matrix is singular at a numeric point"
                checks.append((f"point {k + 1}", False, msg))
                return Agreement(False, None, checks, msg)
        with np.errstate(all="ignore"):
            qa, qb = solve(A, a[:, 0], blocks["free-body"]), solve(B, b[:, 0], blocks["Lagrange"])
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
        return Agreement(True, None, checks, "numeric agreement only", proved=False)
    # 2. Same rows: the cheap exact check.
    same = _same(Mf, Ml) and _same(ff, fl)
    if same:
        checks.append(("M and f equal after expand (T = I)", True, ""))
        return Agreement(True, sp.eye(n), checks, "each free-body equation is the Lagrange equation of its coordinate",
                         sp.eye(n))
    # 3. Rows related by an invertible T(q): every free-body row [M_fbd,i | f_fbd,i] lies in the
    #    row space of [M_lag | f_lag], i.e. det([[M_lag, f_lag], [M_fbd,i, f_fbd,i]]) = 0. This is a
    #    polynomial in sines and cosines, so the zero test needs no division.
    T0 = _relation_at_rest(model, Mf, Ml)
    try:
        return _row_space(model, fbd, lag, checks, T0, budget)
    except NotRational:   # a square root, a float …: sympy's own expressions decide
        return _row_space_sympy(model, fbd, lag, checks, T0)


#: The exact stage's work budget, in term products of its polynomial arithmetic (deterministic: the
#: same matrices cost the same anywhere). A planar course system of up to six coordinates takes
#: far less; past it the check says which rows it proved and stops.
BUDGET = 20_000_000

#: T = M_fbd M_lag⁻¹, which the proof does not need, gets 1/RELATION_SHARE of the budget.
RELATION_SHARE = 20

_ROWS_PROVED = "each free-body row is a combination of the Lagrange rows (exact determinant test)"


def _row_space(model: Model, fbd, lag, checks, T0, budget: int) -> Agreement:
    """The determinant test in the ring of sines and cosines (:mod:`mdof.trigring`): the Lagrange
    rows eliminated once, each free-body row (times its denominator) reduced against them; then
    T = M_fbd M_lag⁻¹ by Cramer's rule, cancelled. Each stage within the work budget."""
    Mf, ff, Ml, fl = fbd.mass_matrix, fbd.forcing, lag.mass_matrix, lag.forcing
    n = Mf.shape[0]
    ring = TrigRing(list(Mf) + list(ff) + list(Ml) + list(fl))
    P = [_poly_row(ring, list(Mf.row(i)) + [ff[i]]) for i in range(n)]
    Q = [_poly_row(ring, list(Ml.row(i)) + [fl[i]]) for i in range(n)]
    work = Work(budget)
    proved: list[int] = []
    try:
        elimination = Elimination([q for q, _ in Q], work)
        for i in range(n):
            residue = ring.reduce(elimination.residue(P[i][0]))
            if residue != 0:
                det = A_row = None
                if not ring.independent:   # not a proof of a difference: sympy decides this row
                    A_row = Ml.row_join(fl).col_join(Mf.row(i).row_join(ff.row(i)))
                    det = A_row.det(method="berkowitz")
                if det is None or not _vanishes(det):
                    msg = "the methods disagree: " + _describe_row(model, i, _row(fbd, i), _row(lag, i))
                    checks.append((f"row {i + 1} of the free-body equations is a combination of the Lagrange rows", False, msg))
                    return Agreement(False, None, checks, msg)
            proved.append(i)
    except (OutOfBudget, ZeroDivisionError) as why:
        names = ", ".join(model.coordinates[i].name for i in range(n) if i not in proved)
        done = ", ".join(model.coordinates[i].name for i in proved) or "none"
        reason = (f"the work budget ({budget:,} term products) ran out" if isinstance(why, OutOfBudget)
                  else "the Lagrange mass matrix is singular as written")
        detail = (f"not decided: {reason}; proved exactly for the rows of {done}, not for those of {names}; "
                  f"the accelerations agree at every numeric point")
        checks.append((_ROWS_PROVED, False, detail))
        msg = ("the methods agree at every numeric point; the exact determinant test proved the rows of "
               f"{done} and could not decide those of {names} ({reason})")
        return Agreement(True, None, checks, msg, T0, proved=False)
    checks.append((_ROWS_PROVED, True, ""))
    # T is a report, not part of the proof: it gets a share of the budget of its own.
    relation_budget = budget // RELATION_SHARE
    try:
        T = _relation(ring, P, Q, elimination.det, Work(relation_budget))
    except OutOfBudget:
        return Agreement(True, None, checks, "the free-body equations are combinations T of the Lagrange "
                         f"equations (proved); T itself was not written out within its work budget "
                         f"({relation_budget:,} term products): T at rest is given", T0)
    return Agreement(True, T, checks, "the free-body equations are combinations T of the Lagrange equations", T0)


def _poly_row(ring: TrigRing, entries: list) -> tuple[list, object]:
    """The entries of one row over their common denominator d: (d · entries, d), polynomials."""
    fractions = [ring.fraction(e) for e in entries]
    d = ring.ring.one
    for _, den in fractions:
        d = d.lcm(den)
    return [ring.reduce(num * d.exquo(den)) for num, den in fractions], d


def _relation(ring: TrigRing, P, Q, det_M, work: Work, tidy=None) -> sp.Matrix:
    """T = M_fbd M_lag⁻¹ by Cramer's rule on the rows as polynomials (row i of the free-body
    route and row j of Lagrange's times their denominators d_i, e_j):
    T_ij = e_j det(M_lag with row j replaced by M_fbd,i) / (d_i det M_lag), each fraction cancelled
    and, when small, tidied (``tidy``, :func:`mdof.zero.tidy` by default)."""
    tidy = tidy or _tidy
    n = len(P)
    M = [q[:n] for q, _ in Q]
    D = ring.reduce(det_M)
    T = sp.zeros(n, n)
    for i, (p, d_i) in enumerate(P):
        for j, (_, e_j) in enumerate(Q):
            rows = M[:j] + [p[:n]] + M[j + 1:]
            num = ring.reduce(work.mul(e_j, _det(rows, work)))
            if num == 0:
                continue
            den = ring.reduce(work.mul(d_i, D))
            work.charge(len(num) * len(den))
            _, num, den = num.cofactors(den)
            if den.LC < 0:
                num, den = -num, -den
            e = ring.as_expr(num) / ring.as_expr(den)
            T[i, j] = tidy(e) if sp.count_ops(e) <= _TIDY_OPS else e
    return T


#: Entries of T up to this many operations are tidied (trigsimp, factor): a small entry reads
#: better, and its tidying costs little.
_TIDY_OPS = 40


def _relation_at_rest(model: Model, Mf: sp.Matrix, Ml: sp.Matrix) -> sp.Matrix:
    """T at q = 0 from the mass matrices at rest: T(0) = M_fbd(0) M_lag(0)⁻¹, in the ring of the
    parameters (sympy's simplify on LU's nested fractions of a larger system takes minutes)."""
    A, B = model.at_rest(Mf), model.at_rest(Ml)
    try:
        ring = TrigRing(list(A) + list(B))
        P = [_poly_row(ring, list(A.row(i))) for i in range(A.rows)]
        Q = [_poly_row(ring, list(B.row(i))) for i in range(B.rows)]
        work = Work(BUDGET)
        return _relation(ring, P, Q, _det([q for q, _ in Q], work), work, tidy=sp.simplify)
    except (NotRational, OutOfBudget):
        return (B.T.LUsolve(A.T)).T.applyfunc(sp.simplify)


def _row_space_sympy(model: Model, fbd, lag, checks, T0) -> Agreement:
    """The determinant test on sympy's expressions, for matrices outside the ring of sines and
    cosines (a square root, a floating-point number …)."""
    Mf, ff, Ml, fl = fbd.mass_matrix, fbd.forcing, lag.mass_matrix, lag.forcing
    n = Mf.shape[0]
    A = Ml.row_join(fl)
    for i in range(n):
        # Without sympy's simplification of each product on the way (dotprodsimp, a cancel of
        # every entry: most of the stage's time with a square root in the rows): the zero test
        # below is exact on the plain products.
        with _dotprodsimp(False):
            det = A.col_join(Mf.row(i).row_join(ff.row(i))).det(method="berkowitz")
        if not _vanishes(det):
            msg = "the methods disagree: " + _describe_row(model, i, _row(fbd, i), _row(lag, i))
            checks.append((f"row {i + 1} of the free-body equations is a combination of the Lagrange rows", False, msg))
            return Agreement(False, None, checks, msg)
    checks.append((_ROWS_PROVED, True, ""))
    T = (Ml.T.LUsolve(Mf.T)).T.applyfunc(_tidy)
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
