"""The static equilibrium at q = 0: each spring's preload, the static force that holds the weights up.

Coordinates are measured from static equilibrium and gravity stays in the model file, so at
q = 0 the springs already carry the weights. Each coordinate's generalized force vanishes there,
the weights' against the springs' static forces P_e (a tension along a line, a moment across a
twist), one balance per coordinate, linear in the preloads:

    Σ_e (∂δ_e/∂q_i) P_e = −Σ_b m_b g ∂y_b/∂q_i      at q = 0,

as a student writes k δ_st = (m₁ + m₂) g for a spring carrying two blocks (P = k δ_st: the
static deflection δ_st = P/k). :func:`solve` finds the preloads the file does not give
(``preload:``) and returns the elements with them (:class:`mdof.elements.Element`: its load is then
P + k δ, its energy P δ + k δ²/2) and the record of the step (:class:`Statics`) the pages show.

When the balances do not determine every preload (statically indeterminate: two springs in
parallel carrying one weight) the undetermined part is taken as zero if the linear equations do
not depend on it (a preload changes them only where its line turns, P × the second-order part of
its length, or where its elongation is curved in the coordinates); otherwise the file is refused,
naming the springs, and a ``preload:`` on one of them settles it. With no weight to carry, every
preload is zero (the springs at their natural length at equilibrium, as the file always meant).
Applied loads are not balanced here: a static load that nothing balances is refused by
:func:`mdof.linear.linearize`, as is a preload given wrong.

A block m hung from a spring k above it, y up: the spring carries the weight, k δ_st = m g::

    >>> from mdof.model import model_from_text
    >>> m = model_from_text('''
    ... parameters: {m: {}, k: {}, g: {}}
    ... coordinates: {y: {}}
    ... gravity: g
    ... bodies: {b: {mass: m, block: {coordinate: y, axis: [0, 1]}}}
    ... points: {C: {at: [0, 2]}}
    ... springs: {k: {between: [C, b], stiffness: k}}
    ... ''')
    >>> (e, rate), = m.statics.balances[0].terms
    >>> e.name, rate, m.statics.balances[0].rhs, m.elements[0].preload
    ('k', -1, -g*m, g*m)
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import sympy as sp

from .kinematics import expand
from .model import derivative


@dataclass(frozen=True)
class Balance:
    """The static balance of one coordinate: Σ rate·P over ``terms`` (element, ∂δ/∂q_i at rest)
    equals ``rhs``, the weights' generalized force at q = 0."""
    coordinate: object
    terms: tuple
    rhs: sp.Expr


@dataclass(frozen=True)
class Statics:
    """The step of the static equilibrium: the ``balances`` (those of coordinates a weight or a
    preload acts on), whether they ``determined`` every preload not given, and the springs whose
    preload is not zero."""
    balances: tuple
    determined: bool

    def preloaded(self, model) -> list:
        return [e for e in model.elements if e.law.preloads and e.preload != 0]


def deflection_latex(model, element) -> str:
    """The static deflection's name as a page and a figure write it: δ_st when one spring is
    preloaded, δ_st,k₁ (the spring's own name under it) when several are."""
    preloaded = [e for e in model.elements if e.law.preloads and e.preload != 0]
    return r"\delta_{\mathrm{st}}" if len(preloaded) <= 1 else rf"\delta_{{\mathrm{{st}},{element.latex}}}"


def plus_deflection(model, element, k_tex: str, inner_tex: str) -> str:
    """``k (δ_st + inner)``: a preloaded spring's force as a student writes it (``k_tex``,
    ``inner_tex`` the LaTeX of its coefficient and of its deformation)."""
    δ = deflection_latex(model, element)
    inner = inner_tex.strip()
    joined = δ if inner in ("", "0") else f"{δ} {inner}" if inner.startswith("-") else f"{δ} + {inner}"
    return rf"{k_tex} \left({joined}\right)"


def _weights(model) -> list[sp.Expr]:
    """−∂V_g/∂q_i at q = 0 for every coordinate: the weights' static generalized forces."""
    out = [sp.S.Zero] * len(model.q)
    if model.gravity is None:
        return out
    for i, q in enumerate(model.q):
        out[i] = expand(-sp.Add(*[b.mass * model.gravity * model.at_rest(derivative(b.position[1], q))
                                  for b in model.bodies if b.position[1].has(q)]))
    return out


