"""A model file is data: reading one never runs code and never hangs.

Each hostile class of the issue gets a case: the CLI answers exit 2 with one line naming the
file, the entry and the field, in well under a second of reading, and nothing is evaluated (a
payload that would create a file leaves no file behind).

The bound on reading is on the CPU seconds of this process (the reader runs in it, on one
thread), not on the wall clock: it is the reader's work that must stay small, and a wall clock
measures the machine's load as well (under ``make test-fast`` beside other work a refusal took
0.54 s of wall clock and failed the bound).
"""
from __future__ import annotations

import re
import subprocess
import sys
import time

import pytest
import sympy as sp
import yaml

from conftest import run_cli
from mdof import expression
from mdof.expression import ExpressionError, parse
from mdof.model import ModelError, load_model, model_from_dict, model_from_text

#: A one-block model whose mass is the expression under test.
BASE = """\
name: hostile
parameters: {m: {latex: m}, k: {latex: k}}
coordinates: {x: {latex: x}}
inputs: {F: {latex: F}}
bodies:
  b: {mass: MASS, block: {coordinate: x, at: [0, 0]}}
points: {W: {at: [-1, 0]}}
springs: {k1: {between: [W, b], stiffness: k}}
"""


def model_text(mass: str) -> str:
    return BASE.replace("MASS", yaml.safe_dump(mass, default_style='"').strip())


HOSTILE = {
    "attribute": "m.__class__.__mro__[1].__subclasses__()",
    "attribute-of-call": "sin(m).func",
    "subscript": "m[0]",
    "string": "'abc'",
    "lambda": "(lambda: m)()",
    "comprehension": "[m for m in (1, 2)]",
    "generator": "sum(m for m in (1, 2))",
    "keyword": "sin(x=m)",
    "dunder-call": "__import__('os').system('true')",
    "builtin-call": "open('x', 'w')",
    "comparison": "m < k",
    "conditional": "m if k else k",
    "walrus": "(y := m)",
    "tuple": "(m, k)",
    "star": "sin(*[m])",
    "function-as-value": "sin",
    "call-of-symbol": "m(1)",
    "tower-of-powers": "9**9**9",
    "symbolic-exponent": "m**k",
    "huge-power-of-sum": "(m + k)**100000",
    "expansion-bomb": "(m + k + 1 + 2*m)**12 * (m + k + 3)**12 * (k + m + 5)**12",
    "very-long": "+".join(["m"] * 3000),
    "deep-parentheses": "(" * 300 + "m" + ")" * 300,
    "not-finite": "1e400*m",
    "bitwise": "m ^ k",
    "floor-division": "m // k",
    # past floating point: each would read as inf or nan at a numeric point
    "tower-of-exp": "exp(exp(exp(exp(exp(exp(k))))))",
    "nested-powers": "((k**12)**12)**12",
    "nested-powers-of-a-sum": "((k**12 + 1)**12 + 1)**12",
    "huge-constant": "exp(1000)*k",
    "tiny-constant": "exp(-1000)*k",
    "huge-integer": "1" + "0" * 301 + "*k",
}


@pytest.mark.parametrize("kind", sorted(HOSTILE))
def test_hostile_expression_is_refused_by_the_reader(kind):
    names = {"m": sp.Symbol("m", positive=True), "k": sp.Symbol("k", positive=True)}
    start = time.process_time()
    with pytest.raises(ExpressionError):
        parse(HOSTILE[kind], names)
    assert time.process_time() - start < 0.5


@pytest.mark.parametrize("kind", sorted(HOSTILE))
def test_hostile_expression_in_a_model_names_file_entry_and_field(kind):
    start = time.process_time()
    with pytest.raises(ModelError) as err:
        model_from_text(model_text(HOSTILE[kind]), "hostile.yaml")
    assert time.process_time() - start < 0.5
    e = err.value
    assert (e.file, e.entry, e.field) == ("hostile.yaml", "bodies.b", "mass")
    assert "\n" not in str(e) and len(str(e)) < 300


