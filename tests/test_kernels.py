"""The kernels' zygote (mdof.report.zygote): each source's kernel is a fresh fork of a process
that made the warm-up's imports; it gives the bytes of a kernel launched from nothing, shares
nothing with the next source, interrupts, stops and dies as a launched kernel does, and a zygote
that cannot start gives launched kernels instead. No timing here (``make bench``).
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest

from test_serve import page, run, source
from test_site import ROOT

from mdof.report import cache, execute, zygote
from mdof.report.messages import BuildError

#: What a source prints of its process: its pid, its parent's, and whether the imports were done.
WHO = ("import os, sys\nfrom mdof.report.literate import md\n"
       "md(f\"pid={os.getpid()} ppid={os.getppid()} warm={'sympy' in sys.modules}\")\n")


def who(text: str) -> dict[str, str]:
    line = next(line for line in text.splitlines() if line.startswith("pid="))
    return dict(part.split("=") for part in line.split())


def gone(pid: int) -> bool:
    """Whether ``pid`` is no process at all (neither running nor a zombie), within 10 s: the
    zygote reaps a kernel once the builder has let it go."""
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        if not Path(f"/proc/{pid}").exists():
            return True
        time.sleep(0.05)
    return False


def test_each_source_runs_in_a_fresh_fork_of_the_zygote_and_sees_nothing_of_the_one_before(tmp_path):
    sources = tmp_path / "src"
    # The first leaves state in a module every kernel imported (the zygote's import, shared by
    # its forks' memory until they write): the second must not see it.
    source(sources, "a", WHO + "import sympy\nsympy.left_by_a = 1\nleak = 42")
    source(sources, "b", WHO + "import sympy\n"
                              "md('seen' if hasattr(sympy, 'left_by_a') or 'leak' in globals() else 'clean')")
    pool = execute.KernelPool()
    try:
        entries = run(sources, tmp_path / "cache", pool)
        forked = pool.zygote.process.pid
        assert pool.zygote.failure is None
    finally:
        pool.close()
    a, b = (page(entries[sources / f"{stem}.py"]) for stem in "ab")
    assert who(a)["ppid"] == who(b)["ppid"] == str(forked)  # forks of the zygote, not launched
    assert who(a)["pid"] != who(b)["pid"]
    assert who(a)["warm"] == who(b)["warm"] == "True"
    assert "clean" in b
    assert gone(forked) and gone(int(who(a)["pid"])) and gone(int(who(b)["pid"]))  # none left after the pool


FIGURE_AND_NUMBERS = """import numpy as np, scipy.linalg
from matplotlib.figure import Figure
from mdof.report.literate import figure, md
a = np.arange(1.0, 401.0).reshape(20, 20) % 7 + np.eye(20) * 20
md(f"eigenvalues: {np.round(scipy.linalg.eigvalsh(a + a.T), 9).tolist()}")  # OpenBLAS in a fork
md(f"product: {float((a @ a).sum())!r}")
def draw(lang):
    fig = Figure(figsize=(2, 1.5))
    fig.add_subplot().plot([0, 1, 2], [0, 1, 4])
    return fig
