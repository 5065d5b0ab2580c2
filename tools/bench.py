"""make bench: an n-mass chain through both routes, the agreement check (every stage, the exact
one included) and the linearisation, beside sympy.physics.mechanics.LagrangesMethod and
KanesMethod on the same chain. Prints a table and the growth exponent of the engine; then the
systems on a cart (:data:`CARTS`: sympy's n_link_pendulum_on_cart for n = 1, 2, 3 as model
files, and two bobs hanging from a free cart), beside sympy's own model (``--no-carts`` skips
them; ``--write-models DIR`` writes their model files).

Times are CPU seconds of this process (``time.process_time``), the least of a few repeats, with
sympy's cache cleared before every run; wall seconds (``perf_counter``) are printed beside them,
and the ratio is taken within the same run. Usage: ``tools/bench.py [N ...]``; ``--lm-up-to N``
sets the largest chain given to LagrangesMethod (100: its time grows roughly as n³).

After the engine table, a report table (``--no-report`` skips it, ``--report-only`` skips the
engine): a clean build of the report (every source, mkdocs), a build with nothing changed, one
source edited (make report after an edit) and the slowest source alone, beside
the floor measured in the same run: an empty kernel that imports sympy, numpy, scipy,
matplotlib and mdof (and, for the build with nothing changed, the bare interpreter: ``python
-c pass``, least of 5, the build least of 5); and the live preview's refresh, measured on ``make serve`` itself (its
kernels ready, from the write of a file to the swapped ``site/``), for each edit of
:data:`PREVIEW_EDITS` (sistema_1's initial condition, which changes one figure of the page,
the others coming from the store of saved SVGs; k in its ``analysis:``; a spring's stiffness,
which changes every figure; its title; a page of ``docs/``) and a new model file.
Builds go to a temporary folder (a copy of ``derivations/``), never to ``site/`` or
``figures/``. Times are wall seconds, with the CPU seconds of the builder's processes in
brackets: the builder runs its kernels itself and waits for them, so they are counted
(``RUSAGE_CHILDREN``); for the preview, the CPU of serve's process tree (``/proc``). Then
the figures table of ``tools/bench_figures.py`` (the figures of a system page alone, beside the same figures at
32edf26, before issue #12, taken from the repository's history and run alternating with this
checkout; ``--no-figures`` skips it).
"""
from __future__ import annotations

import math
import os
import sys
import time

# One BLAS thread: the agreement check solves small dense systems, and on a shared machine a pool
# of spinning BLAS threads costs far more than the solve itself.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import sympy as sp  # noqa: E402
from sympy.core.cache import clear_cache  # noqa: E402
from sympy.physics import mechanics as me  # noqa: E402

from mdof import FreeBodyMethod, LagrangeMethod, agree, linearize, model_from_dict  # noqa: E402

SIZES = [3, 10, 30, 100, 300, 1000]
LM_UP_TO = 100


def chain(n: int) -> dict:
    """wall – k – m – k – m … – m – k – wall, n blocks on a smooth floor."""
    coords = {f"x{i}": {"latex": f"x_{{{i}}}"} for i in range(1, n + 1)}
    bodies = {f"b{i}": {"mass": "m", "block": {"coordinate": f"x{i}", "at": [2 * i, 0]}} for i in range(1, n + 1)}
    ends = ["A"] + [f"b{i}" for i in range(1, n + 1)] + ["B"]
    springs = {f"k{i}": {"between": [ends[i], ends[i + 1]], "stiffness": "k"} for i in range(n + 1)}
    return {"name": f"chain_{n}", "parameters": {"m": "m", "k": "k"}, "coordinates": coords,
            "bodies": bodies, "points": {"A": {"at": [0, 0]}, "B": {"at": [2 * n + 2, 0]}},
            "springs": springs}