def test_payload_that_would_create_a_file_does_not(tmp_path):
    target = tmp_path / "pwned"
    payloads = [
        f"open({str(target)!r}, 'w')",
        f"__import__('pathlib').Path({str(target)!r}).touch()",
        "m.__class__.__init__.__globals__['__builtins__']['open']('" + str(target) + "', 'w')",
        f"[c for c in ().__class__.__base__.__subclasses__() if c.__name__ == 'Popen'][0](['touch', {str(target)!r}])",
    ]
    for i, p in enumerate(payloads):
        path = tmp_path / "model.yaml"
        path.write_text(model_text(p), encoding="utf-8")
        if i == 0:  # one real process, as a user runs it; the rest in this process (faster)
            run = subprocess.run([sys.executable, "-m", "mdof", "derive", str(path)],
                                 capture_output=True, text=True, timeout=60)
        else:
            run = run_cli("derive", path)
        assert run.returncode == 2, run.stderr
        assert run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
        assert str(path) in run.stderr and "bodies.b" in run.stderr and "'mass'" in run.stderr
    assert not target.exists()


def test_yaml_aliases_that_expand_to_millions_of_nodes_are_refused(tmp_path):
    lines = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdefghi", "bcdefghij"):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")  # 9**10 leaves
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\nname: bomb\n", encoding="utf-8")
    start = time.process_time()
    with pytest.raises(ModelError, match="aliases"):
        load_model(path)
    assert time.process_time() - start < 0.5


def test_deeply_nested_yaml_is_refused(tmp_path):
    path = tmp_path / "deep.yaml"
    path.write_text("name: " + "[" * 50000 + "]" * 50000 + "\n", encoding="utf-8")
    with pytest.raises(ModelError, match="nested too deeply"):
        load_model(path)


def test_yaml_nested_past_the_readers_depth_is_refused_in_flow_and_in_block_form(tmp_path):
    """Past MAX_NESTING open collections, brackets or block entries (``- - - x``), the file is
    refused with the same words as one that would exhaust the stack; one level less is read."""
    from mdof.reader import MAX_NESTING, parse_data

    for deep in ("name: " + "[" * (MAX_NESTING + 1) + "]" * (MAX_NESTING + 1),
                 "name:\n  " + "- " * (MAX_NESTING + 1) + "x"):
        with pytest.raises(ModelError, match="nested too deeply"):
            parse_data(deep, "deep.yaml")
    data = parse_data("name: " + "[" * (MAX_NESTING - 1) + "]" * (MAX_NESTING - 1), "deep.yaml")
    for _ in range(MAX_NESTING - 1):
        data = data["name"] if isinstance(data, dict) else data[0]
    assert data == []


