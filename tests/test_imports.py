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
#: modules of HEAVY then in ``sys.modules`` (or its error).
_FORKED = """
import json, os, sys
heavy = %r
for code in sys.argv[1:]:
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


def imported_after_each(codes: list[str]) -> list[list[str]]:
    """The modules of :data:`HEAVY` in ``sys.modules`` after each of ``codes`` ran in a fresh
    interpreter: one interpreter for them all, each code in a child forked from it (what a child
    finds imported is what a fresh interpreter has). A probe that needs SymPy runs in the
    module's interpreter that imported it already (:class:`SympyLoaded`)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    result = subprocess.run([sys.executable, "-c", _FORKED % (HEAVY,), *codes], capture_output=True,
                            text=True, cwd=ROOT, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    found = [json.loads(line) for line in result.stdout.splitlines()[-len(codes):]]
    assert len(found) == len(codes)
    return found


#: One interpreter for the module's probes that need SymPy: it imports SymPy and SciPy's linalg
#: (none of the asserted modules, checked by the fixture), then runs each code it reads (a JSON
#: line) in a child forked from it, which prints what the code printed, then the modules of
#: HEAVY in ``sys.modules`` (or its traceback), then a line that ends the answer.
_SERVER = """
import json, os, sys, traceback
heavy = %r
import sympy, scipy.linalg
print(json.dumps(sorted(m for m in sys.modules if m in heavy or m.split(".")[0] == "mdof")), flush=True)
for line in sys.stdin:
    pid = os.fork()
    if pid == 0:
        status = 0
        try:
            exec(json.loads(line), {"__name__": "__main__"})
            print(json.dumps(sorted(m for m in heavy if m in sys.modules)))
        except BaseException:
            print(json.dumps(traceback.format_exc()))
            status = 1
        sys.stdout.flush(); sys.stderr.flush()
        os._exit(status)
    _, status = os.waitpid(pid, 0)
    print(chr(0) + str(status), flush=True)
"""


class SympyLoaded:
    """The interpreter of :data:`_SERVER`: ``run(code)`` is what a fresh interpreter that had
    imported SymPy and SciPy prints running ``code``, and the modules of HEAVY it then has (five
    of the module's tests started an interpreter each that imported SymPy: 2.8 CPU-s)."""

    def __init__(self):
        env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
        self.process = subprocess.Popen([sys.executable, "-c", _SERVER % (HEAVY,)], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True, cwd=ROOT, env=env)
        self.preloaded = json.loads(self.process.stdout.readline())

    def run(self, code: str) -> tuple[list[str], list[str]]:
        """The lines ``code`` printed, and the modules of HEAVY imported after it."""
        import threading

        self.process.stdin.write(json.dumps(code) + "\n")
        self.process.stdin.flush()
        lines = []
        stuck = threading.Timer(300, self.process.kill)   # the timeout a subprocess.run had
        stuck.start()
        try:
            for line in self.process.stdout:
                if line.startswith("\x00"):
                    break
                lines.append(line.rstrip("\n"))
            else:
                raise AssertionError(f"the probe's interpreter ended: {code}")
        finally:
            stuck.cancel()
        *printed, found = lines
        assert line == "\x000\n", json.loads(found)   # the child's traceback
        return printed, json.loads(found)

    def close(self):
        self.process.stdin.close()
        self.process.wait(timeout=60)
        self.process.stdout.close()


@pytest.fixture(scope="module")
def sympy_loaded():
    probes = SympyLoaded()
    # it imported none of the modules the probes look for, nor any of mdof's
    assert probes.preloaded == ["numpy", "scipy", "sympy"], probes.preloaded
    yield probes
    probes.close()


@pytest.mark.parametrize("module", ["mdof", "mdof.report.build", "mdof.i18n", "mdof.report.engine"])
def test_importing_the_builder_imports_no_engine_sympy_or_jupyter(module):
    assert imported_after(f"import {module}") == []


