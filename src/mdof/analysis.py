"""The numeric analysis a model file asks for: its optional ``analysis:`` section.

The engine derives the equations of a model symbolically; the results page of a system needs
numbers as well — the value of every parameter (in SI units), the state the free response starts
from, the forcing to study and how long to look. A model file says so in one section::

    analysis:
      values:                           # every parameter: a value and its SI unit
        m: {value: 2, unit: kg}
        k: {value: 800, unit: N/m}
        g: 9.81 m/s^2                   # or "VALUE UNIT" in one string
      initial: {x1: 0.01}               # initial displacements (released from rest; others 0)
      forcing:                          # optional; one of
        harmonic: {coordinate: x1, amplitude: 1, frequencies: [1, 60]}   # N (N·m on an angle), rad/s
        # harmonic: {coordinate: x1, amplitude: "me*w**2", frequencies: [1, 60]}   # F₀(ω): unbalance
        # signal: {coordinate: x1, force: "10*sin(5*t)"}                 # N as a function of t (s)
        # base: {point: S, amplitude: 0.01, frequencies: [1, 60]}       # a ground point that moves:, m
      duration: 1.5                     # s, of the time responses

A harmonic ``amplitude`` may depend on the forcing frequency ``w`` (rad/s; a reserved name in that
field only) and on the parameters, as a rotating unbalance's ``me*w**2`` does (:class:`Harmonic`).
``base:`` moves a ground point that ``moves:`` with an input, ``Y cos ωt`` along its motion
(:class:`Base`): the results page draws the transmissibility |X/Y| (:meth:`mdof.linear.LinearSystem.base_response`).

It is read here, not by :mod:`mdof.model`, from the file's raw mapping (:func:`load_analysis`,
:func:`analysis_from_dict`); a mistake is a :class:`~mdof.model.ModelError` naming the file, the
entry and the field. Numbers and the forcing signal are read by :func:`mdof.expression.parse`
(a whitelist: never ``eval``).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import sympy as sp

from . import keys
from .expression import ExpressionError, parse
from .keys import EXPRESSION, NAME, PAIR, TEXT, Entry, Names
from .linear import LinearSystem
from .model import Model, ModelError
from .reader import load_data

__all__ = ["Analysis", "Base", "Harmonic", "Signal", "KEYS", "W", "analysis_from_dict", "check_duration", "load_analysis",
           "raw_section", "UNITS"]

VALUE_RANGE = LinearSystem.VALUE_RANGE

#: The SI symbols a unit may be built from (with ``*``, ``/``, ``·``, ``^`` and integer powers).
UNITS = ("kg", "m", "s", "N", "rad", "J", "W", "Pa", "Hz", "1")
_UNIT = re.compile(r"(?:%s)(?:\^-?\d)?(?:\s*[*/·]\s*(?:%s)(?:\^-?\d)?)*" % (("|".join(UNITS),) * 2))
T = sp.Symbol("t", real=True)
#: The forcing frequency ω (rad/s) in a harmonic forcing's ``amplitude``, written ``w`` there.
W = sp.Symbol("w", positive=True)

#: The keys of the section (:mod:`mdof.keys`), read by :func:`analysis_from_dict`; the model
#: reader refuses any other key in a model file's ``analysis:``, ``mdof schema`` publishes them.
KEYS = Entry({
    "values": Names(Entry({"value": EXPRESSION, "unit": TEXT}, required=("value", "unit"),
                          forms=({"type": "string"},), what="a value and its unit"),
                    among="parameters", noun="parameter"),
    "initial": Names(EXPRESSION, among="coordinates", noun="coordinate"),
    "forcing": Entry({
        "harmonic": Entry({"coordinate": NAME, "amplitude": EXPRESSION, "frequencies": PAIR},
                          required=("coordinate",), what="a harmonic forcing"),
        "signal": Entry({"coordinate": NAME, "force": EXPRESSION}, required=("coordinate", "force"),
                        what="a forcing signal"),
        "base": Entry({"point": NAME, "amplitude": EXPRESSION, "frequencies": PAIR},
                      required=("point", "amplitude", "frequencies"), what="a base motion"),
    }, exclusive=(("harmonic", "signal", "base"),), what="the forcing"),
    "duration": EXPRESSION,
}, required=("values",), what="the analysis")


@dataclass(frozen=True)
class Harmonic:
    """A harmonic force ``F₀ cos ωt`` on one coordinate, ω over ``frequencies`` (rad/s).

    F₀ is ``amplitude`` (a number), or, when the file's amplitude depends on the frequency (a
    rotating unbalance, ``me*w**2``), the law ``law``: an expression of :data:`W` and the
    parameters (``amplitude`` is then None); :meth:`amplitudes` gives F₀ at given frequencies."""
    coordinate: int
    amplitude: float | None
    frequencies: tuple[float, float] | None
    law: sp.Expr | None = None
    values: tuple[tuple[str, float], ...] = ()

    def amplitudes(self, ω) -> "np.ndarray":
        """F₀ at each frequency of ``ω`` (rad/s), with the analysis' values of the parameters."""
        import numpy as np

        ω = np.asarray(ω, float)
        if self.law is None:
            return np.full(ω.shape, float(self.amplitude))
        return _law_values(self.law, dict(self.values), ω)