def pendulum_on_cart(n: int, hanging: bool = False) -> dict:
    """sympy.physics.mechanics.models.n_link_pendulum_on_cart(n) as a model file: a cart q0 on a
    smooth floor pushed by F(t), carrying n bobs m1 … mn on massless links l0 … l(n−1), each
    angle q_i measured from the upward vertical (the pendulum inverted, as sympy's model;
    ``hanging=True``: from the downward vertical, the bobs hanging below the cart)."""
    s = "+" if hanging else "-"
    up = "-" if hanging else "+"
    params = {"m0": {"latex": "m_{0}"}, **{f"m{i}": {"latex": f"m_{{{i}}}"} for i in range(1, n + 1)},
              **{f"l{i}": {"latex": f"l_{{{i}}}"} for i in range(n)}, "g": {"latex": "g"}}
    bodies = {"cart": {"mass": "m0", "block": {"coordinate": "q0", "at": [0, 0]}}}
    joints = {}
    x, y, prev = "q0", "0", "A"
    for i in range(1, n + 1):
        x, y = f"{x} {s} l{i - 1}*sin(q{i})", f"{y} {up} l{i - 1}*cos(q{i})"
        bodies[f"bob{i}"] = {"mass": f"m{i}", "position": [x, y], "shape": {"type": "bob"}}
        joints[f"T{i}"] = {"type": "link", "body": f"bob{i}", "at": prev}
        prev = f"bob{i}"
    return {"name": f"{'bobs' if hanging else 'pendulum'}_on_cart_{n}", "parameters": params,
            "coordinates": {f"q{i}": {"latex": f"q_{{{i}}}"} for i in range(n + 1)},
            "inputs": {"F": {"latex": "F"}}, "gravity": "g", "bodies": bodies,
            "points": {"A": {"body": "cart", "at": [0, 0]}}, "joints": joints,
            "forces": {"F": {"point": "cart", "magnitude": "F(t)", "direction": [1, 0], "latex": "F(t)"}}}


#: The systems on a cart of make bench: (label, model, the sympy model to compare with or None).
CARTS = [(f"n-link pendulum on a cart, n = {n}", lambda n=n: pendulum_on_cart(n), n) for n in (1, 2, 3)] + \
    [("two bobs hanging from a free cart", lambda: pendulum_on_cart(2, hanging=True), None)]


def cart_ours(make) -> dict:
    """CPU and wall seconds to read and derive a system by both routes, then to prove the
    agreement (every stage) and linearise; what the exact stage proved."""
    clear_cache()
    c0, w0 = _clock()
    model = model_from_dict(make())
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)
    fbd.mass_matrix, lag.mass_matrix
    c1, w1 = _clock()
    result = agree(fbd, lag)
    linearize(model, lag)
    c2, w2 = _clock()
    return {"derive": c1 - c0, "total": c2 - c0, "derive_wall": w1 - w0, "total_wall": w2 - w0,
            "proved": result.proved}


def cart_sympy(n: int) -> dict:
    """sympy's own model (KanesMethod), its equations formed."""
    from sympy.physics.mechanics import models

    clear_cache()
    c0, w0 = _clock()
    kane = models.n_link_pendulum_on_cart(n)
    kane.mass_matrix_full, kane.forcing_full
    c1, w1 = _clock()
    return {"total": c1 - c0, "total_wall": w1 - w0}


def write_models(folder: str) -> None:
    """The systems on a cart as model files (YAML), to derive with ``mdof derive``."""
    import yaml

    os.makedirs(folder, exist_ok=True)
    for _, make, _ in CARTS:
        model = make()
        path = os.path.join(folder, model["name"] + ".yaml")
        with open(path, "w", encoding="utf-8") as f:
            yaml.safe_dump(model, f, sort_keys=False, allow_unicode=True)
        print(path)


def carts_table() -> None:
    print()
    print("Systems on a cart (sympy.physics.mechanics.models.n_link_pendulum_on_cart): both routes, "
          "the agreement (exact stage included) and the linearisation; CPU seconds, wall in brackets.")
    print()
    head = f"{'system':<38}  {'derive (s)':>14}  {'+ agree + lin. (s)':>19}  {'exact':>7}  {'sympy model (s)':>16}"
    print(head)
    print("-" * len(head), flush=True)
    for label, make, n in CARTS:
        r = cart_ours(make)
        peer = "—"
        if n is not None:
            k = cart_sympy(n)
            peer = f"{k['total']:.2f} [{k['total_wall']:.1f}]"
        print(f"{label:<38}  {r['derive']:>7.2f} [{r['derive_wall']:>4.1f}]  {r['total']:>10.2f} [{r['total_wall']:>5.1f}]  "
              f"{'proved' if r['proved'] else 'partial':>7}  {peer:>16}", flush=True)


