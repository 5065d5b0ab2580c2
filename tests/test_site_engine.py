"""The site engine, one switch (issue #20, part 4): MkDocs (the default) or ProperDocs, its
maintained drop-in fork, build the same site from the same ``mkdocs.yml``
(src/mdof/report/engine.py)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from test_site import BUILDER, run_builder, tree

ROOT = Path(__file__).resolve().parents[1]
#: The one line in which the engines' pages may differ: the generator each names.
GENERATOR = re.compile(rb'<meta name="generator" content="[^"]*">')


def test_the_switch_names_the_engine(monkeypatch):
    from mdof.report import build, engine

    monkeypatch.delenv(engine.ENV, raising=False)
    assert build.parse_args([]).engine == engine.DEFAULT == "mkdocs"
    assert build.parse_args(["--engine", "properdocs"]).engine == "properdocs"
    monkeypatch.setenv(engine.ENV, "properdocs")
    assert build.parse_args([]).engine == "properdocs"  # make report SITE_ENGINE=properdocs
    assert build.parse_args(["--engine", "mkdocs"]).engine == "mkdocs"
    assert set(engine.ENGINES) == {"mkdocs", "properdocs"}
    assert all(e.installed() for e in engine.ENGINES.values())  # both pinned in requirements.txt


def test_an_unknown_engine_is_refused_with_exit_2_naming_the_engines(tmp_path):
    import os

    for command, env in [([sys.executable, str(BUILDER), "--engine", "hugo"], {}),
                         ([sys.executable, str(BUILDER)], {"SITE_ENGINE": "hugo"})]:
        result = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, timeout=120,
                                env={**os.environ, **env})
        assert result.returncode == 2
        assert "hugo" in result.stderr and "mkdocs" in result.stderr and "properdocs" in result.stderr
        assert "Traceback" not in result.stderr
    assert not (tmp_path / "site").exists()


def test_the_builder_names_the_switch_not_mkdocs():
    """The builder reaches the engine only through mdof.report.engine (its configuration, its
    build, its log, what the hooks import)."""
    report = ROOT / "src" / "mdof" / "report"
    for name in ("build.py", "site.py", "hooks.py", "search_split.py", "serve.py", "cache.py"):
        code = (report / name).read_text(encoding="utf-8")
        assert not re.search(r"^\s*(from|import) mkdocs\b", code, re.M), name
        assert not re.search(r"^\s*(from|import) properdocs\b", code, re.M), name


def test_both_engines_build_the_same_pages(real_build, tmp_path):
    """The real site, built by MkDocs (the shared build) and by ProperDocs from the same cache:
    every page's HTML the same but for the generator's name, every other file the same bytes."""
    shutil.copytree(real_build / "build" / "cache", tmp_path / "build" / "cache")
    result = run_builder(tmp_path, ROOT / "derivations", "--config", str(ROOT / "mkdocs.yml"), "--engine", "properdocs",
                         docs=ROOT / "docs")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "running" not in result.stdout  # the sources came from the cache: only the engine ran
    assert "properdocs build --strict" in result.stdout
    mkdocs, properdocs = tree(real_build / "site"), tree(tmp_path / "site")
    assert sorted(mkdocs) == sorted(properdocs)
    pages = [name for name in mkdocs if name.endswith(".html")]
    assert len(pages) >= 30
    for name in pages:
        generators = GENERATOR.findall(mkdocs[name]), GENERATOR.findall(properdocs[name])
        assert generators[0] and b"mkdocs-1." in generators[0][0] and b"ProperDocs" in generators[1][0], name
        assert GENERATOR.sub(b"", mkdocs[name]) == GENERATOR.sub(b"", properdocs[name]), name
    others = [name for name in mkdocs if not name.endswith(".html")]
    assert [name for name in others if mkdocs[name] != properdocs[name]] == []
    assert tree(real_build / "figures") == tree(tmp_path / "figures")


@pytest.mark.parametrize("name", ["mkdocs", "properdocs"])
def test_one_engine_per_process(name):
    """ProperDocs takes the names of MkDocs' modules (``properdocs.replacement``): a process runs
    one engine, and says so when asked for the other."""
    other = "properdocs" if name == "mkdocs" else "mkdocs"
    code = (f"from mdof.report import engine\nengine.named({name!r}).activate()\n"
            f"import mdof.report.hooks\n"
            f"try:\n    engine.named({other!r}).activate()\nexcept engine.BuildError as exc:\n    print(exc)\n"
            f"print(engine.current().name, engine.current().version)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    refused, current = result.stdout.splitlines()
    assert f"the site engine {name} already runs in this process; {other} cannot run beside it" == refused
    assert current.split()[0] == name and re.fullmatch(r"1\.6\.\d+", current.split()[1])