@dataclass(frozen=True)
class Base:
    """The ground point ``point`` moving ``Y cos ωt`` along its prescribed motion, ω over
    ``frequencies`` (rad/s): the point ``moves:`` with the one input ``input``, u(t), as
    ``direction · u(t)`` to first order; Y (``amplitude``, m) is the point's amplitude, so
    u = Y/|direction| cos ωt."""
    point: str
    input: str
    direction: tuple[float, float]
    amplitude: float
    frequencies: tuple[float, float]

    @property
    def stroke(self) -> float:
        """|direction|: how far the point moves per unit of its input."""
        return math.hypot(*self.direction)


@dataclass(frozen=True)
class Signal:
    """A force given as a function of time on one coordinate."""
    coordinate: int
    force: sp.Expr
    text: str

    def __call__(self, t: float) -> float:
        return float(self.force.subs(T, t))


@dataclass(frozen=True)
class Analysis:
    """The numbers of a results page: see the module's documentation."""
    values: Mapping[str, float]
    units: Mapping[str, str]
    initial: tuple[float, ...]
    forcing: Harmonic | Signal | Base | None
    duration: float
    source: str = "<model>"

    @property
    def force_on(self) -> int:
        """The coordinate the forcing acts on (the first one without forcing, or with a base motion)."""
        return self.forcing.coordinate if isinstance(self.forcing, (Harmonic, Signal)) else 0


def raw_section(path: str | Path) -> Any:
    """The raw ``analysis:`` mapping of a model file (``None`` when it has none)."""
    data = load_data(path)
    return data.get("analysis") if isinstance(data, dict) else None


def load_analysis(path: str | Path, model: Model) -> Analysis | None:
    """The analysis of the model file ``path`` (already read as ``model``), or ``None``."""
    raw = raw_section(path)
    return None if raw is None else analysis_from_dict(raw, model, str(path))