def _clock() -> tuple[float, float]:
    return time.process_time(), time.perf_counter()


def ours(n: int) -> dict[str, float]:
    """Seconds (CPU and wall) to read the chain and derive it by both routes, then in all with
    the agreement check (numeric points, expand, exact test) and the linearisation."""
    clear_cache()
    c0, w0 = _clock()
    model = model_from_dict(chain(n))
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)
    fbd.mass_matrix, lag.mass_matrix
    c1, w1 = _clock()
    result = agree(fbd, lag)
    lin = linearize(model, lag)
    c2, w2 = _clock()
    assert result.holds and result.identity and lin.K.shape == (n, n)
    assert [name for name, ok, _ in result.checks if ok] == [name for name, _, _ in result.checks]
    return {"derive": c1 - c0, "total": c2 - c0, "derive_wall": w1 - w0, "total_wall": w2 - w0}


def mechanics(n: int) -> dict[str, float]:
    clear_cache()
    c0, w0 = _clock()
    m, k = sp.symbols("m k", positive=True)
    q = me.dynamicsymbols(f"x1:{n + 1}")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    parts = []
    for i in range(n):
        P = O.locatenew(f"P{i}", q[i] * N.x)
        P.set_vel(N, q[i].diff() * N.x)
        p = me.Particle(f"p{i}", P, m)
        parts.append(p)
    ext = [0] + list(q) + [0]
    V = sum(k * (ext[i + 1] - ext[i]) ** 2 / 2 for i in range(n + 1))
    L = me.Lagrangian(N, *parts) - V
    lm = me.LagrangesMethod(L, q)
    lm.form_lagranges_equations()
    lm.mass_matrix, lm.forcing
    c1, w1 = _clock()
    return {"total": c1 - c0, "total_wall": w1 - w0}


def kane(n: int) -> dict[str, float]:
    """The same chain by sympy.physics.mechanics.KanesMethod (each spring's force on its
    particles), its mass matrix and forcing formed."""
    clear_cache()
    c0, w0 = _clock()
    m, k = sp.symbols("m k", positive=True)
    q = me.dynamicsymbols(f"x1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    parts, loads = [], []
    ext = [0] + list(q) + [0]
    for i in range(n):
        P = O.locatenew(f"P{i}", q[i] * N.x)
        P.set_vel(N, u[i] * N.x)
        parts.append(me.Particle(f"p{i}", P, m))
        loads.append((P, (-k * (ext[i + 1] - ext[i]) + k * (ext[i + 2] - ext[i + 1])) * N.x))
    km = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)])
    km.kanes_equations(parts, loads)
    km.mass_matrix, km.forcing
    c1, w1 = _clock()
    return {"total": c1 - c0, "total_wall": w1 - w0}


def best(run, n: int, repeats: int) -> dict[str, float]:
    """Each figure the least over the repeats (noise on a shared machine only adds)."""
    runs = [run(n) for _ in range(repeats)]
    return {key: min(r[key] for r in runs) for key in runs[0]}


def _repeats(n: int) -> int:
    return 3 if n <= 100 else 1


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: What the floor's kernel imports: what a source needs to derive, solve and draw. scipy.linalg by
#: name: mdof imports it only when the modes are computed, and a floor without it would be 0.3 s
#: lower than the one the preview's rows were measured against before (the kernels' warm-up,
#: mdof.report.execute.WARM_UP, imports it too).
FLOOR_CODE = ("import sympy, numpy, scipy, scipy.linalg, matplotlib, matplotlib.pyplot, mdof, mdof.draw, "
              "mdof.report.narration")