def test_an_oversized_model_file_is_refused_before_it_is_parsed(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text("name: big\n# " + "x" * (300 * 1024) + "\n", encoding="utf-8")
    with pytest.raises(ModelError, match="bytes"):
        load_model(path)


def test_a_file_that_is_not_text_is_refused(tmp_path):
    path = tmp_path / "binary.yaml"
    path.write_bytes(b"\xff\xfe\x00name: x")
    with pytest.raises(ModelError, match="UTF-8"):
        load_model(path)


@pytest.mark.parametrize("value", ["1e400", "nan", "-inf", "inf"])
def test_params_that_are_not_finite_exit_2(value):
    run = run_cli("derive", "derivations/systems/sistema_1.yaml", "--params", f"m={value},k=100")
    assert run.returncode == 2
    assert "--params" in run.stderr and "finite" in run.stderr and "Traceback" not in run.stderr


@pytest.mark.parametrize("value", [".inf", "-.inf", ".nan"])
def test_a_yaml_number_that_is_not_finite_is_refused(value):
    text = BASE.replace('MASS', value)
    with pytest.raises(ModelError, match="not finite") as err:
        model_from_text(text, "x.yaml")
    assert err.value.field == "mass"


def test_what_a_model_may_write_still_reads():
    m, k, L = sp.symbols("m k L", positive=True)
    θ = sp.Symbol("theta")
    F = sp.Function("F")
    t = sp.Symbol("t", real=True)
    names = {"m": m, "k": k, "L": L, "theta": θ, "F": F, "t": t}
    assert parse("2*m + k/3 - -L", names) == 2 * m + k / 3 + L
    assert parse("m*L**2/12 + m*(L/2)**2", names) == m * L ** 2 / 3
    assert parse("Rational(1, 3)*m*L**2", names) == m * L ** 2 / 3
    assert parse("L/2*sin(theta) + sqrt(k/m)*cos(pi/4)", names) == \
        L / 2 * sp.sin(θ) + sp.sqrt(k / m) * sp.cos(sp.pi / 4)
    assert parse("F(t)*exp(-t)", names) == F(t) * sp.exp(-t)
    assert parse("0.5*m", names) == m / 2   # a decimal is the fraction of its digits
    assert parse("(m + k)**12", names) == (m + k) ** 12
    assert parse("m**-2", names) == m ** -2
    assert parse("Matrix([[m, 0], [0, k]])", names, matrices=True) == sp.diag(m, k)


def test_an_unknown_symbol_is_named():
    with pytest.raises(expression.UnknownName) as err:
        parse("m*q", {"m": sp.Symbol("m")})
    assert err.value.name == "q"
    data = yaml.safe_load(model_text("m*q"))
    with pytest.raises(ModelError, match="unknown symbol 'q'"):
        model_from_dict(data, "x.yaml")


def test_the_matrix_form_is_only_for_the_report():
    with pytest.raises(ExpressionError):
        parse("Matrix([[1]])", {})


@pytest.mark.parametrize("text, message", [
    ("exp(exp(exp(exp(exp(exp(k))))))", "exp inside exp is not allowed"),
    ("((k**12)**12)**12", "the expression has degree 1728 in k (exponents multiplied through nested powers; at most 24)"),
    ("k**12*k**12*k", "degree 25 in k"),
    ("exp(1000)*k", "the number exp(1000) is too large (numbers lie between 1e-300 and 1e300 in size)"),
    ("5e-324*k", "the number 5.00e-324 is too small"),
])
def test_an_expression_past_floating_point_is_one_line_naming_the_field(text, message):
    with pytest.raises(ModelError) as err:
        model_from_text(model_text("m").replace("stiffness: k", f"stiffness: {yaml.safe_dump(text, default_style=chr(34)).strip()}"),
                        "block.yaml")
    assert str(err.value).startswith("block.yaml: springs.k1: field 'stiffness': ") and message in str(err.value)


def test_the_bounds_leave_what_a_course_model_writes():
    m, k = sp.symbols("m k", positive=True)
    names = {"m": m, "k": k}
    assert parse("k**12*k**12", names) == k ** 24
    assert parse("(k**2 + 1)**12", names) == (k ** 2 + 1) ** 12
    assert parse("exp(-k/m)*exp(690)", names) == sp.exp(-k / m) * sp.exp(690)
    assert parse("1e300*k", names) == sp.Integer(10) ** 300 * k and parse("1e-300", names) > 0


def test_a_block_whose_stiffness_overflows_at_the_numeric_points_still_agrees():
    """k·exp(k¹²) is inside the bounds, but at the numeric points (k up to 2) exp(4096) is beyond
    floating point: those points decide nothing, the exact checks prove the agreement, exit 0."""
    import mdof

    d = mdof.derive(model_from_text(BASE.replace("MASS", "m").replace("stiffness: k", "stiffness: k*exp(k**12)")))
    assert d.agreement.holds
    skipped = [c for c in d.agreement.checks if "not finite" in c[2]]
    assert skipped and all(ok for _, ok, _ in skipped)
    assert any(name.startswith("M and f equal") for name, ok, _ in d.agreement.checks if ok)


@pytest.mark.parametrize("written, exact", [
    ("0.1234567890123", sp.Rational(1234567890123, 10 ** 13)),
    ("2.718281828459045", sp.Rational(2718281828459045, 10 ** 15)),
    ("1.4142135623731", sp.Rational(14142135623731, 10 ** 13)),
    ("0.25", sp.Rational(1, 4)),
    ("1.0e-300", sp.Rational(1, 10 ** 300)),
])
def test_a_decimal_stays_the_decimal_written(written, exact):
    """As a YAML number and as an expression text, a decimal is the fraction of its digits:
    never E, sqrt(2) or a product of radicals, and a tiny one stays positive."""
    for value in (written, f'"{written}*m"'):
        model = model_from_text(BASE.replace("MASS", value))
        mass = model.bodies[0].mass
        expected = exact if value == written else exact * sp.Symbol("m", positive=True)
        assert mass == expected and mass.is_positive
        assert not mass.has(sp.E, sp.sqrt(2)) and not mass.atoms(sp.Pow) - {p for p in mass.atoms(sp.Pow) if p.base.is_Symbol}

#: Expressions inside the length bound (< 1000 characters) with more than 400 syntax nodes: only
#: the node bound stands between them and the builder (900 unary minus signs nest 900 deep).
MANY_PARTS = {
    "unary-minus-chain": "-" * 900 + "m",
    "unary-plus-chain": "+" * 900 + "m",
    "long-sum": "+".join(["m"] * 450),
    "long-product": "*".join(["k"] * 450),
    "alternating-signs": "-+" * 450 + "m",
}


@pytest.mark.parametrize("kind", sorted(MANY_PARTS))
def test_an_expression_with_too_many_parts_is_refused_by_the_node_bound_alone(kind):
    text = MANY_PARTS[kind]
    assert len(text) < 1000  # the length bound lets it through; the node bound must not
    with pytest.raises(ExpressionError, match="parts"):
        parse(text, {"m": sp.Symbol("m", positive=True), "k": sp.Symbol("k", positive=True)})


@pytest.mark.parametrize("kind", sorted(MANY_PARTS))
def test_an_expression_with_too_many_parts_exits_2_with_one_line(kind, tmp_path):
    path = tmp_path / "hostile.yaml"
    path.write_text(model_text(MANY_PARTS[kind]))
    run = run_cli("derive", path)
    assert run.returncode == 2 and run.stdout == ""
    lines = run.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"mdof: {path}: bodies.b: field 'mass': "), run.stderr
    assert "parts" in lines[0]