def test_mdof_imports_its_parts_on_first_use(sympy_loaded):
    # the names of mdof and its submodules, as before the imports were deferred
    # the first two from a bare interpreter; the others from one with SymPy imported already
    bare, linear = imported_after_each(["import mdof; mdof.derive; mdof.Derivation", "from mdof import LinearSystem"])
    (_, linearize), (_, load) = (sympy_loaded.run(code) for code in ("import mdof; mdof.linear.linearize",
                                                                      "import mdof; mdof.load_model"))
    assert bare == [] and "sympy" in linear
    assert "mdof.model" in linearize and "mdof.reader" in load


#: The engine's modules (the package's top level and its joints; mdof.__main__ runs the CLI).
ENGINE_MODULES = sorted({f"mdof.{p.stem}" for p in (ROOT / "src" / "mdof").glob("*.py")} - {"mdof.__init__", "mdof.__main__"}
                        | {f"mdof.joints.{p.stem}" for p in (ROOT / "src" / "mdof" / "joints").glob("*.py")} - {"mdof.joints.__init__"})


def test_every_engine_module_imports_first(sympy_loaded):
    """Each module of the engine imported before any other of the package, as a tool or a
    notebook may (``from mdof.new import template``): none of them may rely on a module that
    imports it being imported first (mdof.reader and mdof.model import each other; the reader
    failed, half made, when it came first). One interpreter with SymPy imported, a child each."""
    assert "mdof.reader" in ENGINE_MODULES and "mdof.joints.pin" in ENGINE_MODULES
    for m in ENGINE_MODULES:
        printed, _ = sympy_loaded.run(f"import {m}")   # a child that fails says so: its traceback
        assert printed == [], m


def test_mdof_names_what_it_exports():
    import mdof

    for name in mdof.__all__:
        assert getattr(mdof, name) is not None, name
    assert set(mdof.__all__) <= set(dir(mdof))
    assert mdof.linear.LinearSystem is mdof.LinearSystem
    with pytest.raises(AttributeError, match="no attribute 'no_such_part'"):
        mdof.no_such_part  # noqa: B018


def test_mdof_compare_is_the_function_even_after_its_module_was_imported(sympy_loaded):
    """Importing the submodule mdof.compare binds it on the package; the exported name must stay
    the function (the suite failed when a test that imported the module ran first)."""
    code = ("import sys, types\nimport mdof.compare\nfrom mdof import compare\nimport mdof\n"
            "assert isinstance(compare, types.FunctionType), compare\nassert mdof.compare is compare\n"
            "from mdof.compare import MethodsDisagree\nprint('ok')")
    assert sympy_loaded.run(code)[0] == ["ok"]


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


def test_reading_and_deriving_every_joint_kind_imports_no_matplotlib(sympy_loaded):
    code = ("import mdof\nfrom mdof.model import load_model\nfrom mdof.fbd import FreeBodyMethod\n"
            "for name in ('rolling_disk', 'double_pendulum', 'pulley_cable', 'block_pendulum', 'gear_pair'):\n"
            "    m = load_model(f'tests/fixtures/systems/{name}.yaml')\n"
            "    FreeBodyMethod(m).equations\n"
            "import sys\nprint(sorted(k for k in sys.modules if k == 'matplotlib' or k.startswith('mdof.draw')))")
    assert sympy_loaded.run(code)[0][-1:] == ["[]"]


def test_a_source_spelling_the_models_symbols_imports_no_site_engine(sympy_loaded):
    # What the narration asks of plain text in a source's kernel (TeX as Unicode,
    # mdof.report.tex_plain) is not the search hook's module, which imports MkDocs.
    _, found = sympy_loaded.run("from mdof.model import load_model\nfrom mdof.report import narration\n"
                                "m = load_model('derivations/systems/sistema_1.yaml')\n"
                                "assert narration.symbol_spellings(m, 'es')\n")
    assert not {"mkdocs", "properdocs", "material"} & set(found), found