def _children_cpu() -> float:
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def floor() -> dict[str, float]:
    """Seconds to start a kernel of this environment, import what a source imports, and stop it."""
    from jupyter_client.manager import KernelManager

    c0, w0 = _children_cpu(), time.perf_counter()
    import tempfile

    sock = tempfile.mkdtemp(prefix="mdof-floor-")
    km = KernelManager(kernel_name="python3", transport="ipc", ip=os.path.join(sock, "k"))
    km.start_kernel(env={**os.environ, "MPLBACKEND": "Agg"})
    kc = km.client()
    kc.start_channels()
    kc.wait_for_ready(timeout=120)
    try:
        reply = kc.execute_interactive(FLOOR_CODE, timeout=120, output_hook=lambda msg: None)
        assert reply["content"]["status"] == "ok", reply["content"]
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
        import shutil

        shutil.rmtree(sock, ignore_errors=True)
    return {"wall": time.perf_counter() - w0, "cpu": _children_cpu() - c0}


def interpreter() -> dict[str, float]:
    """Seconds to start this environment's interpreter and stop it (``python -c pass``): what a
    build with nothing changed cannot go below."""
    import subprocess

    c0, w0 = _children_cpu(), time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    return {"wall": time.perf_counter() - w0, "cpu": _children_cpu() - c0}


def build(tmp: str, *extra: str) -> dict[str, float]:
    """One run of the builder on the copy in ``tmp``: wall and CPU seconds, the sources' times."""
    import re
    import subprocess

    cmd = [sys.executable, os.path.join(ROOT, "tools", "build_report.py"), "--sources", os.path.join(tmp, "derivations"),
           "--build", os.path.join(tmp, "build"), "--site", os.path.join(tmp, "site"),
           "--figures", os.path.join(tmp, "figures"), *extra]
    c0, w0 = _children_cpu(), time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - w0, _children_cpu() - c0
    if out.returncode:
        raise SystemExit(f"bench: the build failed:\n{out.stderr}")
    ran = {m.group(1): float(m.group(2)) for m in re.finditer(r"report: (\S+): ran in ([0-9.]+) s", out.stdout + out.stderr)}
    return {"wall": wall, "cpu": cpu, "ran": ran}


def _edit(tmp: str, name: str) -> None:
    with open(os.path.join(tmp, "derivations", name), "a", encoding="utf-8") as f:
        f.write(f"\n# %%\n_bench_edit = {time.perf_counter_ns()}\n")


def _tree_cpu(pid: int) -> float:
    """CPU seconds of ``pid`` and its descendants, those that ended and were waited for
    included (``cutime``/``cstime`` of /proc/PID/stat): the build server's kernels."""
    ticks = os.sysconf("SC_CLK_TCK")
    stats: dict[int, tuple[int, float]] = {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        stats[int(name)] = (int(fields[1]), sum(int(x) for x in fields[11:15]) / ticks)
    total, todo = 0.0, [pid]
    while todo:
        p = todo.pop()
        total += stats.get(p, (0, 0.0))[1]
        todo.extend(child for child, (parent, _) in stats.items() if parent == p)
    return total


class Preview:
    """``make serve`` on the copy in ``tmp`` (a free port): its lines with their arrival times."""

    def __init__(self, tmp: str):
        import queue
        import subprocess
        import threading

        cmd = [sys.executable, "-u", "-m", "mdof.report.serve", "--port", "0",
               "--sources", os.path.join(tmp, "derivations"), "--docs", os.path.join(tmp, "docs"), "--build", os.path.join(tmp, "build"),
               "--site", os.path.join(tmp, "site"), "--figures", os.path.join(tmp, "figures")]
        self.proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.lines: queue.Queue = queue.Queue()
        self.log: list[str] = []

        def read() -> None:
            for line in self.proc.stdout:
                self.lines.put((time.perf_counter(), line))
            self.lines.put((time.perf_counter(), None))

        threading.Thread(target=read, daemon=True).start()

    def wait_for(self, *starts: str, containing: str = "", timeout: float = 600) -> float:
        """The arrival time of the next line that starts with one of ``starts`` (and holds
        ``containing``)."""
        import queue

        end = time.perf_counter() + timeout
        while True:
            try:
                at, line = self.lines.get(timeout=max(0.1, end - time.perf_counter()))
            except queue.Empty:
                line = None
            if line is None:
                self.stop()
                raise SystemExit("bench: make serve stopped or did not answer:\n" + "".join(self.log[-30:]))
            self.log.append(line)
            if line.startswith(("serve: the build failed", "report: error")):
                self.stop()
                raise SystemExit("bench: the preview's build failed:\n" + "".join(self.log[-30:]))
            if line.startswith(starts) and containing in line:
                return at

    def stop(self) -> None:
        import signal

        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=60)
            except Exception:  # noqa: BLE001
                self.proc.kill()


