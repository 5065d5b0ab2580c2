"""The fast paths of the engine give what the plain sympy calls give, and `make bench` runs.

No timing here: speed is measured by ``make bench`` only. These tests hold the shortcuts to
their promise: the same expressions (compared by ``srepr``), the same elimination steps, the
same rank, on every model file and on the benchmark's chain.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import mdof
from mdof.fbd import FreeBodyMethod, _linear_coefficient
from mdof.kinematics import _diff, derivative, expand
from mdof.zero import sin_cos
from mdof.numeric import matrix_rank

from conftest import free_body_route, tool

ROOT = Path(__file__).resolve().parents[1]
MODELS = sorted((ROOT / "derivations" / "systems").glob("*.yaml")) + \
    sorted((ROOT / "tests" / "fixtures" / "systems").glob("*.yaml"))


def _bench():
    return tool("bench")


x, y, z = sp.symbols("x y z", real=True)
k, m, L = sp.symbols("k m L", positive=True)
θ, φ = sp.symbols("theta phi", real=True)
F = sp.Function("F")
t = mdof.model.t
EXPRESSIONS = [
    x, k * x ** 2 / 2, k * (x - y) ** 2 / 2, -k * x * y + m * z, (x + 2 * y) ** 3 * (z - 1),
    sp.sin(θ) ** 2 * (x + sp.cos(θ)) ** 2, L * sp.sin(θ) * sp.cos(φ) - L ** 2 * θ ** 2 / 3,
    -(x - y) * (x + y), 2 * (x + y), x * (x ** 2 + 1) ** 2 - x ** 5, (sp.pi * x + 1) ** 2,
    x / L + y ** 2 / (2 * L), sp.sqrt(k / m) * x, sp.exp(x) * y, F(t) * x + sp.Derivative(F(t), t) * y,
    sp.sin(2 * θ) * x, sp.Rational(1, 3) * (x + θ) ** 2 * sp.cos(θ + φ), sp.Float(0.5) * (x + y) ** 2,
    x ** -2 * y, sp.Abs(x) * y, sp.tan(θ) * x,
]


def _old_derivative(e, s):
    """The engine's derivative before the fast rules: the expression's own rule, else diff."""
    if s not in e.free_symbols:
        return sp.S.Zero
    try:
        out = e._eval_derivative(s)
    except (AttributeError, NotImplementedError, TypeError):
        out = None
    return sp.diff(e, s) if out is None else out


@pytest.mark.parametrize("e", EXPRESSIONS, ids=str)
def test_derivative_builds_what_sympy_builds(e):
    for s in (x, y, θ, k, t):
        assert sp.srepr(derivative(e, s)) == sp.srepr(_old_derivative(e, s))
        assert sp.srepr(_diff(e, s)) == sp.srepr(e.diff(s))


@pytest.mark.parametrize("e", EXPRESSIONS, ids=str)
def test_expand_gives_what_sympy_expand_gives(e):
    assert sp.srepr(expand(e)) == sp.srepr(sp.expand(e))
    assert sp.srepr(expand(sp.expand(e))) == sp.srepr(sp.expand(e))


def test_matrix_rank_is_numpys():
    rng = np.random.default_rng(12)
    for _ in range(300):
        n = int(rng.integers(1, 9))
        A = rng.normal(size=(n, n)) * (rng.random((n, n)) < 0.35)
        if rng.random() < 0.3:
            A[:, 0] = 0
        if n > 1 and rng.random() < 0.3:
            A[1] = A[0]
        assert matrix_rank(A) == np.linalg.matrix_rank(A)
    assert matrix_rank(np.diag([1.0, 2.0, 0.0])) == 2
    assert matrix_rank(np.diag([1.0, 1e-30, 3.0])) == np.linalg.matrix_rank(np.diag([1.0, 1e-30, 3.0]))


def _reference_elimination(fbd: FreeBodyMethod):
    """The elimination as it was written first (every row looked at for every reaction): the
    steps the faster one must take too."""
    m = fbd.model
    reactions = [R for j in m.joints for R in j.reactions]
    rows = {i: b.residual for i, b in enumerate(fbd.balances)}
    used, steps, remaining = set(), [], list(reactions)
    holds = {i: row.free_symbols & set(reactions) for i, row in rows.items()}
    while remaining:
        best = None
        for i, row in rows.items():
            if i in used or not holds[i]:
                continue
            for R in sorted(holds[i], key=reactions.index):
                coef = _linear_coefficient(row, R)
                if coef == 0:
                    continue
                key = (len(holds[i]) - 1, int(m.at_rest(coef) == 0), sp.count_ops(coef), i)
                if best is None or key < best[0]:
                    best = (key, R, i, coef)
        _, R, i, coef = best
        value = -(rows[i].xreplace({R: 0})) / coef
        # cos θ/sin θ, not trigsimp's 1/tan θ, as the engine writes it (mdof.zero.sin_cos)
        value = sp.expand(value if coef.is_number else sin_cos(sp.trigsimp(value)))
        used.add(i)
        steps.append((R, i, value))
        for k_ in rows:
            if k_ not in used and R in holds[k_]:
                rows[k_] = sp.expand(rows[k_].xreplace({R: value}))
                holds[k_] = rows[k_].free_symbols & set(reactions)
        remaining.remove(R)
    return steps, {i: rows[i] for i in rows if i not in used}


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.stem)
def test_elimination_takes_the_same_steps(path):
    fbd = free_body_route(path)  # the process's route of the file (tests/conftest.py): read only
    steps, left = _reference_elimination(fbd)
    assert [(s.reaction, s.balance, sp.srepr(s.value)) for s in fbd.steps] == \
        [(R, i, sp.srepr(v)) for R, i, v in steps]
    assert {eq.balance: sp.srepr(eq.lhs) for eq in fbd._elimination[2]} == \
        {i: sp.srepr(v) for i, v in left.items()}


def test_bench_chain_agrees_and_is_a_chain():
    bench = _bench()
    n = 12
    d = mdof.derive(mdof.model_from_dict(bench.chain(n)))
    assert d.agreement.holds and d.agreement.identity
    m_, k_ = (p.symbol for p in d.model.parameters)
    K = sp.zeros(n, n)
    for i in range(n):
        K[i, i] = 2 * k_
        if i:
            K[i, i - 1] = K[i - 1, i] = -k_
    assert d.linear.K == K and d.linear.M == m_ * sp.eye(n)


def test_the_engine_steps_start_no_garbage_collection():
    """Reading a model, each route's derivation (asked for by its mass matrix), the agreement
    and the linearisation each run with the cyclic collector paused (:mod:`mdof.collector`): on
    the bench's 1000-mass chain their full collections were 0.3 s of 2.4 s and freed nothing.
    With a collection due every 50 allocations, a step not paused starts dozens; a paused one
    none within, and at most the one its first allocation after the block starts. The
    collector is on again after each."""
    import gc

    bench = _bench()
    started: list[int] = []

    def count(phase, info):
        if phase == "start":
            started.append(info["generation"])

    state = {}
    steps = [("read", lambda: state.update(model=mdof.model_from_dict(bench.chain(12)))),
             ("routes", lambda: state.update(fbd=mdof.FreeBodyMethod(state["model"]), lag=mdof.LagrangeMethod(state["model"]))),
             ("free-body route", lambda: state["fbd"].mass_matrix),
             ("Lagrange route", lambda: state["lag"].mass_matrix),
             ("agreement", lambda: mdof.agree(state["fbd"], state["lag"])),
             ("linearisation", lambda: mdof.linearize(state["model"], state["lag"]))]
    threshold = gc.get_threshold()
    gc.set_threshold(50)
    gc.callbacks.append(count)
    counts = {}
    try:
        for name, step in steps:
            before = len(started)
            step()
            counts[name] = len(started) - before
            assert gc.isenabled(), name
    finally:
        gc.callbacks.remove(count)
        gc.set_threshold(*threshold)
    # Making the two route objects is no step of the engine: it allocates little, paused or not.
    assert {name: n <= 1 for name, n in counts.items() if name != "routes"} == \
        {name: True for name, _ in steps if name != "routes"}, counts


def test_bench_prints_its_table(capsys, monkeypatch):
    bench = _bench()
    monkeypatch.setattr(sys, "argv", ["bench.py"])
    # the report table builds the site, the carts table derives systems of 4 coordinates: make bench only
    assert bench.main(["3", "5", "--lm-up-to", "3", "--no-report", "--no-carts"]) == 0
    out = capsys.readouterr().out
    assert "LagrangesMethod" in out and "KanesMethod" in out and "growth exponent" in out
    assert "Systems on a cart" not in out
    assert "left out for n = 5" in out
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert [r[0] for r in rows] == ["3", "5"]
    # n = 3: both peers timed, each with its ratio; n = 5: neither.
    assert len(rows[0]) == 11 and rows[1][-4:] == ["—"] * 4


def _bench_figures():
    return tool("bench_figures")


def test_figures_baseline_is_the_commit_before_issue_12():
    """make bench's figures table runs the repository as it was before issue #12, from its own
    history; here only that the checkout holds the sources the table runs (no timing)."""
    bench = _bench_figures()
    with bench.base_checkout() as (tmp, why):
        if tmp is None:
            pytest.skip(why)  # an archive of the project without .git
        for stem in bench.STEMS:
            assert (Path(tmp) / "derivations" / f"{stem}.py").is_file()
        assert (Path(tmp) / "src" / "mdof" / "report" / "literate.py").is_file()


def test_figures_table_without_history_says_its_ratio_is_recorded(tmp_path, capsys):
    """Without git history (a folder that is no repository) the table falls back to the seconds
    recorded at the base commit and says that they were not measured in this run."""
    bench = _bench_figures()
    with bench.base_checkout(root=str(tmp_path)) as (tmp, why):
        assert tmp is None and why
    bench.table([], root=str(tmp_path))
    out = capsys.readouterr().out
    assert "NOT measured in this run" in out and f"recorded at {bench.BASE_COMMIT}" in out


def test_every_preview_edit_finds_its_text():
    """The preview rows edit files of the project: each text an edit replaces is in its file
    once (else `make bench` stops before timing), and the new model file's stem is free."""
    bench = _bench()
    for name, (rel, old, new) in bench.PREVIEW_EDITS.items():
        text = (ROOT / rel).read_text(encoding="utf-8")
        assert text.count(old) == 1 and new not in text, name
    assert set(bench.PREVIEW_ROWS) == {*bench.PREVIEW_EDITS, "new", "new_whole"}
    for repeat in range(3):
        assert not (ROOT / "derivations" / "systems" / f"{bench.new_stem(repeat)}.yaml").exists()


