import contextlib
import fcntl
import functools
import inspect
import os
import re
from pathlib import Path

import pytest

import worker_exit

worker_exit.install()  # a pytest-xdist worker leaves at once (tests/worker_exit.py)

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "derivations" / "systems"

# Every build the tests start checks each figure it would copy by the key of its inputs: the
# figure is drawn anyway and the build fails if the bytes differ (mdof.report.figure_inputs),
# so a key that misses something a draw reads fails the suite where a build would have shipped
# a stale figure. A test about the copies themselves asks for "on" (run_builder's env).
os.environ.setdefault("MDOF_FIGURE_INPUTS", "check")


def discover_systems(folder: Path = SYSTEMS, reserved: dict[str, str] | None = None) -> list[str]:
    """The stems of every model file (``*.yaml``) in ``folder``, sorted: what "every shipped
    system" means for the tests, so that a new file in derivations/systems/ is tested without
    editing a list. It is the report's discovery (a ``.yml`` file or a stem that cannot name a
    page is a :class:`~mdof.report.messages.BuildError`, not skipped). ``reserved``: the names
    of :func:`mdof.report.systems.reserved_names` for the folder's sources, if already read."""
    from mdof.report.systems import find_models, reserved_names

    if reserved is None:
        reserved = reserved_names(Path(folder).parent, ROOT / "docs")
    return [p.stem for p in find_models(folder, reserved)]


def _shipped() -> tuple[list[str], dict[str, str]]:
    from mdof.report.messages import BuildError
    from mdof.report.systems import reserved_names

    try:
        reserved = reserved_names(SYSTEMS.parent, ROOT / "docs")
        return discover_systems(reserved=reserved), reserved
    except BuildError as exc:  # one line at collection, as make report says it
        raise pytest.UsageError(f"derivations/systems: {exc}") from None


#: The shipped systems, as found on disk when the tests are collected, and the names the report
#: keeps for itself (every literate source of derivations/ read: once per process, for both).
SYSTEM_STEMS, SHIPPED_RESERVED = _shipped()


@pytest.fixture(params=SYSTEM_STEMS)
def system(request) -> str:
    """The stem of one shipped model file; a test that takes it runs once per file on disk."""
    return request.param


@pytest.fixture(scope="session")
def derivations(tmp_path_factory):
    """Every shipped model, derived once per test run: under pytest-xdist the first worker that
    needs them derives them (under a lock) and pickles them into the run's folder, and the other
    workers load that file (a Derivation pickles whole; example_7_3 alone takes seconds to
    derive). The tests only read them, and they are the ones :func:`derived` gives."""
    import pickle

    shared = run_folder(tmp_path_factory)
    store = shared / "derivations.pickle"
    paths = {stem: SYSTEMS / f"{stem}.yaml" for stem in SYSTEM_STEMS}
    with _locked(shared / "derivations.lock"):
        if store.is_file():   # another worker's: they are this process's derived() from now on
            for stem, d in pickle.loads(store.read_bytes()).items():
                _DERIVED.setdefault(_key(paths[stem]), d)
            return {stem: derived(path) for stem, path in paths.items()}
        out = {stem: derived(path) for stem, path in paths.items()}   # the ones derived() made already kept
        store.write_bytes(pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL))
        return out


@contextlib.contextmanager
def _locked(path: Path):
    """Hold an exclusive lock on ``path`` (created) while the block runs: the pytest-xdist workers
    of one run (``make test``) take turns."""
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def tool(name: str):
    """The script ``tools/<name>.py`` (``make_pdf``, ``bench``, ``bench_figures``) loaded as a
    module of its own, afresh at each call: the tools are scripts, not modules of the package."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(f"mdof_tool_{name}", ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_folder(tmp_path_factory) -> Path:
    """The temporary folder of the whole run: under pytest-xdist each worker has a folder of its
    own (``popen-gw0``, …) in it, so what is built there is seen by every worker."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@pytest.fixture(scope="session")
