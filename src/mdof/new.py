"""``mdof new NAME``: a commented model file that builds at once and shows every section.

``python -m mdof new my_system [--lang es|en] [--dir derivations/systems]`` writes
``derivations/systems/my_system.yaml``: a block on a spring carrying a pendulum, with every
section of the format (``parameters`` … ``joints``, ``drawing``, ``analysis``), its comments and
its placeholder titles in the chosen language (both languages' titles are there, since the
report is bilingual). It refuses to overwrite a file. ``make new NAME=my_system`` calls it; the
next ``make report`` gives the system its chapter.

Its first line, ``# yaml-language-server: $schema=model.schema.json``, points an editor (VS Code's
YAML extension) to the schema of the format (``mdof schema``, :func:`mdof.reader.schema`), which it
writes beside the file when it is not there yet (derivations/systems/ holds it already): the
editor then completes the keys and underlines a misspelt one as the student types.

Registered in :mod:`mdof.cli` by :func:`register` (one line there).
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from mdof.i18n import DEFAULT, LANGUAGES
from mdof.reader import SCHEMA_FILE, schema_text

COMMENTS = {
    "es": {
        "head": "Modelo {name}: un bloque sobre un resorte que lleva un péndulo (plantilla de `mdof new`).\n"
                "Cambie lo que quiera; `make report` le da a este archivo su capítulo (diagrama de cuerpo libre,\n"
                "Lagrange, concordancia y resultados). Comprobarlo: .venv/bin/python -m mdof derive {path}",
        "title": "Nuevo sistema {name}", "description": "Un bloque de masa 2m sobre un resorte k y un amortiguador c lleva un péndulo de barra de masa m y largo L; una fuerza F(t) empuja la punta.",
        "parameters": "símbolos positivos: nombre LaTeX y significado en cada idioma",
        "coordinates": "medidas desde el equilibrio estático",
        "inputs": "funciones prescritas del tiempo (fuerzas, movimientos de la base)",
        "gravity": "uniforme, hacia −y; con las coordenadas desde el equilibrio, cada resorte lleva\n"
                   "# la fuerza estática que sostiene los pesos (hallada del equilibrio, o `preload:` en el resorte)",
        "bodies": "un bloque desliza según su coordenada; una barra esbelta cuelga de un pasador;\n"
                  "# un cuerpo general: {mass: …, position: [x_G, y_G], angle: …, inertia: …}",
        "points": "en el suelo (`moves: [0, y(t)]` para una base que se mueve), en un cuerpo\n"
                  "# (marco del cuerpo, desde su centro de masa) o en una barra (distancia al pasador)",
        "springs": "actúan según la línea de sus extremos en el equilibrio (`axis:` si coinciden)",
        "dampers": "misma forma que springs, con `coefficient:`; la página de resultados usa las ecuaciones amortiguadas\n"
                   "# (ζ y ω_d de cada modo; `dampers: {}` para un sistema sin amortiguamiento)",
        "forces": "una fuerza en un punto, con su magnitud y su dirección",
        "moments": "un par sobre un cuerpo: {body: bar, magnitude: M(t)}",
        "joints": "uniones extra: {type: pin, body: …, at: PUNTO} o {type: surface, body: …, normal: [0, 1]}",
        "drawing": "valores de los parámetros sólo para dibujar el esquema",
        "analysis": "los números de la página de resultados, en unidades SI",
        "values": "cada parámetro: valor y unidad SI",
        "initial": "desplazamientos iniciales, desde el reposo (las demás coordenadas en 0)",
        "forcing": "armónica en una coordenada (N; rad/s) o `signal: {coordinate: x, force: \"10*sin(5*t)\"}`",
        "duration": "s, de las respuestas en el tiempo",
    },
    "en": {
        "head": "Model {name}: a block on a spring carrying a pendulum (template of `mdof new`).\n"
                "Change anything; `make report` gives this file its chapter (free-body diagrams,\n"
                "Lagrange, agreement and results). Check it: .venv/bin/python -m mdof derive {path}",
        "title": "New system {name}", "description": "A block of mass 2m on a spring k and a damper c carries a rod pendulum of mass m and length L; a force F(t) pushes its tip.",
        "parameters": "positive symbols: LaTeX name and meaning in each language",
        "coordinates": "measured from static equilibrium",
        "inputs": "prescribed functions of time (forces, base motions)",
        "gravity": "uniform, along −y; with the coordinates from equilibrium, each spring carries the\n"
                   "# static force that holds the weights up (found from the equilibrium, or `preload:` on the spring)",
        "bodies": "a block slides along its coordinate; a slender rod hangs from a pin;\n"
                  "# a general body: {mass: …, position: [x_G, y_G], angle: …, inertia: …}",
        "points": "on the ground (`moves: [0, y(t)]` for a moving base), on a body (body frame,\n"
                  "# from its mass centre) or on a rod (distance from its pin)",
        "springs": "act along the line their ends make at equilibrium (`axis:` when they coincide)",
        "dampers": "same form as springs, with `coefficient:`; the results page uses the damped equations\n"
                   "# (each mode's ζ and ω_d; `dampers: {}` for an undamped system)",
        "forces": "a force at a point, with its magnitude and direction",
        "moments": "a couple on a body: {body: bar, magnitude: M(t)}",
        "joints": "extra joints: {type: pin, body: …, at: POINT} or {type: surface, body: …, normal: [0, 1]}",
        "drawing": "parameter values used only to draw the sketch",
        "analysis": "the numbers of the results page, in SI units",
        "values": "every parameter: value and SI unit",
        "initial": "initial displacements, released from rest (other coordinates at 0)",
        "forcing": "harmonic on one coordinate (N; rad/s) or `signal: {coordinate: x, force: \"10*sin(5*t)\"}`",
        "duration": "s, of the time responses",
    },
}
TITLES = {"es": "Nuevo sistema {name}", "en": "New system {name}"}
DESCRIPTIONS = {lang: COMMENTS[lang]["description"] for lang in COMMENTS}

TEMPLATE = """\
# yaml-language-server: $schema={schema}
{head}
name: {name}
title: {{{titles}}}
description: {{{descriptions}}}
parameters:                 # {c[parameters]}
  m: {{latex: m, es: masa de la barra, en: mass of the rod}}
  k: {{latex: k, es: rigidez del resorte, en: spring stiffness}}
  c: {{latex: c, es: coeficiente del amortiguador, en: damper coefficient}}
  L: {{latex: L, es: largo de la barra, en: length of the rod}}
  g: {{latex: g, es: aceleración de la gravedad, en: acceleration of gravity}}
