"""Time the figures of system pages: every ``figure(...)`` call of a literate source (draw and
save, in every language), the derivation and the rest of the source left out.

    .venv/bin/python tools/bench_figures.py [STEM ...] [--repeats N] [--out DIR] [--profile FILE]
        [--root DIR] [--against DIR]

Each run executes ``derivations/STEM.py`` in a fresh process (the build runs each source in a
kernel of its own, so first-use costs such as loading fonts count) with
:func:`mdof.report.literate.figure` wrapped by a clock; the figure seconds are the sum over the
source's figures. A row is the least of ``--repeats`` runs (3; noise on a shared machine only
adds). ``--out DIR`` keeps the SVGs (``DIR/STEM/*.svg``) to compare bytes; ``--profile FILE``
profiles the figure calls alone of one run (cProfile, ``pstats`` format); ``--root DIR`` runs
another checkout (its ``src/`` and ``derivations/``, e.g. ``git archive f269838`` unpacked);
``--against DIR`` alternates runs of this checkout with runs of DIR, so that both see the same
load, and prints their ratio. Default stems: ``sistema_1`` and ``example_7_2``.

Without ``--against`` (and ``tools/bench.py``, which prints this table too) the baseline is
the repository at :data:`BASE_COMMIT`, before any work of issue #12, taken from its own history
(``git archive``) into a temporary folder and run alternating with this checkout: the ratio is
measured in one run, on one load. Where git or that commit is missing (an archive without
``.git``, a shallow clone), the table says so and falls back to :data:`RECORDED`.
``--no-baseline`` times this checkout alone.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STEMS = ["sistema_1", "example_7_2"]
#: The commit issue #12 ("Speed") was filed against: the parent of its first commit (035cba3).
BASE_COMMIT = "32edf26"
#: Figure CPU seconds at :data:`BASE_COMMIT`, least of 3 runs alternating with the branch's on
#: the 2-core shared machine, in its quietest run of that session (15 December 2026; busier
#: runs gave up to 3.80 and 2.70); printed only when that commit cannot be checked out, since a
#: ratio across runs on a shared machine is only a rough one.
RECORDED = {"sistema_1": 2.43, "example_7_2": 2.15}


@contextlib.contextmanager
def base_checkout(commit: str = BASE_COMMIT, root: str = ROOT):
    """A temporary folder holding ``git archive COMMIT`` of ``root``'s repository, or ``None``
    (with the reason as the second item) when git or the commit is not there."""
    git = shutil.which("git")
    if not git:
        yield None, "git is not installed"
        return
    ok = subprocess.run([git, "-C", root, "rev-parse", "--verify", "--quiet", f"{commit}^{{commit}}"],
                        capture_output=True, text=True)
    if ok.returncode:
        yield None, f"commit {commit} is not in {root} (no .git, or a shallow clone)"
        return
    with tempfile.TemporaryDirectory(prefix=f"mdof-base-{commit}-") as tmp:
        archive = subprocess.Popen([git, "-C", root, "archive", commit], stdout=subprocess.PIPE)
        untar = subprocess.run(["tar", "-x", "-C", tmp], stdin=archive.stdout, capture_output=True)
        archive.stdout.close()
        if archive.wait() or untar.returncode:
            yield None, f"git archive {commit} failed: {untar.stderr.decode(errors='replace').strip()}"
            return
        yield tmp, None


def _child(stem: str, out: str, profile: str | None, root: str) -> dict:
    """In this process: run the source, clock each figure call; return the seconds per figure."""
    import contextlib
    import runpy

    os.environ["MDOF_SOURCE_STEM"] = stem
    os.environ["MDOF_FIGURES_DIR"] = out
    import mdof.report.literate as literate

    real = literate.figure
    seconds: dict[str, list[float]] = {}
    prof = None
    if profile:
        import cProfile

        prof = cProfile.Profile()

    def clocked(name, *args, **kwargs):
        c0, t0 = time.process_time(), time.perf_counter()
        if prof:
            prof.enable()
        try:
            return real(name, *args, **kwargs)
        finally:
            if prof:
                prof.disable()
            c, w = seconds.setdefault(name, [0.0, 0.0])
            seconds[name] = [c + time.process_time() - c0, w + time.perf_counter() - t0]

    # Before the source and the narration import it: they take `figure` by name.
    literate.figure = clocked
    source = os.path.join(root, "derivations", f"{stem}.py")
    os.chdir(os.path.dirname(source))
    with open(os.devnull, "w") as null, contextlib.redirect_stdout(null):
        runpy.run_path(source, run_name="__main__")
    if prof:
        prof.dump_stats(profile)
    return seconds


def run(stem: str, out: str | None = None, profile: str | None = None, root: str = ROOT) -> dict:
    """One fresh process for ``stem``: ``{"total": s, "wall": s, "figures": {name: s}}`` (CPU
    seconds of the process but ``wall``)."""
    root = os.path.abspath(root)
    with tempfile.TemporaryDirectory(prefix="mdof-figbench-") as tmp:
        cmd = [sys.executable, os.path.abspath(__file__), "--child", stem, "--out", out or tmp, "--root", root]
        if profile:
            cmd += ["--profile", os.path.abspath(profile)]
        env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg"}
        env.pop("MDOF_SOURCE_STEM", None)
        if root != ROOT:  # the other checkout's package before the one installed here
            env["PYTHONPATH"] = os.pathsep.join([os.path.join(root, "src"), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
        r = subprocess.run(cmd, cwd=root, capture_output=True, text=True, env=env)
    if r.returncode:
        raise SystemExit(f"bench_figures: {stem} failed:\n{r.stderr}")
    figures = json.loads(r.stdout.strip().splitlines()[-1])
    return {"total": sum(c for c, _ in figures.values()), "wall": sum(w for _, w in figures.values()),
            "figures": {k: c for k, (c, _) in figures.items()}}


def table(stems=STEMS, repeats: int = 3, out: str | None = None, root: str = ROOT,
          against: str | None = None, baseline: bool = True) -> None:
    """The table. Its runs alternate with those of ``against`` (another checkout), by default
    :data:`BASE_COMMIT` taken from the repository's history (:func:`base_checkout`), so that
    both see the same load; the ratio is taken between them. ``baseline=False``: no baseline."""
    print(f"Figures of a system page: every figure() call of its source (draw + save, every language), "
          f"CPU seconds (wall in brackets), least of {repeats} fresh processes; the derivation left out.")
    if against:
        print(f"Baseline: {against}, its runs alternating with this checkout's (the same load).")
        _table(stems, repeats, out, root, against, "against")
    elif not baseline:
        _table(stems, repeats, out, root, None, None)
    else:
        with base_checkout(root=root) as (tmp, why):
            if tmp:
                print(f"Baseline: the repository before issue #12 (git archive {BASE_COMMIT}), its runs "
                      f"alternating with this checkout's (the same load); ratio = this / baseline.")
                _table(stems, repeats, out, root, tmp, f"before issue #12 ({BASE_COMMIT})")
            else:
                print(f"Baseline: NOT measured in this run ({why}); the CPU seconds recorded at "
                      f"{BASE_COMMIT} (before issue #12) on another day: the ratio is only a rough one.")
                _table(stems, repeats, out, root, None, f"recorded at {BASE_COMMIT}")


def _table(stems, repeats, out, root, against, name) -> None:
    print()
    width = max(14, len(name or "") + 2)
    head = f"{'':<44}{'seconds':>14}" + (f"{name:>{width}}{'ratio':>8}" if name else "")
    print(head)
    print("-" * len(head))
    for stem in stems:
        mine, theirs = [], []
        for _ in range(repeats):
            mine.append(run(stem, out, root=root))  # figure() writes OUT/STEM/*.svg
            if against and os.path.exists(os.path.join(against, "derivations", f"{stem}.py")):
                theirs.append(run(stem, root=against))
        r = min(mine, key=lambda r: r["total"])
        total = r["total"]
        t = min(theirs, key=lambda r: r["total"]) if theirs else None
        # the recorded seconds stand in only when no checkout was run: never in another's column
        base = t["total"] if t else RECORDED.get(stem) if (name and against is None) else None
        label = f"figures of {stem} ({len(r['figures'])}, both languages)"
        cell = f"{total:.2f} [{r['wall']:.2f}]"
        other = f"{base:.2f} [{t['wall']:.2f}]" if t else f"{base:.2f}" if base else "—"
        ratio = f"{total / base:.2f}" if base else "—"
        print(f"{label:<44}{cell:>14}" + (f"{other:>{width}}{ratio:>8}" if name else ""), flush=True)
        print("    " + ", ".join(f"{k} {v:.2f}" for k, v in sorted(r["figures"].items(), key=lambda kv: -kv[1])))
        if t:
            print("    baseline: " + ", ".join(f"{k} {v:.2f}" for k, v in sorted(t["figures"].items(), key=lambda kv: -kv[1])))


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("stems", nargs="*", default=STEMS)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out")
    ap.add_argument("--profile")
    ap.add_argument("--root", default=ROOT)
    ap.add_argument("--against")
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        print(json.dumps(_child(a.child, a.out, a.profile, a.root)))
        return 0
    out = os.path.abspath(a.out) if a.out else None
    if a.profile:
        stem = a.stems[0]
        r = run(stem, out, a.profile, a.root)
        print(f"{stem}: {r['total']:.2f} s in figures; profile in {a.profile}")
        return 0
    table(a.stems, a.repeats, out, a.root, a.against, not a.no_baseline)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