#: The preview's edits, each a file of the copy (from its root) and a pair of texts written in
#: turn: sistema_1's initial condition (the free response and its caption change: one figure of
#: five, the rest copied from the store of saved SVGs), the value of k in its ``analysis:`` (the
#: results page), the stiffness of a spring (every equation, table and figure of the page), its
#: title (every page's navigation), and a page of ``docs/`` (no source runs).
PREVIEW_EDITS = {
    "initial": ("derivations/systems/sistema_1.yaml", "initial: {x1: 0.01}", "initial: {x1: 0.015}"),
    "analysis": ("derivations/systems/sistema_1.yaml", "k: {value: 800, unit: N/m}", "k: {value: 900, unit: N/m}"),
    "spring": ("derivations/systems/sistema_1.yaml", "k3: {between: [b2, b3], stiffness: k}",
               "k3: {between: [b2, b3], stiffness: 3*k}"),
    "title": ("derivations/systems/sistema_1.yaml", 'es: "Sistema 1: cadena de tres masas"',
              'es: "Sistema 1: cadena de tres bloques"'),
    "docs": ("docs/index.es.md", "# 1. Introducción", "# 1. Introducción general"),
}
#: What each row of the table says.
PREVIEW_ROWS = {
    "initial": "sistema_1's initial condition (1 figure of 5)",
    "analysis": "k in sistema_1's analysis: (results page)",
    "spring": "a spring's stiffness (every figure changes)",
    "title": "sistema_1's title (every page's navigation)",
    "docs": "a page of docs/ (index.es.md)",
    "new": "a new model file, to its first pages",
    "new_whole": "a new model file, to its whole chapter",
}
#: The line the preview prints when a new chapter's first pages are in place, before the whole
#: site: the "new" row stops there (its CPU, in brackets, is the whole build's), "new_whole" at
#: the whole site.
FIRST_PAGES = "serve: the first pages of"
#: The model files the "new" row adds: what ``mdof new`` writes, under a stem of its own, one
#: stem for each repeat (:func:`new_stem`). Written again under one stem, the second write found
#: the chapter's result in the cache of the first (its source did not run: 4.1 s beside the
#: first's 10.1 s on 18 December 2026), and the least of the repeats was that cached write,
#: which no student adding a file waits for.
NEW_STEM = "bench_new_system"


def new_stem(repeat: int) -> str:
    """The stem of the model file the ``repeat``-th write of the "new" row adds (from 0)."""
    return f"{NEW_STEM}_{repeat + 1}"