coordinates:                # {c[coordinates]}
  x: {{latex: x, es: desplazamiento del bloque, en: displacement of the block}}
  theta: {{latex: \\theta, es: giro de la barra, en: rotation of the rod}}
inputs:                     # {c[inputs]}
  F: {{latex: F, es: fuerza en la punta, en: force at the tip}}
gravity: g                  # {c[gravity]}
bodies:                     # {c[bodies]}
  cart: {{mass: 2*m, block: {{coordinate: x, at: [0, 0]}}, es: bloque, en: block}}
  bar: {{mass: m, rod: {{length: L, pin: A, angle: theta}}, es: barra, en: rod}}
points:                     # {c[points]}
  W: {{at: [-3, 0]}}
  A: {{body: cart, at: [0, 0]}}
  tip: {{body: bar, along: L}}
springs:                    # {c[springs]}
  k1: {{between: [W, cart], stiffness: k}}
dampers:                    # {c[dampers]}
  c1: {{between: [W, cart], coefficient: c}}
forces:                     # {c[forces]}
  F: {{point: tip, magnitude: F(t), direction: [1, 0]}}
moments: {{}}                 # {c[moments]}
joints: {{}}                  # {c[joints]}
drawing:                    # {c[drawing]}
  values: {{L: 2}}
analysis:                   # {c[analysis]}
  values:                   # {c[values]}
    m: {{value: 1, unit: kg}}
    k: {{value: 400, unit: N/m}}
    c: {{value: 4, unit: N*s/m}}
    L: {{value: 0.5, unit: m}}
    g: {{value: 9.81, unit: m/s^2}}
  initial: {{x: 0.02}}        # {c[initial]}
  forcing:                  # {c[forcing]}
    harmonic: {{coordinate: x, amplitude: 1, frequencies: [1, 40]}}
  duration: 3               # {c[duration]}
