"""Running the literate sources: each in a Jupyter kernel of its own (nbclient), from this
environment.

A *job* is one source to run (:func:`run_source`); :func:`run_all` runs a build's jobs, several
at a time, in kernels of a :class:`KernelPool`: all on one event loop (the kernels are processes
of their own, so they run in parallel), each source in a kernel that runs nothing else and is
stopped afterwards. A kernel is set up (:data:`KERNEL_SETUP`: this environment, warnings as
errors) and does the imports every source makes (:data:`WARM_UP`) before the source is known;
the live preview (:mod:`mdof.report.serve`) keeps such kernels ready, so that an edit does not
wait for a kernel to start and import sympy, numpy, scipy and matplotlib. A kernel is a fork of
the pool's zygote (:mod:`mdof.report.zygote`), which made those imports once: milliseconds, not
the 1.8 s of CPU a kernel launched from nothing spends on them. The source's stem, its
figures folder and the store of derivations reach the kernel through environment variables
(the contract of :mod:`mdof.report.literate`, and :func:`mdof.report.cache.derived`) set just
before its first cell. Any output on stderr fails the cell; a failure names the source, the
cell, its line and the error (:class:`~mdof.report.messages.BuildError`). What a run produces
is stored in the cache (:mod:`mdof.report.cache`).
"""

from __future__ import annotations

import os
import re
import sys
import tempfile
import textwrap
import time
from pathlib import Path
from typing import Any

from mdof.report import cache
from mdof.report.messages import BuildError, model_file_from, say
from mdof.report.sources import ENV_FIGURES, ENV_STEM, ENV_SVG_STORE, Source, convert

ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")

# Run in each kernel before the source's first cell.
KERNEL_SETUP = """\
import os as _os, sys as _sys, warnings as _warnings
_warnings.simplefilter("error")
if _os.path.realpath(_sys.prefix) != {prefix!r}:
    raise RuntimeError("the kernel runs on " + _sys.prefix + ", not on the project's environment {prefix}")
del _os, _sys, _warnings
"""


def kernel_error_line(traceback: list[str], start: int | None) -> str:
    """``" at line N: code"`` for the failing line of the cell, from an IPython traceback."""
    text = ANSI.sub("", "\n".join(traceback))
    frame = re.search(r"Cell In\[\d+\], line (\d+)\n(.*?)(?:\n\n|\Z)", text, re.S)
    if not frame:
        return ""
    arrow = re.search(r"^-+> *\d+ (.*)$", frame.group(2), re.M)
    code = f": {arrow.group(1).strip()}" if arrow else ""
    line = int(frame.group(1))
    return f" at line {start + line}{code}" if start else f" at line {line} of the cell{code}"


#: What a kernel imports before its source runs, so that a kernel of the pool
#: (:class:`KernelPool`) is *warm*: started, set up, imports done. The imports every source
#: makes, and the ones the shared sections make on the way (``scipy.integrate`` for the
#: responses, ``sympy.physics``, ``mdof.influence``: 0.4 s at the first call otherwise). Then
#: one small figure saved into memory: matplotlib's first figure of a process loads its fonts
#: and builds its mathtext parser, 0.11 s of CPU that each kernel's first figure paid (a fork of
#: the zygote now has them). Modules and matplotlib's own caches only, so nothing a source
#: prints depends on them (``tests/test_kernels.py`` compares a figure drawn after it with one
#: drawn without it). Done inside a function, so the source's namespace stays empty; run with
#: ``store_history=False``, so the source's cells keep the execution counts of a bare kernel
#: (the downloaded notebook's bytes do not depend on where the source ran).
WARM_UP = """\
def _warm():
    import io
    import sympy, sympy.physics, numpy, scipy, scipy.linalg, scipy.integrate, matplotlib, matplotlib.figure
    import matplotlib.backends.backend_svg
    import mdof, mdof.draw, mdof.influence, mdof.simulate
    import mdof.report.literate, mdof.report.narration, mdof.report.chapter
    figure = matplotlib.figure.Figure(figsize=(2, 2))
    axes = figure.add_subplot()
    axes.plot([0, 1], [0, 1], label=r"$x_1$")
    axes.set_xlabel(r"$\\omega$ [rad/s]")
    axes.legend()
    figure.savefig(io.BytesIO(), format="svg")
_warm()
del _warm
"""

