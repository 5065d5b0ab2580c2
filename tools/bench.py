"""make bench: an n-mass chain through both routes and the agreement check, beside
sympy.physics.mechanics.LagrangesMethod on the same chain. Prints a table."""
from __future__ import annotations

import sys
import time

import sympy as sp
from sympy.physics import mechanics as me

from mdof import FreeBodyMethod, LagrangeMethod, agree, linearize, model_from_dict


def chain(n: int) -> dict:
    """wall – k – m – k – m … – m – k – wall, n blocks on a smooth floor."""
    coords = {f"x{i}": {"latex": f"x_{{{i}}}"} for i in range(1, n + 1)}
    bodies = {f"b{i}": {"mass": "m", "block": {"coordinate": f"x{i}", "at": [2 * i, 0]}} for i in range(1, n + 1)}
    ends = ["A"] + [f"b{i}" for i in range(1, n + 1)] + ["B"]
    springs = {f"k{i}": {"between": [ends[i], ends[i + 1]], "stiffness": "k"} for i in range(n + 1)}
    return {"name": f"chain_{n}", "parameters": {"m": "m", "k": "k"}, "coordinates": coords,
            "bodies": bodies, "points": {"A": {"at": [0, 0]}, "B": {"at": [2 * n + 2, 0]}},
            "springs": springs}


def ours(n: int) -> tuple[float, float]:
    t0 = time.perf_counter()
    model = model_from_dict(chain(n))
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)
    fbd.mass_matrix, lag.mass_matrix
    t1 = time.perf_counter()
    result = agree(fbd, lag)
    linearize(model, lag)
    assert result.identity
    return t1 - t0, time.perf_counter() - t0


def mechanics(n: int) -> float:
    t0 = time.perf_counter()
    m, k = sp.symbols("m k", positive=True)
    q = me.dynamicsymbols(f"x1:{n + 1}")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    parts = []
    for i in range(n):
        P = O.locatenew(f"P{i}", q[i] * N.x)
        P.set_vel(N, q[i].diff() * N.x)
        p = me.Particle(f"p{i}", P, m)
        parts.append(p)
    ext = [0] + list(q) + [0]
    V = sum(k * (ext[i + 1] - ext[i]) ** 2 / 2 for i in range(n + 1))
    L = me.Lagrangian(N, *parts) - V
    lm = me.LagrangesMethod(L, q)
    lm.form_lagranges_equations()
    lm.mass_matrix, lm.forcing
    return time.perf_counter() - t0


def main() -> int:
    sizes = [int(a) for a in sys.argv[1:]] or [3, 10, 30, 100]
    print(f"{'n':>5} {'derive (s)':>11} {'+ agree (s)':>12} {'LagrangesMethod (s)':>20} {'ratio':>7}", flush=True)
    for n in sizes:
        derive_t, total = ours(n)
        lm = mechanics(n)
        print(f"{n:>5} {derive_t:>11.3f} {total:>12.3f} {lm:>20.3f} {lm / total:>7.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
