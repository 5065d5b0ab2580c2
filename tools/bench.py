"""make bench: an n-mass chain through both routes, the agreement check (every stage, the exact
one included) and the linearisation, beside sympy.physics.mechanics.LagrangesMethod on the same
chain. Prints a table and the growth exponent of the engine.

Times are CPU seconds of this process (``time.process_time``), the least of a few repeats, with
sympy's cache cleared before every run; wall seconds (``perf_counter``) are printed beside them,
and the ratio is taken within the same run. Usage: ``tools/bench.py [N ...]``; ``--lm-up-to N``
sets the largest chain given to LagrangesMethod (100: its time grows roughly as n³).
"""
from __future__ import annotations

import math
import os
import sys
import time

# One BLAS thread: the agreement check solves small dense systems, and on a shared machine a pool
# of spinning BLAS threads costs far more than the solve itself.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import sympy as sp  # noqa: E402
from sympy.core.cache import clear_cache  # noqa: E402
from sympy.physics import mechanics as me  # noqa: E402

from mdof import FreeBodyMethod, LagrangeMethod, agree, linearize, model_from_dict  # noqa: E402

SIZES = [3, 10, 30, 100, 300, 1000]
LM_UP_TO = 100


def chain(n: int) -> dict:
    """wall – k – m – k – m … – m – k – wall, n blocks on a smooth floor."""
    coords = {f"x{i}": {"latex": f"x_{{{i}}}"} for i in range(1, n + 1)}
    bodies = {f"b{i}": {"mass": "m", "block": {"coordinate": f"x{i}", "at": [2 * i, 0]}} for i in range(1, n + 1)}
    ends = ["A"] + [f"b{i}" for i in range(1, n + 1)] + ["B"]
    springs = {f"k{i}": {"between": [ends[i], ends[i + 1]], "stiffness": "k"} for i in range(n + 1)}
    return {"name": f"chain_{n}", "parameters": {"m": "m", "k": "k"}, "coordinates": coords,
            "bodies": bodies, "points": {"A": {"at": [0, 0]}, "B": {"at": [2 * n + 2, 0]}},
            "springs": springs}


def _clock() -> tuple[float, float]:
    return time.process_time(), time.perf_counter()


def ours(n: int) -> dict[str, float]:
    """Seconds (CPU and wall) to read the chain and derive it by both routes, then in all with
    the agreement check (numeric points, expand, exact test) and the linearisation."""
    clear_cache()
    c0, w0 = _clock()
    model = model_from_dict(chain(n))
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)
    fbd.mass_matrix, lag.mass_matrix
    c1, w1 = _clock()
    result = agree(fbd, lag)
    lin = linearize(model, lag)
    c2, w2 = _clock()
    assert result.holds and result.identity and lin.K.shape == (n, n)
    assert [name for name, ok, _ in result.checks if ok] == [name for name, _, _ in result.checks]
    return {"derive": c1 - c0, "total": c2 - c0, "derive_wall": w1 - w0, "total_wall": w2 - w0}


def mechanics(n: int) -> dict[str, float]:
    clear_cache()
    c0, w0 = _clock()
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
    c1, w1 = _clock()
    return {"total": c1 - c0, "total_wall": w1 - w0}


def best(run, n: int, repeats: int) -> dict[str, float]:
    """Each figure the least over the repeats (noise on a shared machine only adds)."""
    runs = [run(n) for _ in range(repeats)]
    return {key: min(r[key] for r in runs) for key in runs[0]}


def _repeats(n: int) -> int:
    return 3 if n <= 100 else 1


def main(argv: list[str]) -> int:
    lm_up_to = LM_UP_TO
    if "--lm-up-to" in argv:
        k = argv.index("--lm-up-to")
        lm_up_to = int(argv[k + 1])
        argv = argv[:k] + argv[k + 2:]
    sizes = [int(a) for a in argv] or SIZES
    ours(3)  # imports and first-call set-up out of the way
    print("n-mass chain: both routes derived, then proven to agree (numeric points, expand, exact) "
          "and linearised.")
    print("CPU seconds of this process, least of 3 runs (1 for n > 100), sympy's cache cleared "
          "before each; wall seconds in brackets.")
    print()
    head = f"{'n':>5}  {'derive (s)':>16}  {'+ agree + linearise (s)':>24}  {'LagrangesMethod (s)':>20}  {'ratio':>6}"
    print(head)
    print("-" * len(head), flush=True)
    totals: dict[int, float] = {}
    skipped = []
    for n in sizes:
        r = best(ours, n, _repeats(n))
        totals[n] = r["total"]
        derive = f"{r['derive']:.3f} [{r['derive_wall']:.2f}]"
        total = f"{r['total']:.3f} [{r['total_wall']:.2f}]"
        if n <= lm_up_to:
            lm = best(mechanics, n, 1 if n >= 100 else _repeats(n))
            lm_s, ratio = f"{lm['total']:.3f} [{lm['total_wall']:.1f}]", f"{lm['total'] / r['total']:.1f}"
        else:
            skipped.append(n)
            lm_s, ratio = "—", "—"
        print(f"{n:>5}  {derive:>16}  {total:>24}  {lm_s:>20}  {ratio:>6}", flush=True)
    print()
    if skipped:
        print(f"LagrangesMethod is left out for n = {', '.join(map(str, skipped))}: its time grows roughly "
              f"as n³ (minutes at n = 300); the rows there time the engine alone.")
    big = sorted(totals)[-2:]
    if len(big) == 2 and big[0] > 0 and totals[big[0]] > 0:
        a, b = big
        slope = math.log(totals[b] / totals[a]) / math.log(b / a)
        print(f"growth exponent of the engine (slope of log time vs log n, n = {a} → {b}): {slope:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