def analysis_from_dict(raw: Any, model: Model, source: str = "<model>") -> Analysis:
    """Check and read an ``analysis:`` mapping against ``model``."""
    def fail(message: str, entry: str = "analysis", field: str | None = None):
        raise ModelError(message, file=source, entry=entry, field=field)

    def number(value: Any, entry: str, field: str | None = None, *, positive: bool = False,
               allow_zero: bool = True) -> float:
        if isinstance(value, bool):
            fail(f"expected a number, got {value!r}", entry, field)
        if isinstance(value, (int, float)):
            x = float(value)
        elif isinstance(value, str):
            try:
                e = parse(value, {})
            except ExpressionError as exc:
                fail(f"{exc}", entry, field)
            if not (e.is_number and e.is_real):   # sqrt(-1) is a number, not a real one
                fail(f"expected a real number, got {value!r}", entry, field)
            x = float(e)
        else:
            fail(f"expected a number, got {value!r}", entry, field)
        if not math.isfinite(x):
            fail(f"{value!r} is not a finite number", entry, field)
        if positive and (x < 0 or (x == 0 and not allow_zero)):
            fail(f"expected a positive number, got {value!r}", entry, field)
        return x

    def coordinate(value: Any, entry: str) -> int:
        names = [c.name for c in model.coordinates]
        if value not in names:
            fail(f"unknown coordinate {value!r} (the coordinates are {', '.join(names)})", entry, "coordinate")
        return names.index(value)

    if not isinstance(raw, dict):
        fail("expected a mapping with values, initial, forcing and duration")
    keys.check(raw, KEYS, ["analysis"], fail)

    values: dict[str, float] = {}
    units: dict[str, str] = {}
    given = raw.get("values")
    if not isinstance(given, dict):
        fail("give the value of every parameter under 'values:' (e.g. m: {value: 2, unit: kg})",
             "analysis", "values")
    declared = [p.name for p in model.parameters]
    for name, spec in given.items():
        entry = f"analysis.values.{name}"
        if name not in declared:
            fail(f"unknown parameter {name!r} (the parameters are {', '.join(declared)})", entry)
        if isinstance(spec, str) and " " in spec.strip():
            text, unit = spec.strip().rsplit(" ", 1)
            spec = {"value": text, "unit": unit}
        if not isinstance(spec, dict) or "value" not in spec or "unit" not in spec:
            fail("expected {value: NUMBER, unit: SI unit} or \"NUMBER UNIT\"", entry)
        values[name] = number(spec["value"], entry, "value", positive=True, allow_zero=False)
        lo, hi = VALUE_RANGE   # the range the modes and responses compute in (mdof.linear)
        if not lo <= values[name] <= hi:
            fail(f"{spec['value']!r} is outside [{lo:g}, {hi:g}] (SI units)", entry, "value")
        unit = spec["unit"]
        if not isinstance(unit, str) or not _UNIT.fullmatch(unit.strip()):
            fail(f"{unit!r} is not an SI unit written with {', '.join(UNITS)} (e.g. N/m, kg*m^2, m/s^2; 1 for none)",
                 entry, "unit")
        units[name] = unit.strip()
    missing = [n for n in declared if n not in values]
    if missing:
        fail(f"no value for {', '.join(missing)} (every parameter needs one)", "analysis.values")

    initial = [0.0] * len(model.coordinates)
    start = raw.get("initial", {}) or {}
    if not isinstance(start, dict):
        fail("expected a mapping of coordinates to initial displacements", "analysis", "initial")
    for name, value in start.items():
        initial[coordinate(name, f"analysis.initial.{name}")] = number(value, f"analysis.initial.{name}")

    def frequencies(body: dict, entry: str) -> tuple[float, float] | None:
        band = body.get("frequencies")
        if band is None:
            return None
        if not isinstance(band, list) or len(band) != 2:
            fail("expected [lowest, highest] in rad/s", entry, "frequencies")
        lo, hi = (number(v, entry, "frequencies", positive=True) for v in band)
        if not lo < hi:
            fail(f"the lowest frequency {lo:g} is not below the highest {hi:g}", entry, "frequencies")
        return lo, hi

    forcing: Harmonic | Signal | Base | None = None
    spec = raw.get("forcing")
    if spec is not None:
        if not isinstance(spec, dict) or len(spec) != 1 or next(iter(spec)) not in ("harmonic", "signal", "base"):
            fail("expected one of harmonic: {coordinate, amplitude, frequencies}, signal: {coordinate, force} "
                 "or base: {point, amplitude, frequencies}", "analysis", "forcing")
        (kind, body), = spec.items()
        entry = f"analysis.forcing.{kind}"
        if not isinstance(body, dict):
            fail("expected a mapping", entry)
        if kind == "base":
            forcing = _base(model, body, values, entry, fail, number, frequencies(body, entry))
        elif kind == "harmonic":
            index = coordinate(body.get("coordinate"), entry)
            band = frequencies(body, entry)
            text = body.get("amplitude", 1)
            law = _law(model, text, values, band, entry, fail) if isinstance(text, str) else None
            if law is None or not law.free_symbols:   # a number: as before ("0*w" is the number 0)
                given = float(law) if law is not None and law.is_real else text
                amplitude = number(given, entry, "amplitude", positive=True, allow_zero=False)
                forcing = Harmonic(index, amplitude, band)
            else:
                forcing = Harmonic(index, None, band, law, tuple(sorted(values.items())))
        else:
            index = coordinate(body.get("coordinate"), entry)
            text = body.get("force")
            if not isinstance(text, (str, int, float)) or isinstance(text, bool):
                fail("expected an expression of t, e.g. \"10*sin(5*t)\"", entry, "force")
            try:
                force = parse(str(text), {"t": T})
            except ExpressionError as exc:
                fail(str(exc), entry, "force")
            if force.free_symbols - {T}:
                fail(f"the force may only depend on t, not on {', '.join(sorted(map(str, force.free_symbols - {T})))}",
                     entry, "force")
            forcing = Signal(index, force, str(text))

    duration = number(raw.get("duration", 2.0), "analysis", "duration", positive=True, allow_zero=False)
    if isinstance(forcing, Signal):
        problem = _singular(forcing.force, duration)
        if problem:
            fail(f"the force {forcing.text!r} {problem}", f"analysis.forcing.signal", "force")
    return Analysis(values, units, tuple(initial), forcing, duration, source)


