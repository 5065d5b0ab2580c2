"""Linear analysis about the equilibrium q = 0.

:func:`linearize` turns ``M(q) q̈ = f(q, q̇, t)`` into ``M q̈ + C q̇ + K q = F(t)``
the way the chapter does: coordinates from equilibrium, the springs' static forces
(preloads, :mod:`mdof.statics`) balancing the weights there, gravity on a rotating body kept
through its potential and a preload where its spring turns. It checks that q = 0 is an
equilibrium (a preload given wrong, a static load that nothing balances, is refused). :class:`LinearSystem` holds the matrices and gives
natural frequencies and mode shapes for numeric values (``scipy.linalg.eigh``)
and, where sympy manages, in closed form; :func:`modal_free_response` and
:func:`frequency_response` are the closed-form responses. With damping, :func:`damped_modes`
gives each mode's damping ratio ζ and damped natural frequency ω_d from the eigenvalues of the
state-space form ẏ = A y (:func:`state_matrix`; complex modes, any C, proportional or not), and
:func:`damped_free_response` the free response from the same eigen-decomposition. Time integration lives in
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

A mass-spring-damper, m = 2 kg, k = 800 N/m, c = 8 N·s/m: ω = √(k/m) = 20 rad/s,
ζ = c/(2√(km)) = 0.1 and ω_d = ω√(1 − ζ²)::

    >>> import numpy as np
    >>> modes = damped_modes(np.array([[2.0]]), np.array([[8.0]]), np.array([[800.0]]))
    >>> round(float(modes.ω[0]), 9), round(float(modes.ζ[0]), 9), round(float(modes.ω_d[0]), 6)
    (20.0, 0.1, 19.899749)
    >>> bool(abs(modes.ω_d[0] - 20 * np.sqrt(1 - 0.1 ** 2)) < 1e-9)
    True
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np
import sympy as sp

# scipy.linalg is imported by the functions that compute with it: reading a model file's
# analysis: section (mdof.analysis, which the builder does before any source runs) needs this
# module's range of values, not SciPy's second of imports.
from . import polynomial
from .collector import paused_collector
from .kinematics import expand, filled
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
        import scipy.linalg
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
            # sqrt of a negative ω² is no frequency: say why instead of printing nan (or 0).
            raise ModelError(f"the stiffness matrix is not positive semi-definite: the equilibrium is "
                             f"unstable for these values (ω² = {λ.min():.4g} for the lowest mode)",
                             file=self.model.source, entry="--params")
        λ = np.clip(λ, 0, None)
        for j in range(Φ.shape[1]):
            i = int(np.argmax(np.abs(Φ[:, j])))
            Φ[:, j] /= Φ[i, j]
        return np.sqrt(λ), Φ

    def natural_frequencies(self, params: Mapping[str, float]) -> np.ndarray:
        return self.modes(params)[0]

    def damping_missing(self, params: Mapping[str, float]) -> list[str]:
        """The parameters of C that ``params`` leaves out (then only the undamped modes can be
        given), sorted."""
        given = {p.symbol for p in self.model.parameters if p.name in params}
        declared = {p.symbol for p in self.model.parameters}
        return sorted(str(s) for s in (self.C.free_symbols & declared) - given)

    def input_coefficients(self, name: str) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
        """How the force vector depends on the input ``name``, u(t): B₀, B₁, B₂ (n × 1) with
        F = B₀ u + B₁ u̇ + B₂ ü + (the other inputs), to first order about u = 0. A base that
        moves u(t) through a spring k and a damper c gives B₀ = k, B₁ = c."""
        u = next(i for i in self.model.inputs if i.name == name)
        U = sp.symbols("u0:3", cls=sp.Dummy)
        F = self.F
        for d in sorted(F.atoms(sp.Derivative), key=lambda e: -e.derivative_count):
            if d.expr == u.expr:                     # ü before u̇ before u
                F = F.xreplace({d: U[min(d.derivative_count, 2)]})
        F = F.xreplace({u.expr: U[0]})
        others = {}
        for i in self.model.inputs:                  # the other inputs (and their rates) at rest
            if i is not u:
                others.update({d: 0 for d in F.atoms(sp.Derivative) if d.expr == i.expr})
                others[i.expr] = 0
        F = F.xreplace(others)
        at_rest = dict.fromkeys(U, 0)
        return tuple(F.diff(Uk).xreplace(at_rest).applyfunc(expand) for Uk in U)

    def base_response(self, params: Mapping[str, float], name: str, ω: np.ndarray) -> np.ndarray:
        """X/U (complex, n × len(ω)): the steady amplitudes of the coordinates per unit amplitude
        of the input ``name`` when u(t) = U cos ωt moves a base, from the linear equations and
        the input's coefficients (:meth:`input_coefficients`):
        X = (K − ω² M + iω C)⁻¹ (B₀ + iω B₁ − ω² B₂) U."""
        M, C, K, *B = self._arrays(params, (self.M, self.C, self.K, *self.input_coefficients(name)), damping=True)
        b0, b1, b2 = (b[:, 0] for b in B)
        ω = np.asarray(ω, float)
        out = np.empty((M.shape[0], len(ω)), complex)
        for j, w in enumerate(ω):
            out[:, j] = np.linalg.solve(K - w ** 2 * M + 1j * w * C, b0 + 1j * w * b1 - w ** 2 * b2)
        return out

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
        # Its roots are its numerator's: an inertia over a radius squared (J₂ r₁²/r₂², I_p/r²)
        # makes det(K − ω² M) a fraction, whose denominator holds parameters only.
        poly = sp.numer(sp.together(self.characteristic_polynomial(ω2)))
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


@paused_collector()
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
    K, C, F = {}, {}, {}   # the entries, the matrices built at the end (kinematics.filled)
    place = {s: (0, j) for j, s in enumerate(q)}
    place.update({s: (1, j) for j, s in enumerate(qd)})
    for i in range(n):
        fi = f[i]
        if fi == 0:
            continue
        free = fi.free_symbols
        static = expand(fi.xreplace(rest).xreplace(inputs))
        if static != 0 and sp.cancel(sp.together(static)) == 0:
            static = sp.S.Zero   # fractions over (L² + h²)² and 2 (L² + h²)²: an inclined line's
        if static != 0:
            given = [e for e in model.elements if e.law.preloads and e.given]
            why = ("a static force that nothing balances" if not given else
                   "the preloads given, " + ", ".join(f"{e.name}: {sp.sstr(e.preload)}" for e in given)
                   + ", do not balance the weights")
            raise ModelError(f"q = 0 is not an equilibrium: the equation of {model.coordinates[i].name} "
                             f"keeps {sp.sstr(static)} there ({why})",
                             file=model.source, entry=f"coordinates.{model.coordinates[i].name}")
        # Only the coordinates and rates the equation holds (a chain's holds three of n).
        held = sorted(place[s] for s in free if s in place)
        p = polynomial.poly(fi)
        if p is not None:
            # A polynomial: each derivative taken and valued at rest factor by factor
            # (:mod:`mdof.polynomial`), the same entries as expand(−∂f/∂s at rest).
            def at_rest(g):
                v = g.xreplace(rest)   # a coordinate gives the int 0 of ``rest``
                return v.xreplace(inputs) if isinstance(v, sp.Basic) else v
            entries = []
            for kind, j in held:
                d = polynomial.derivative(p, q[j] if kind == 0 else qd[j])
                d = None if d is None else polynomial.at(d, at_rest)
                if d is None:
                    break
                entries.append(polynomial.expr(polynomial.scaled(d, -1)))
            if len(entries) == len(held):
                for (kind, j), e in zip(held, entries):
                    (K if kind == 0 else C)[i, j] = e
                F[i, 0] = expand(fi.xreplace(rest))
                continue
        for kind, j in held:
            X, s = (K, q[j]) if kind == 0 else (C, qd[j])
            X[i, j] = expand(-derivative(fi, s).xreplace(rest).xreplace(inputs))
        F[i, 0] = expand(fi.xreplace(rest))
    _check_mass(model, M0)
    return LinearSystem(model, M0, filled(n, n, C), filled(n, n, K), filled(n, 1, F))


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
    import scipy.linalg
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
    """Steady-state amplitudes |X(ω)| (n × len(ω)) for the harmonic force F(t) = force · cos ωt,
    damped by C: X = (K − ω² M + iω C)⁻¹ force. ``force`` is one vector (n), or one per
    frequency (n × len(ω)) when its amplitude depends on ω (a rotating unbalance, m e ω²)."""
    force = np.asarray(force, float)
    out = np.empty((M.shape[0], len(ω)))
    for j, w in enumerate(ω):
        out[:, j] = np.abs(np.linalg.solve(K - w ** 2 * M + 1j * w * C, force if force.ndim == 1 else force[:, j]))
    return out


# -- damped modes: the state-space form ---------------------------------------------------------

def state_matrix(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> np.ndarray:
    """A of the first-order form ẏ = A y of M q̈ + C q̇ + K q = 0, with y = (q, q̇):
    A = [[0, I], [−M⁻¹K, −M⁻¹C]] (2n × 2n)."""
    M, C, K = (np.atleast_2d(np.asarray(X, float)) for X in (M, C, K))
    n = M.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n)],
                     [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])


@dataclass(frozen=True)
class DampedModes:
    """The damped modes of M q̈ + C q̇ + K q = 0, from the 2n eigenvalues of the state matrix A
    (:func:`state_matrix`), one row per mode in the order of the undamped natural frequencies
    (each eigenvalue goes with the undamped mode its eigenvector moves most, measured in the
    mass-normalised undamped modal coordinates; with proportional damping that is exact).

    A mode's two eigenvalues are λ = −ζω ± iω√(1 − ζ²) when it oscillates (ζ < 1): then
    ω = |λ|, ζ = −Re λ / |λ| and ω_d = Im λ. An overdamped mode (ζ > 1) has two real ones,
    λ₁λ₂ = ω² and λ₁ + λ₂ = −2ζω, and no ω_d (0 here, :attr:`overdamped` says it); a critically
    damped one (ζ = 1) a double real one. A mode of zero frequency (a rigid-body motion) has no
    damping ratio (ζ is nan there).
    """
    λ: np.ndarray          # n × 2, each mode's two eigenvalues (the one with Im λ ≥ 0 first)
    ω: np.ndarray          # n, rad/s: √(λ₁λ₂)
    ζ: np.ndarray          # n, damping ratios
    ω_d: np.ndarray        # n, rad/s: damped natural frequencies, 0 where a mode does not oscillate

    @property
    def oscillates(self) -> np.ndarray:
        """Whether each mode oscillates (a complex pair of eigenvalues, ζ < 1)."""
        return self.ω_d > 0

    @property
    def critical(self) -> np.ndarray:
        """Whether each mode is critically damped (a double real eigenvalue, ζ = 1)."""
        with np.errstate(invalid="ignore"):
            return ~self.oscillates & (np.abs(self.ζ - 1) <= _CRITICAL)

    @property
    def overdamped(self) -> np.ndarray:
        """Whether each mode is overdamped (two distinct real eigenvalues, ζ > 1)."""
        with np.errstate(invalid="ignore"):
            return ~self.oscillates & ~self.critical & (self.ω > 0)


#: Relative size of an imaginary part below which an eigenvalue is real (a computed double real
#: eigenvalue splits by about √ε into a pair that may be complex), and the distance of ζ from 1
#: below which a mode is critically damped.
_REAL = 1e-7
_CRITICAL = 1e-6


def damped_modes(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> DampedModes:
    """Each mode's ω, damping ratio ζ and damped natural frequency ω_d from the eigenvalues of
    the state-space form (:class:`DampedModes`), for any C (proportional or not)."""
    import scipy.linalg
    from scipy.optimize import linear_sum_assignment

    M, C, K = (np.atleast_2d(np.asarray(X, float)) for X in (M, C, K))
    n = M.shape[0]
    λ, Ψ = scipy.linalg.eig(state_matrix(M, C, K))
    _, Φ = scipy.linalg.eigh(K, M)                       # undamped, Φᵀ M Φ = I: the order of the rows
    P = np.abs(Φ.T @ M @ Ψ[:n])                          # n × 2n: how much each eigenvector moves each mode
    P /= np.where(P.sum(axis=0) > 0, P.sum(axis=0), 1)
    scale = max(1.0, float(np.abs(λ).max()))
    real = np.abs(λ.imag) <= _REAL * np.maximum(np.abs(λ), scale * 1e-12)
    upper = [j for j in range(2 * n) if not real[j] and λ[j].imag > 0]
    lower = [j for j in range(2 * n) if not real[j] and λ[j].imag < 0]
    units: list[tuple[int, int]] = []                   # the two eigenvalues of each damped mode
    for j in upper:                                      # a complex pair: λ and its conjugate
        k = min(lower, key=lambda i: abs(λ[i] - λ[j].conjugate()))
        lower.remove(k)
        units.append((j, k))
    reals = [j for j in range(2 * n) if real[j]]
    if reals:                                            # two real eigenvalues per mode: by eigenvector
        rows, cols = linear_sum_assignment(-P[:, reals].T[:, np.repeat(np.arange(n), 2)])
        by_mode: dict[int, list[int]] = {}
        for r, c in zip(rows, cols):
            by_mode.setdefault(c // 2, []).append(reals[r])
        alone = sorted((js[0] for js in by_mode.values() if len(js) == 1), key=lambda j: λ[j].real)
        units += [tuple(js) for js in by_mode.values() if len(js) == 2]
        units += [(alone[i], alone[i + 1]) for i in range(0, len(alone), 2)]
    rows, cols = linear_sum_assignment(-np.array([[P[r, a] + P[r, b] for r in range(n)] for a, b in units]))
    order = [units[i] for i in rows[np.argsort(cols)]]
    pairs = np.array([[λ[a], λ[b]] for a, b in order])
    pairs = np.where(real[np.array(order)], pairs.real, pairs)
    ω = np.sqrt(np.abs(pairs[:, 0] * pairs[:, 1]))
    with np.errstate(invalid="ignore", divide="ignore"):
        ζ = np.where(ω > 0, -(pairs[:, 0] + pairs[:, 1]).real / (2 * np.where(ω > 0, ω, 1)), np.nan)
    ω_d = np.where(real[np.array(order)].any(axis=1), 0.0, np.abs(pairs[:, 0].imag))
    return DampedModes(pairs, ω, ζ, ω_d)


def damped_free_response(M: np.ndarray, C: np.ndarray, K: np.ndarray, q0, v0, time: np.ndarray) -> np.ndarray:
    """Damped free response by superposition of the state-space modes, q(t) as n × len(time).

    y(t) = Σ_r a_r ψ_r e^{λ_r t} with A ψ_r = λ_r ψ_r and Σ a_r ψ_r = y(0) = (q0, v0): complex
    modes, so any C (proportional or not). Eigenvalues that coincide (a critically damped mode,
    a rigid-body motion) have too few eigenvectors; their invariant subspace (ordered Schur
    vectors W, with A W = W T) carries them instead, as W e^{T t}.
    """
    import scipy.linalg
    A = state_matrix(M, C, K)
    n = A.shape[0] // 2
    time = np.asarray(time, float)
    λ, Ψ = scipy.linalg.eig(A)
    scale = max(1.0, float(np.abs(λ).max()))
    left = list(range(2 * n))
    blocks = []                                          # (W, T): A W = W T
    while left:
        j = left[0]
        near = [i for i in left if abs(λ[i] - λ[j]) <= 1e-5 * scale]
        left = [i for i in left if i not in near]
        if len(near) == 1:
            blocks.append((Ψ[:, [j]], np.array([[λ[j]]])))
            continue
        centre = λ[near].mean()
        T, Z, k = scipy.linalg.schur(A.astype(complex), output="complex",
                                     sort=lambda x: abs(x - centre) <= 1e-5 * scale)
        blocks.append((Z[:, :k], T[:k, :k]))
    W = np.hstack([w for w, _ in blocks])
    a = np.linalg.solve(W, np.concatenate([np.asarray(q0, float), np.asarray(v0, float)]))
    y = np.zeros((2 * n, len(time)), complex)
    start = 0
    for w, T in blocks:
        k = w.shape[1]
        c = a[start:start + k]
        start += k
        if k == 1:
            y += (w[:, 0] * c[0])[:, None] * np.exp(T[0, 0] * time)[None, :]
        else:
            # e^{T t} through a dense matrix similar to T: scipy's expm treats a triangular one
            # apart, by divided differences of e^{T_ii}, which cancel when the T_ii all but coincide.
            Q, _ = np.linalg.qr(np.vander(np.arange(2.0, k + 2)))
            B = Q.T @ T @ Q
            y += np.stack([w @ (Q @ (scipy.linalg.expm(B * s) @ (Q.T @ c))) for s in time], axis=1)
    return y[:n].real


# -- proportional damping: the undamped modes diagonalise C -------------------------------------

#: Relative size (to the largest entry) below which an off-diagonal entry of Φᵀ C Φ is zero: the
#: damping is then proportional (the page's sentence and the CLI's ``proportional_damping``).
_PROPORTIONAL = 1e-9


def modal_damping(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The undamped ω (ascending), the mass-normalised modes Φ (Φᵀ M Φ = I) and Φᵀ C Φ.

    Modes of one repeated frequency are any basis of their plane: the one in which C's block is
    diagonal is taken (so that proportional damping, C M⁻¹ K = K M⁻¹ C, always shows as a
    diagonal Φᵀ C Φ)."""
    import scipy.linalg

    M, C, K = (np.atleast_2d(np.asarray(X, float)) for X in (M, C, K))
    λ, Φ = scipy.linalg.eigh(K, M)
    scale = max(1.0, float(np.abs(λ).max()))
    start = 0
    while start < len(λ):
        end = start + 1
        while end < len(λ) and abs(λ[end] - λ[start]) <= 1e-9 * scale:
            end += 1
        if end - start > 1:                              # a repeated frequency: turn within its plane
            block = Φ[:, start:end]
            _, R = np.linalg.eigh(block.T @ C @ block)
            Φ[:, start:end] = block @ R
        start = end
    return np.sqrt(np.clip(λ, 0, None)), Φ, Φ.T @ C @ Φ


