"""The command line: JSON, exit codes, and one clear message for every kind of bad input."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
import sympy as sp

from mdof import cli
from conftest import SYSTEMS, derived, run_cli

GOOD = (SYSTEMS / "sistema_1.yaml").read_text()


def run(*args, cwd=None):
    """A real ``python -m mdof`` process: what a user's shell sees."""
    return subprocess.run([sys.executable, "-m", "mdof", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def test_json_of_every_system(system, derivations, cli_derives_shared, capsys):
    stem = system  # (derivations: the run's, which the CLI's derive reads)
    assert cli.main(["derive", str(SYSTEMS / f"{stem}.yaml"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("system", "coordinates", "mass_matrix", "damping_matrix", "stiffness_matrix",
                "force_vector", "methods_agree"):
        assert key in data
    assert data["system"] == stem and data["methods_agree"] is True
    n = len(data["coordinates"])
    M = sp.Matrix([[sp.sympify(e) for e in row] for row in data["mass_matrix"]])
    assert M.shape == (n, n) and M == M.T
    # The exact equations are given besides the linear ones only when they differ from them.
    assert ("nonlinear_mass_matrix" in data) == derivations[stem].nonlinear



def test_json_reads_back_with_plain_names(cli_derives_shared, capsys):
    cli.main(["derive", str(SYSTEMS / "example_7_2.yaml"), "--json"])
    data = json.loads(capsys.readouterr().out)
    F = [sp.sympify(e) for e in data["force_vector"]]
    k1, k2, y1, y2 = sp.Symbol("k1"), sp.Symbol("k2"), sp.Function("y1")(sp.Symbol("t")), sp.Function("y2")(sp.Symbol("t"))
    assert sp.expand(F[0] - (k1 * y1 + k2 * y2)) == 0
    K = [[sp.sympify(e) for e in row] for row in data["stiffness_matrix"]]
    assert K[0][0] == sp.Symbol("k1") + sp.Symbol("k2") + sp.Symbol("k3")


def test_params_give_ascending_natural_frequencies(cli_derives_shared, capsys):
    assert cli.main(["derive", str(SYSTEMS / "sistema_2.yaml"), "--json", "--params", "m=2,k=500,L=1.2,g=9.81"]) == 0
    ω = json.loads(capsys.readouterr().out)["natural_frequencies"]
    assert len(ω) == 3 and ω == sorted(ω) and ω[0] > 0


def test_exit_1_when_the_methods_disagree(monkeypatch, capsys):
    import mdof
    from mdof.fbd import FreeBodyMethod

    class Missing(FreeBodyMethod):
        @property
        def forces(self):
            out = {b: list(fs) for b, fs in super().forces.items()}
            out["b1"] = [f for f in out["b1"] if f.source != "k1"]
            return out

    monkeypatch.setattr(mdof, "FreeBodyMethod", Missing)
    assert cli.main(["derive", str(SYSTEMS / "sistema_1.yaml"), "--json"]) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["methods_agree"] is False
    assert "disagree" in captured.err and "equation of x1" in captured.err


def test_help_explains_it():
    out = run_cli("derive", "--help").stdout
    assert "exit status" in out and "--params" in out and "mass_matrix" in out


BAD = {
    "malformed YAML": ("name: [unclosed", "malformed YAML at line"),
    "unknown symbol": (GOOD.replace("stiffness: 2*k", "stiffness: 2*kk"), "springs.k2: field 'stiffness': unknown symbol 'kk'"),
    "unused coordinate": (GOOD.replace("coordinates:\n", "coordinates:\n  x9: {latex: x_9}\n"), "coordinates.x9: no body moves with this coordinate"),
    "spring to an unknown point": (GOOD.replace("between: [b3, B]", "between: [b3, Q]"), "springs.k4: field 'between': unknown point 'Q'"),
    "non-positive mass": (GOOD.replace("b2: {mass: m,", "b2: {mass: -m,"), "bodies.b2: field 'mass': the mass must be positive"),
    "zero stiffness": (GOOD.replace("stiffness: 2*k", "stiffness: 0"), "springs.k2: field 'stiffness': the stiffness must be positive"),
    "singular mass matrix": (GOOD.replace("b3: {mass: m, block: {coordinate: x3, at: [7, 0]}", "b3: {mass: m, block: {coordinate: x2, at: [7, 0]}")
                             .replace("  k4: {between: [b3, B], stiffness: k}", "  k4: {between: [b3, B], stiffness: k}\n  k5: {between: [B, W], stiffness: k}")
                             .replace("  B: {at: [9, 0]}", "  B: {at: [9, 0]}\n  W: {at: [11, 0], moves: [x3, 0]}"),
                             "the mass matrix is singular (no inertia moves with x3)"),
    "not an equilibrium": (GOOD + "forces:\n  P: {point: b1, magnitude: m*g, direction: [1, 0]}\n",
                           "coordinates.x1: q = 0 is not an equilibrium"),
    "unknown section": (GOOD + "sprongs: {}\n", "unknown section 'sprongs'"),
    "not a mapping": ("- 1\n- 2\n", "the file must hold a mapping"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_one_clear_message(case, tmp_path):
    text, expected = BAD[case]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = run_cli("derive", path, "--json")
    assert result.returncode == 2, result.stdout + result.stderr
    assert "Traceback" not in result.stderr and result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"mdof: {path}: ")
    assert expected in lines[0], lines[0]


def test_missing_file_and_bad_params(tmp_path):
    r = run_cli("derive", tmp_path / "nope.yaml")
    assert r.returncode == 2 and "cannot read the file" in r.stderr
    r = run_cli("derive", SYSTEMS / "sistema_1.yaml", "--params", "m=1,kk=3")
    assert r.returncode == 2 and "unknown parameter(s) kk" in r.stderr and "Traceback" not in r.stderr


def test_readme_example_model_derives(tmp_path):
    import re
    from conftest import ROOT
    text = re.search(r"```yaml\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    path = tmp_path / "my_system.yaml"
    path.write_text("\n".join(line[3:] for line in text.splitlines()))
    r = run_cli("derive", path, "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["coordinates"] == ["x", "theta"]


def test_bad_input_in_a_real_process_is_one_line_on_stderr(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(GOOD.replace("stiffness: 2*k", "stiffness: 2*kk"))
    r = run("derive", path, "--json")
    assert r.returncode == 2 and r.stdout == "" and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [f"mdof: {path}: springs.k2: field 'stiffness': unknown symbol 'kk' "
                                             "in '2*kk' (declare it under parameters, coordinates or inputs)"]


def test_a_reader_that_stops_reading_is_not_an_internal_error():
    """``mdof derive FILE | head``: the pipe is closed before mdof writes (its read end is shut
    before the process starts, so every write fails, no race). Exit 141, a shell's status for
    a program ended by SIGPIPE, and nothing on stderr: not "internal error (BrokenPipeError)"."""
    import os

    read, write = os.pipe()
    os.close(read)
    try:
        r = subprocess.run([sys.executable, "-m", "mdof", "derive", str(SYSTEMS / "sistema_1.yaml")],
                           stdout=write, stderr=subprocess.PIPE, text=True, timeout=300)
    finally:
        os.close(write)
    assert (r.returncode, r.stderr) == (141, "")


SUPPORT = SYSTEMS.parent.parent / "tests" / "fixtures" / "systems" / "support_motion.yaml"


@pytest.mark.parametrize("params, where", [
    ("m=1e-300,k=1e300", "--params: field 'm': the value 1e-300 of m is outside [1e-100, 1e+100]"),
    ("m=5e-324,k=1e308", "--params: field 'm': the value 4.94066e-324 of m is outside"),
    ("m=0,k=100", "--params: field 'm': parameter m must be positive, got 0"),
    ("m=1,k=-100", "--params: field 'k': parameter k must be positive, got -100"),
    ("m=1,k=100,q=3", "--params: field 'q': unknown parameter(s) q"),
    ("m=2,m=3,k=1", "--params: field 'm': m is given twice"),
    ("m=1", "--params: field 'k': give a value for k"),
    ("m=1,k=100,c=-1", "--params: field 'c': parameter c must be zero or positive, got -1"),
])
def test_support_motion_bad_params_exit_2_naming_the_parameter(params, where):
    r = run_cli("derive", SUPPORT, "--json", "--params", params)
    assert r.returncode == 2 and r.stdout == "" and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [r.stderr.strip()] and where in r.stderr, r.stderr


@pytest.mark.parametrize("params", ["m=1,k=100", "m=1,k=100,c=0", "m=1,k=100,c=3"])
def test_support_motion_modes_are_undamped_and_say_so(params):
    """The seismic block's natural frequency is √(k/m) = 10 rad/s whatever its damper (left
    out, zero or given): the modes are those of M and K, and the JSON says so; with c given
    (0 too) it also gives the damping ratio c/(2√(km)), and with c left out it says C is left out."""
    r = run_cli("derive", SUPPORT, "--json", "--params", params)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["natural_frequencies"] == pytest.approx([10.0]) and "undamped" in data["modes_note"]
    plain = run_cli("derive", SUPPORT, "--params", params)
    given = dict(p.split("=") for p in params.split(","))
    if "c" in given:
        assert data["damping_ratios"] == pytest.approx([float(given["c"]) / (2 * 10.0)])
        assert "natural frequencies (undamped: of M and K) (rad/s): 10" in plain.stdout
    else:
        assert "damping_ratios" not in data and "give c for the damping ratios" in data["modes_note"]
        assert "natural frequencies (undamped: of M and K, C left out) (rad/s): 10" in plain.stdout


def test_an_undamped_chain_has_no_modes_note():
    data = json.loads(run_cli("derive", SYSTEMS / "sistema_1.yaml", "--json", "--params", "m=1,k=100").stdout)
    assert "modes_note" not in data and len(data["natural_frequencies"]) == 3


FIXTURES = sorted((SYSTEMS.parent.parent / "tests" / "fixtures" / "systems").glob("*.yaml"))


def _read_back(data: dict) -> dict:
    names = cli.locals_for(data)
    read = lambda s: sp.sympify(s, locals=names)  # noqa: E731
    out = {key: sp.Matrix([[read(e) for e in row] for row in data[key]])
           for key in ("mass_matrix", "damping_matrix", "stiffness_matrix")}
    out["force_vector"] = sp.Matrix([read(e) for e in data["force_vector"]])
    if "nonlinear_mass_matrix" in data:
        out["nonlinear_mass_matrix"] = sp.Matrix([[read(e) for e in row] for row in data["nonlinear_mass_matrix"]])
        out["nonlinear_forcing"] = sp.Matrix([read(e) for e in data["nonlinear_forcing"]])
    out["reactions"] = {R: read(v) for R, v in data["reactions"].items()}
    return out


def _engine(d) -> dict:
    out = {"mass_matrix": d.linear.M, "damping_matrix": d.linear.C, "stiffness_matrix": d.linear.K,
           "force_vector": d.linear.F}
    if d.nonlinear:
        out["nonlinear_mass_matrix"] = d.lagrange.mass_matrix
        out["nonlinear_forcing"] = d.lagrange.forcing
    out["reactions"] = {str(R): v for R, v in d.fbd.reactions.items()}
    return out


def _same(read: dict, engine: dict) -> None:
    assert read.keys() == engine.keys()
    for key, value in engine.items():
        if key == "reactions":
            assert read[key].keys() == value.keys()
            for R in value:
                assert sp.expand(read[key][R] - value[R]) == 0, (key, R)
        else:
            assert (read[key] - value).applyfunc(sp.expand) == sp.zeros(*value.shape), key


def test_every_shipped_json_reads_back_as_the_engines_equations(derivations):
    """The strings, read with sympify(s, locals=...) from the JSON's own symbols and
    functions, are the engine's expressions: same symbols, same assumptions."""
    for stem, d in derivations.items():
        data = json.loads(json.dumps(cli.derivation_json(d)))
        _same(_read_back(data), _engine(d))


@pytest.mark.parametrize("path", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_every_fixture_json_reads_back_as_the_engines_equations(path):
    d = derived(path)  # once per process (tests/conftest.py): other modules read it too
    data = json.loads(json.dumps(cli.derivation_json(d)))
    _same(_read_back(data), _engine(d))


def test_block_on_a_beam_named_E_I_S_N_O_Q_beta_gamma_reads_back_as_its_symbols(capsys):
    """Without the JSON's names, sympify reads E as Euler's number and I as the imaginary unit;
    with them, each is the file's positive symbol (and F the input)."""
    path = [p for p in FIXTURES if p.stem == "beam_names"][0]
    assert cli.main(["derive", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    names = cli.locals_for(data)
    K = sp.sympify(data["stiffness_matrix"][0][0], locals=names)
    E, I, N, beta, gamma = (sp.Symbol(s, positive=True) for s in ("E", "I", "N", "beta", "gamma"))
    assert K == E * I / N ** 3 + beta * gamma
    try:   # a bare sympify reads N as sympy's evalf function: an error, or another expression
        bare = sp.sympify(data["stiffness_matrix"][0][0])
    except (TypeError, ValueError, sp.SympifyError):
        bare = None
    assert bare != K and sp.sympify("E") == sp.E and sp.sympify("E", locals=names) == E
    assert sp.sympify(data["mass_matrix"][0][0], locals=names) == sp.Symbol("Q", positive=True) * sp.Symbol("S", positive=True)
    assert sp.sympify(data["force_vector"][0], locals=names) == gamma * sp.Function("F", real=True)(sp.Symbol("t", real=True))
    assert set(data["symbols"]) == {"E", "I", "S", "N", "O", "Q", "beta", "gamma", "x", "x_dot", "x_ddot", "t"}
    assert data["functions"] == {"F": "real"}


def test_an_internal_error_is_exit_3_not_exit_1(monkeypatch, capsys):
    """Exit 1 means only "the methods disagree": a bug of the engine is one line and exit 3."""
    def broken(path):
        raise OverflowError("too many digits in integer")

    monkeypatch.setattr(cli, "derive", broken)
    assert cli.main(["derive", str(SYSTEMS / "sistema_1.yaml")]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "internal error (OverflowError: too many digits in integer)" in err[0]