#: Run by a kernel of the live preview's pool after :data:`WARM_UP`: the mathtext the sources
#: of the last build parsed (their records, :func:`mdof.report.figures.mathtext_record`) is
#: parsed ahead, into the cache the figures share (:func:`mdof.draw.svg.replay_mathtext`).
#: A cache only: what a source prints does not depend on it.
PRIME = """\
def _prime():
    import mdof.draw.svg
    mdof.draw.svg.replay_mathtext(*{paths!r})
_prime()
del _prime
"""

#: Run in the kernel just before the source: what is particular to this source (its stem, its
#: figures folder, the store of derivations) goes into the environment here, not at the
#: kernel's launch, so that a kernel started before the source was known can run it.
JOB_SETUP = """\
import os as _os
_os.environ.update({env!r})
del _os
"""

STARTUP_TIMEOUT = 120

#: ``MDOF_ZYGOTE=0`` in the builder's environment: every kernel is launched from nothing, as
#: before the zygote (:mod:`mdof.report.zygote`); the same results, only slower.
ENV_ZYGOTE = "MDOF_ZYGOTE"


def kernel_env() -> dict[str, str]:
    """The environment every kernel is launched with (the same for a warm and a bare one)."""
    env = dict(os.environ)
    env.update({"MPLBACKEND": "Agg", "PYDEVD_DISABLE_FILE_VALIDATION": "1", "PYTHONHASHSEED": "0"})
    for name in (ENV_STEM, ENV_FIGURES, ENV_SVG_STORE, cache.ENV_DERIVED, cache.ENV_DERIVED_KEY):
        env.pop(name, None)
    return env


class Kernel:
    """One started kernel: its manager and client, its private folder (IPC sockets, log), and
    whether the warm-up imports ran (``warm``) for the sources of ``key`` (folder, digest)."""

    def __init__(self, km: Any, kc: Any, tmp: str, log: Any, key: tuple[str, str]):
        self.km, self.kc, self.tmp, self.log, self.key = km, kc, tmp, log, key
        self.warm = False

    @property
    def log_path(self) -> Path:
        return Path(self.tmp) / "kernel.log"

    async def stop(self) -> None:
        """Kill the kernel and wait for it (so that its CPU time is counted as its parent's
        children's), then remove its folder."""
        import shutil

        try:
            self.kc.stop_channels()
            await self.km.shutdown_kernel(now=True)
        except Exception:  # noqa: BLE001 - a kernel that is already gone is stopped
            pass
        finally:
            try:
                await self.km.cleanup_resources()
            except Exception:  # noqa: BLE001
                pass
            self.log.close()
            shutil.rmtree(self.tmp, ignore_errors=True)


async def _quiet_execute(kc: Any, code: str, timeout: float) -> str | None:
    """Run ``code`` without storing it in the history; ``None``, or what went wrong (an error,
    or output on stderr: the warm-up must be as silent as the source's own imports would be)."""
    problems: list[str] = []

    def hook(msg: dict[str, Any]) -> None:
        kind, content = msg["header"]["msg_type"], msg["content"]
        if kind == "stream" and content.get("name") == "stderr":
            problems.append(content.get("text", ""))
        elif kind == "error":
            problems.append(f"{content.get('ename')}: {content.get('evalue')}")

    reply = await kc.execute_interactive(code, store_history=False, allow_stdin=False, timeout=timeout,
                                         output_hook=hook)
    if reply["content"]["status"] != "ok" and not problems:
        problems.append(str(reply["content"].get("ename", "failed")))
    return "".join(problems) or None