def test_bench_preview_waits_only_for_the_kernels_it_is_owed(tmp_path, monkeypatch):
    """make bench's preview rows, on a stand-in for ``make serve`` that answers as serve does: a
    rebuild that ran a source is followed by "kernels ready", a rebuild of a page of docs/ (no
    source) by nothing. The bench used to wait for that line before every write, and so for
    ever after the docs edit; every row is now measured."""
    bench = _bench()
    import os
    import shutil

    shutil.copytree(ROOT / "derivations" / "systems", tmp_path / "derivations" / "systems")
    (tmp_path / "docs").mkdir()
    shutil.copy(ROOT / "docs" / "index.es.md", tmp_path / "docs" / "index.es.md")

    def snapshot():
        return {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}

    class Serve:  # the lines make serve prints, in the order it prints them
        def __init__(self, tmp):
            self.proc = type("P", (), {"pid": os.getpid()})()
            self.log, self.pending, self.seen = [], ["serve: http://127.0.0.1:1/\n", "serve: 3 kernels ready (started, imports done)\n"], snapshot()

        def wait_for(self, *starts, containing="", timeout=600):
            while True:
                if not self.pending:
                    now = snapshot()
                    changed = [p for p in set(now) | set(self.seen) if now.get(p) != self.seen.get(p)]
                    new = [p.stem for p in changed if p not in self.seen]  # a new model file: its first pages first
                    added.extend(f"{stem}.yaml" for stem in new)
                    self.seen = now
                    if not changed:  # nothing more will come: serve's silence, the real wait's timeout
                        raise SystemExit("bench: make serve stopped or did not answer")
                    ran = any("docs" not in p.relative_to(tmp_path).parts for p in changed)
                    self.pending = (["report: derivations/sistema_1.py: running ...\n"] if ran else []) + \
                        ([f"{bench.FIRST_PAGES} {new[0]} in place 0.05 s after the edit\n"] if new else []) + \
                        ["serve: site rebuilt 0.1 s after the edit; open pages reload\n"] + \
                        (["serve: 3 kernels ready (started, imports done)\n"] if ran else [])
                line = self.pending.pop(0)
                self.log.append(line)
                if line.startswith(starts) and containing in line:
                    return bench.time.perf_counter()

        def stop(self):
            pass

    added = []  # the files each write created
    monkeypatch.setattr(bench, "Preview", Serve)
    monkeypatch.setattr(bench.time, "sleep", lambda seconds: None)
    live = bench.preview(str(tmp_path), [*bench.PREVIEW_EDITS, "new"], repeats=2)
    assert sorted(live) == sorted([*bench.PREVIEW_EDITS, "new", "new_whole"]) == sorted(bench.PREVIEW_ROWS)
    # a new model file: its row stops at its first pages, its whole chapter comes after
    assert live["new"]["wall"] < live["new_whole"]["wall"]
    # each write of the "new" row is a model file never built before (one stem written twice
    # was found in the cache the second time, and the row took that cached write)
    assert added == [f"{bench.new_stem(0)}.yaml", f"{bench.new_stem(1)}.yaml"]
    assert (tmp_path / "docs" / "index.es.md").read_bytes() == (ROOT / "docs" / "index.es.md").read_bytes()
