"""Linear analysis about the equilibrium q = 0.

:func:`linearize` turns ``M(q) q̈ = f(q, q̇, t)`` into ``M q̈ + C q̇ + K q = F(t)``
the way the chapter does: coordinates from equilibrium, static forces that
balance each other already gone (the model measures spring elongations from
equilibrium), gravity on a rotating body kept through its potential. It checks
that q = 0 is an equilibrium. :class:`LinearSystem` holds the matrices and gives
natural frequencies and mode shapes for numeric values (``scipy.linalg.eigh``)
and, where sympy manages, in closed form; :func:`modal_free_response` and
:func:`frequency_response` are the closed-form responses. Time integration lives in
:mod:`mdof.simulate` (``integrate_free_response`` and ``integrate_forced_response`` are
re-exported here).

Example::

    >>> from mdof.model import load_model
    >>> from mdof.lagrange import LagrangeMethod
    >>> from mdof.linear import linearize
    >>> model = load_model("derivations/systems/sistema_1.yaml")
    >>> lin = linearize(model, LagrangeMethod(model))
    >>> lin.K
    Matrix([
    [ 3*k, -2*k,   0],
    [-2*k,  3*k,  -k],
    [   0,   -k, 2*k]])
    >>> ω, Φ = lin.modes({"m": 1, "k": 100})
    >>> [round(float(w), 3) for w in ω]
    [7.801, 14.924, 22.725]
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np
import scipy.linalg
import sympy as sp

from .kinematics import expand
from .model import Model, ModelError, derivative
from .routes import EquationsOfMotion
from .simulate import integrate_forced_response, integrate_free_response


@dataclass
class LinearSystem:
    """``M q̈ + C q̇ + K q = F(t)``: M, C, K are n × n, F is n × 1."""
    model: Model
    M: sp.Matrix
    C: sp.Matrix
    K: sp.Matrix
    F: sp.Matrix

    #: The range a parameter's value lies in (SI units), so that M, K and ω² = k/m stay inside
    #: floating point: 1e-300 kg on 1e300 N/m would be ω² = 1e600.
    VALUE_RANGE = (1e-100, 1e100)

    def values(self, params: Mapping[str, float], *, damping: bool = True) -> dict:
        """Substitution from parameter names; every parameter the matrices use must be given
        (those that enter only C need not be when ``damping`` is False). A value is a finite
        positive number within :data:`VALUE_RANGE`; a parameter that enters only C may be 0
        (no damping). A mistake is a :class:`ModelError` naming the parameter (``--params``)."""
        names = {p.name: p.symbol for p in self.model.parameters}

        def fail(message: str, name: str | None = None):
            raise ModelError(message, file=self.model.source, entry="--params", field=name)

        unknown = sorted(set(params) - set(names))
        if unknown:
            fail(f"unknown parameter(s) {', '.join(unknown)} (known: {', '.join(names)})", unknown[0])
        undamped = self.M.free_symbols | self.K.free_symbols
        damping_only = (self.C.free_symbols - undamped) & set(names.values())   # (and F: c u̇(t))
        needed = (undamped | (self.C.free_symbols if damping else set())) & set(names.values())
        missing = sorted(str(s) for s in needed - {names[k] for k in params})
        if missing:
            fail(f"give a value for {', '.join(missing)}", missing[0])
        lo, hi = self.VALUE_RANGE
        sub = {}
        for k, v in params.items():
            v = float(v)
            zero_ok = names[k] in damping_only
            if not math.isfinite(v) or v < 0 or (v == 0 and not zero_ok):
                fail(f"parameter {k} must be {'zero or ' if zero_ok else ''}positive, got {v:g}", k)
            if v != 0 and not lo <= v <= hi:
                fail(f"the value {v:g} of {k} is outside [{lo:g}, {hi:g}] (SI units)", k)
            sub[names[k]] = sp.Float(repr(v)) if v != 0 else sp.S.Zero
        return sub

    def _arrays(self, params: Mapping[str, float], matrices, damping: bool) -> tuple:
        sub = self.values(params, damping=damping)
        out = []
        for X in matrices:
            try:
                A = np.array(X.subs(sub).evalf(), dtype=float)
            except (TypeError, OverflowError):
                A = np.full(X.shape, np.nan)
            if not np.all(np.isfinite(A)):
                raise ModelError(f"with {_given(params)} a matrix entry is not a finite number",
                                 file=self.model.source, entry="--params")
            out.append(A)
        return tuple(out)

    def numeric(self, params: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M, C, K as float arrays for the given parameter values."""
        return self._arrays(params, (self.M, self.C, self.K), damping=True)

    def modes(self, params: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """Natural frequencies ω (rad/s, ascending) and mode shapes (columns, largest entry +1):
        those of M and K, undamped (a parameter that enters only C need not be given)."""
        M, K = self._arrays(params, (self.M, self.K), damping=False)
        try:
            λ, Φ = scipy.linalg.eigh(K, M)
        except (np.linalg.LinAlgError, ValueError):
            raise ModelError(f"with {_given(params)} the mass matrix is not positive definite in floating "
                             "point", file=self.model.source, entry="--params") from None
        if not (np.all(np.isfinite(λ)) and np.all(np.isfinite(Φ))):
            raise ModelError(f"with {_given(params)} the natural frequencies are beyond floating point",
                             file=self.model.source, entry="--params")
        if np.any(λ < -1e-9 * max(1.0, np.abs(λ).max())):
            raise ModelError("the stiffness matrix is not positive semi-definite: the equilibrium is "
                             "unstable for these values", file=self.model.source, entry="--params")
        λ = np.clip(λ, 0, None)
        for j in range(Φ.shape[1]):
            i = int(np.argmax(np.abs(Φ[:, j])))
            Φ[:, j] /= Φ[i, j]
        return np.sqrt(λ), Φ

    def natural_frequencies(self, params: Mapping[str, float]) -> np.ndarray:
        return self.modes(params)[0]

    def characteristic_polynomial(self, ω2: sp.Symbol | None = None) -> sp.Expr:
        """det(K − ω² M), factored."""
        ω2 = ω2 or sp.Dummy("omega2", positive=True)   # a Dummy: a parameter may be called omega2
        return sp.factor((self.K - ω2 * self.M).det(method="berkowitz"))

    def symbolic_frequencies(self) -> list[sp.Expr] | None:
        """ω² in closed form when the characteristic polynomial factors into degrees ≤ 2."""
        n = self.M.shape[0]
        if n > 4:
            return None
        ω2 = sp.Dummy("omega2", positive=True)
        poly = self.characteristic_polynomial(ω2)
        roots: list[sp.Expr] = []
        for factor, mult in sp.factor_list(poly)[1]:
            if not factor.has(ω2):
                continue
            deg = sp.degree(factor, ω2)
            if deg > 2:
                return None
            for r in sp.solve(factor, ω2):
                roots.extend([sp.simplify(r)] * mult)
        if len(roots) != n:
            return None
        return roots


def _given(params: Mapping[str, float]) -> str:
    return ", ".join(f"{k}={float(v):g}" for k, v in params.items())


def rows(lin: LinearSystem) -> list[sp.Expr]:
    """The linear equations as expressions equal to zero: (M q̈ + C q̇ + K q − F)_i."""
    m = lin.model
    e = lin.M * sp.Matrix(m.qdd) + lin.C * sp.Matrix(m.qd) + lin.K * sp.Matrix(m.q) - lin.F
    return [expand(x) for x in e]


def quadratic_part(model: Model, expr: sp.Expr) -> sp.Expr:
    """The small-motion form of an energy: its Taylor polynomial of order 2 in q, q̇ and
    the inputs about the equilibrium (what T and V become when sin θ ≈ θ, cos θ ≈ 1 − θ²/2)."""
    ε = sp.Symbol("epsilon")
    small = {s: ε * s for s in model.q + model.qd}
    small.update({i.expr: ε * i.expr for i in model.inputs})
    e = sp.sympify(expr).xreplace(small)
    return sp.expand(sp.series(e, ε, 0, 3).removeO().subs(ε, 1))


def linearize(model: Model, route: EquationsOfMotion) -> LinearSystem:
    """Linearise a route's ``M(q) q̈ = f(q, q̇, t)`` about q = 0, q̇ = 0, inputs at zero.

    Raises :class:`ModelError` when q = 0 is not an equilibrium or the mass
    matrix is singular there.
    """
    M0 = model.at_rest(route.mass_matrix)
    f = route.forcing
    q, qd = model.q, model.qd
    rest = {s: 0 for s in q + qd}
    inputs = {k: v for k, v in model.rest().items() if k not in rest}  # inputs and their rates
    n = len(q)
    K = sp.zeros(n, n)
    C = sp.zeros(n, n)
    F = sp.zeros(n, 1)
    place = {s: (0, j) for j, s in enumerate(q)}
    place.update({s: (1, j) for j, s in enumerate(qd)})
    for i in range(n):
        fi = f[i]
        if fi == 0:
            continue
        free = fi.free_symbols
        static = expand(fi.xreplace(rest).xreplace(inputs))
        if static != 0:
            raise ModelError(f"q = 0 is not an equilibrium: the equation of {model.coordinates[i].name} "
                             f"keeps {sp.sstr(static)} there (a static force that nothing balances)",
                             file=model.source, entry=f"coordinates.{model.coordinates[i].name}")
        # Only the coordinates and rates the equation holds (a chain's holds three of n).
        for kind, j in sorted(place[s] for s in free if s in place):
            X, s = (K, q[j]) if kind == 0 else (C, qd[j])
            X[i, j] = expand(-derivative(fi, s).xreplace(rest).xreplace(inputs))
        F[i] = expand(fi.xreplace(rest))
    _check_mass(model, M0)
    return LinearSystem(model, M0, C, K, F)


def _check_mass(model: Model, M: sp.Matrix) -> None:
    from .numeric import Evaluator, matrix_rank, numeric_points
    A = Evaluator(numeric_points(model, 1)[0]).matrix(M)   # the non-zero entries only
    if not np.all(np.isfinite(A)):   # beyond floating point at that point: the exact rank decides
        singular = M.rank(simplify=True) < M.shape[0]
    else:
        singular = matrix_rank(A) < M.shape[0]
    if singular:
        dead = [model.coordinates[i].name for i in range(M.shape[0]) if not np.any(A[i])]
        hint = f" (no inertia moves with {', '.join(dead)})" if dead else ""
        raise ModelError("the mass matrix is singular" + hint, file=model.source, entry="bodies")


def check_symmetric(model: Model, lin: LinearSystem) -> None:
    """M, C and K from the Lagrange route must be symmetric; raise if not."""
    for name, X in (("mass", lin.M), ("damping", lin.C), ("stiffness", lin.K)):
        entries = X.todok()
        # Cheap first: only the non-zero entries and their mirrors, and one written the same
        # as its mirror needs no expand.
        if all(e == entries.get((j, i), sp.S.Zero) or expand(e - entries.get((j, i), sp.S.Zero)) == 0
               for (i, j), e in entries.items()):
            continue
        D = (X - X.T).applyfunc(sp.expand)   # not symmetric: name the first entry that differs
        if D != sp.zeros(*X.shape):
            (i, j), _ = next(iter(D.todok().items()))
            raise ModelError(f"the {name} matrix is not symmetric (entries {i + 1},{j + 1} and {j + 1},{i + 1})",
                             file=model.source, entry="bodies")


# -- responses (numbers in, numbers out; plotting lives in mdof.draw) -------------------------

def modal_free_response(M: np.ndarray, K: np.ndarray, q0, v0, time: np.ndarray) -> np.ndarray:
    """Undamped free response by modal superposition, q(t) as an n × len(time) array.

    q(t) = Σ_r φ_r (a_r cos ω_r t + b_r/ω_r sin ω_r t) with mass-normalised modes φ_r,
    a = Φᵀ M q0 and b = Φᵀ M v0.
    """
    λ, Φ = scipy.linalg.eigh(K, M)          # Φᵀ M Φ = I
    ω = np.sqrt(np.clip(λ, 0, None))
    a = Φ.T @ M @ np.asarray(q0, float)
    b = Φ.T @ M @ np.asarray(v0, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(ω[:, None] > 0, np.sin(np.outer(ω, time)) / np.where(ω > 0, ω, 1)[:, None],
                     time[None, :])
    η = a[:, None] * np.cos(np.outer(ω, time)) + b[:, None] * s
    return Φ @ η


def frequency_response(M: np.ndarray, C: np.ndarray, K: np.ndarray, force, ω: np.ndarray) -> np.ndarray:
    """Steady-state amplitudes |X(ω)| (n × len(ω)) for the harmonic force F(t) = force · cos ωt."""
    force = np.asarray(force, float)
    out = np.empty((M.shape[0], len(ω)))
    for j, w in enumerate(ω):
        out[:, j] = np.abs(np.linalg.solve(K - w ** 2 * M + 1j * w * C, force))
    return out