async def start_kernel(key: tuple[str, str], warm: bool, prime: list[str] | tuple[str, ...] = (),
                       zygote: Any = None) -> Kernel:
    """Start a kernel of this environment in ``key[0]`` (the sources folder), set it up
    (:data:`KERNEL_SETUP`) and, with ``warm``, run :data:`WARM_UP`, then :data:`PRIME` with the
    records ``prime``. With a ``zygote`` (:class:`mdof.report.zygote.Zygote`, which has made the
    imports of :data:`WARM_UP`) and ``warm``, the kernel is a fork of it (or launched as without
    one, when it cannot give one)."""
    from jupyter_client.manager import AsyncKernelManager

    tmp = tempfile.mkdtemp(prefix="mdof-kernel-")
    log = open(Path(tmp) / "kernel.log", "w")  # noqa: SIM115 - closed by Kernel.stop
    # IPC sockets in a private folder: no TCP port, no warning about unencrypted TCP.
    km = AsyncKernelManager(kernel_name="python3", transport="ipc", ip=os.path.join(tmp, "k"))
    if zygote is not None and warm:  # a bare kernel (warm=False) is never one that made the imports
        from mdof.report import zygote as zygotes

        zygotes.provide(km, zygote)
    try:
        await km.start_kernel(env=kernel_env(), cwd=key[0], stderr=log,
                              extra_arguments=["--HistoryManager.hist_file=:memory:"])
        kc = km.client()
        kc.start_channels()
        await kc.wait_for_ready(timeout=STARTUP_TIMEOUT)
    except BaseException:
        log.close()
        try:
            await km.shutdown_kernel(now=True)
        except Exception:  # noqa: BLE001
            pass
        import shutil

        shutil.rmtree(tmp, ignore_errors=True)
        raise
    kc.allow_stdin = False
    kernel = Kernel(km, kc, tmp, log, key)
    again = None  # start another kernel instead: a bare one (False) or one without PRIME (True)
    try:  # a step that fails or times out stops the kernel: nothing is left behind
        problem = await _quiet_execute(kc, KERNEL_SETUP.format(prefix=os.path.realpath(sys.prefix)), STARTUP_TIMEOUT)
        if problem:
            raise BuildError(f"the kernel could not be set up: {problem.strip()}")
        if warm:
            # A warm-up that fails (an engine that does not import, a warning) leaves no trace:
            # the kernel is dropped and the source runs in a bare one, where the same import fails
            # in the source's own cell, with the message a cold build gives.
            if await _quiet_execute(kc, WARM_UP, STARTUP_TIMEOUT) is not None:
                again = False
            elif prime and await _quiet_execute(kc, PRIME.format(paths=list(prime)), STARTUP_TIMEOUT) is not None:
                again = True  # a cache that could not be filled: a kernel without it
            else:
                kernel.warm = True
    except BaseException:
        await kernel.stop()
        raise
    if again is not None:
        await kernel.stop()
        return await start_kernel(key, warm=again, zygote=zygote)
    return kernel


