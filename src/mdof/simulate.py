"""Numerical integration of the nonlinear equations M(q) q̈ = f(q, q̇, t).

The symbolic mass matrix and forcing of a route are turned into numpy functions
(``sympy.lambdify``) and integrated with ``scipy.integrate.solve_ivp``. Pure
numbers in, numbers out; plotting lives in :mod:`mdof.draw`.

Example::

    >>> import mdof, numpy as np
    >>> from mdof.simulate import integrate_nonlinear
    >>> d = mdof.derive("derivations/systems/example_7_3.yaml")          # doctest: +SKIP
    >>> q = integrate_nonlinear(d.lagrange, {"m": 1, "k": 50, "L": 0.5, "g": 9.81},
    ...                         [0, 0.5, 0], [0, 0, 0], np.linspace(0, 2, 201))  # doctest: +SKIP
"""
from __future__ import annotations

from typing import Mapping

import numpy as np
import sympy as sp

from .model import ModelError, t


def first_crossing(x: np.ndarray, y: np.ndarray, level: float) -> float | None:
    """The first x at which y rises above ``level`` (linear interpolation), or None."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    above = np.nonzero(y > level)[0]
    if not len(above) or above[0] == 0:
        return None
    i = above[0]
    return float(x[i - 1] + (level - y[i - 1]) * (x[i] - x[i - 1]) / (y[i] - y[i - 1]))


def integrate_nonlinear(route, values: Mapping[str, float], q0, v0, time: np.ndarray,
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
