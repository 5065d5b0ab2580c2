"""What a chapter generated from a model file alone says beyond the shared narration, and what
the sources that list every system (``comparison``, ``results``) call.

* :func:`heading` -- a generated page's title (and the words under it) in every language, the
  model's title as text (:func:`mdof.plain.markdown`), never spliced into the source;
* :func:`model_path` -- where a source finds its model file: ``systems/<stem>.yaml`` in the
  project, or ``<stem>.yaml`` beside a downloaded notebook;
* :func:`results_section` -- the results page from the model file's ``analysis:`` section
  (:mod:`mdof.analysis`): :func:`mdof.report.narration.results_section` with those values, and
  the forcing the file asks for (a harmonic force over a band, or a time signal); without the
  section, a note (in every language) on how to add it;
* :func:`systems` -- the systems of the report in their order (:mod:`mdof.report.systems`), with
  their pages, for links.

Its words are in the catalogues ``mdof/i18n/<lang>/chapter.yaml``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from mdof import draw, plain
from mdof.analysis import W, Base, Harmonic, Signal, band, check_duration, load_analysis
from mdof.i18n import LANGUAGES
from mdof.model import ModelError, dot_names
from mdof.report import narration as R
from mdof.report.literate import figure, say
from mdof.report.systems import HEADINGS, discover, words

#: The ``analysis:`` section the note of a chapter without one shows (indented for the note).
EXAMPLE = """\
analysis:
  values:                     # every parameter: value and SI unit
{values}
  initial: {{{initial}: 0.01}}      # initial displacements, released from rest
  forcing:
    harmonic: {{coordinate: {initial}, amplitude: 1, frequencies: [0.5, 50]}}   # N, rad/s
  duration: 2                 # s"""


def model_path(stem: str) -> str:
    """``systems/<stem>.yaml`` when it exists (the project), else ``<stem>.yaml`` (a download)."""
    here = Path("systems") / f"{stem}.yaml"
    return here.as_posix() if here.is_file() else f"{stem}.yaml"


def heading(d, kind: str) -> None:
    """The title of the generated page ``kind`` (fbd, lagrange, results) in every language,
    with the model's title as text: the generated source names no word of the model file, it
    asks for them here when it runs (:func:`mdof.report.systems.generated_source`)."""
    title_key, intro_key = HEADINGS[kind]
    stem = Path(d.model.source).stem
    out = {}
    for lang in LANGUAGES:
        title = d.model.title.get(lang) or next(iter(d.model.title.values()), stem)
        text = "# " + words(title_key, lang, title=plain.markdown(title))
        if intro_key:
            text += "\n\n" + words(intro_key, lang, fbd=f"../fbd/{stem}.md")
        out[lang] = text
    say(**out)


def systems(sources: str | Path = "."):
    """The systems of the report, ordered (:func:`mdof.report.systems.discover`)."""
    return discover(Path(sources))


def link(target: str, page: str) -> str:
    """The relative link from ``page`` to the page ``target`` (both page names, no ``.md``)."""
    return "../" * page.count("/") + f"{target}.md"


def _example(d) -> str:
    values = "\n".join(f"    {p.name}: {{value: 1, unit: ...}}" for p in d.model.parameters)
    text = EXAMPLE.format(values=values, initial=d.model.coordinates[0].name)
    return text.replace("\n", "\n      ")


def results_section(d, model: str | Path, *, intro: bool = True):
    """The results page of a generated chapter (or of any source that keeps its values in the
    model file; ``intro=False`` when the source says what the page holds in its own words);
    returns ``(ω, Φ)``, or ``None`` when the file has no ``analysis:``. A mistake the values
    reveal (an unstable equilibrium, a mass matrix singular for them) names the file's
    ``analysis.values``, where they come from, not ``--params`` (the command line's)."""
    try:
        return _results_section(d, model, intro)
    except ModelError as exc:
        if exc.entry != "--params":
            raise
        raise ModelError(exc.message, file=exc.file, entry="analysis.values", field=exc.field) from None


def _results_section(d, model: str | Path, intro: bool):
    analysis = load_analysis(model, d.model)
    file = Path(model).name
    if analysis is None:
        say(**{lang: words("no_analysis", lang, file=file, example=_example(d)) for lang in LANGUAGES})
        return None
    check_duration(analysis, d.linear.modes(dict(analysis.values))[0])   # before a word of the page
    if intro:
        say(**{lang: words("results_intro", lang) for lang in LANGUAGES})
    units = ", ".join(f"${p.latex}$ [{R.pretty_unit(analysis.units[p.name])}]" for p in d.model.parameters)
    say(**{lang: words("units_line", lang, units=units) for lang in LANGUAGES})
    ω, Φ = R.results_section(d, dict(analysis.values), list(analysis.initial),
                             force_on=analysis.force_on, duration=analysis.duration)
    forced_section(d, analysis, ω)
    return ω, Φ