class KernelPool:
    """Kernels started ahead of the sources, on an event loop of their own (a thread).

    ``warm`` kernels are kept ready (:meth:`refill`), each started, set up and with the imports
    done (:data:`WARM_UP`); a source takes one, runs in it and the kernel is then stopped: each
    kernel runs one source, so nothing a source leaves (its variables, sympy's cache, the
    state of ``mdof.report.literate``) reaches another. A kernel is only given to a source of
    the folder and the dependencies (:func:`mdof.report.cache.dependencies_digest`: the
    engine, the requirements, the builder) it was started for: when they change, the ready
    kernels, which imported the old engine, are stopped. With ``warm=0`` (a build from the
    command line) every source starts its own kernel; the same code runs it either way.

    With ``zygote`` (unless the environment says ``MDOF_ZYGOTE=0``), the kernels are forks of a
    :class:`mdof.report.zygote.Zygote` of the pool's folder and dependencies, started with the
    first kernel that needs it and stopped with the pool or when they change.
    """

    def __init__(self, warm: int = 0, zygote: bool = True):
        import asyncio
        import threading

        self.size = warm
        self.key: tuple[str, str] | None = None
        self.ready: list[Any] = []  # asyncio tasks, each giving a started Kernel
        self.stopping: set[Any] = set()  # asyncio tasks, each stopping a kernel that ran its source
        self.prime: list[str] = []  # mathtext records the next kernels parse ahead (PRIME)
        self.announcing: Any = None  # the task that says when the ready kernels are warm
        self.use_zygote = zygote and os.environ.get(ENV_ZYGOTE, "1") != "0"
        self.zygote: Any = None  # the Zygote of self.key, once a kernel asked for it
        self.stopping_zygotes: list[Any] = []  # of an environment since changed: stopped with the pool
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, name="mdof-kernels", daemon=True)
        self.thread.start()

    def _call(self, coro: Any) -> Any:
        import asyncio

        return asyncio.run_coroutine_threadsafe(coro, self.loop).result()

    # --- on the pool's loop

    async def _discard(self, tasks: list[Any]) -> None:
        for task in tasks:
            try:
                kernel = await task
            except BaseException:  # noqa: BLE001 - a kernel that did not start needs no stop
                continue
            await kernel.stop()

    async def _prepare(self, key: tuple[str, str]) -> None:
        if key != self.key:
            stale, self.ready, self.key = self.ready, [], key
            await self._discard(stale)
            await self._stopped()  # the kernels it forked are stopped by their managers first
            await self._stop_zygote()

    def _zygote(self, key: tuple[str, str]) -> Any:
        """The zygote of ``key``'s kernels (started now if there is none), or ``None``."""
        if not self.use_zygote or key != self.key:
            return None
        env = kernel_env()
        if self.zygote is not None and self.zygote.env != {k: v for k, v in env.items() if k != "PYTHONEXECUTABLE"}:
            zygote, self.zygote = self.zygote, None  # this process' environment changed: another one
            self.stopping_zygotes.append(zygote)
        if self.zygote is None:
            from mdof.report.zygote import Zygote

            self.zygote = Zygote(key[0], env, WARM_UP)
        return self.zygote

    async def _stop_zygote(self) -> None:
        import asyncio

        zygotes = [*self.stopping_zygotes, *([self.zygote] if self.zygote is not None else [])]
        self.zygote, self.stopping_zygotes = None, []
        for zygote in zygotes:  # it kills the kernels it forked that are still running
            await asyncio.get_running_loop().run_in_executor(None, zygote.stop)

    async def _refill(self) -> None:
        import asyncio

        started = []
        while self.key is not None and len(self.ready) + len(started) < self.size:
            started.append(asyncio.ensure_future(start_kernel(self.key, warm=True, prime=list(self.prime),
                                                              zygote=self._zygote(self.key))))
        self.ready.extend(started)
        if started:
            tasks = list(self.ready)

            async def announce() -> None:  # the preview says when an edit will find them ready
                kernels = await asyncio.gather(*tasks, return_exceptions=True)
                warm = sum(isinstance(k, Kernel) and k.warm for k in kernels)
                print(f"serve: {warm} kernel{'s' if warm != 1 else ''} ready (started, imports done)", flush=True)

            self.announcing = asyncio.ensure_future(announce())  # held: a task nobody holds may be collected

    async def _take(self, key: tuple[str, str]) -> Kernel:
        await self._prepare(key)
        while self.ready:
            task = self.ready.pop(0)
            try:
                kernel = await task
            except BuildError:
                raise
            except Exception:  # noqa: BLE001 - a warm kernel that failed to start: start another
                continue
            if kernel.key == key:
                return kernel
            await kernel.stop()
        return await start_kernel(key, warm=True, zygote=self._zygote(key))

    def retire(self, kernel: Kernel) -> None:
        """Stop ``kernel`` (it ran its source) in the background: its source's result does not
        wait for the kernel to die (0.1 s), and :meth:`close` waits for every one."""
        import asyncio

        task = asyncio.ensure_future(kernel.stop())
        self.stopping.add(task)
        task.add_done_callback(self.stopping.discard)

    async def _stopped(self) -> None:
        import asyncio

        while self.stopping:
            await asyncio.gather(*list(self.stopping), return_exceptions=True)

    # --- from the builder's thread

    def prepare(self, cwd: str, digest: str) -> None:
        """Say which sources the next build runs (their folder and dependencies' digest): ready
        kernels of other ones are stopped."""
        self._call(self._prepare((cwd, digest)))

    def refill(self) -> None:
        """Start warm kernels until ``warm`` are ready, in the background (the caller goes on)."""
        self._call(self._refill())

    def run(self, jobs: list[dict[str, Any]], workers: int) -> list[dict[str, Any]]:
        """Run the jobs, at most ``workers`` at a time, in the order given; their results."""
        return self._call(self._run(jobs, workers))

    async def _run(self, jobs: list[dict[str, Any]], workers: int) -> list[dict[str, Any]]:
        import asyncio

        gate = asyncio.Semaphore(max(1, workers))

        async def one(job: dict[str, Any]) -> dict[str, Any]:
            async with gate:
                return await run_source(self, job)

        return list(await asyncio.gather(*(one(job) for job in jobs)))

    def close(self) -> None:
        """Stop every kernel and the loop."""
        try:
            self._call(self._prepare(("", "")))
            self._call(self._stopped())
            self._call(self._stop_zygote())
        finally:
            self.loop.call_soon_threadsafe(self.loop.stop)
            self.thread.join(timeout=10)
            if not self.thread.is_alive():
                self.loop.close()


