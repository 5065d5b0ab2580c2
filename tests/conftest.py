from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = ROOT / "derivations" / "systems"


def discover_systems(folder: Path = SYSTEMS) -> list[str]:
    """The stems of every model file (``*.yaml``) in ``folder``, sorted: what "every shipped
    system" means for the tests, so that a new file in derivations/systems/ is tested without
    editing a list. It is the report's discovery (a ``.yml`` file or a stem that cannot name a
    page is a :class:`~mdof.report.messages.BuildError`, not skipped)."""
    from mdof.report.systems import find_models, reserved_names

    return [p.stem for p in find_models(folder, reserved_names(Path(folder).parent, ROOT / "docs"))]


def _shipped() -> list[str]:
    from mdof.report.messages import BuildError

    try:
        return discover_systems()
    except BuildError as exc:  # one line at collection, as make report says it
        raise pytest.UsageError(f"derivations/systems: {exc}") from None


#: The shipped systems, as found on disk when the tests are collected.
SYSTEM_STEMS = _shipped()


@pytest.fixture(params=SYSTEM_STEMS)
def system(request) -> str:
    """The stem of one shipped model file; a test that takes it runs once per file on disk."""
    return request.param


@pytest.fixture(scope="session")
def derivations():
    """Every shipped model, derived once per test session."""
    import mdof
    return {stem: mdof.derive(SYSTEMS / f"{stem}.yaml") for stem in SYSTEM_STEMS}


@pytest.fixture(scope="session")
def real_build(tmp_path_factory):
    """The real report (every source of derivations/, the real docs and mkdocs.yml), built once
    per session into a temporary folder; returns that folder (site/, figures/, build/)."""
    from test_site import run_builder
    tmp = tmp_path_factory.mktemp("real")
    result = run_builder(tmp, ROOT / "derivations", "--config", str(ROOT / "mkdocs.yml"), docs=ROOT / "docs")
    assert result.returncode == 0, result.stdout + result.stderr
    return tmp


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
