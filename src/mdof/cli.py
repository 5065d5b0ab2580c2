"""Command line: ``python -m mdof derive FILE.yaml --json [--params m=1,k=100]``, ``python -m
mdof schema`` (the JSON Schema of a model file, :func:`mdof.reader.schema`) and ``python -m mdof
new NAME`` (:mod:`mdof.new`).

Exit status: 0 when the two methods agree, 1 when they do not, 2 on bad input, 3 on an internal
error (a bug: exit 1 says only that the methods disagree), 141 when the reader of the output
stops reading (``| head``).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

import numpy as np
import sympy as sp

from . import derive
from .model import ModelError
from .reader import SCHEMA_FILE, schema_text

_EPILOG = """\
The JSON object has the keys:
  system, title, coordinates, velocities, parameters, inputs
  symbols, functions
      every name the expressions use with its assumption ({"m": "positive", "x": "real",
      "x_dot": "real", ...}; inputs {"F": "real"}): read a string back with
      sympy.sympify(s, locals=...) built from them, so that E, I, S, N, O, Q, beta, gamma are
      the file's symbols, not Euler's number, the imaginary unit or sympy's functions
  mass_matrix, damping_matrix, stiffness_matrix, force_vector
      the linearised M q'' + C q' + K q = F(t) about q = 0, in the symmetric form of the
      Lagrange route, as lists of strings that sympy.sympify(s, locals=...) reads back (see
      symbols); the file's names appear as written (m, k, x1, theta), inputs as F(t), y1(t)
  methods_agree, agreement (the checks run and the matrix T with M_fbd = T M_lag)
  reactions (each reaction of the free-body route as an expression of q, q', q'')
  nonlinear_mass_matrix, nonlinear_forcing (only for a nonlinear model: M(q) q'' = f(q, q', t),
      rates written <q>_dot)
  natural_frequencies (rad/s, ascending) and mode_shapes (columns), with --params: those of
      M and K (undamped; with dampers modes_note says so, and a parameter that enters only C
      may be left out or 0); every other value is positive, between 1e-100 and 1e100
  damping_ratios, damped_natural_frequencies (rad/s), mode_kinds, proportional_damping
      with dampers and every parameter of C given: one per mode, in the order of
      natural_frequencies, from the eigenvalues of the state-space form; mode_kinds is
      "underdamped", "critical", "overdamped" or "rigid" (zero frequency), and a value a mode
      does not have is null (no damped frequency unless underdamped; no zeta for a rigid mode);
      proportional_damping is true when Phi^T C Phi is diagonal (C = a M + b K, for instance)

exit status: 0 the methods agree, 1 they do not, 2 bad input (the message names the
file, the entry and the field), 3 an internal error of mdof (one line; please report it), 141 the reader of the
output stopped reading (| head).

example:
  python -m mdof derive derivations/systems/sistema_1.yaml --json --params m=1,k=100
"""


def _strings(X: sp.Matrix) -> list:
    return [[sp.sstr(X[i, j]) for j in range(X.shape[1])] for i in range(X.shape[0])]


def _column(X: sp.Matrix) -> list:
    return [sp.sstr(X[i, 0]) for i in range(X.shape[0])]


def _parse_params(text: str | None) -> dict[str, float] | None:
    if not text:
        return None
    out: dict[str, float] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        name, sep, value = item.partition("=")
        if name.strip() in out:
            raise ModelError(f"{name.strip()} is given twice", entry="--params", field=name.strip())
        if not sep:
            raise ModelError(f"expected NAME=VALUE, got {item!r}", entry="--params")
        try:
            number = float(value)
        except ValueError:
            raise ModelError(f"the value of {name.strip()} is not a number: {value!r}", entry="--params",
                             field=name.strip()) from None
        if not math.isfinite(number):
            raise ModelError(f"the value of {name.strip()} is not a finite number: {value.strip()!r}",
                             entry="--params", field=name.strip())
        out[name.strip()] = number
    return out


def _symbols(d) -> dict[str, str]:
    """Every symbol the JSON's expressions may hold, by name, with its assumption: the
    parameters (positive), the coordinates and the rates the engine writes ``<q>_dot``,
    ``<q>_ddot`` (real), and t (real)."""
    m = d.model
    out = {p.name: "positive" for p in m.parameters}
    for c in m.coordinates:
        for s in (c.q, c.qd, c.qdd):
            out[s.name] = "real"
    out["t"] = "real"
    return out


def locals_for(data: dict) -> dict:
    """The ``locals`` of ``sympy.sympify`` that read the strings of ``data`` (this command's
    JSON) back as the engine's own symbols and functions.

        >>> import sympy as sp
        >>> data = {"symbols": {"E": "positive", "x": "real", "t": "real"}, "functions": {"F": "real"}}
        >>> sp.sympify("E*x + F(t)", locals=locals_for(data)).free_symbols == {sp.Symbol("E", positive=True),
        ...     sp.Symbol("x", real=True), sp.Symbol("t", real=True)}
        True
    """
    names: dict = {n: sp.Symbol(n, **{a: True}) for n, a in data["symbols"].items()}
    names.update({n: sp.Function(n, **{a: True}) for n, a in data["functions"].items()})
    return names


def derivation_json(d, params: dict[str, float] | None = None) -> dict:
    """The JSON-ready summary of a :class:`mdof.Derivation`."""
    m = d.model
    out = {
        "system": m.name,
        "title": dict(m.title),
        "coordinates": [c.name for c in m.coordinates],
        "velocities": [c.qd.name for c in m.coordinates],
        "parameters": [p.name for p in m.parameters],
        "inputs": [f"{i.name}(t)" for i in m.inputs],
        # The names the strings below use, with their assumptions, so that E, I, S, N, O, Q,
        # beta or gamma read back as the file's symbols and not as sympy's constants
        # (sympify(s, locals=...), see the README).
        "symbols": _symbols(d),
        "functions": {i.name: "real" for i in m.inputs},
        "mass_matrix": _strings(d.linear.M),
        "damping_matrix": _strings(d.linear.C),
        "stiffness_matrix": _strings(d.linear.K),
        "force_vector": _column(d.linear.F),
        "methods_agree": bool(d.agreement.holds),
        "agreement": {
            "checks": [{"check": name, "passed": ok, "detail": detail} for name, ok, detail in d.agreement.checks],
            "relation": _strings(d.agreement.relation) if d.agreement.relation is not None else None,
            "message": d.agreement.message,
            "proved": bool(d.agreement.proved),
        },
        "reactions": {str(R): sp.sstr(v) for R, v in d.fbd.reactions.items()},
    }
    if d.nonlinear:
        out["nonlinear_mass_matrix"] = _strings(d.lagrange.mass_matrix)
        out["nonlinear_forcing"] = _column(d.lagrange.forcing)
    if params is not None:
        ω, Φ = d.linear.modes(params)
        out["params"] = params
        out["natural_frequencies"] = [float(w) for w in ω]
        out["mode_shapes"] = [[float(x) for x in row] for row in Φ]
        if d.linear.C != sp.zeros(*d.linear.C.shape):
            out.update(_damped_json(d.linear, params))
    return out


def _damped_json(lin, params: dict[str, float]) -> dict:
    """The damped modes' part of the JSON (a model with dampers): each mode's ζ, ω_d and kind
    from the state-space eigenvalues, in the order of ``natural_frequencies``, and whether the
    damping is proportional; only the note when a parameter of C is not given. JSON has no nan:
    a value a mode does not have (ω_d of a mode that does not oscillate, ζ of a rigid mode) is
    null, and ``mode_kinds`` says why."""
    from .linear import damped_modes, mode_kinds, proportional_damping

    missing = lin.damping_missing(params)
    if missing:
        return {"modes_note": "undamped: the natural frequencies and modes of M and K, C left out "
                              f"(give {', '.join(missing)} for the damping ratios)"}
    M, C, K = lin.numeric(params)
    modes = damped_modes(M, C, K)
    kinds = mode_kinds(modes)
    return {
        "damping_ratios": [float(z) + 0.0 if np.isfinite(z) else None for z in modes.ζ],   # + 0.0: no -0.0
        "damped_natural_frequencies": [float(w) if kind == "underdamped" else None
                                       for w, kind in zip(modes.ω_d, kinds)],
        "mode_kinds": kinds,
        "proportional_damping": proportional_damping(M, C, K),
        "modes_note": "natural_frequencies and mode_shapes are undamped (of M and K); damping_ratios, "
                      "damped_natural_frequencies and mode_kinds come from the eigenvalues of the "
                      "state-space form, -zeta*|lambda| +- i*omega_d, one per mode in the same order",
    }


def _derive(args) -> int:
    params = _parse_params(args.params)
    d = derive(args.file)
    data = derivation_json(d, params)
    if args.json:
        print(json.dumps(data, indent=2, ensure_ascii=False))
    else:
        print(f"{d.model.title.get('en', d.model.name)}: coordinates {', '.join(data['coordinates'])}")
        for key, title in (("mass_matrix", "M"), ("damping_matrix", "C"), ("stiffness_matrix", "K")):
            print(f"{title} = {sp.Matrix(d.linear.M.shape[0], d.linear.M.shape[1], sum(data[key], []))}")
        print(f"F = {data['force_vector']}")
        if "natural_frequencies" in data:
            note = " (undamped: of M and K" + ("" if "damping_ratios" in data else ", C left out") + ")" if "modes_note" in data else ""
            print(f"natural frequencies{note} (rad/s): " + ", ".join(f"{w:.6g}" for w in data["natural_frequencies"]))
        if "damping_ratios" in data:
            print("damping ratios: " + ", ".join("-" if z is None else f"{z:.6g}" for z in data["damping_ratios"])
                  + " (" + ", ".join(data["mode_kinds"]) + ("; proportional damping" if data["proportional_damping"]
                                                            else "; not proportional") + ")")
        if not d.agreement.holds:
            print("THE METHODS DISAGREE: " + d.agreement.message)
        elif d.agreement.proved:
            print("the methods agree")
        else:   # the exact stage ran out of its work budget: say what it proved
            print("the methods agree at every numeric point, not proved exactly: " + d.agreement.message)
    if not d.agreement.holds:
        print(f"mdof: {args.file}: {d.agreement.message}", file=sys.stderr)
    return 0 if d.agreement.holds else 1


def main(argv: list[str] | None = None) -> int:
    try:
        return _main(argv)
    except BrokenPipeError:
        # The reader stopped reading (`mdof derive FILE | head`): not an error of mdof. What is
        # left unflushed goes nowhere, so that Python's exit flush does not raise again, and
        # the status is a shell's for a program ended by SIGPIPE (128 + 13).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


def _main(argv: list[str] | None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m mdof",
        description="Derive the equations of motion of a planar lumped system by free-body diagrams "
                    "and by Lagrange's equations, and check that both agree.",
        epilog=_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    __import__("mdof.new").new.register(sub)  # `mdof new NAME` (src/mdof/new.py)
    p = sub.add_parser("derive", help="derive one model file", epilog=_EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="the model file (YAML)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--params", help="numeric values, e.g. m=1,k=100 (gives natural frequencies)")
    sub.add_parser("schema", help="print the JSON Schema of a model file",
                   description="Print the JSON Schema (draft 2020-12) of a model file, generated from "
                               "the keys the reader accepts: an editor validates and completes with it "
                               f"(derivations/systems/{SCHEMA_FILE} is this output; mdof new points "
                               "its files to it).")
    args = parser.parse_args(argv)
    if args.command == "schema":
        print(schema_text(), end="")
        return 0
    try:
        return _derive(args)
    except ModelError as exc:
        if exc.file is None:
            exc.file = args.file
        print(f"mdof: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader closed the pipe: main says nothing
        raise
    except Exception as exc:  # noqa: BLE001 - a bug of the engine: not exit 1, which says "disagree"
        text = " ".join(str(exc).split())[:200]
        print(f"mdof: {getattr(args, 'file', '')}: internal error ({type(exc).__name__}: {text}); "
              "please report it with the model file", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