def preview(tmp: str, edits: list[str], repeats: int = 2) -> dict[str, dict[str, float]]:
    """The live preview's refresh: ``make serve`` running on the copy in ``tmp`` with its kernels
    ready; each of :data:`PREVIEW_EDITS` named in ``edits`` written ``repeats`` times, back and
    forth, and (``"new"`` in ``edits``) a new model file written, then removed (a file of another
    stem at each repeat, :func:`new_stem`, so that each is built from nothing); wall seconds from
    the write to the line saying the new ``site/`` is in place (printed after the swap), and the
    CPU seconds of serve's processes (the build server and its kernels) meanwhile; the least of
    the repeats for each edit."""
    originals: dict[str, str] = {}
    for name in edits:
        if name == "new":
            continue
        rel, old, _ = PREVIEW_EDITS[name]
        path = os.path.join(tmp, rel)
        if path not in originals:
            with open(path, encoding="utf-8") as f:
                originals[path] = f.read()
        if old not in originals[path]:
            raise SystemExit(f"bench: {old!r} is not in {rel}; update tools/bench.py")
    run = Preview(tmp)
    runs: dict[str, list[dict[str, float]]] = {name: [] for name in edits}
    if "new" in edits:
        runs["new_whole"] = []
    texts = dict(originals)
    # The preview says its kernels are ready once for each build that took some (it starts new
    # ones then): the first build, and every rebuild that ran a source. A rebuild that ran none (a
    # page of docs/) starts none and says nothing, so the bench waits only for the announcements
    # it is owed (waiting for one after the docs edit hung until wait_for's timeout).
    owed = [1]

    def announced() -> int:
        return sum(1 for line in run.log if line.startswith("serve: ") and " ready (started" in line)

    def write(path: str, text: str | None) -> dict[str, float]:
        c0 = _tree_cpu(run.proc.pid)
        seen = len(run.log)
        w0 = time.perf_counter()
        if text is None:
            os.remove(path)
        else:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        first = None  # a new chapter's first pages, in place before the whole site (mdof.report.first_pages)
        while True:
            w1 = run.wait_for("serve: site rebuilt", "serve: nothing on the site changed", FIRST_PAGES)
            if not run.log[-1].startswith(FIRST_PAGES):
                break
            first = w1
        if any(line.startswith("report: ") and line.rstrip().endswith(": running ...") for line in run.log[seen:]):
            owed[0] += 1
        return {"wall": w1 - w0, "cpu": _tree_cpu(run.proc.pid) - c0, **({"first": first - w0} if first else {})}

    def measured(name: str, result: dict[str, float]) -> None:  # as it goes: a long run shows where it is
        runs[name].append(result)
        print(f"bench: preview {name}: {result['wall']:.1f} s [{result['cpu']:.1f}]", file=sys.stderr, flush=True)

    def ready() -> None:
        while announced() < owed[0]:  # the preview waits for an edit with its kernels ready
            run.wait_for("serve: ", containing=" ready (started")
        time.sleep(0.5)

    try:
        run.wait_for("serve: http://")
        for name in edits:
            if name == "new":
                from mdof.new import template
                for i in range(repeats):  # each a file never built: the first write of a new system
                    new = os.path.join(tmp, "derivations", "systems", f"{new_stem(i)}.yaml")
                    ready()
                    result = write(new, template(new_stem(i)))
                    measured(name, {"wall": result.get("first", result["wall"]), "cpu": result["cpu"]})
                    measured("new_whole", {"wall": result["wall"], "cpu": result["cpu"]})
                    ready()
                    write(new, None)
                continue
            rel, old, changed = PREVIEW_EDITS[name]
            path = os.path.join(tmp, rel)
            for i in range(repeats):
                ready()
                a, b = (old, changed) if i % 2 == 0 else (changed, old)
                texts[path] = texts[path].replace(a, b)
                measured(name, write(path, texts[path]))
            if repeats % 2:  # back to the original text before the next edit
                ready()
                texts[path] = texts[path].replace(changed, old)
                write(path, texts[path])
    finally:
        run.stop()
        for path, text in originals.items():
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
    return {name: min(r, key=lambda r: r["wall"]) for name, r in runs.items()}