def real_build(tmp_path_factory):
    """The real report (every source of derivations/, the real docs and mkdocs.yml), built once
    per test run into a temporary folder; returns that folder (site/, figures/, build/). A
    session fixture runs once per pytest-xdist worker: the first worker that needs the site
    builds it, under a lock, and every other one waits for it and reads the same folder (a failed
    build fails them with its output, without building again). Tests only read it: a test
    that edits a site copies it (``shutil.copytree``)."""
    from test_site import run_builder
    shared = run_folder(tmp_path_factory)
    tmp, failed = shared / "real", shared / "real.failed"
    with _locked(shared / "real.lock"):
        if failed.exists():
            pytest.fail(failed.read_text(encoding="utf-8"), pytrace=False)
        if not (shared / "real.done").exists():
            tmp.mkdir(exist_ok=True)
            result = run_builder(tmp, ROOT / "derivations", "--config", str(ROOT / "mkdocs.yml"), docs=ROOT / "docs")
            if result.returncode != 0:
                failed.write_text(f"the real build failed:\n{result.stdout}{result.stderr}", encoding="utf-8")
            assert result.returncode == 0, result.stdout + result.stderr
            (shared / "real.done").touch()
    return tmp


# --------------------------------------------------------------------------- the run as a timeline


def pytest_addoption(parser):
    parser.addoption("--timeline", metavar="FILE", default=None,
                     help="write one JSON line per test phase (worker, test, phase, start, end: wall "
                          "clock seconds; cpu: CPU seconds of the worker and of the subprocesses it "
                          "waited for) to FILE, each pytest-xdist worker to FILE.<worker>: which "
                          "tests wait for the shared build, whether a worker idles at the end")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """With ``--timeline``: the phases of each test, timed (what ``--durations`` sums, placed)."""
    path = item.config.getoption("--timeline")
    if not path:
        yield
        return
    import json

    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    phases = item.stash.setdefault(_PHASES, [])
    yield
    cpu = item.stash.get(_CPU, {})
    with open(f"{path}.{worker}", "a", encoding="utf-8") as out:
        for phase, start, end in phases:
            out.write(json.dumps({"worker": worker, "test": item.nodeid, "phase": phase,
                                  "start": round(start, 3), "end": round(end, 3),
                                  "cpu": round(cpu.get(phase, 0.0), 3)}) + "\n")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    if item.config.getoption("--timeline"):
        item.stash.setdefault(_PHASES, []).append((call.when, call.start, call.stop))
    yield


