"""Reading an expression written in a model file, without ever running it.

A model file is data from anyone, so its expressions are read by a whitelist, not by an
evaluating parser: Python's own tokenizer builds the syntax tree (:mod:`ast`), and only these
nodes are turned into sympy objects — numbers, the file's declared names, ``+ - * / **``,
unary minus and plus, parentheses, and calls *by name* of the listed functions (``sin``,
``cos``, ``sqrt``, … and the file's inputs such as ``F(t)``). Anything else (attribute access,
subscripts, strings, lambdas, comprehensions, keyword arguments, dunder names) is refused with
an :class:`ExpressionError` before a single object is built.

The work is bounded as well, so that a hostile expression is refused at once instead of
hanging whatever expands it later: the text is at most :data:`MAX_LENGTH` characters and
:data:`MAX_NODES` syntax nodes, an exponent is a number no larger than :data:`MAX_POWER`, the
degree of the expression (its exponents multiplied through nested powers, so that
``((k**12)**12)**12`` is k¹⁷²⁸) is at most :data:`MAX_DEGREE`, ``exp`` is not nested in ``exp``,
every number in it (``exp(1000)``, ``10**400``) lies within :data:`MAX_MAGNITUDE` of one (floating
point holds it, and products of a few of them), and the number of terms the expression would
have once fully expanded is at most :data:`MAX_TERMS`. Past these bounds an expression would
overflow the numeric stages (a value ``nan``, a false "the methods disagree") or hang them.

A decimal stays the decimal written: it becomes the exact fraction of its digits
(``0.25`` is 1/4, ``0.1234567890123`` is 1234567890123/10¹³), never a constant it happens to
approach (``2.718281828459045`` is not e, ``1.4142135623731`` not √2).

Example::

    >>> import sympy as sp
    >>> m, k = sp.symbols("m k", positive=True)
    >>> parse("2*m + k/3", {"m": m, "k": k})
    k/3 + 2*m
    >>> parse("0.25*m", {"m": m}), parse("2.718281828459045", {})
    (m/4, 543656365691809/200000000000000)
    >>> parse("((k**12)**12)**12", {"k": k})
    Traceback (most recent call last):
      ...
    mdof.expression.ExpressionError: the expression has degree 1728 in k (exponents multiplied through nested powers; at most 24)
    >>> parse("m.__class__", {"m": m})
    Traceback (most recent call last):
      ...
    mdof.expression.ExpressionError: not allowed in an expression: attribute access ('.')
"""
from __future__ import annotations

import ast
from collections import ChainMap
import math
from typing import Any, Mapping

import sympy as sp

#: Longest expression text accepted (characters).
MAX_LENGTH = 1000
#: Most syntax nodes in one expression.
MAX_NODES = 400
#: Largest exponent, in absolute value (numerator and denominator of a rational one).
MAX_POWER = 12
#: Most terms an expression may have once fully expanded.
MAX_TERMS = 5000
#: Largest degree of an expression in any one symbol (exponents multiplied through nested
#: powers and added over products): k**12*k**12 is 24, (k**12)**12 is 144.
MAX_DEGREE = 24
#: Largest size of a number in an expression, and smallest size of a nonzero one: 10**300 and
#: 10**-300 (floating point ends near 1.8e308 and 4.9e-324).
MAX_MAGNITUDE = sp.Float("1e300")

#: The functions (and constants) a model file may use by name.
FUNCTIONS: dict[str, Any] = {
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sqrt": sp.sqrt, "exp": sp.exp,
    "Abs": sp.Abs, "Rational": sp.Rational, "pi": sp.pi,
}


class ExpressionError(ValueError):
    """An expression that is not allowed or cannot be read; the message says why."""


# What a refused node is called in a message (the reader of a model file is no Python expert).
_REFUSED = {
    ast.Attribute: "attribute access ('.')", ast.Subscript: "subscripts ('[...]')",
    ast.Lambda: "lambda", ast.ListComp: "comprehensions", ast.SetComp: "comprehensions",
    ast.DictComp: "comprehensions", ast.GeneratorExp: "comprehensions",
    ast.Compare: "comparisons", ast.BoolOp: "'and'/'or'", ast.IfExp: "'if ... else'",
    ast.NamedExpr: "':='", ast.Starred: "'*' unpacking", ast.Dict: "mappings",
    ast.Set: "sets", ast.Tuple: "tuples", ast.JoinedStr: "strings", ast.Await: "'await'",
    ast.Yield: "'yield'", ast.YieldFrom: "'yield'",
}
_OPERATORS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