def report_table() -> None:
    import shutil
    import tempfile

    print()
    print("Report: wall seconds (CPU seconds of the builder's or the preview's processes, kernels "
          "included, in brackets), least of 2 for the short rows; ratios in the same run.")
    print()
    with tempfile.TemporaryDirectory(prefix="mdof-bench-") as tmp:
        shutil.copytree(os.path.join(ROOT, "derivations"), os.path.join(tmp, "derivations"),
                        ignore=shutil.ignore_patterns("figures", "__pycache__"))
        shutil.copytree(os.path.join(ROOT, "docs"), os.path.join(tmp, "docs"))  # the docs edit's copy
        fl = min((floor() for _ in range(2)), key=lambda r: r["wall"])
        bare = min((interpreter() for _ in range(5)), key=lambda r: r["wall"])
        clean = build(tmp, "--force")
        slow_name = max(clean["ran"], key=clean["ran"].get) if clean["ran"] else None
        same = min((build(tmp) for _ in range(5)), key=lambda r: r["wall"])
        edits = []
        for _ in range(2):
            _edit(tmp, "sistema_1.py")
            edits.append(build(tmp))
        edit = min(edits, key=lambda r: r["wall"])
        live = preview(tmp, [*PREVIEW_EDITS, "new"])
        slow = None
        if slow_name:
            _edit(tmp, os.path.basename(slow_name))
            slow = build(tmp)
    def cell(r):
        return f"{r['wall']:.1f} [{r['cpu']:.1f}]"
    head = f"{'':<50}{'seconds':>16}  {'ratio':>22}"
    print(head)
    print("-" * len(head))
    print(f"{'floor: empty kernel + imports':<50}{cell(fl):>16}")
    if slow is not None:
        print(f"{'slowest source alone (' + os.path.basename(slow_name) + ', + mkdocs)':<50}{cell(slow):>16}")
        print(f"{'clean build (every source, mkdocs)':<50}{cell(clean):>16}  "
              f"{clean['wall'] / slow['wall']:>8.2f} × slowest source (goal ≤ 2.5)")
    print(f"{'bare interpreter (python -c pass)':<50}{cell(bare):>16}")
    print(f"{'nothing changed':<50}{cell(same):>16}  {same['wall'] / fl['wall']:>8.2f} × floor, "
          f"{same['wall'] - bare['wall']:.2f} s beyond the bare interpreter (goal ≤ 0.5)")
    print(f"{'one source edited (sistema_1.py, make report)':<50}{cell(edit):>16}  {edit['wall'] / fl['wall']:>8.2f} × floor")
    print(f"{'':<50}ran: {', '.join(os.path.basename(k) for k in edit['ran']) or 'nothing'}")
    preview_rows(live, fl)
    if clean["ran"]:
        print()
        print("clean build, each source's own wall seconds (two at a time): "
              + ", ".join(f"{os.path.basename(k)} {v:.1f}" for k, v in sorted(clean["ran"].items(), key=lambda kv: -kv[1])))


def _cell(r: dict[str, float]) -> str:
    return f"{r['wall']:.1f} [{r['cpu']:.1f}]"


def preview_rows(live: dict[str, dict[str, float]], fl: dict[str, float]) -> None:
    """The rows of the live preview's refresh, each beside the floor ``fl`` of the same run."""
    print("preview refresh (make serve: warm kernels; from the write of a file to site/ swapped)")
    for name, what in PREVIEW_ROWS.items():
        if name in live:
            print(f"{'  ' + what:<50}{_cell(live[name]):>16}  {live[name]['wall'] / fl['wall']:>8.2f} × floor (goal ≤ 2)")


def preview_table(repeats: int = 2) -> None:
    """``--preview-only``: the floor and the preview's rows alone (the least of ``repeats``
    writes of each edit), on a copy built once first (as ``make serve`` after ``make report``)."""
    import shutil
    import tempfile

    print()
    print("Preview: wall seconds (CPU seconds of the preview's processes, kernels included, in "
          f"brackets), least of {repeats}; ratios in the same run.")
    print()
    with tempfile.TemporaryDirectory(prefix="mdof-bench-") as tmp:
        shutil.copytree(os.path.join(ROOT, "derivations"), os.path.join(tmp, "derivations"),
                        ignore=shutil.ignore_patterns("figures", "__pycache__"))
        shutil.copytree(os.path.join(ROOT, "docs"), os.path.join(tmp, "docs"))
        fl = min((floor() for _ in range(2)), key=lambda r: r["wall"])
        first = build(tmp)
        live = preview(tmp, [*PREVIEW_EDITS, "new"], repeats)
        fl = min([fl, floor()], key=lambda r: r["wall"])  # the floor on both sides of the preview
    print(f"{'floor: empty kernel + imports':<50}{_cell(fl):>16}")
    print(f"{'clean build of the copy, before the preview':<50}{_cell(first):>16}")
    preview_rows(live, fl)