def _cpu() -> float:
    """CPU seconds of this process and of the subprocesses it has waited for (a builder, its
    kernels; not Chromium, whose processes Playwright's driver owns): beside a phase's wall
    clock, what it computed rather than waited for."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _timed_cpu(when: str):
    @pytest.hookimpl(hookwrapper=True)
    def phase(item):
        if not item.config.getoption("--timeline"):
            yield
            return
        start = _cpu()
        yield
        item.stash.setdefault(_CPU, {})[when] = _cpu() - start
    return phase


pytest_runtest_setup, pytest_runtest_call, pytest_runtest_teardown = map(_timed_cpu, ("setup", "call", "teardown"))

_PHASES = pytest.StashKey[list]()
_CPU = pytest.StashKey[dict]()


@pytest.fixture(scope="session")
def browser(tmp_path_factory):
    """Debian's Chromium (tests/test_browser.py), launched once per pytest-xdist worker for every
    browser test of the run, not once per module: a session fixture of a test module would be
    one per module that imports it. Skips without Chromium (fails in CI)."""
    from test_browser import launched, need_chromium

    need_chromium()
    yield from launched(run_folder(tmp_path_factory))


@pytest.fixture(scope="session")
def server(real_build):
    """The real site served on 127.0.0.1, once per worker: ``(base, site)``."""
    from test_browser import served

    yield from served(real_build)

# --------------------------------------------------------------------------- made once, read by many


@pytest.fixture(autouse=True)
def _parsed_mathtext_shared():
    """Every test's figures share one cache of parsed mathtext, as the figures of a build do
    (:func:`mdof.draw.svg.share_mathtext`, which the build's first figure installs): a label that
    many tests draw (every shipped system's, in both languages) is parsed once per process, not
    again by each new figure's renderer, and parsing was most of what drawing a figure cost the
    tests. The bytes are the same with it and without it (``tests/test_patches.py``, whose tests
    remove it to see matplotlib's own; the next test has it again)."""
    from mdof.draw.svg import share_mathtext

    share_mathtext()


def _key(path) -> str:
    return str(Path(path).resolve())


@functools.cache
def _route(key: str):
    if key in _DERIVED:   # the process's derivation of the file has its route, eliminated already
        return _DERIVED[key].fbd
    from mdof.fbd import FreeBodyMethod
    from mdof.model import load_model

    return FreeBodyMethod(load_model(key))


def free_body_route(path):
    """The free-body route of the model file ``path`` (its model is ``.model``), made once per
    process for every test that only reads it or draws from it: the route of :func:`derived`'s
    derivation of the file when the process has one (the same model, the same route)."""
    return _route(_key(path))


#: The derivations of :func:`derived`, by resolved path (the shipped ones also the run's
#: ``derivations``, whichever came first in the process).
_DERIVED: dict = {}


def derived(path):
    """``mdof.derive(path)``, derived once per test run for every test that only reads the
    derivation (its equations, agreement, linear system; the pages narrated from it): once per
    process, and under pytest-xdist the first worker that needs it pickles it for the others
    (:func:`_shared`). A test that changes a derivation, or one of its routes, derives its own."""
    key = _key(path)
    if key not in _DERIVED:
        _DERIVED[key] = _shared(key)
    return _DERIVED[key]


#: The run's folder of derivations shared by the pytest-xdist workers (set by :func:`_run_store`).
_STORE: list[Path] = []


@pytest.fixture(scope="session", autouse=True)
def _run_store(tmp_path_factory):
    """Under pytest-xdist, where :func:`derived` shares its derivations: the run's folder."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        folder = run_folder(tmp_path_factory) / "derived"
        folder.mkdir(exist_ok=True)
        _STORE[:] = [folder]
    yield
    _STORE.clear()


def _shared(key: str):
    """``mdof.derive(key)``, or the one another worker of the run derived and pickled (a model
    file of the tests, as the run's ``derivations`` are: the two workers derived the fixtures
    they both read twice, double_pendulum_relative alone 2 s). Each file under a lock of its own:
    a worker that needs one being derived waits for it instead of deriving it too."""
    import hashlib
    import pickle

    import mdof

    if not _STORE:
        return mdof.derive(key)
    stem = _STORE[0] / hashlib.sha1(key.encode()).hexdigest()[:16]
    store = stem.with_suffix(".pickle")
    with _locked(stem.with_suffix(".lock")):
        if store.is_file():
            return pickle.loads(store.read_bytes())
        d = mdof.derive(key)
        try:
            data = pickle.dumps(d, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception:  # noqa: BLE001 - a derivation that does not pickle stays this worker's
            return d
        part = stem.with_suffix(".part")
        part.write_bytes(data)
        part.replace(store)
        return d


@pytest.fixture
def cli_derives_shared(monkeypatch):
    """The command line's ``derive`` made :func:`derived` for one test: a test of what ``mdof
    derive`` prints and exits with for a shipped or fixture model reads the process's
    derivation of that file, not a second one (its arguments, JSON, words and exit status run
    as ever). A test of a file it writes, or of a broken route, derives through the CLI."""
    from mdof import cli

    monkeypatch.setattr(cli, "derive", derived)


def drawn(fbd, what: str, lang: str = "es", bodies: tuple[str, ...] | None = None):
    """The figure ``what`` (``"schematic"`` or ``"free bodies"``, of ``bodies`` or all) of the
    route ``fbd`` in ``lang``, drawn once per process for the tests that only read it (its
    artists, their gids and texts, their extents): the tests of one figure's forces, words,
    overlaps and labels look at one drawing. A test that changes a figure, or compares two
    drawings of one, draws its own. One drawing however it is asked for: ``drawn(fbd, what)``
    and ``drawn(fbd, what, "es")`` were two keys of the cache, and two drawings; ``bodies`` are
    the names plot_free_bodies keeps (in model order), and all of them is the figure of all."""
    if bodies is not None:
        names = tuple(b.name for b in fbd.model.bodies)
        bodies = tuple(n for n in names if n in bodies)
        bodies = None if bodies == names else bodies
    return _drawn(fbd, what, lang, bodies)


@functools.cache
def _drawn(fbd, what: str, lang: str, bodies: tuple[str, ...] | None):
    from mdof import draw

    if what == "schematic":
        return draw.plot_schematic(fbd.model, lang=lang).figure
    if what == "free bodies":
        return draw.plot_free_bodies(fbd, lang=lang, bodies=list(bodies) if bodies is not None else None)
    raise ValueError(f"no figure {what!r}")


def broken_diagram(model, mistake):
    """The free-body route of ``model`` with one deliberate mistake in its diagrams, as a student
    could make it: ``mistake(forces)`` edits the copy of ``{body: [Force, …]}`` it is given (or
    returns a replacement)."""
    from mdof.fbd import FreeBodyMethod

    class BrokenDiagram(FreeBodyMethod):
        @property
        def forces(self):
            out = {body: list(fs) for body, fs in super().forces.items()}
            return mistake(out) or out

    return BrokenDiagram(model)


def run_cli(*args):
    """``python -m mdof ARGS`` in this process (a subprocess costs a second of imports each):
    the exit status and what it printed. An uncaught exception would fail the calling test,
    which is what "never a traceback" means; ``test_cli`` still runs one real process."""
    import contextlib
    import io
    import types

    from mdof import cli
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main([str(a) for a in args])
        except SystemExit as exc:  # argparse: --help and usage errors
            code = exc.code
    return types.SimpleNamespace(returncode=code, stdout=out.getvalue(), stderr=err.getvalue())


# --------------------------------------------------------------------------- slow tests, groups, order

#: What makes a test slow: it builds a site (``run_builder``, the shared ``real_build``), runs
#: sources in Jupyter kernels (``run_sources``, ``KernelPool``, ``NotebookClient``, the preview's
#: ``Builder``) or drives Chromium. ``make test-fast`` runs every test without it (``-m "not
#: slow"``); ``make test`` runs them all.
SLOW = re.compile(r"\b(?:real_build|run_builder|run_sources|KernelPool|NotebookClient|Builder|sync_playwright|need_chromium)\b")
#: Of those, what starts a build of its own (not only reads the shared one or a browser).
BUILDS = re.compile(r"\b(?:run_builder|run_sources|KernelPool|NotebookClient|Builder)\b")


_SOURCES: dict = {}


def _source(function) -> str:
    """The code of ``function``: a module of tests/ is parsed once for all its functions."""
    module = inspect.getmodule(function)
    if module not in _SOURCES:
        import ast

        try:
            text = inspect.getsource(module)
            lines = text.splitlines()
            _SOURCES[module] = {node.name: "\n".join(lines[node.lineno - 1:node.end_lineno])
                                for node in ast.parse(text).body
                                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))}
        except (OSError, TypeError, SyntaxError):
            _SOURCES[module] = {}
    text = _SOURCES[module].get(function.__name__) if function.__qualname__ == function.__name__ else None
    if text is None:  # a method, or a function made at run time
        try:
            text = inspect.getsource(function)
        except (OSError, TypeError):
            text = ""
    return text


def _module_helpers(module, pattern: re.Pattern) -> re.Pattern | None:
    """The calls of ``module``'s own functions that do what ``pattern`` finds, directly or
    through another of them (a helper ``build()`` that calls ``run_builder``)."""
    own = {name: _source(f) for name, f in vars(module).items()
           if inspect.isfunction(f) and f.__module__ == module.__name__}
    found: set[str] = set()
    while True:
        calls = re.compile(r"(?<![\w.])(?:" + "|".join(map(re.escape, sorted(found))) + r")\s*\(") if found else None
        more = {name for name, text in own.items() if name not in found
                and (pattern.search(text) or (calls and calls.search(text)))}
        if not more:
            return calls
        found |= more


def _does(item, pattern: re.Pattern, cache: dict, shared: tuple[str, ...] = ()) -> bool:
    """Whether ``item``'s test function, or a fixture of tests/ it uses (but those ``shared``),
    or a helper of their modules they call, does what ``pattern`` finds."""
    functions = [getattr(item, "function", None)]
    infos = getattr(item, "_fixtureinfo", None)
    for name in item.fixturenames:
        if name not in shared:
            functions += [d.func for d in (infos.name2fixturedefs.get(name, ()) if infos else ())]
    for function in filter(None, functions):
        module = inspect.getmodule(function)
        if module is None or not str(getattr(module, "__file__", "")).startswith(str(ROOT / "tests")):
            continue
        key = (pattern.pattern, module.__name__)
        if key not in cache:
            cache[key] = _module_helpers(module, pattern)
        text = _source(function)
        if pattern.search(text) or (cache[key] and cache[key].search(text)):
            return True
    return False


def _module_scoped(item) -> bool:
    infos = getattr(item, "_fixtureinfo", None)
    return any(d.scope in ("module", "class", "package")
               for name in item.fixturenames for d in (infos.name2fixturedefs.get(name, ()) if infos else ()))


_CACHE: dict = {}


def pytest_itemcollected(item):
    """Mark each test from what they do, so that a new test module lands in the right place
    without a list to edit:

    - ``slow``: the test (or a fixture it uses, or a helper of its module they call) builds a
      site, starts kernels or drives Chromium (:data:`SLOW`); ``make test-fast`` leaves it out;
    - ``xdist_group``: the tests that share a module-scoped fixture run on one pytest-xdist
      worker (``make test`` runs ``--dist loadgroup``), so that the fixture (a site built for the
      module, say) is made once, not once per worker (and not again after another module's test).
    """
    slow = item.get_closest_marker("slow") is not None
    if not slow and _does(item, SLOW, _CACHE):
        item.add_marker(pytest.mark.slow)
        slow = True
    if item.get_closest_marker("xdist_group") is None and _module_scoped(item):
        item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
    grouped = item.get_closest_marker("xdist_group") is not None
    item.stash[_RANK] = (0 if slow and _does(item, BUILDS, _CACHE, shared=("real_build",))
                         else 1 if slow else 2 if grouped else 3)


@pytest.hookimpl(trylast=True)  # after pytest's own reordering and the selection
def pytest_collection_modifyitems(items):
    """The order: tests that start builds of their own first, then the other slow ones, then
    the groups, then the rest one by one, which fill the workers' gaps at the end (``make test``
    runs ``--no-loadscope-reorder``, so pytest-xdist hands the work out in this order). The tests
    of one group stay together and in their order."""
    first: dict[str, list[int]] = {}
    for index, item in enumerate(items):
        mark = item.get_closest_marker("xdist_group")
        unit = item.stash[_UNIT] = str(mark.args[0]) if mark and mark.args else item.nodeid
        rank = item.stash.get(_RANK, 3)
        first[unit] = [min(first[unit][0], rank), first[unit][1]] if unit in first else [rank, index]
    items.sort(key=lambda item: tuple(first[item.stash[_UNIT]]))


_RANK = pytest.StashKey[int]()
_UNIT = pytest.StashKey[str]()