def forced_section(d, analysis, ω) -> None:
    """The forcing the analysis asks for, beyond the unit force of the shared results."""
    from mdof.linear import frequency_response, integrate_forced_response

    forcing = analysis.forcing
    labels = [f"${c.latex}$" for c in d.model.coordinates]
    Mn, Cn, Kn = d.linear.numeric(dict(analysis.values))
    n = len(labels)
    if isinstance(forcing, Harmonic) and forcing.frequencies:
        lo, hi = forcing.frequencies
        w = band(forcing.frequencies)
        force = np.zeros(n)
        units = draw.coordinate_units(d.model)
        unit = R.force_unit(units, forcing.coordinate)
        damped = "_damped" if np.any(Cn != 0) else ""
        if forcing.law is None:
            force[forcing.coordinate] = forcing.amplitude
            amp = frequency_response(Mn, Cn, Kn, force, w)   # the amplitudes under F₀, in m or rad
            F0 = forcing.amplitude
            caption = {lang: ("harmonic_caption" + damped, {"amplitude": R.num(forcing.amplitude, lang, "g", math=True)})
                       for lang in LANGUAGES}
        else:
            # F₀(ω) (a rotating unbalance's m e ω²): one force vector per frequency.
            force[forcing.coordinate] = 1.0
            F0 = forcing.amplitudes(w)
            amp = frequency_response(Mn, Cn, Kn, np.outer(force, F0), w)
            opts = R._options(d)
            # ω after the parameters, as a coordinate would be: m₀ e ω², not ω² m₀ e.
            law = R.latex(forcing.law, **{**opts, "symbol_names": {**opts["symbol_names"], W: r"\omega"},
                                          "coordinates": opts["coordinates"] + [W]})
            caption = {lang: ("harmonic_law_caption" + damped, {"law": law}) for lang in LANGUAGES}
        say(**{lang: words("harmonic_intro", lang, figure=R.figure_ref("respuesta_armonica"),
                           coordinate=labels[forcing.coordinate]) for lang in LANGUAGES})
        figure("respuesta_armonica",
               lambda lang: draw.plot_frequency_response(w, amp, labels, lang=lang, natural=ω, units=units,
                                                         force=F0).figure,
               caption={lang: words(caption[lang][0], lang, **caption[lang][1], unit=unit,
                                    coordinate=labels[forcing.coordinate], low=R.num(lo, lang, "g"),
                                    high=R.num(hi, lang, "g"),
                                    axes=R.twin_note(units, "twin_matched", left="m", right="rad")[lang])
                        for lang in LANGUAGES})
    elif isinstance(forcing, Base):
        base_section(d, analysis, ω)
    elif isinstance(forcing, Signal):
        import sympy as sp

        time = np.linspace(0, analysis.duration, 801)
        f = sp.lambdify(sp.Symbol("t", real=True), forcing.force, "numpy")

        def vector(t):
            out = np.zeros(n)
            out[forcing.coordinate] = float(f(t))
            return out

        q0 = np.asarray(analysis.initial, float)
        q = integrate_forced_response(Mn, Cn, Kn, vector, q0, np.zeros(n), time)
        units = draw.coordinate_units(d.model)
        say(**{lang: words("signal_intro", lang, figure=R.figure_ref("respuesta_forzada")) for lang in LANGUAGES})
        figure("respuesta_forzada",
               lambda lang: draw.plot_response(time, {words("legend_forced", lang): q}, labels, lang=lang,
                                                   units=units).figure,
               caption={lang: words("signal_caption", lang, force=sp.latex(forcing.force),
                                    coordinate=labels[forcing.coordinate],
                                    initial=R.initial_state(labels, units, q0, lang),
                                    axes=R.twin_note(units, "twin_zero")[lang]) for lang in LANGUAGES})


def base_section(d, analysis, ω) -> None:
    """The transmissibility of a base motion (``forcing: base:``): |X/Y| of each coordinate
    against ω/ω₁, from the linear equations and the input's coefficients in the force vector
    (:meth:`mdof.linear.LinearSystem.base_response`), with each coordinate's largest steady
    amplitude under the file's Y."""
    base = analysis.forcing
    values = dict(analysis.values)
    m = d.model
    labels = [f"${c.latex}$" for c in m.coordinates]
    units = draw.coordinate_units(m)
    w = band(base.frequencies)
    T = np.abs(d.linear.base_response(values, base.input, w)) / base.stroke   # |X/Y|: Y = stroke · U
    moving = ω[ω > 0]
    ω1 = float(moving[0]) if len(moving) else 1.0
    r = w / ω1
    u = next(i for i in m.inputs if i.name == base.input)
    lo, hi = base.frequencies
    dot = dot_names(u.latex)[0]

    def peaks(lang):
        out = []
        for i in range(len(labels)):
            j = int(np.argmax(T[i]))
            out.append(words("base_peak", lang, coordinate=labels[i],
                             amplitude=R.num(T[i, j] * base.amplitude, lang, math=True), unit=units[i],
                             frequency=R.num(w[j], lang)))
        return "; ".join(out)

    say(**{lang: words("base_intro", lang, figure=R.figure_ref("transmisibilidad")) for lang in LANGUAGES})
    figure("transmisibilidad",
           lambda lang: draw.plot_transmissibility(r, T, labels, lang=lang, natural=ω / ω1, units=units).figure,
           caption={lang: words("base_caption" + ("_damped" if np.any(d.linear.numeric(values)[1] != 0) else ""),
                                lang, point=plain.markdown(base.point), input=f"${u.latex}(t)$",
                                rate=f"${dot}(t)$", amplitude=R.num(base.amplitude, lang, "g", math=True),
                                omega1=R.num(ω1, lang), low=R.num(lo, lang, "g"), high=R.num(hi, lang, "g"),
                                peaks=peaks(lang),
                                axes=R.twin_note(units, "twin_matched", left=f"({draw.words('dimensionless', lang)})",
                                                 right="rad/m")[lang])
                    for lang in LANGUAGES})