def figures_table() -> None:
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import bench_figures

    print()
    bench_figures.table()


def main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="tools/bench.py", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sizes", nargs="*", type=int, metavar="N", help=f"chain sizes (default: {' '.join(map(str, SIZES))})")
    parser.add_argument("--lm-up-to", type=int, default=LM_UP_TO, metavar="N",
                        help=f"the largest chain given to LagrangesMethod (default: {LM_UP_TO})")
    parser.add_argument("--no-report", action="store_true", help="skip the report table (and the figures table)")
    parser.add_argument("--report-only", action="store_true", help="skip the engine table")
    parser.add_argument("--no-figures", action="store_true", help="skip the figures table")
    parser.add_argument("--no-carts", action="store_true", help="skip the table of the systems on a cart")
    parser.add_argument("--preview-only", action="store_true",
                        help="only the live preview's rows (make serve, each edit beside the floor)")
    parser.add_argument("--repeats", type=int, default=2, metavar="N",
                        help="writes of each edit of the preview, the least taken (default: 2)")
    parser.add_argument("--write-models", metavar="DIR", help="write the model files of the systems on a cart "
                        "to DIR and stop")
    args = parser.parse_args(argv)
    report, engine, figures, carts = not args.no_report, not args.report_only, not args.no_figures, not args.no_carts
    if args.write_models:
        write_models(args.write_models)
        return 0
    if args.preview_only:
        preview_table(max(1, args.repeats))
        return 0
    if not engine:
        report_table()
        if figures:
            figures_table()
        return 0
    lm_up_to = args.lm_up_to
    sizes = args.sizes or SIZES
    ours(3)  # imports and first-call set-up out of the way
    print("n-mass chain: both routes derived, then proven to agree (numeric points, expand, exact) "
          "and linearised.")
    print("CPU seconds of this process, least of 3 runs (1 for n > 100), sympy's cache cleared "
          "before each; wall seconds in brackets.")
    print()
    head = (f"{'n':>5}  {'derive (s)':>16}  {'+ agree + linearise (s)':>24}  {'LagrangesMethod (s)':>20}  {'ratio':>6}"
            f"  {'KanesMethod (s)':>18}  {'ratio':>6}")
    print(head)
    print("-" * len(head), flush=True)
    totals: dict[int, float] = {}
    skipped = []
    for n in sizes:
        r = best(ours, n, _repeats(n))
        totals[n] = r["total"]
        derive = f"{r['derive']:.3f} [{r['derive_wall']:.2f}]"
        total = f"{r['total']:.3f} [{r['total_wall']:.2f}]"
        peers = []
        for run in (mechanics, kane):
            if n <= lm_up_to:
                lm = best(run, n, 1 if n >= 100 else _repeats(n))
                peers += [f"{lm['total']:.3f} [{lm['total_wall']:.1f}]", f"{lm['total'] / r['total']:.1f}"]
            else:
                peers += ["—", "—"]
        if n > lm_up_to:
            skipped.append(n)
        print(f"{n:>5}  {derive:>16}  {total:>24}  {peers[0]:>20}  {peers[1]:>6}  {peers[2]:>18}  {peers[3]:>6}", flush=True)
    print()
    if skipped:
        print(f"LagrangesMethod and KanesMethod are left out for n = {', '.join(map(str, skipped))}: their time "
              f"grows roughly as n³ (minutes at n = 300); the rows there time the engine alone.")
    big = sorted(totals)[-2:]
    if len(big) == 2 and big[0] > 0 and totals[big[0]] > 0:
        a, b = big
        slope = math.log(totals[b] / totals[a]) / math.log(b / a)
        print(f"growth exponent of the engine (slope of log time vs log n, n = {a} → {b}): {slope:.2f}")
    if carts:
        carts_table()
    if report:
        report_table()
        if figures:
            figures_table()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