# -- latex: names are TeX from an allowed set (mdof.latex) ---------------------------------------

#: The one-block model with a plain mass, for the names.
LATEX_BASE = BASE.replace("MASS", "m")
#: Where a model file holds a ``latex:`` name: (entry, field, the model text with NAME in it).
LATEX_PLACES = {
    "parameter": ("parameters.m", "latex", LATEX_BASE.replace("m: {latex: m}", "m: {latex: NAME}")),
    "coordinate": ("coordinates.x", "latex", LATEX_BASE.replace("x: {latex: x}", "x: {latex: NAME}")),
    "input": ("inputs.F", "latex", LATEX_BASE.replace("F: {latex: F}", "F: {latex: NAME}")),
    "spring": ("springs.k1", "latex", LATEX_BASE.replace("stiffness: k}", "stiffness: k, latex: NAME}")),
    "surface": ("bodies.b", "block.surface_latex",
                LATEX_BASE.replace("block: {coordinate: x,", "block: {coordinate: x, surface_latex: NAME,")),
    "force": ("forces.P", "latex", LATEX_BASE + "forces: {P: {point: b, magnitude: F(t), latex: NAME}}\n"),
    "joint": ("joints.O", "latex", LATEX_BASE.replace("bodies:", "bodies:\n  r: {mass: m, inertia: m, position: [-1, 0], "
                                                "angle: x}\n", 1).replace("mass: m, block: {coordinate: x, at: [0, 0]}",
                                                                            "mass: m, position: [x, 0]")
              + "joints: {O: {type: pin, body: r, at: W, latex: NAME}}\n"),
}