#: Frequencies at which a forcing's band is sampled (the results page's curves, the amplitude law's check).
BAND_SAMPLES = 1500


def band(frequencies: tuple[float, float]) -> "np.ndarray":
    """The frequencies (rad/s) a forcing's band is drawn at."""
    import numpy as np

    return np.linspace(frequencies[0], frequencies[1], BAND_SAMPLES)


def _law(model: Model, text: str, values: Mapping[str, float], frequencies, entry: str, fail) -> sp.Expr:
    """A harmonic amplitude written with names: F₀ as an expression of the forcing frequency
    ``w`` (:data:`W`) and the parameters, checked finite, real and not negative over the band,
    and not zero all over it; a number when the text names nothing (then read as before)."""
    import numpy as np

    names = {p.name: p.symbol for p in model.parameters}
    shadowed = "w" in names
    names["w"] = W                       # reserved in this field: the forcing frequency
    try:
        law = parse(text, names)
    except ExpressionError as exc:
        fail(f"{exc} (the amplitude may use the forcing frequency w and the parameters)", entry, "amplitude")
    if not law.free_symbols:
        return law
    if shadowed and W in law.free_symbols:
        fail("w is the forcing frequency in this field, and also a parameter of the model: rename the "
             "parameter to use it here", entry, "amplitude")
    if W in law.free_symbols and frequencies is None:
        fail(f"the amplitude {text!r} depends on the forcing frequency w: give frequencies: [lowest, highest] "
             "in rad/s", entry, "frequencies")
    ω = band(frequencies) if frequencies is not None else np.array([1.0])
    if frequencies is not None and W in law.free_symbols:
        problem = _singular(law.xreplace({p.symbol: sp.Rational(repr(values[p.name])) for p in model.parameters}),
                            frequencies, W, "rad/s", "ω")
        if problem:
            fail(f"the amplitude {text!r} {problem}", entry, "amplitude")
    with np.errstate(all="ignore"):
        F0 = _law_values(law, values, ω.astype(complex))
    bad = ~(np.isfinite(F0) & (np.abs(np.imag(F0)) <= 1e-12 * (1 + np.abs(np.real(F0)))) & (np.real(F0) >= 0))
    if bad.any():
        fail(f"the amplitude {text!r} is not a finite number of at least 0 at ω = {ω[int(np.argmax(bad))]:.6g} rad/s",
             entry, "amplitude")
    if not np.any(np.real(F0) > 0):
        fail(f"the amplitude {text!r} is 0 over the whole band", entry, "amplitude")
    return law


def _law_values(law: sp.Expr, values: Mapping[str, float], ω) -> "np.ndarray":
    """F₀(ω) of an amplitude law at the frequencies ``ω``, the parameters at ``values``."""
    import numpy as np

    symbols = sorted(law.free_symbols - {W}, key=lambda s: s.name)
    f = sp.lambdify([W, *symbols], law, "numpy")
    out = np.broadcast_to(np.asarray(f(ω, *(values[s.name] for s in symbols))), np.shape(ω))
    return np.real(out) if not np.iscomplexobj(ω) else out