async def run_source(pool: KernelPool, job: dict[str, Any]) -> dict[str, Any]:
    """Execute one source in a kernel of ``pool`` and convert it; store the result in the cache.

    Returns ``{"ok": True, "seconds": ...}`` or ``{"ok": False, "error": message}`` (with
    ``"model"``: the :class:`~mdof.model.ModelError` it stopped on and where, :func:`said_once`);
    never raises.
    """
    started = time.monotonic()
    say(f"{job['name']}: running ...")
    try:
        source = Source(Path(job["path"]))
        with cache.writing(Path(job["entry"]), job["key"]) as entry:
            try:
                kernel = await pool._take((job["cwd"], job["common"]))
            except BuildError as exc:  # start_kernel does not know which source it is for
                raise BuildError(f"{job['name']}: {exc}") from None
            try:
                notebook = await execute(source, job, cache.figures(entry), kernel)
            finally:
                pool.retire(kernel)
            cache.write_pages(entry, convert(source))
            cache.notebook(entry).write_text(portable_notebook(notebook), encoding="utf-8")
    except BuildError as exc:
        error, model = str(exc), exc.model
    except Exception as exc:  # noqa: BLE001 - report, do not stop the other sources
        error, model = f"{job['name']}: {type(exc).__name__}: {exc}", None
    else:
        seconds = time.monotonic() - started
        say(f"{job['name']}: ran in {seconds:.1f} s")
        if job.get("on_done"):
            job["on_done"]()
        return {"ok": True, "seconds": seconds}
    say(f"{job['name']}: FAILED")
    return {"ok": False, "error": error, **({"model": model} if model else {})}


def said_once(results: list[dict[str, Any]]) -> list[str]:
    """The messages of failed jobs, a model's mistake said once: when several sources stop on
    the same :class:`~mdof.model.ModelError` (a model file every summary reads, found wrong only
    as it is derived: a singular mass matrix), its message is one line, then where each source
    stopped on it (``model`` of :func:`run_source`'s result: the message and the place).

    >>> for message in said_once([
    ...         {"error": "b.py: cell 2 failed: ModelError: m.yaml: bad", "model": ("m.yaml: bad", "b.py: cell 2")},
    ...         {"error": "a.py: cell 1 failed: ModelError: m.yaml: bad", "model": ("m.yaml: bad", "a.py: cell 1")},
    ...         {"error": "c.py: cell 1 failed: AssertionError"}]):
    ...     print(message)
    m.yaml: bad
        in a.py: cell 1
        in b.py: cell 2
    c.py: cell 1 failed: AssertionError
    """
    places: dict[str, list[str]] = {}
    for result in results:
        if result.get("model"):
            message, place = result["model"]
            places.setdefault(message, []).append(place)
    out, said = [], set()
    for result in results:
        message = (result.get("model") or (None,))[0]
        if message is None or len(places[message]) == 1:
            out.append(result["error"])
        elif message not in said:
            said.add(message)
            out.append("\n".join([message, *(f"    in {place}" for place in sorted(places[message]))]))
    return out