HOSTILE_TEX = {
    "href": r"\href{javascript:alert(1)}{x}",
    "url": r"\url{http://example.com}",
    "html": r"\htmlClass{x}{y}",
    "require": r"\require{html}",
    "class": r"\class{x}{y}",
    "style": r"\style{color:red}{x}",
    "def": r"\def\x{y}\x",
    "newcommand": r"\newcommand{\x}{y}",
    "dollar": "x$<img src=x onerror=alert(1)>$",
    "percent": "x % comment",
    "hash": "#1",
    "ampersand": "a & b",
    "angle": "<b>x</b>",
    "pipe": "a|b",
    "line-break": r"a\\b",
    "unbalanced": "x_{1",
    "closing": "x}_1",
    "newline": "x\ny",
    "long": "x" * 101,
}


@pytest.mark.parametrize("kind", sorted(HOSTILE_TEX))
@pytest.mark.parametrize("place", sorted(LATEX_PLACES))
def test_a_latex_name_outside_the_allowed_set_is_refused(place, kind):
    entry, field, text = LATEX_PLACES[place]
    text = text.replace("NAME", yaml.safe_dump(HOSTILE_TEX[kind], default_style='"', width=1000).strip())
    with pytest.raises(ModelError) as err:
        model_from_text(text, "hostile.yaml")
    e = err.value
    assert (e.file, e.entry, e.field) == ("hostile.yaml", entry, field), str(e)
    assert "\n" not in str(e)


@pytest.mark.parametrize("place", sorted(LATEX_PLACES))
def test_an_allowed_latex_name_reads(place):
    entry, _, text = LATEX_PLACES[place]
    name = r"\dot{\varphi}_{1}'"
    model = model_from_text(text.replace("NAME", yaml.safe_dump(name, default_style='"').strip()), "ok.yaml")
    names = ([e.latex for e in model.parameters + model.coordinates + model.inputs + model.elements + model.loads]
             + [tex for j in model.joints for tex in j.latex])
    assert name in names or rf"N_{{{name}}}" in names or f"{name}_x" in names  # kept as written


def test_a_hostile_latex_name_exits_2_from_the_cli(tmp_path):
    path = tmp_path / "hostile.yaml"
    path.write_text(LATEX_BASE.replace("m: {latex: m}", r'm: {latex: "\\href{javascript:alert(1)}{m}"}'), encoding="utf-8")
    run = run_cli("derive", path)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    assert str(path) in run.stderr and "parameters.m" in run.stderr and "'latex'" in run.stderr
    assert "\\href" in run.stderr


def test_every_allowed_latex_command_is_typeset_by_mathtext():
    """The figures write the names through matplotlib's mathtext: a command on the list that it
    did not know would break a figure instead of being refused when the file is read."""
    from matplotlib.mathtext import MathTextParser

    from mdof import latex
    parser = MathTextParser("path")
    for command in sorted(latex.COMMANDS):
        arg = "{x}" if command in latex.ACCENTS or command in latex.FONTS else ""
        tex = rf"\{command}{arg}_1'"
        assert latex.problem(tex) is None
        parser.parse(f"${tex}$")  # raises ValueError on a command mathtext does not know


def test_the_readme_names_every_allowed_command():
    from conftest import ROOT
    from mdof import latex
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("allowed set only")
    said = set(re.findall(r"\\([A-Za-z]+)", text[start:text.index("anything else", start)]))
    assert said == latex.COMMANDS - set(latex.GREEK)


@pytest.mark.parametrize("value", [r'"\\href{javascript:alert(1)}{m}"', '"m$x$"', '"x_{1"'])
def test_a_latex_name_written_alone_is_checked_too(value):
    """``m: NAME`` is short for ``m: {latex: NAME}``: the same check, the same field."""
    with pytest.raises(ModelError) as err:
        model_from_text(LATEX_BASE.replace("m: {latex: m}", f"m: {value}"), "short.yaml")
    assert (err.value.entry, err.value.field) == ("parameters.m", "latex")


#: Names that become symbols and, without a ``latex:``, the TeX of their formulas.
NAME_PLACES = {
    "spring": ("springs.NAME", None, LATEX_BASE.replace("springs: {k1:", "springs: {NAME:")),
    "force": ("forces.NAME", None, LATEX_BASE + "forces: {NAME: {point: b, magnitude: F(t)}}\n"),
    "surface": ("bodies.b", "block.surface", LATEX_BASE.replace("block: {coordinate: x,", "block: {coordinate: x, surface: NAME,")),
    "joint": ("joints.NAME", None, LATEX_PLACES["joint"][2].replace("joints: {O:", "joints: {NAME:").replace(", latex: NAME", "")),
}