def parse(text: str, names: Mapping[str, Any], *, evaluate: bool = True,
          matrices: bool = False) -> sp.Expr:
    """The sympy expression written in ``text`` with the given ``names``.

    ``names`` maps each name the text may use to its sympy object (a symbol, an applied or
    undefined function); :data:`FUNCTIONS` are always available. ``evaluate=False`` keeps
    the written form (for display). ``matrices=True`` also admits ``Matrix([[...], ...])``.
    Raises :class:`ExpressionError` for anything outside the whitelist or the bounds.
    """
    if not isinstance(text, str):
        raise ExpressionError(f"expected a text, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"the expression is {len(text)} characters long (at most {MAX_LENGTH})")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExpressionError(f"not an expression ({exc.msg})") from None
    except (RecursionError, MemoryError, ValueError):
        raise ExpressionError("the expression is nested too deeply") from None
    count = sum(1 for _ in ast.walk(tree))
    if count > MAX_NODES:
        raise ExpressionError(f"the expression has {count} parts (at most {MAX_NODES})")
    # The text's names before the functions, looked up in place: a copy of a model's names for
    # each of its expressions costs O(n²) reading a chain of n bodies.
    known = ChainMap(names, FUNCTIONS)
    out = _Builder(known, evaluate, matrices).build(tree.body)
    for e in (out if isinstance(out, sp.MatrixBase) else [out]):
        _check_size(e)
        _check_degree(e)
        _check_numbers(e)
    return out


class _Builder:
    def __init__(self, names: Mapping[str, Any], evaluate: bool, matrices: bool):
        self.names, self.evaluate, self.matrices = names, evaluate, matrices
        self.chains: dict[type, set[int]] = {}  # sums and products built from a chain of + - or * /
        self._keep: list = []

    def build(self, node: ast.AST):
        method = getattr(self, f"_{type(node).__name__}", None)
        if method is None:
            what = _REFUSED.get(type(node), f"'{type(node).__name__}'")
            raise ExpressionError(f"not allowed in an expression: {what}")
        return method(node)

    def _Constant(self, node: ast.Constant):
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            kind = "strings" if isinstance(v, (str, bytes)) else repr(v)
            raise ExpressionError(f"not allowed in an expression: {kind}" if kind == "strings"
                                  else f"not allowed in an expression: the constant {kind}")
        if isinstance(v, float):
            if not math.isfinite(v):
                raise ExpressionError(f"the number {v!r} is not finite")
            return decimal(v) if self.evaluate else sp.Float(repr(v))
        return sp.Integer(v)

    def _Name(self, node: ast.Name):
        name = node.id
        if name.startswith("_"):
            raise ExpressionError(f"the name '{name}' is not allowed (names may not start with '_')")
        if name not in self.names:
            raise UnknownName(name)
        value = self.names[name]
        if callable(value) and not isinstance(value, sp.Basic):
            raise ExpressionError(f"'{name}' is a function: call it, as in {name}(...)")
        return value

    def _UnaryOp(self, node: ast.UnaryOp):
        v = self.build(node.operand)
        if isinstance(node.op, ast.USub):
            return -v if (self.evaluate or isinstance(v, sp.Number)) else sp.Mul(sp.S.NegativeOne, v, evaluate=False)
        if isinstance(node.op, ast.UAdd):
            return v
        raise ExpressionError(f"the operator '{type(node.op).__name__}' is not allowed in an expression")

    def _BinOp(self, node: ast.BinOp):
        op = type(node.op)
        if op not in _OPERATORS:
            raise ExpressionError(f"the operator '{type(node.op).__name__}' is not allowed "
                                  "(only + - * / **)")
        a, b = self.build(node.left), self.build(node.right)
        if op is ast.Pow:
            return self._power(a, b)
        if isinstance(a, sp.MatrixBase) or isinstance(b, sp.MatrixBase):
            raise ExpressionError("arithmetic on matrices is not allowed in an expression")
        if self.evaluate:
            return {ast.Add: lambda: a + b, ast.Sub: lambda: a - b,
                    ast.Mult: lambda: a * b, ast.Div: lambda: a / b}[op]()
        # The written form, flattened as sympy's own evaluate=False reader does:
        # a + b - c is one sum of three terms, a*b/c one product of three factors.
        if op is ast.Sub:
            b = sp.Mul(sp.S.NegativeOne, b, evaluate=False)
        if op is ast.Div:
            b = sp.Pow(b, sp.S.NegativeOne, evaluate=False)
        kind = sp.Add if op in (ast.Add, ast.Sub) else sp.Mul
        args = [x for e in (a, b) for x in (e.args if id(e) in self.chains.get(kind, ()) else (e,))]
        out = kind(*args, evaluate=False)
        self.chains.setdefault(kind, set()).add(id(out))
        self._keep.append(out)  # the ids stay valid while the builder lives
        return out

    def _power(self, base, exponent):
        # Only small numeric exponents: a tower (9**9**9) or a huge power of a sum would
        # otherwise hang sympy, now or when a route expands it.
        if not (isinstance(exponent, sp.Number) and exponent.is_finite):
            raise ExpressionError("an exponent must be a number (no symbols)")
        if exponent.is_Rational:
            ok = abs(exponent.p) <= MAX_POWER and exponent.q <= MAX_POWER
        else:
            ok = abs(float(exponent)) <= MAX_POWER
        if not ok:
            raise ExpressionError(f"the exponent {exponent} is too large (at most {MAX_POWER})")
        return sp.Pow(base, exponent, evaluate=self.evaluate)

    def _Call(self, node: ast.Call):
        if not isinstance(node.func, ast.Name):
            raise ExpressionError("only functions called by name are allowed, as in sin(theta)")
        if node.keywords:
            raise ExpressionError("keyword arguments are not allowed in an expression")
        name = node.func.id
        if name == "Matrix" and self.matrices:
            return self._matrix(node)
        if name.startswith("_"):
            raise ExpressionError(f"the name '{name}' is not allowed (names may not start with '_')")
        if name not in self.names:
            raise UnknownName(name)
        f = self.names[name]
        if isinstance(f, sp.Basic) and not isinstance(f, sp.FunctionClass):
            raise ExpressionError(f"'{name}' is not a function and cannot be called")
        args = [self.build(a) for a in node.args]
        if any(isinstance(a, sp.MatrixBase) for a in args):
            raise ExpressionError("a function of a matrix is not allowed in an expression")
        if f is sp.Rational:
            if not (len(args) == 2 and all(isinstance(a, sp.Integer) for a in args)) or args[1] == 0:
                raise ExpressionError("Rational takes two whole numbers, as in Rational(1, 3)")
            return sp.Rational(*args)
        try:
            return f(*args, evaluate=self.evaluate) if self.evaluate is False else f(*args)
        except TypeError as exc:
            raise ExpressionError(f"cannot call {name} with {len(args)} argument(s) ({exc})") from None

    def _matrix(self, node: ast.Call):
        if len(node.args) != 1 or not isinstance(node.args[0], ast.List):
            raise ExpressionError("Matrix takes one list, as in Matrix([[a, b], [c, d]])")
        rows = node.args[0].elts
        if all(isinstance(r, ast.List) for r in rows):
            data = [[self.build(e) for e in r.elts] for r in rows]
            if len({len(r) for r in data}) > 1:
                raise ExpressionError("the rows of a Matrix must have the same length")
        else:
            data = [[self.build(e)] for e in rows]
        if any(isinstance(e, sp.MatrixBase) for r in data for e in r):
            raise ExpressionError("a Matrix may not hold matrices")
        return sp.Matrix(data)


def decimal(value: float) -> sp.Rational:
    """The exact number a decimal is written as: the fraction of the shortest text that gives
    back the same float (``repr``), so ``0.1`` is 1/10 and ``1e-300`` is 10⁻³⁰⁰ (positive),
    never a constant nsimplify would guess (``2.718281828459045`` is not e).

        >>> decimal(0.1234567890123), decimal(1.4142135623731), decimal(1e-300) > 0
        (1234567890123/10000000000000, 14142135623731/10000000000000, True)
    """
    return sp.Rational(repr(float(value)))


class UnknownName(ExpressionError):
    """A name that is neither declared in the file nor one of :data:`FUNCTIONS`."""

    def __init__(self, name: str):
        self.name = name
        super().__init__(f"unknown symbol '{name}'")


def _check_size(e: sp.Basic) -> None:
    """Refuse an expression whose full expansion would have more than MAX_TERMS terms."""
    biggest = 0

    def terms(x: sp.Basic) -> int:
        nonlocal biggest
        if x.is_Atom:
            n = 1
        elif x.is_Add:
            n = sum(terms(a) for a in x.args)
        elif x.is_Mul:
            n = 1
            for a in x.args:
                n = min(n * terms(a), 10 * MAX_TERMS)
        elif x.is_Pow:
            k = terms(x.base)
            terms(x.exp)
            p = x.exp
            n = math.comb(int(p) + k - 1, k - 1) if (p.is_Integer and p > 1 and k > 1) else k
        else:  # a function: expand goes inside its arguments
            for a in x.args:
                terms(a)
            n = 1
        biggest = max(biggest, n)
        return min(n, 10 * MAX_TERMS)

    terms(e)
    if biggest > MAX_TERMS:
        raise ExpressionError(f"the expression would expand to more than {MAX_TERMS} terms")


def _check_degree(e: sp.Basic) -> None:
    """Refuse an expression whose degree in a symbol exceeds MAX_DEGREE, and exp inside exp:
    both end as numbers floating point cannot hold ((k**12)**12)**12 at k = 2 is 2¹⁷²⁸)."""
    def degree(x: sp.Basic, inside_exp: bool) -> dict:
        if x.is_Symbol:
            return {x: 1}
        if x.is_Atom:
            return {}
        if x.is_Pow and x.exp.is_number:
            k = abs(x.exp)
            out = {s: d * k for s, d in degree(x.base, inside_exp).items()}
        elif isinstance(x, sp.exp) or (x.is_Pow and x.base == sp.E):
            if inside_exp:
                raise ExpressionError("exp inside exp is not allowed (its value overflows floating point)")
            for a in x.args:
                degree(a, True)
            return {}
        elif x.is_Mul:
            out = {}
            for a in x.args:
                for s, d in degree(a, inside_exp).items():
                    out[s] = out.get(s, 0) + d
        else:  # a sum takes the largest degree; a function's arguments are bounded on their own
            out = {}
            parts = [degree(a, inside_exp) for a in x.args]
            if x.is_Add:
                for part in parts:
                    for s, d in part.items():
                        out[s] = max(out.get(s, 0), d)
        for s, d in out.items():
            if d > MAX_DEGREE:
                raise ExpressionError(f"the expression has degree {sp.nsimplify(d)} in {s} (exponents multiplied "
                                      f"through nested powers; at most {MAX_DEGREE})")
        return out

    degree(e, False)


def _check_numbers(e: sp.Basic) -> None:
    """Refuse a number in the expression (a constant part such as exp(1000)) larger than
    MAX_MAGNITUDE or, nonzero, smaller than 1/MAX_MAGNITUDE: floating point would hold it as
    inf or 0, and a numeric check would read nan."""
    for x in sp.postorder_traversal(e):
        if not (isinstance(x, sp.Basic) and x.is_number) or x.is_Integer and abs(x) < 10 ** 15:
            continue
        try:
            v = abs(sp.N(x, 15))
            if not v.is_Number:
                continue  # a complex or undecidable constant: not a size question
            # (a margin, so that 1e300 and 1e-300 themselves, read exactly, are inside)
            big, small = v > MAX_MAGNITUDE * 1.000001, 0 < v * MAX_MAGNITUDE < 0.999999
        except (OverflowError, ValueError, TypeError, RecursionError):
            v, big, small = None, True, False
        if big or small:
            shown = sp.sstr(x)
            if len(shown) > 40:
                short = sp.N(v, 3) if v is not None else None
                text = sp.sstr(short) if short is not None and short.is_finite and short.is_nonzero else ""
                shown = text if 0 < len(text) <= 40 else shown[:40] + "…"
            raise ExpressionError(f"the number {shown} is {'too large' if big else 'too small'} "
                                  f"(numbers lie between 1e-300 and 1e300 in size)")
