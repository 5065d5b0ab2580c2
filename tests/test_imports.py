"""What importing a part of mdof imports: a tool that needs only part of the package (the report's
builder finding that nothing changed, the languages) does not wait for SymPy, SciPy, matplotlib,
the site engine or Jupyter (issue #20, part 1). Structural tests (which modules are in
``sys.modules``), each in a fresh interpreter; the times are in ``make bench``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: What a build with nothing changed has no use for.
HEAVY = ("sympy", "scipy", "numpy", "matplotlib", "mkdocs", "properdocs", "material", "jupytext", "nbclient",
         "nbformat", "jupyter_client", "mdof.model", "mdof.reader")


#: Run in a fresh interpreter: each code of argv[1:] in a child forked from it, which prints the
#: modules of HEAVY then in ``sys.modules`` (or its error); a code marked ``PRELOAD`` is run by
#: the interpreter itself, for the children forked after it, and prints them too.
_FORKED = """
import json, os, sys
heavy = %r
for code in sys.argv[1:]:
    if code.startswith("PRELOAD "):
        exec(code[len("PRELOAD "):], {"__name__": "__main__"})
        print(json.dumps(sorted(m for m in heavy if m in sys.modules)), flush=True)
        continue
    pid = os.fork()
    if pid == 0:
        try:
            exec(code, {"__name__": "__main__"})
            print(json.dumps(sorted(m for m in heavy if m in sys.modules)), flush=True)
            status = 0
        except BaseException:
            import traceback
            traceback.print_exc()
            status = 1
        sys.stdout.flush(); sys.stderr.flush()
        os._exit(status)
    _, status = os.waitpid(pid, 0)
    if status:
        sys.exit(f"the probe failed: {code}")
