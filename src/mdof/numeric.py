"""Numbers for symbolic expressions: the one generator of random points of a model and their
evaluation.

:func:`numeric_points` draws substitutions for every symbol of a model (parameters,
coordinates, rates, inputs and their rates, t). The agreement check evaluates both routes
there (:mod:`mdof.compare`), the free-body route decides the sign and the coordinate of each
left-over equation there (:mod:`mdof.fbd`), and the linearisation tests the mass matrix there.

    >>> import mdof
    >>> m = mdof.load_model("derivations/systems/sistema_1.yaml")
    >>> p = numeric_points(m, 1)[0]
    >>> 0.5 <= p[m.parameters[0].symbol] <= 2, round(evaluate(m.q[0] - m.q[0], p), 12)
    (True, 0.0)
"""
from __future__ import annotations

import math
import random

import numpy as np
import sympy as sp

from .kinematics import t


def numeric_points(model, count: int = 3, seed: int = 2024) -> list[dict]:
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


class Evaluator:
    """:func:`evaluate` at one point, the point's substitutions split once (not once per
    expression): derivatives of the inputs first, then the inputs, then the symbols; a stage with
    nothing to replace is skipped (it would give the expression back unchanged)."""

    def __init__(self, point: dict):
        self.derivs = {k: v for k, v in point.items() if isinstance(k, sp.Derivative)}
        rest = {k: v for k, v in point.items() if not isinstance(k, sp.Derivative)}
        self.functions = {k: v for k, v in rest.items() if not isinstance(k, sp.Symbol)}
        self.symbols = {k: v for k, v in rest.items() if isinstance(k, sp.Symbol)}
        # An expression met again (the same entry in both routes, a mass on every diagonal
        # place) gets the float it got the first time: the evaluation is deterministic.
        self.memo: dict[sp.Expr, float] = {}
        self.floats = {k: float(v) for k, v in self.symbols.items()}
        self.values = {k: float(v) for k, v in {**self.functions, **self.derivs}.items()}

    def __call__(self, expr: sp.Expr) -> float:
        value = self.memo.get(expr)
        if value is None:
            try:
                value = self._walk(expr)
            except OverflowError:   # beyond floating point: the caller sees it is not finite
                value = float("inf")
            self.memo[expr] = value
        return value

    def _walk(self, e: sp.Expr) -> float:
        """The float of e by a walk of its tree in floats (sums, products, powers, sines and
        cosines, the point's symbols and inputs): no expression is rebuilt, which xreplace does
        at every node. Any other node goes to :meth:`_substitute`."""
        value = self.memo.get(e)
        if value is not None:
            return value
        if e.is_Symbol:
            value = self.floats.get(e)
            if value is None:
                value = self._substitute(e)
        elif e.is_Number:
            value = float(e)
        elif e.is_Add:
            value = 0.0
            for a in e.args:
                value += self._walk(a)
        elif e.is_Mul:
            value = 1.0
            for a in e.args:
                value *= self._walk(a)
        elif e.is_Pow and e.exp.is_Integer:
            b = self._walk(e.base)
            value = b ** int(e.exp) if b != 0 or e.exp > 0 else self._substitute(e)
        elif isinstance(e, (sp.sin, sp.cos)):
            x = self._walk(e.args[0])
            value = math.sin(x) if isinstance(e, sp.sin) else math.cos(x)
        elif e in self.values:
            value = self.values[e]
        else:
            value = self._substitute(e)
        self.memo[e] = value
        return value

    def _substitute(self, e: sp.Expr) -> float:
        """The float of e by substitution (derivatives of the inputs, inputs, symbols)."""
        if self.derivs:
            e = e.xreplace(self.derivs)
        if self.functions:
            e = e.xreplace(self.functions)
        return float(e.xreplace(self.symbols))

    def matrix(self, M: sp.Matrix) -> np.ndarray:
        """A float array of a sympy matrix, evaluating its non-zero entries only."""
        out = np.zeros(M.shape)
        for (i, j), e in M.todok().items():
            out[i, j] = self(e)
        return out


def matrix_rank(A: np.ndarray, blocks: list[list[int]] | None = None) -> int:
    """``numpy.linalg.matrix_rank(A)`` of a square matrix, block by block when A (permuted)
    is block diagonal — the mass matrix of a chain is diagonal, and an SVD of the whole n × n
    costs O(n³). The singular values of A are those of its blocks, and the threshold is numpy's,
    max σ · n · ε over all of them; with one block it is numpy's call itself. ``blocks``
    (:func:`pattern_blocks` of the sympy matrix A was evaluated from) when known."""
    n = A.shape[0]
    blocks = _blocks(A) if blocks is None else blocks
    if len(blocks) <= 1:
        return int(np.linalg.matrix_rank(A))
    # A block of one entry has that entry's size as its singular value (an SVD call each would
    # cost more than all the rest on a chain's diagonal).
    single = [b[0] for b in blocks if len(b) == 1]
    σ = np.concatenate([np.abs(A[single, single])] +
                       [np.linalg.svd(A[np.ix_(b, b)], compute_uv=False) for b in blocks if len(b) > 1])
    tol = σ.max() * n * np.finfo(σ.dtype).eps
    return int(np.count_nonzero(σ > tol))


def _blocks(A: np.ndarray) -> list[list[int]]:
    """The index sets of the connected parts of A's non-zero pattern (rows and columns joined)."""
    return _components(A.shape[0], zip(*np.nonzero(A)))


def pattern_blocks(M: sp.Matrix) -> list[list[int]]:
    """The blocks of a square sympy matrix's pattern of non-zero entries: every float matrix
    :meth:`Evaluator.matrix` makes of it is block diagonal in them (its zeros are M's zeros and
    maybe more), so :func:`matrix_rank` and :func:`solve` may take them for each point."""
    return _components(M.shape[0], M.todok().keys())


def _components(n: int, entries) -> list[list[int]]:
    parent = list(range(n))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in entries:
        a, b = root(int(i)), root(int(j))
        if a != b:
            parent[max(a, b)] = min(a, b)
    groups: dict[int, list[int]] = {}
    for i in range(n):
        groups.setdefault(root(i), []).append(i)
    return list(groups.values())


def evaluate(expr: sp.Expr, point: dict) -> float:
    """A float from an expression and a full substitution (derivatives replaced first)."""
    return Evaluator(point)(expr)


def solve(A: np.ndarray, b: np.ndarray, blocks: list[list[int]] | None = None) -> np.ndarray:
    """``numpy.linalg.solve(A, b)`` of a square A, block by block when A (permuted) is block
    diagonal, as :func:`matrix_rank` (an LU of the whole n × n costs O(n³)); with one block it is
    numpy's call itself; ``blocks`` (:func:`pattern_blocks`) when known."""
    blocks = _blocks(A) if blocks is None else blocks
    if len(blocks) <= 1:
        return np.linalg.solve(A, b)
    x = np.empty(A.shape[0], dtype=np.result_type(A, b, float))
    single = [block[0] for block in blocks if len(block) == 1]
    if single:   # a block of one entry: its one division
        if not np.all(A[single, single]):
            raise np.linalg.LinAlgError("Singular matrix")
        x[single] = b[single] / A[single, single]
    for block in blocks:
        if len(block) > 1:
            x[block] = np.linalg.solve(A[np.ix_(block, block)], b[block])
    return x
