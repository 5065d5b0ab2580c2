"""mdof.polynomial: the engine's internal polynomial arithmetic gives, structure for structure,
the expressions sympy's own expand, diff and xreplace give (so the routes' equations are the
same whichever path built them)."""
import random

import sympy as sp

from mdof import polynomial
from mdof.kinematics import expand, expanded_derivative

x, y = sp.symbols("x y", real=True)
m, k = sp.symbols("m k", positive=True)
F = sp.Function("F", real=True)
t = sp.Symbol("t", real=True)
ATOMS = [x, y, m, k, sp.sin(x), sp.cos(x), sp.sin(y), F(t), sp.Rational(1, 2), sp.Integer(3),
         sp.Integer(-2), sp.Rational(-5, 7), x ** 2, sp.cos(x) ** 2]


def _random(rng: random.Random, depth: int) -> sp.Expr:
    if depth == 0:
        return rng.choice(ATOMS)
    r = rng.random()
    parts = [_random(rng, depth - 1) for _ in range(rng.randint(2, 3))]
    if r < 0.4:
        return sp.Add(*parts)
    if r < 0.8:
        return sp.Mul(*parts)
    if r < 0.9:
        return parts[0] - parts[1]
    return parts[0] ** rng.randint(1, 3)


def _same(a: sp.Expr, b: sp.Expr) -> bool:
    """Equal, structure for structure. One object is that at once (sympy's cache hands the same
    expression back); else equal, of one hash and one tree (:func:`_one_tree`)."""
    return a is b or (a == b and hash(a) == hash(b) and _one_tree(a, b))


def _one_tree(a: sp.Basic, b: sp.Basic) -> bool:
    """Node for node the same class, the same arguments in the same order, the same atoms (a
    symbol's name and assumptions, a number's class and value): what ``srepr`` prints is made
    of these (it also orders the terms it prints, this does not), so two trees that pass print
    the same, and walking them costs a fraction of printing both (a third of this module's time)."""
    if a is b:
        return True
    if type(a) != type(b) or len(a.args) != len(b.args):
        return False
    if not a.args:
        return a._hashable_content() == b._hashable_content()
    return all(_one_tree(x, y) for x, y in zip(a.args, b.args))


def test_random_polynomials_expand_and_differentiate_as_sympy_does():
    rng = random.Random(20)
    tried = 0
    for _ in range(300):
        e = _random(rng, rng.randint(0, 3))
        p = polynomial.poly(e)
        if p is None:   # a power of a sum beyond MAX_POWER: sympy's own expand decides
            assert _same(expand(e), sp.expand(e)), e
            continue
        tried += 1
        want = sp.expand(e)   # each of sympy's answers made once, for both of the engine's paths
        assert _same(polynomial.expr(p), want), e
        assert _same(expand(e), want), e
        for s in (x, y, m):
            want = sp.expand(sp.diff(e, s))
            assert _same(polynomial.expr(polynomial.derivative(p, s)), want), (e, s)
            assert _same(expanded_derivative(e, s), want), (e, s)
        value = x + 2 * m
        sub = polynomial.substitute(p, y, polynomial.poly(value))
        if sub is None:   # y inside a factor (sin y): no polynomial substitution
            assert not polynomial.free_in_factors(p, y), e
        else:
            assert _same(polynomial.expr(sub), sp.expand(e.xreplace({y: value}))), e
        rest = polynomial.at(p, lambda g: g.xreplace({x: 0, F(t): 0}))
        assert _same(polynomial.expr(rest), sp.expand(e.xreplace({x: 0, F(t): 0}))), e
    assert tried > 250


def test_what_is_no_polynomial_goes_to_sympy():
    for e in (sp.sqrt(x), 1 / x, sp.Float(0.5) * x, sp.sin(x + y), sp.exp(x), (x + y) ** 9, sp.pi * x):
        assert polynomial.poly(e) is None
        assert _same(expand(e), sp.expand(e))
    # an input of the variable has a derivative that is no polynomial here
    assert polynomial.derivative(polynomial.poly(F(t) * x), t) is None
    assert _same(expanded_derivative(F(t) * x, t), sp.expand(sp.diff(F(t) * x, t)))