def _base(model: Model, body: dict, values: Mapping[str, float], entry: str, fail, number, frequencies) -> Base:
    """``base: {point, amplitude, frequencies}``: the ground point that moves, the one input it
    moves with, its direction of motion at the analysis' values, and Y."""
    moving = [p.name for p in model.points.values() if p.body is None and p.moves is not None]
    listed = f"the ground points that move are {', '.join(moving)}" if moving else \
        "no ground point moves: give one moves: [u(t), 0] with an input"
    name = body.get("point")
    point = model.points.get(name) if isinstance(name, str) else None
    if point is None:
        fail(f"unknown point {name!r} ({listed})", entry, "point")
    if point.body is not None or point.moves is None:
        where = f"a point of body {point.body}" if point.body is not None else "a ground point that does not move"
        fail(f"{name} is {where}; a base motion moves a ground point with moves: ({listed})", entry, "point")
    inputs = [i for i in model.inputs if point.moves.has(i.function)]
    if len(inputs) != 1:
        fail(f"the point {name} moves with {len(inputs)} inputs ({', '.join(i.name for i in inputs) or 'none'}); "
             "a base motion needs one", entry, "point")
    u = inputs[0]
    U = sp.Dummy("u")
    sub = {p.symbol: values[p.name] for p in model.parameters}
    rest = {i.expr: 0 for i in model.inputs if i is not u}
    moves = point.moves.xreplace(rest).xreplace({u.expr: U})
    direction = [sp.diff(x, U).subs(U, 0).xreplace(sub) for x in moves]
    if not all(x.is_number for x in direction) or all(x == 0 for x in direction):
        fail(f"the point {name} does not move to first order with {u.name}(t)", entry, "point")
    if body.get("amplitude") is None:
        fail("give the amplitude Y of the point's motion (m)", entry, "amplitude")
    amplitude = number(body["amplitude"], entry, "amplitude", positive=True, allow_zero=False)
    if frequencies is None:
        fail("give frequencies: [lowest, highest] in rad/s", entry, "frequencies")
    return Base(name, u.name, tuple(float(x) for x in direction), amplitude, frequencies)


#: Samples of the time responses (the grid the results page plots and integrates on).
SAMPLES = 801
#: Longest time response, in periods of the slowest mode: past that the SAMPLES points no
#: longer draw its oscillation (eight samples a period), and the integration's work grows without use.
MAX_PERIODS = 100


def _singular(force: sp.Expr, duration, variable: sp.Symbol = T, unit: str = "s", name: str = "t") -> str:
    """Why a force of t cannot be integrated over [0, duration] ('' when it can): where sympy
    finds it discontinuous or not real (tan t at π/2, 1/t at 0), or a sample of the time grid
    where it is not a finite real number. ``duration`` may be an interval (lo, hi) of another
    ``variable`` (an amplitude law of ω over its band: then only sympy's test is made here)."""
    from sympy.calculus.util import continuous_domain

    lo, hi = (0.0, duration) if variable is T else duration
    interval = sp.Interval(sp.Rational(repr(float(lo))), sp.Rational(repr(float(hi))))
    try:
        domain = continuous_domain(force, variable, interval)
    except (NotImplementedError, ValueError, TypeError, RecursionError):
        domain = interval  # sympy cannot tell: the samples below decide
    if domain != interval:
        gap = interval - domain
        where = gap.inf if gap is not sp.S.EmptySet else None
        at = f" (at {name} = {float(where):.6g} {unit})" if where is not None and where.is_number else ""
        return f"is singular or not real on the interval [{lo:g}, {hi:g}] {unit}{at}"
    if variable is not T:
        return ""
    import numpy as np

    time = np.linspace(0, float(duration), SAMPLES)
    # lambdify prints the whitelist's own sympy tree (its functions and t), as the results page does
    with np.errstate(all="ignore"):
        v = np.broadcast_to(np.asarray(sp.lambdify(T, force, "numpy")(time.astype(complex))), time.shape)
    bad = ~(np.isfinite(v) & (np.abs(np.imag(v)) <= 1e-12 * (1 + np.abs(np.real(v)))))
    if bad.any():
        return f"is not a finite real number at t = {time[int(np.argmax(bad))]:.6g} s"
    return ""


def check_duration(analysis: Analysis, ω) -> None:
    """Refuse a duration longer than :data:`MAX_PERIODS` periods of the slowest mode (ω in
    rad/s, ascending; rigid modes, ω = 0, left aside), naming the field and the longest allowed."""
    slow = [float(w) for w in ω if float(w) > 0]
    if not slow:
        return
    period = 2 * math.pi / min(slow)
    if analysis.duration > MAX_PERIODS * period:
        raise ModelError(f"{analysis.duration:g} s is {analysis.duration / period:.3g} periods of the slowest "
                         f"mode (ω₁ = {min(slow):.4g} rad/s, period {period:.3g} s); the time responses "
                         f"({SAMPLES} samples) show at most {MAX_PERIODS} periods: at most "
                         f"{MAX_PERIODS * period:.3g} s", file=analysis.source, entry="analysis",
                         field="duration")