"""

NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def template(name: str, lang: str = DEFAULT, path: str = "") -> str:
    """The text of a new model file named ``name``, commented in ``lang``."""
    c = COMMENTS[lang]
    head = "\n".join(f"# {line}" for line in c["head"].format(name=name, path=path or f"{name}.yaml").splitlines())
    titles = ", ".join(f'{code}: "{TITLES[code].format(name=name)}"' for code in LANGUAGES if code in TITLES)
    descriptions = ", ".join(f'{code}: "{DESCRIPTIONS[code]}"' for code in LANGUAGES if code in DESCRIPTIONS)
    return TEMPLATE.format(head=head, name=name, titles=titles, descriptions=descriptions, c=c,
                           schema=SCHEMA_FILE)


def write(name: str, folder: Path, lang: str = DEFAULT) -> Path:
    """Write ``folder/<name>.yaml``; a FileExistsError when it exists, a ValueError for a bad name."""
    if not NAME.fullmatch(name):
        raise ValueError(f"{name!r} is not a system name (a letter, then letters, digits and _)")
    from mdof.report.messages import BuildError
    from mdof.report.systems import reserved_names  # the names make report refuses, found as it finds them

    taken = None
    if Path(folder).name == "systems":  # a build's folder of models: its parent holds the sources
        try:
            taken = reserved_names(Path(folder).parent).get(name.lower())
        except BuildError as exc:  # a source make report would refuse as well
            raise ValueError(f"the names the report takes cannot be checked: {exc}") from None
    if taken:
        raise ValueError(f"{name!r} is {taken}: choose another NAME")
    target = Path(folder) / f"{name}.yaml"
    if target.exists():
        raise FileExistsError(f"{target} already exists; it is left as it was (choose another NAME or remove it)")
    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target, "x", encoding="utf-8") as out:  # "x": never overwrite, even in a race
        out.write(template(name, lang, str(target)))
    schema = target.parent / SCHEMA_FILE
    if not schema.exists():  # the one the first line names; a file already there is left alone
        schema.write_text(schema_text(), encoding="utf-8")
    return target


def run(args: argparse.Namespace) -> int:
    try:
        target = write(args.name, Path(args.dir), args.lang)
    except (FileExistsError, ValueError) as exc:
        print(f"mdof: new: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {target}; `make report` builds its chapter (fbd/{args.name}, lagrange/{args.name}, "
          f"results/{args.name})")
    return 0


class _Parser(argparse.ArgumentParser):
    """The parser of ``mdof new``: it runs the command once its arguments are read, so that
    :mod:`mdof.cli` needs only the one line that registers it."""

    def parse_known_args(self, args=None, namespace=None):
        namespace, extra = super().parse_known_args(args, namespace)
        if extra:
            self.error(f"unrecognized arguments: {' '.join(extra)}")
        raise SystemExit(run(namespace))


def register(sub) -> None:
    """Add ``new`` to the sub-commands ``sub`` of :mod:`mdof.cli`."""
    previous = sub._parser_class
    sub._parser_class = _Parser
    try:
        p = sub.add_parser("new", help="write a commented model file to start a new system",
                           description="Write derivations/systems/NAME.yaml: a commented model file "
                                       "that builds at once and shows every section of the format. "
                                       "Never overwrites a file.")
    finally:
        sub._parser_class = previous
    p.add_argument("name", metavar="NAME", help="the system's name (the file's stem)")
    p.add_argument("--lang", choices=LANGUAGES, default=DEFAULT,
                   help=f"language of the comments and placeholder titles (default: {DEFAULT})")
    p.add_argument("--dir", default="derivations/systems", metavar="DIR",
                   help="where the model files are (default: derivations/systems)")
