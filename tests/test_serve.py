"""The live preview's warm kernels (mdof.report.execute.KernelPool) and build server
(mdof.report.serve): each source runs in a kernel of its own, the ready kernels are dropped when
the engine changes, a failing source says what a cold build says, and a rebuild in the preview
gives the bytes of a cold build. No timing here: speed is measured by ``make bench`` only.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from types import SimpleNamespace

import pytest

from test_site import FIXTURES, ROOT, run_builder, tree

from mdof.report import build, cache, execute, serve
from mdof.report.messages import BuildError

HEADER = "# ---\n# jupyter:\n#   jupytext:\n#     text_representation:\n#       extension: .py\n#       format_name: percent\n# ---\n\n"


def source(folder: Path, stem: str, code: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{stem}.py"
    path.write_text(HEADER + f'# %% [markdown] page="{stem}"\n# # {stem}\n\n# %%\n{code}\n', encoding="utf-8")
    return path


def run(sources: Path, cache_dir: Path, pool=None, force: bool = False) -> dict[Path, Path]:
    args = SimpleNamespace(force=force, timeout=120, traceback=False, jobs=2, root=ROOT, pool=pool)
    return build.run_sources(sources, cache_dir, args)


def page(entry: Path) -> str:
    (texts,) = cache.read_pages(entry).values()
    return texts["es"]


@pytest.fixture
def pool():
    p = execute.KernelPool(warm=2)
    yield p
    p.close()


def test_a_warm_kernel_runs_one_source_and_shares_nothing_with_the_next(tmp_path, pool):
    first = tmp_path / "first"
    source(first, "a", "import sys\nfrom mdof.report.literate import md\n"
                       "md('warm' if 'sympy' in sys.modules else 'cold')\nleak = 42")
    run(first, tmp_path / "cache", pool)
    pool.refill()
    second = tmp_path / "second"
    source(second, "b", "import sys\nfrom mdof.report.literate import md\n"
                        "md('warm' if 'sympy' in sys.modules else 'cold')\n"
                        "md('leaked' if 'leak' in globals() or 'sympy' in globals() else 'clean')")
    entries = run(second, tmp_path / "cache", pool)
    text = page(entries[second / "b.py"])
    assert "warm" in text  # the imports were done before the source arrived
    assert "clean" in text  # and neither the other source's variables nor the warm-up's names


FIGURE = """from matplotlib.figure import Figure
from mdof.report.literate import figure
def draw(lang):
    fig = Figure(figsize=(2, 1.5))
    fig.add_subplot().set_xlabel(r"$\\ddot{x}_{1}$ (m/s²)")
    return fig