def proportional_damping(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> bool:
    """Whether the damping is proportional (classical): Φᵀ C Φ diagonal for the undamped modes
    (:func:`modal_damping`), as for C = αM + βK. C = 0 is proportional."""
    _, _, D = modal_damping(M, C, K)
    off = D - np.diag(np.diag(D))
    return bool(np.abs(off).max(initial=0.0) <= _PROPORTIONAL * float(np.abs(D).max(initial=0.0)))


def modal_damping_ratios(M: np.ndarray, C: np.ndarray, K: np.ndarray) -> np.ndarray:
    """ζᵢ = (Φᵀ C Φ)ᵢᵢ / (2ωᵢ) for the mass-normalised undamped modes, ascending ω: each mode's
    damping ratio when the damping is proportional (:func:`proportional_damping`); nan for a mode
    of zero frequency."""
    ω, _, D = modal_damping(M, C, K)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ω > 0, np.diag(D) / (2 * np.where(ω > 0, ω, 1)), np.nan)


def mode_kinds(modes: DampedModes) -> list[str]:
    """Each damped mode's kind, as the CLI's JSON writes it: ``underdamped`` (ζ < 1, it
    oscillates at ω_d), ``critical`` (ζ = 1), ``overdamped`` (ζ > 1) or ``rigid`` (ω = 0: no ζ)."""
    out = []
    for r in range(len(modes.ω)):
        out.append("underdamped" if modes.oscillates[r] else "critical" if modes.critical[r]
                   else "overdamped" if modes.overdamped[r] else "rigid")
    return out