def _hessian(model, e) -> sp.Matrix:
    """∂²δ/∂q_i∂q_j at q = 0 of an element's deformation as a preload would measure it."""
    δ = e.path.deformation(model, e.path.turns(model))
    n = len(model.q)
    H = sp.zeros(n, n)
    for i, qi in enumerate(model.q):
        if not δ.has(qi):
            continue
        di = derivative(δ, qi)
        for j, qj in enumerate(model.q):
            H[i, j] = expand(model.at_rest(derivative(di, qj)))
    return H


def solve(model, fail) -> tuple[list, Statics | None]:
    """The elements with every spring's preload, and the step's record (None when no weight and
    no preload is there). ``fail(message, entry, field)`` refuses an indeterminate file."""
    springs = [e for e in model.elements if e.law.preloads]
    given = [e for e in springs if e.given]
    weights = _weights(model)
    if not springs or (not given and all(w == 0 for w in weights)):
        return model.elements, None
    rates = {e.name: [expand(model.at_rest(derivative(e.path.deformation(model), q))) for q in model.q]
             for e in springs}
    unknown = [e for e in springs if not e.given]
    P = {e.name: sp.Dummy(f"P_{e.name}") for e in unknown}
    balances, equations = [], []
    for i, c in enumerate(model.coordinates):
        terms = tuple((e, rates[e.name][i]) for e in springs if rates[e.name][i] != 0)
        if not terms and weights[i] == 0:
            continue
        balances.append(Balance(c, terms, weights[i]))
        known = sp.Add(*[r * e.preload for e, r in terms if e.given])
        free = [r * P[e.name] for e, r in terms if not e.given]
        if free:  # a row no unknown preload enters cannot be helped: linearize refuses it
            equations.append(sp.Add(*free) + known - weights[i])
    values = {e.name: sp.S.Zero for e in unknown}
    determined = True
    solution = sp.linsolve(equations, list(P.values())) if equations and P else sp.FiniteSet(())
    if solution == sp.EmptySet:
        determined = False      # inconsistent: linearize names the coordinate nothing balances
    elif P:
        (point,) = solution
        left = sorted(set().union(*(sp.sympify(v).free_symbols for v in point)) & set(P.values()),
                      key=lambda s: s.name)
        if left:
            determined = False
            loaded = any(expand(eq.xreplace(dict.fromkeys(P.values(), 0))) != 0 for eq in equations)
            if loaded:
                _refuse_if_needed(model, unknown, P, point, left, fail)
        zero = dict.fromkeys(left, 0)
        values = {e.name: expand(sp.sympify(v).xreplace(zero)) for e, v in zip(unknown, point)}
    elements = [dataclasses.replace(e, preload=values[e.name]) if e.name in values else e
                for e in model.elements]
    new = {e.name: e for e in elements if e.law.preloads}
    balances = [Balance(b.coordinate, tuple((new[e.name], r) for e, r in b.terms), b.rhs) for b in balances]
    return elements, Statics(tuple(balances), determined)


def _refuse_if_needed(model, unknown, P, point, left, fail) -> None:
    """Refuse when a preload the balances leave free changes the linear equations."""
    H = {e.name: _hessian(model, e) for e in unknown}
    for z in left:
        direction = [sp.diff(v, z) for v in point]
        K = sp.zeros(len(model.q), len(model.q))
        for e, v in zip(unknown, direction):
            if v != 0:
                K += v * H[e.name]
        # Exactly zero, fractions over an inclined line's length combined (ℓ² and 2ℓ²).
        if any(sp.cancel(sp.together(x)) != 0 for x in K if x != 0):
            names = [e.name for e, v in zip(unknown, direction) if v != 0]
            fail(f"statically indeterminate: the weights do not determine the static forces of "
                 f"{', '.join(names)}, and the linear equations depend on them; write the static "
                 f"force of one of them as preload: (a tension along a line, N; a moment across a twist, "
                 f"N·m)", f"springs.{names[0]}", "preload")