figure("f", draw, caption="$x$")
"""


def test_the_next_warm_kernel_has_parsed_the_labels_the_last_build_drew(tmp_path, pool):
    from mdof.draw import svg

    sources = tmp_path / "sources"
    source(sources, "a", FIGURE)
    run(sources, tmp_path / "cache", pool)
    record = tmp_path / "cache" / cache.SVG_STORE / "mathtext" / "a.json"
    assert pool.prime == [str(record)]
    assert any(call[1] == r"$\ddot{x}_{1}$ (m/s²)" for call in json.loads(record.read_text(encoding="utf-8")))
    pool.refill()
    source(sources, "b", "from mdof.draw import svg\nfrom mdof.report.literate import md\n"
                         "md(f'parsed ahead: {svg._shared.cache_info().currsize}, asked: {len(svg._parsed)}')")
    entries = run(sources, tmp_path / "cache", pool)
    count = len(json.loads(record.read_text(encoding="utf-8")))
    assert f"parsed ahead: {count}, asked: 0" in page(entries[sources / "b.py"])
    # a record that is not one is skipped, and a replay asks for nothing itself
    (tmp_path / "bad.json").write_text('{"not": "a record"}', encoding="utf-8")
    assert svg.replay_mathtext(tmp_path / "bad.json", tmp_path / "missing.json", record) == count
    assert svg._parsed == {}


def test_the_downloaded_notebook_is_the_same_from_a_warm_kernel(tmp_path, pool):
    sources = tmp_path / "src"
    source(sources, "n", "x = 1 + 1\nx")
    cold = run(sources, tmp_path / "cold")
    pool.prepare(str(sources), cache.dependencies_digest(sources, ROOT))
    pool.refill()
    warm = run(sources, tmp_path / "warm", pool)
    path = sources / "n.py"
    assert cache.notebook(warm[path]).read_bytes() == cache.notebook(cold[path]).read_bytes()
    nb = json.loads(cache.notebook(warm[path]).read_text())
    assert [c.get("execution_count") for c in nb["cells"] if c["cell_type"] == "code"] == [1]


def test_ready_kernels_of_an_other_engine_are_stopped(tmp_path, pool):
    sources = tmp_path / "src"
    source(sources, "s", "pass")
    pool.prepare(str(sources), "engine-before")
    pool.refill()
    kernels = [pool._call(_result(t)) for t in list(pool.ready)]
    assert kernels and all(k.key == (str(sources), "engine-before") for k in kernels)
    pool.prepare(str(sources), "engine-after")  # what run_sources does after an edit of src/mdof
    assert pool.ready == []
    assert all(not pool._call(k.km.is_alive()) for k in kernels)


async def _result(task):
    return await task


@pytest.mark.parametrize("stem", ["bad", "noisy", "warns"])
def test_a_failing_source_says_the_same_in_a_warm_kernel(tmp_path, pool, stem):
    sources = tmp_path / "failing"
    sources.mkdir()
    shutil.copy(FIXTURES / "failing" / f"{stem}.py", sources)
    messages = []
    for cache_dir, p in [(tmp_path / "cold", None), (tmp_path / "warm", pool)]:
        if p is not None:
            p.prepare(str(sources), cache.dependencies_digest(sources, ROOT))
            p.refill()
        with pytest.raises(BuildError) as exc:
            run(sources, cache_dir, p)
        messages.append(str(exc.value))
    assert messages[0] == messages[1]
    assert f"failing/{stem}.py: cell 2" in messages[0] and "Traceback" not in messages[0]


def test_stored_derivations_print_the_same_as_fresh_ones(tmp_path, monkeypatch):
    import sympy as sp

    import mdof

    model = ROOT / "derivations" / "systems" / "sistema_2.yaml"
    monkeypatch.setenv(cache.ENV_DERIVED, str(tmp_path / "store"))
    monkeypatch.setenv(cache.ENV_DERIVED_KEY, "digest")
    stored = cache.derived(model)  # derives and stores
    (file,) = (tmp_path / "store").glob("sistema_2-*.pickle")
    loaded = cache.derived(model)  # loads
    assert loaded is not stored
    fresh = mdof.derive(model)
    for d in (stored, loaded):
        names = d.model.symbol_names
        assert sp.latex(d.linear.M, symbol_names=names) == sp.latex(fresh.linear.M, symbol_names=names)
        assert sp.latex(d.linear.K, symbol_names=names) == sp.latex(fresh.linear.K, symbol_names=names)
        assert d.agreement.checks == fresh.agreement.checks and d.agreement.identity == fresh.agreement.identity
        assert list(map(str, d.fbd.reactions)) == list(map(str, fresh.fbd.reactions))
    monkeypatch.setenv(cache.ENV_DERIVED_KEY, "an edited engine")
    cache.derived(model)
    assert not file.exists()  # replaced, not kept beside the new one


def test_the_preview_rebuilds_the_bytes_of_a_cold_build_and_restarts_for_a_new_engine(tmp_path, monkeypatch, capfd):
    sources = tmp_path / "sources"
    shutil.copytree(FIXTURES / "sources", sources)
    extra = ["--sources", str(sources), "--docs", str(FIXTURES / "docs"), "--config", str(FIXTURES / "mkdocs.yml"),
             "--site", str(tmp_path / "preview" / "site"), "--build", str(tmp_path / "preview" / "build"),
             "--figures", str(tmp_path / "preview" / "figures")]
    digests = iter(["an engine from before the edit"])
    real = serve.engine_digest
    monkeypatch.setattr(serve, "engine_digest", lambda: next(digests, None) or real())
    builder = serve.Builder(ROOT, extra, warm=1)
    try:
        assert "error" not in builder.info
        # the build server was started for another engine: it asks to be replaced, and the
        # fresh one builds
        assert builder.build()
        assert "the engine changed" in capfd.readouterr().out
        demo = sources / "demo.py"
        demo.write_text(demo.read_text(encoding="utf-8").replace("La ecuación", "La ecuación editada"), encoding="utf-8")
        assert builder.build()  # in a warm kernel of the same build server
        assert "the engine changed" not in capfd.readouterr().out
    finally:
        builder.stop()
    assert not builder.process.is_alive()
    cold = run_builder(tmp_path / "cold", sources)
    assert cold.returncode == 0, cold.stderr
    preview = tree(tmp_path / "preview" / "site")
    assert "editada" in preview["fbd/sistema_1.html"].decode()
    assert preview == tree(tmp_path / "cold" / "site")