def portable_notebook(notebook: Any) -> str:
    """The executed notebook as a download: without the job's set-up cell (it holds this
    machine's paths), with fixed cell ids and no execution times, so that the same source gives the
    same bytes; a kernelspec so that Jupyter opens it with Python 3."""
    import copy

    import nbformat

    nb = copy.deepcopy(notebook)
    nb.cells = nb.cells[1:]
    for number, cell in enumerate(nb.cells, 1):
        cell["id"] = f"cell-{number}"
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.execution_count = None if cell.execution_count is None else cell.execution_count - 1
            for output in cell.get("outputs", []):
                if "execution_count" in output:
                    output["execution_count"] = cell.execution_count
    # Its labels are kept: the numbers are the document's, which the builder gives when it
    # stages the download (mdof.report.downloads.numbered_notebook).
    nb.metadata.pop("jupytext", None)
    nb.metadata["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    nb.nbformat, nb.nbformat_minor = 4, 5
    return nbformat.writes(nb) + "\n"


async def execute(source: Source, job: dict[str, Any], figures: Path, kernel: Kernel) -> Any:
    """Run the code cells of ``source`` in ``kernel``; outputs are stored in ``source.nb``.
    Returns the executed notebook (the set-up cell first: the source's environment)."""
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    env = {ENV_STEM: source.stem, ENV_FIGURES: str(figures), **job.get("env", {})}
    setup = nbformat.v4.new_code_cell(JOB_SETUP.format(env=env))
    notebook = nbformat.v4.new_notebook(cells=[setup, *source.nb.cells], metadata=source.nb.metadata)
    client = NotebookClient(
        notebook,
        km=kernel.km,
        timeout=job["timeout"],
        resources={"metadata": {"path": job["cwd"]}},
        record_timing=False,
    )
    client.kc = kernel.kc  # started and waited for by the pool

    def fail(number: int, message: str) -> BuildError:
        if number == 0:
            return BuildError(f"{source.name}: the kernel could not be set up: {message}")
        return source.error(number, message)

    for number, cell in enumerate(notebook.cells):
        if cell.cell_type != "code":
            continue
        try:
            await client.async_execute_cell(cell, number)
        except CellExecutionError as exc:
            line = source.lines[number - 1] if number else None
            tb = next((o.get("traceback", []) for o in cell.outputs if o.output_type == "error"), [])
            at = kernel_error_line(tb, line)
            model_error = exc.ename == "ModelError" and bool(exc.evalue)
            # its file named from the project, as the builder's own check of the model files names it
            evalue = model_file_from(exc.evalue, job["cwd"]) if model_error else exc.evalue
            value = f"{exc.ename}: {evalue}" if evalue else exc.ename
            message = f"failed{at}: {value}"
            if job["traceback"] and tb:
                message += "\n" + textwrap.indent(ANSI.sub("", "\n".join(tb)), "    ")
            error = fail(number, message)
            if model_error and not job["traceback"]:
                # the model's mistake and where this source met it, said once for every source (said_once)
                error = BuildError(str(error), model=(evalue, f"{source.name}: {source.where(number)} failed{at}"))
            raise error from None
        except CellTimeoutError:
            raise fail(number, f"did not finish within {job['timeout']} s (--timeout)") from None
        except DeadKernelError:
            kernel.log.flush()
            tail = "\n".join(kernel.log_path.read_text(errors="replace").splitlines()[-15:])
            raise fail(number, "killed the kernel" + (f"; kernel log:\n{tail}" if tail else "")) from None
        stderr = "".join(o.text for o in cell.outputs if o.output_type == "stream" and o.name == "stderr")
        if stderr:
            stderr = ANSI.sub("", stderr).rstrip()
            text = textwrap.indent(stderr if len(stderr) <= 800 else "..." + stderr[-800:], "    ")
            raise fail(number, f"wrote to stderr (warnings and stderr output fail the build):\n{text}")
        if number and job.get("on_cell"):  # the live preview's first pages (mdof.report.first_pages)
            job["on_cell"](source, number, notebook, figures)
    return notebook


#: The seconds each source took at its last run, kept beside the cache entries: the longest
#: sources start first, so that two workers finish together (a long source started last would
#: run alone at the end).
TIMES = "times.json"


def _times_path(jobs: list[dict[str, Any]]) -> Path | None:
    return Path(jobs[0]["entry"]).parent / TIMES if jobs else None


def _read_times(path: Path | None) -> dict[str, float]:
    import json

    try:
        return {str(k): float(v) for k, v in json.loads(path.read_text(encoding="utf-8")).items()}
    except (OSError, ValueError, AttributeError, TypeError):
        return {}


def longest_first(jobs: list[dict[str, Any]], times: dict[str, float]) -> list[dict[str, Any]]:
    """The jobs, those that took longest last time first (an unknown one first of all: it may be
    long); ties in the order given.

    >>> [j["name"] for j in longest_first([{"name": "a"}, {"name": "b"}, {"name": "c"}], {"a": 1.0, "b": 5.0})]
    ['c', 'b', 'a']
    """
    return sorted(jobs, key=lambda job: -times.get(job["name"], float("inf")))


def run_all(jobs: list[dict[str, Any]], workers: int, pool: KernelPool | None = None) -> list[str]:
    """Run the jobs (``workers`` at a time, the longest first) in kernels of ``pool`` (a pool
    of its own, with no kernel started ahead, when ``None``); return the error messages."""
    import json

    failed: list[dict[str, Any]] = []
    times_path = _times_path(jobs)
    times = _read_times(times_path)
    jobs = longest_first(jobs, times)
    own = pool is None
    # A zygote costs what one launched kernel costs: for a build of one source, none.
    pool = pool or KernelPool(zygote=len(jobs) > 1)
    try:
        for job, result in zip(jobs, pool.run(jobs, workers)):
            if result["ok"]:
                times[job["name"]] = round(result["seconds"], 2)
            else:
                failed.append(result)
        return said_once(failed)
    finally:
        if own:
            pool.close()
        if times_path is not None:
            try:
                times_path.write_text(json.dumps(times, indent=0, sort_keys=True) + "\n", encoding="utf-8")
            except OSError:
                pass