"""


def imported_after(code: str) -> list[str]:
    """The modules of :data:`HEAVY` in ``sys.modules`` after ``code`` ran in a fresh interpreter."""
    return imported_after_each([code])[0]


def imported_after_each(codes: list[str], preload: str = "") -> list[list[str]]:
    """The modules of :data:`HEAVY` in ``sys.modules`` after each of ``codes`` ran in a fresh
    interpreter: one interpreter for them all, each code in a child forked from it (what a child
    finds imported is what a fresh interpreter has; four interpreters, three of them importing
    SymPy, were 3 s of the fast tests). The codes after the first ``None`` run in children of
    the interpreter once it has run ``preload`` (SymPy, say), which imports none of the
    asserted modules (checked here), so a probe that finds one imported found what its code did."""
    first = codes.index(None) if None in codes else len(codes)
    argv = [*codes[:first], *([f"PRELOAD {preload}", *codes[first + 1:]] if first < len(codes) else [])]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run([sys.executable, "-c", _FORKED % (HEAVY,), *argv], capture_output=True,
                            text=True, cwd=ROOT, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    found = [json.loads(line) for line in result.stdout.splitlines()[-len(argv):]]
    if first < len(codes):
        preloaded = found.pop(first)
        assert not set(preloaded) & {"mdof.model", "mdof.reader", "matplotlib"}, preloaded
    assert len(found) == len(codes) - (first < len(codes))
    return found


@pytest.mark.parametrize("module", ["mdof", "mdof.report.build", "mdof.i18n", "mdof.report.engine"])
def test_importing_the_builder_imports_no_engine_sympy_or_jupyter(module):
    assert imported_after(f"import {module}") == []


def test_mdof_imports_its_parts_on_first_use():
    # the names of mdof and its submodules, as before the imports were deferred
    # the first two from a bare interpreter; the others from one with SymPy imported already
    bare, linear, linearize, load = imported_after_each(
        ["import mdof; mdof.derive; mdof.Derivation", "from mdof import LinearSystem", None,
         "import mdof; mdof.linear.linearize", "import mdof; mdof.load_model"], preload="import sympy, scipy.linalg")
    assert bare == [] and "sympy" in linear
    assert "mdof.model" in linearize and "mdof.reader" in load


#: The engine's modules (the package's top level and its joints; mdof.__main__ runs the CLI).
ENGINE_MODULES = sorted({f"mdof.{p.stem}" for p in (ROOT / "src" / "mdof").glob("*.py")} - {"mdof.__init__", "mdof.__main__"}
                        | {f"mdof.joints.{p.stem}" for p in (ROOT / "src" / "mdof" / "joints").glob("*.py")} - {"mdof.joints.__init__"})


def test_every_engine_module_imports_first():
    """Each module of the engine imported before any other of the package, as a tool or a
    notebook may (``from mdof.new import template``): none of them may rely on a module that
    imports it being imported first (mdof.reader and mdof.model import each other; the reader
    failed, half made, when it came first). One interpreter with SymPy imported, a child each."""
    assert "mdof.reader" in ENGINE_MODULES and "mdof.joints.pin" in ENGINE_MODULES
    found = imported_after_each([None, *(f"import {m}" for m in ENGINE_MODULES)], preload="import sympy, scipy.linalg")
    assert len(found) == len(ENGINE_MODULES)


def test_mdof_names_what_it_exports():
    import mdof

    for name in mdof.__all__:
        assert getattr(mdof, name) is not None, name
    assert set(mdof.__all__) <= set(dir(mdof))
    assert mdof.linear.LinearSystem is mdof.LinearSystem
    with pytest.raises(AttributeError, match="no attribute 'no_such_part'"):
        mdof.no_such_part  # noqa: B018


def test_mdof_compare_is_the_function_even_after_its_module_was_imported():
    """Importing the submodule mdof.compare binds it on the package; the exported name must stay
    the function (the suite failed when a test that imported the module ran first)."""
    code = ("import sys, types\nimport mdof.compare\nfrom mdof import compare\nimport mdof\n"
            "assert isinstance(compare, types.FunctionType), compare\nassert mdof.compare is compare\n"
            "from mdof.compare import MethodsDisagree\nprint('ok')")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env,
                            timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr


def _imports_of(path: Path, package: str) -> set[str]:
    """Every module a source file imports, at its top or inside a function, relative imports
    resolved against ``package``."""
    import ast

    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1] if node.level else []
            head = ".".join([*base, node.module] if node.module else base)
            out.add(head)
            out |= {f"{head}.{a.name}" for a in node.names}  # ``from .. import draw``
    return out


def _is_drawing(module: str) -> bool:
    return any(module == m or module.startswith(m + ".") for m in ("matplotlib", "mdof.draw"))


def test_the_joints_hold_no_drawing_code_and_never_import_draw():
    """Layering: ``draw`` imports the engine, never the reverse. The drawing of every joint kind
    is in mdof/draw/sketches.py (issue #18); a joint module that imports matplotlib or mdof.draw
    again, even inside a method, fails here, as does a class with a drawing hook."""
    modules = sorted((ROOT / "src" / "mdof" / "joints").glob("*.py"))
    assert len(modules) >= 7
    found = {p.name: sorted(m for m in _imports_of(p, "mdof.joints") if _is_drawing(m)) for p in modules}
    assert {name: ms for name, ms in found.items() if ms} == {}
    # the check itself sees an import hidden in a method, relative or absolute
    hidden = _imports_of_text("def f():\n    from ..draw.canvas import dot\n    import matplotlib.pyplot\n"
                              "from .. import draw\n", "mdof.joints")
    assert {"mdof.draw.canvas", "matplotlib.pyplot", "mdof.draw"} <= {m for m in hidden if _is_drawing(m)}
    assert not _is_drawing("mdof.drawing_words")
    from mdof import joints

    hooks = {cls.__name__: [a for a in dir(cls) if a.startswith("sketch")] for cls in set(joints.REGISTRY.values())}
    assert {name: attrs for name, attrs in hooks.items() if attrs} == {}


def _imports_of_text(text: str, package: str) -> set[str]:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "probe.py"
        path.write_text(text, encoding="utf-8")
        return _imports_of(path, package)


def test_reading_and_deriving_every_joint_kind_imports_no_matplotlib():
    code = ("import mdof\nfrom mdof.model import load_model\nfrom mdof.fbd import FreeBodyMethod\n"
            "for name in ('rolling_disk', 'double_pendulum', 'pulley_cable', 'block_pendulum', 'gear_pair'):\n"
            "    m = load_model(f'tests/fixtures/systems/{name}.yaml')\n"
            "    FreeBodyMethod(m).equations\n"
            "import sys\nprint(sorted(k for k in sys.modules if k == 'matplotlib' or k.startswith('mdof.draw')))")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=env,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == "[]"


def test_a_source_spelling_the_models_symbols_imports_no_site_engine():
    # What the narration asks of plain text in a source's kernel (TeX as Unicode,
    # mdof.report.tex_plain) is not the search hook's module, which imports MkDocs.
    found = imported_after("from mdof.model import load_model\nfrom mdof.report import narration\n"
                           "m = load_model('derivations/systems/sistema_1.yaml')\n"
                           "assert narration.symbol_spellings(m, 'es')\n")
    assert not {"mkdocs", "properdocs", "material"} & set(found), found