figure("f", draw, caption="$x$")
"""


def test_a_source_gives_the_same_bytes_from_a_fork_and_from_a_launched_kernel(tmp_path):
    """Pages, figures and the downloaded notebook (its execution counts) of a source that uses
    numpy's and scipy's BLAS (whose threads a fork must start again) and draws a figure."""
    sources = tmp_path / "src"
    source(sources, "n", FIGURE_AND_NUMBERS + "x = 1 + 1\nx")
    results = {}
    for name, use in [("forked", True), ("launched", False)]:
        pool = execute.KernelPool(zygote=use)
        try:
            entries = run(sources, tmp_path / name, pool)
            assert (pool.zygote is not None) == use
        finally:
            pool.close()
        entry = entries[sources / "n.py"]
        results[name] = {p.relative_to(entry).as_posix(): p.read_bytes() for p in sorted(entry.rglob("*")) if p.is_file()}
    assert results["forked"].keys() == results["launched"].keys()
    assert [k for k in results["forked"] if results["forked"][k] != results["launched"][k]] == []
    assert any(k.endswith(".svg") for k in results["forked"])
    assert "eigenvalues: [" in page(entry) and "product: " in page(entry)


def test_a_zygote_that_cannot_start_gives_kernels_launched_as_before(tmp_path, monkeypatch):
    sources = tmp_path / "src"
    source(sources, "s", WHO)
    monkeypatch.setattr(zygote, "BOOT", "import sys; sys.exit(3)")  # a zygote that dies at once
    pool = execute.KernelPool()
    try:
        entries = run(sources, tmp_path / "cache", pool)
        failure = pool.zygote.failure
    finally:
        pool.close()
    assert failure and "exited" in failure
    seen = who(page(entries[sources / "s.py"]))
    assert seen["ppid"] == str(os.getpid())  # launched by this process, as without a zygote
    assert seen["warm"] == "True"


def test_a_zygote_whose_warm_up_fails_is_not_used(tmp_path):
    """The warm-up runs in the zygote as in a kernel (warnings are errors, stderr fails it): a
    failure there gives launched kernels, where the source's own cell fails as a cold build's."""
    folder = tmp_path / "src"
    folder.mkdir()
    noisy = zygote.Zygote(str(folder), execute.kernel_env(), "import warnings\nwarnings.warn('from the warm-up')")
    written = zygote.Zygote(str(folder), execute.kernel_env(), "import sys\nprint('to stderr', file=sys.stderr)")
    pool = execute.KernelPool()  # its event loop: a zygote is waited for on one
    try:
        for z, said in [(noisy, "from the warm-up"), (written, "to stderr")]:
            assert pool._call(z.ready()) is False
            assert said in z.failure
    finally:
        noisy.stop()
        written.stop()
        pool.close()


def _kernel(pool, key):
    return pool._call(execute.start_kernel(key, warm=True, zygote=pool._zygote(key)))


@pytest.mark.parametrize("forked", [True, False], ids=["forked", "launched"])
def test_a_forked_kernel_is_interrupted_and_killed_as_a_launched_one(tmp_path, forked):
    import subprocess

    folder = tmp_path / "src"
    folder.mkdir()
    pool = execute.KernelPool(zygote=forked)
    key = (str(folder), cache.dependencies_digest(folder, ROOT))
    pool.prepare(*key)
    try:
        kernel = _kernel(pool, key)
        pid = kernel.km.provisioner.pid
        assert isinstance(kernel.km.provisioner.process, zygote.ForkedKernel if forked else subprocess.Popen)
        assert os.getpgid(pid) == pid  # a session (and group) of its own: signals reach its group

        async def interrupted():
            kc = kernel.kc
            msg_id = kc.execute("import time\nprint('sleeping', flush=True)\ntime.sleep(60)",
                                stop_on_error=False)  # the next request is not aborted
            while True:  # interrupted once it sleeps, not before
                msg = await kc.get_iopub_msg(timeout=30)
                if msg["msg_type"] == "stream" and "sleeping" in msg["content"]["text"]:
                    break
            await kernel.km.interrupt_kernel()
            while True:
                reply = await kc.get_shell_msg(timeout=30)
                if reply["parent_header"].get("msg_id") == msg_id:
                    return reply["content"]

        content = pool._call(interrupted())
        assert content["status"] == "error" and content["ename"] == "KeyboardInterrupt"
        assert pool._call(kernel.km.is_alive())  # interrupted, not dead
        reply = pool._call(kernel.kc.execute_interactive("1 + 1", timeout=30))
        assert reply["content"]["status"] == "ok"
        pool._call(kernel.stop())
        assert not pool._call(kernel.km.is_alive())
        assert gone(pid)  # killed and reaped: no zombie

        # a kernel killed from outside: its manager sees it dead, and nothing is left
        other = _kernel(pool, key)
        other_pid = other.km.provisioner.pid
        os.kill(other_pid, signal.SIGKILL)
        deadline = time.monotonic() + 10
        while pool._call(other.km.is_alive()) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not pool._call(other.km.is_alive())
        assert other.km.provisioner.process.returncode == -signal.SIGKILL
        pool._call(other.stop())
        assert gone(other_pid)
        if not forked:
            return

        # a kernel still running when its zygote stops (its build is gone) is killed with it
        left = _kernel(pool, key)
        left_pid = left.km.provisioner.pid
        forked = pool.zygote
        forked.stop()
        assert gone(left_pid) and gone(forked.process.pid)
        assert not pool._call(left.km.is_alive())
        pool._call(left.stop())
    finally:
        pool.close()


def test_a_source_that_kills_its_kernel_says_the_same_from_a_fork_and_from_a_launched_kernel(tmp_path):
    sources = tmp_path / "src"
    source(sources, "dies", "import os, sys\nprint('last words', file=sys.__stderr__, flush=True)\nos._exit(3)")
    messages = []
    for name, use in [("forked", True), ("launched", False)]:
        pool = execute.KernelPool(zygote=use)
        try:
            with pytest.raises(BuildError) as exc:
                run(sources, tmp_path / name, pool)
        finally:
            pool.close()
        messages.append(str(exc.value))
    assert messages[0] == messages[1]
    assert "killed the kernel" in messages[0] and "last words" in messages[0]


def test_a_zygote_killed_during_a_build_leaves_launched_kernels_and_no_orphan(tmp_path):
    folder = tmp_path / "src"
    folder.mkdir()
    pool = execute.KernelPool()
    key = (str(folder), cache.dependencies_digest(folder, ROOT))
    pool.prepare(*key)
    try:
        forked = _kernel(pool, key)
        forked_pid = forked.km.provisioner.pid
        pool.zygote.process.kill()  # as if it crashed
        pool.zygote.process.wait()
        # its kernel dies with it (ipykernel's parent poller): its manager sees it dead
        assert gone(forked_pid)
        deadline = time.monotonic() + 10
        while pool._call(forked.km.is_alive()) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not pool._call(forked.km.is_alive())
        pool._call(forked.stop())
        launched = _kernel(pool, key)  # the zygote cannot fork: launched as without one
        assert not isinstance(launched.km.provisioner.process, zygote.ForkedKernel)
        assert pool.zygote.failure
        reply = pool._call(launched.kc.execute_interactive("1 + 1", timeout=30))
        assert reply["content"]["status"] == "ok"
        launched_pid = launched.km.provisioner.pid
        pool._call(launched.stop())
        assert gone(launched_pid)
    finally:
        pool.close()


DRAW_SCHEMATIC = """
import sys
from mdof.report import execute
if sys.argv[1] == "warm":
    exec(execute.WARM_UP)
import mdof
from mdof.draw import plot_schematic, save_svg
d = mdof.derive("derivations/systems/sistema_1.yaml")
save_svg(plot_schematic(d.model, lang="es").figure, sys.argv[2], svg_id="sistema_1-esquema-es")
"""


def test_the_warm_ups_figure_leaves_the_bytes_of_a_sources_figures_as_a_bare_interpreter_draws_them(tmp_path):
    """The warm-up saves a small figure so that matplotlib's fonts and mathtext parser are
    ready in every kernel; what it leaves behind is caches only: sistema_1's schematic after it
    is byte for byte the one an interpreter that never ran it draws."""
    import subprocess
    import sys

    saved = {}
    for how in ("warm", "bare"):
        path = tmp_path / f"{how}.svg"
        result = subprocess.run([sys.executable, "-c", DRAW_SCHEMATIC, how, str(path)], cwd=ROOT,
                                capture_output=True, text=True, timeout=300)
        assert result.returncode == 0 and not result.stderr, result.stderr
        saved[how] = path.read_bytes()
    assert b"<svg" in saved["bare"] and saved["warm"] == saved["bare"]
