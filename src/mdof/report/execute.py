"""Running the literate sources: each in its own Jupyter kernel (nbclient), from this environment.

A *job* is one source to run (:func:`run_source`, in a worker process when several run in
parallel, :func:`run_all`). The kernel gets the source's stem and a figures folder through the
environment variables of the contract (:mod:`mdof.report.literate`), runs with warnings as errors,
and any output on stderr fails the cell; a failure names the source, the cell, its line and the
error (:class:`~mdof.report.messages.BuildError`). What a run produces is stored in the cache
(:mod:`mdof.report.cache`).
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

from mdof.report import cache, numbering
from mdof.report.messages import BuildError, say
from mdof.report.sources import ENV_FIGURES, ENV_STEM, Source, convert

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


def run_source(job: dict[str, Any]) -> dict[str, Any]:
    """Execute one source in a fresh kernel and convert it; store the result in the cache.

    Runs in a worker process. Returns ``{"ok": True, "seconds": ...}`` or
    ``{"ok": False, "error": message}``; never raises.
    """
    started = time.monotonic()
    say(f"{job['name']}: running ...")
    try:
        source = Source(Path(job["path"]))
        with cache.writing(Path(job["entry"]), job["key"]) as entry:
            notebook = execute(source, job, cache.figures(entry))
            cache.write_pages(entry, convert(source))
            cache.notebook(entry).write_text(portable_notebook(notebook), encoding="utf-8")
        return {"ok": True, "seconds": time.monotonic() - started}
    except BuildError as exc:
        return {"ok": False, "error": str(exc)}
    except Exception as exc:  # noqa: BLE001 - report, do not crash the pool
        return {"ok": False, "error": f"{job['name']}: {type(exc).__name__}: {exc}"}


def portable_notebook(notebook: Any) -> str:
    """The executed notebook as a download: without the kernel set-up cell (it names this
    environment), with fixed cell ids and no execution times, so that the same source gives the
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
    numbering.resolve_notebook(nb.cells)  # the numbers of the pages, not the labels
    nb.metadata.pop("jupytext", None)
    nb.metadata["kernelspec"] = {"display_name": "Python 3", "language": "python", "name": "python3"}
    nb.nbformat, nb.nbformat_minor = 4, 5
    return nbformat.writes(nb) + "\n"


def execute(source: Source, job: dict[str, Any], figures: Path) -> Any:
    """Run the code cells of ``source`` in a kernel; outputs are stored in ``source.nb``.
    Returns the executed notebook (the set-up cell first)."""
    import nbformat
    from jupyter_client.manager import AsyncKernelManager
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    env = dict(os.environ)
    env.update(
        {
            ENV_STEM: source.stem,
            ENV_FIGURES: str(figures),
            "MPLBACKEND": "Agg",
            "PYDEVD_DISABLE_FILE_VALIDATION": "1",
            "PYTHONHASHSEED": "0",
        }
    )
    setup = nbformat.v4.new_code_cell(KERNEL_SETUP.format(prefix=os.path.realpath(sys.prefix)))
    notebook = nbformat.v4.new_notebook(cells=[setup, *source.nb.cells], metadata=source.nb.metadata)
    with tempfile.TemporaryDirectory(prefix="mdof-kernel-") as tmp:
        # IPC sockets in a private folder: no TCP port, no warning about unencrypted TCP.
        km = AsyncKernelManager(kernel_name="python3", transport="ipc", ip=os.path.join(tmp, "k"))
        client = NotebookClient(
            notebook,
            km=km,
            timeout=job["timeout"],
            resources={"metadata": {"path": job["cwd"]}},
            record_timing=False,
        )
        log_path = Path(tmp) / "kernel.log"

        def fail(number: int, message: str) -> BuildError:
            if number == 0:
                return BuildError(f"{source.name}: the kernel could not be set up: {message}")
            return source.error(number, message)

        with open(log_path, "w") as log, client.setup_kernel(env=env, stderr=log):
            for number, cell in enumerate(notebook.cells):
                if cell.cell_type != "code":
                    continue
                try:
                    client.execute_cell(cell, number)
                except CellExecutionError as exc:
                    line = source.lines[number - 1] if number else None
                    tb = next((o.get("traceback", []) for o in cell.outputs if o.output_type == "error"), [])
                    at = kernel_error_line(tb, line)
                    value = f"{exc.ename}: {exc.evalue}" if exc.evalue else exc.ename
                    message = f"failed{at}: {value}"
                    if job["traceback"] and tb:
                        message += "\n" + textwrap.indent(ANSI.sub("", "\n".join(tb)), "    ")
                    raise fail(number, message) from None
                except CellTimeoutError:
                    raise fail(number, f"did not finish within {job['timeout']} s (--timeout)") from None
                except DeadKernelError:
                    log.flush()
                    tail = "\n".join(log_path.read_text(errors="replace").splitlines()[-15:])
                    raise fail(number, "killed the kernel" + (f"; kernel log:\n{tail}" if tail else "")) from None
                stderr = "".join(o.text for o in cell.outputs if o.output_type == "stream" and o.name == "stderr")
                if stderr:
                    stderr = ANSI.sub("", stderr).rstrip()
                    text = textwrap.indent(stderr if len(stderr) <= 800 else "..." + stderr[-800:], "    ")
                    raise fail(number, f"wrote to stderr (warnings and stderr output fail the build):\n{text}")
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


def run_all(jobs: list[dict[str, Any]], workers: int) -> list[str]:
    """Run the jobs (in parallel when there are several, the longest first); return the error
    messages."""
    errors: list[str] = []
    times_path = _times_path(jobs)
    times = _read_times(times_path)
    jobs = longest_first(jobs, times)
    try:
        return _run(jobs, workers, errors, times)
    finally:
        if times_path is not None:
            import json

            try:
                times_path.write_text(json.dumps(times, indent=0, sort_keys=True) + "\n", encoding="utf-8")
            except OSError:
                pass


def _run(jobs: list[dict[str, Any]], workers: int, errors: list[str], times: dict[str, float]) -> list[str]:
    def done(job: dict[str, Any], result: dict[str, Any]) -> None:
        if result["ok"]:
            times[job["name"]] = round(result["seconds"], 2)
            say(f"{job['name']}: ran in {result['seconds']:.1f} s")
        else:
            say(f"{job['name']}: FAILED")
            errors.append(result["error"])

    if workers <= 1 or len(jobs) <= 1:
        for job in jobs:
            done(job, run_source(job))
        return errors
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context) as pool:
        futures = {pool.submit(run_source, job): job for job in jobs}
        for future in as_completed(futures):
            done(futures[future], future.result())
    return errors