@pytest.mark.parametrize("name", [r"\href{javascript:alert(1)}{x}", "k<img src=x onerror=alert(1)>", "a b", "x$y"])
@pytest.mark.parametrize("place", sorted(NAME_PLACES))
def test_a_name_that_would_become_tex_is_a_name(place, name):
    entry, field, text = NAME_PLACES[place]
    quoted = yaml.safe_dump(name, default_style='"', width=1000).strip()
    with pytest.raises(ModelError, match="not a valid name") as err:
        model_from_text(text.replace("NAME", quoted), "names.yaml")
    assert (err.value.entry, err.value.field) == (entry.replace("NAME", name), field)


#: The sizes only the drawing uses: a block's width and height, a general body's shape sizes.
DRAWN_SIZES = {
    "block.width": BASE.replace("block: {coordinate: x, at: [0, 0]}", "block: {coordinate: x, at: [0, 0], width: PAYLOAD}"),
    "block.height": BASE.replace("block: {coordinate: x, at: [0, 0]}", "block: {coordinate: x, at: [0, 0], height: PAYLOAD}"),
    "shape.radius": BASE.replace("block: {coordinate: x, at: [0, 0]}",
                                 "position: [x, 0], shape: {type: disk, radius: PAYLOAD}"),
    "shape.length": BASE.replace("block: {coordinate: x, at: [0, 0]}",
                                 "position: [x, 0], shape: {type: bar, length: PAYLOAD}"),
}


@pytest.mark.parametrize("field", sorted(DRAWN_SIZES))
def test_a_size_only_the_drawing_reads_runs_no_code(field, tmp_path):
    """A block's width or a shape's radius went to the drawing as the text written, and the
    drawing's sympify ran it: `make report` created the file. Now the reader reads it like any
    expression and refuses the payload, naming the field."""
    target = tmp_path / "pwned"
    payload = yaml.safe_dump(f"__import__('os').system('touch {target}') or 1", default_style='"').strip()
    path = tmp_path / "model.yaml"
    path.write_text(DRAWN_SIZES[field].replace("MASS", "m").replace("PAYLOAD", payload), encoding="utf-8")
    run = run_cli("derive", path)
    assert run.returncode == 2, run.stderr
    assert f"field '{field}'" in run.stderr and run.stderr.count("\n") == 1
    assert not target.exists()


def test_the_drawing_refuses_a_text_where_an_expression_belongs():
    """Defence in depth: should a text of a file reach the drawing, it is not evaluated."""
    from mdof import draw
    from mdof.draw.frame import Frame
    model = model_from_text(BASE.replace("MASS", "m"))
    frame = Frame(model, {})
    assert frame.num(sp.Symbol("m", positive=True) * 0 + 2) == 2.0
    with pytest.raises(TypeError, match="a text, not an expression"):
        frame.num("__import__('os')")
    draw.plot_schematic(model)   # the model's own sizes are expressions


def test_a_shape_is_one_of_the_drawn_kinds():
    text = BASE.replace("block: {coordinate: x, at: [0, 0]}", "position: [x, 0], shape: {type: disc, radius: 1}")
    with pytest.raises(ModelError, match=r"field 'shape.type': unknown shape type 'disc' \(did you mean 'disk'\?\)"):
        model_from_text(text.replace("MASS", "m"))


def test_a_general_body_drawn_as_a_rod_is_a_bar():
    """`shape: {type: rod}` on a body given by its position had no pin to hang from: the drawing
    failed with KeyError 'pin'. It is read as a bar of its length."""
    from mdof import draw
    text = BASE.replace("block: {coordinate: x, at: [0, 0]}",
                        "position: [x, 0], angle: 0, inertia: m, shape: {type: rod, length: 2}")
    model = model_from_text(text.replace("MASS", "m"))
    assert model.body("b").shape == {"type": "bar", "length": 2}
    draw.plot_schematic(model)
