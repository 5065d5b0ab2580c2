"""Time integration: the nonlinear equations M(q) q̈ = f(q, q̇, t) of a route, and the linear
M q̈ + C q̇ + K q = F(t) free or forced (numbers in, numbers out; plotting lives in
:mod:`mdof.draw`).

For the nonlinear equations the symbolic mass matrix and forcing of a route are turned into numpy functions
(``sympy.lambdify``) and integrated with ``scipy.integrate.solve_ivp`` (DOP853).

Example::

    >>> import mdof, numpy as np
    >>> from mdof.simulate import integrate_nonlinear
    >>> d = mdof.derive("derivations/systems/sistema_2.yaml")
    >>> q = integrate_nonlinear(d.lagrange, {"m": 1, "k": 50, "L": 0.5, "g": 9.81},
    ...                         [0.1, 0, 0], [0, 0, 0], np.linspace(0, 1, 11))
    >>> q.shape
    (3, 11)
    >>> M, C, K = (np.eye(1), np.zeros((1, 1)), 4 * np.eye(1))
    >>> round(float(integrate_free_response(M, C, K, [1.0], [0.0], np.array([0.0, np.pi / 2]))[0, 1]), 6)
    -1.0
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Mapping

import numpy as np
import sympy as sp

from .errors import ModelError
from .kinematics import t

if TYPE_CHECKING:
    from .routes import EquationsOfMotion


def first_crossing(x: np.ndarray, y: np.ndarray, level: float) -> float | None:
    """The first x at which y rises above ``level`` (linear interpolation), or None."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    above = np.nonzero(y > level)[0]
    if not len(above) or above[0] == 0:
        return None
    i = above[0]
    return float(x[i - 1] + (level - y[i - 1]) * (x[i] - x[i - 1]) / (y[i] - y[i - 1]))


def integrate_nonlinear(route: "EquationsOfMotion", values: Mapping[str, float], q0, v0, time: np.ndarray,
                        rtol: float = 1e-10, atol: float = 1e-12) -> np.ndarray:
    """q(t) (n × len(time)) of the free motion (inputs at zero) of a route's nonlinear equations."""
    from scipy.integrate import solve_ivp

    model = route.model
    sub = {p.symbol: values[p.name] for p in model.parameters if p.name in values}
    missing = [p.name for p in model.parameters if p.name not in values]
    if missing:
        raise ModelError(f"give a value for {', '.join(missing)}", file=model.source, entry="values")
    rest = {i.expr: 0 for i in model.inputs}
    M = route.mass_matrix.xreplace(sub).xreplace(rest)
    f = route.forcing.xreplace(sub).xreplace(rest)
    args = model.q + model.qd + [t]
    M_of = sp.lambdify(args, M, "numpy")
    f_of = sp.lambdify(args, f, "numpy")
    n = len(model.q)

    def rhs(time_, y):
        a = (*y, time_)
        acc = np.linalg.solve(np.asarray(M_of(*a), float), np.asarray(f_of(*a), float).ravel())
        return np.concatenate([y[n:], acc])

    sol = solve_ivp(rhs, (time[0], time[-1]), np.concatenate([q0, v0]).astype(float), t_eval=time,
                    method="DOP853", rtol=rtol, atol=atol)
    return sol.y[:n]


def integrate_free_response(M: np.ndarray, C: np.ndarray, K: np.ndarray, q0, v0, time: np.ndarray,
                            rtol: float = 1e-10, atol: float = 1e-12) -> np.ndarray:
    """Free response by numerical integration (scipy ``solve_ivp``, DOP853), n × len(time)."""
    from scipy.integrate import solve_ivp
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    sol = solve_ivp(lambda _t, y: A @ y, (time[0], time[-1]), np.concatenate([q0, v0]),
                    t_eval=time, method="DOP853", rtol=rtol, atol=atol)
    return sol.y[:n]


def integrate_forced_response(M: np.ndarray, C: np.ndarray, K: np.ndarray, force, q0, v0, time: np.ndarray,
                              method: str = "DOP853", rtol: float = 1e-9, atol: float = 1e-12,
                              max_step: float = np.inf) -> np.ndarray:
    """Response to a force vector ``force(t)`` (a callable returning n values), n × len(time)."""
    from scipy.integrate import solve_ivp
    n = M.shape[0]
    Minv = np.linalg.inv(M)

    def rhs(t, y):
        q, v = y[:n], y[n:]
        return np.concatenate([v, Minv @ (np.asarray(force(t), float) - C @ v - K @ q)])

    sol = solve_ivp(rhs, (time[0], time[-1]), np.concatenate([q0, v0]), t_eval=time, method=method,
                    rtol=rtol, atol=atol, max_step=max_step)
    return sol.y[:n]
